"""The package's layers: no import circle in src/vleo, no module importing from a layer above its own, and only
vleo.plots draws (imports matplotlib).

The scan reads every module's source (no import runs): module-level and function-level imports alike, TYPE_CHECKING
ones included. `from pkg import name` is an edge to the submodule `pkg.name` where that is a module, else to `pkg`
(whose __init__ defines or re-exports `name`). The warm process's pre-import list (vleo.runtime.warm_process.PRELOAD)
names modules as strings for importlib: it is not an import of this module's code and is not scanned."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"

# lowest first: a module may import its own layer's modules and lower layers' only. `vleo` is the package root
# (its __init__ holds __version__ only)
LAYERS = (
    ("vleo", "vleo.errors", "vleo.paper", "vleo.io", "vleo.plausible", "vleo.rng"),
    ("vleo.physics",),
    ("vleo.walls",),
    ("vleo.design",),
    ("vleo.geometry",),
    ("vleo.dsmc",),
    ("vleo.aero",),
    ("vleo.orbit",),
    ("vleo.uncertainty",),
    ("vleo.study",),
    ("vleo.plots",),
    ("vleo.runtime",),
    ("vleo.preflight", "vleo.first_run", "vleo.commands"),
    ("vleo.cli", "vleo.__main__"),
)
DRAWING = ("matplotlib", "mpl_toolkits")
DRAWS = ("vleo.plots",)  # the only package that may import DRAWING


def modules(src: Path) -> dict[str, tuple[Path, bool]]:
    """{dotted name: (path, is a package __init__)} of every module under src/vleo."""
    out = {}
    for path in sorted((src / "vleo").rglob("*.py")):
        parts = list(path.relative_to(src).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        out[".".join(parts[:-1] if is_package else parts)] = (path, is_package)
    return out


def scan(src: Path) -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    """({module: vleo modules it imports}, {module: top-level packages outside vleo it imports})."""
    mods = modules(src)
    edges, external = {}, {}
    for name, (path, is_package) in mods.items():
        package = name if is_package else name.rpartition(".")[0]
        inside, outside = set(), set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [(alias.name, None) for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[:len(package.split(".")) - (node.level - 1)]
                    source = ".".join(base + ([node.module] if node.module else []))
                else:
                    source = node.module
                targets = [(source, alias.name) for alias in node.names]
            else:
                continue
            for source, imported in targets:
                if source.split(".")[0] != "vleo":
                    outside.add(source.split(".")[0])
                elif imported is not None and f"{source}.{imported}" in mods:
                    inside.add(f"{source}.{imported}")
                elif source in mods:
                    inside.add(source)
                else:
                    raise AssertionError(f"{name} imports {source!r}, which is not a module under {src}")
        inside.discard(name)
        edges[name], external[name] = inside, outside
    return edges, external


def layer_of(module: str) -> int:
    """Index in LAYERS of the longest entry that is `module` or a package holding it."""
    best = None
    for i, layer in enumerate(LAYERS):
        for entry in layer:
            if (module == entry or module.startswith(entry + ".")) and (best is None or len(entry) > len(best[1])):
                best = (i, entry)
    if best is None or (best[1] == "vleo" and module != "vleo"):
        raise AssertionError(f"{module} is in no layer: place its top-level module or package in "
                             "tests/test_import_layers.py LAYERS (a module may import only its own layer and lower)")
    return best[0]


def circles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan, iterative)."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []
    for root in sorted(edges):
        if root in index:
            continue
        work = [(root, iter(sorted(edges[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            v, children = work[-1]
            w = next(children, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(edges[w]))))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                component = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    component.append(w)
                    if w == v:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


def upward_imports(edges: dict[str, set[str]]) -> list[str]:
    layer = {m: layer_of(m) for m in edges}  # every module placed, importing or not
    return [f"{m} -> {t}" for m in sorted(edges) for t in sorted(edges[m])
            if layer[t] > layer[m]]


def drawing_outside_plots(external: dict[str, set[str]]) -> list[str]:
    return [f"{m} imports {', '.join(sorted(external[m] & set(DRAWING)))}" for m in sorted(external)
            if external[m] & set(DRAWING) and not any(m == p or m.startswith(p + ".") for p in DRAWS)]


@pytest.fixture(scope="module")
def vleo_imports():
    return scan(SRC)


def test_every_module_has_a_layer(vleo_imports):
    edges, _ = vleo_imports
    for module in edges:
        layer_of(module)


def test_no_import_circle(vleo_imports):
    edges, _ = vleo_imports
    assert circles(edges) == []


def test_no_import_from_a_higher_layer(vleo_imports):
    edges, _ = vleo_imports
    assert upward_imports(edges) == []


def test_only_plots_import_matplotlib(vleo_imports):
    _, external = vleo_imports
    assert drawing_outside_plots(external) == []


def test_the_scan_sees_what_it_must(tmp_path):
    """On a small tree: function-level and relative imports, `from pkg import submodule` against `from pkg import
    name`, a circle through a package __init__, an upward import, matplotlib outside plots, an unplaced package."""
    files = {
        "vleo/__init__.py": "",
        "vleo/errors.py": "",
        "vleo/geometry/__init__.py": "from vleo.geometry.a import f\n",
        "vleo/geometry/a.py": "def f():\n    from vleo.dsmc import run\n",  # upward, function level
        "vleo/geometry/b.py": "from . import a\nfrom vleo.geometry import c\n",  # submodules: no circle
        "vleo/geometry/c.py": "from vleo import errors\n",
        "vleo/dsmc/__init__.py": "from .core import run\n",
        "vleo/dsmc/core.py": "from vleo.dsmc import helper\nrun = 1\n",  # `helper` is __init__'s: a circle
        "vleo/orbit/__init__.py": "import matplotlib.pyplot\n",
        "vleo/plots/__init__.py": "from matplotlib.figure import Figure\n",
        "vleo/newpkg/__init__.py": "",
    }
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    edges, external = scan(tmp_path)
    assert edges["vleo.geometry.b"] == {"vleo.geometry.a", "vleo.geometry.c"}
    assert edges["vleo.geometry.c"] == {"vleo.errors"}
    assert edges["vleo.geometry.a"] == {"vleo.dsmc"}
    assert circles(edges) == [["vleo.dsmc", "vleo.dsmc.core"]]
    assert drawing_outside_plots(external) == ["vleo.orbit imports matplotlib"]
    with pytest.raises(AssertionError, match="vleo.newpkg is in no layer"):
        upward_imports(edges)
    del edges["vleo.newpkg"]
    assert upward_imports(edges) == ["vleo.geometry.a -> vleo.dsmc"]
