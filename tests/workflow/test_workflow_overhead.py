"""Contracts behind the workflow's per-job cost (docs/speed.md; the times themselves are benchmarks, not tests):
the light steps do not import what they do not use, and the batched panel-model step writes exactly the
files that one `vleo aero` process per database writes."""

import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ENV = dict(os.environ, NUMBA_NUM_THREADS="1", MPLBACKEND="Agg",
           PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))


def _loaded_by_imports(script: str, top_level: bool = True) -> set[str]:
    """Packages (or with top_level=False every module) loaded by the adapter's own import statements (its
    body needs `snakemake`)."""
    tree = ast.parse((ROOT / "workflow/scripts" / script).read_text())
    code = "\n".join(ast.unparse(n) for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom)))
    names = "{m.split('.')[0] for m in sys.modules}" if top_level else "set(sys.modules)"
    code += f"\nimport sys\nprint(' '.join(sorted({names})))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=ENV, cwd=ROOT)
    assert out.returncode == 0, out.stderr[-2000:]
    return set(out.stdout.split())


@pytest.mark.parametrize("script, absent", [
    # one record per DSMC case (98 jobs in the full study): numpy only
    ("lifetime.py", {"matplotlib", "scipy", "numba", "trimesh", "pandas"}),
    # a DSMC job traces particles: no plotting, no tables
    ("dsmc_case.py", {"matplotlib", "pandas"}),
])
def test_light_adapters_import_only_what_they_use(script, absent):
    assert not _loaded_by_imports(script) & absent


@pytest.mark.parametrize("script", ["dsmc_case.py", "dsmc_cll.py", "app_dsmc.py", "app_species.py",
                                    "dsmc_field.py", "app_field.py"])
def test_dsmc_adapters_reach_the_dsmc_without_trimesh(script):
    """The DSMC reads the workflow's binary STLs itself (vleo.geometry.mesh_io.read_dsmc_mesh), evaluates erf itself
    (vleo.physics.erf) and takes the mesh's convexity from the mesh step's JSON: trimesh and what it pulls in,
    scipy's special functions and qhull, plotting and tables are loaded, if at all, after the DSMC has run.
    (numba itself imports the top-level `scipy` package to check its version: ~0.05 s.)"""
    absent = {"trimesh", "networkx", "PIL", "rtree", "scipy.spatial", "scipy.special", "scipy.optimize",
              "scipy.linalg", "matplotlib", "pandas"}
    assert not _loaded_by_imports(script, top_level=False) & absent


def test_vleo_aero_twice_in_one_process_writes_what_two_processes_write(tmp_path):
    """The batched rule aero_databases calls `vleo aero` once per database in one process: no state may
    carry over from one database to the next (byte-identical CSV; JSON identical but for its wall_s)."""
    from vleo.geometry.bodies import MeshResolution, reference_cylinder

    stl = tmp_path / "ref.stl"
    reference_cylinder(resolution=MeshResolution(n_around=24, n_along=1)).export(stl)
    surfaces = [("0.95", "0.95"), ("0.20", "0.40")]

    def argv(alpha, g, out):
        return ["aero", str(stl), "--alpha-t", alpha, "--g", g, "--aoa", "-4:4:2", "--out", str(out)]

    for alpha, g in surfaces:  # one process each, as one job per database did
        one = argv(alpha, g, tmp_path / f"single_{alpha}_{g}.csv")
        run = subprocess.run([sys.executable, "-c", f"from vleo.cli import main; raise SystemExit(main({one!r}))"],
                             capture_output=True, text=True, env=ENV)
        assert run.returncode == 0, run.stderr[-2000:]
    calls = "; ".join(f"assert main({argv(a, g, tmp_path / f'batch_{a}_{g}.csv')!r}) == 0" for a, g in surfaces)
    run = subprocess.run([sys.executable, "-c", f"from vleo.cli import main; {calls}"], capture_output=True,
                         text=True, env=ENV)
    assert run.returncode == 0, run.stderr[-2000:]
    for alpha, g in surfaces:
        single, batch = (tmp_path / f"{kind}_{alpha}_{g}" for kind in ("single", "batch"))
        assert Path(f"{batch}.csv").read_bytes() == Path(f"{single}.csv").read_bytes()
        js, jb = (json.loads(Path(f"{p}.json").read_text()) for p in (single, batch))
        for d, stem in ((js, single), (jb, batch)):
            d.pop("wall_s")
            assert d.pop("csv") == f"{stem.name}.csv"
        assert jb == js
