"""Fuzz: random bad values (seeded generator) for every CLI option and every config key.

CLI: exit code 2, a message naming the option, no traceback, no output file (any computation starting is
itself a failure: the checks come first). Config: the schema or the cross-checks reject the value with a
message naming the key, as `snakemake -n` would show it."""

import argparse
import copy
import functools
import importlib
import pkgutil
import random
import subprocess
import sys
from pathlib import Path

import pytest
import trimesh
import yaml
from snakemake.utils import validate

import vleo.commands
import vleo.dsmc
from vleo import preflight
from vleo.cli import build_parser, main
from vleo.runtime.config_check import check_config

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = str(ROOT / "workflow/schemas/config.schema.yaml")
SEED = 20261215


# --- CLI options, generated from the parsers ---------------------------------------------------------
#
# Every option of every sub-command carries a spec (vleo.preflight: action.vleo_spec); the bad values come
# from the spec itself, so a new option is fuzzed as soon as it is declared. The commands' `run` functions
# are replaced by a tripwire: each bad value must be refused by the checks that run before the command.

@functools.cache
def _subparsers() -> dict:
    """{name: parser} of every sub-command (an alias such as `lifetime` shares its command's parser)."""
    sp = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    unique = {}
    for name, sub in sp.choices.items():
        if all(sub is not other for other in unique.values()):
            unique[name] = sub
    return unique


def _valued_actions(sub):
    """The actions that take a value (not --help, not a store_true flag)."""
    return [a for a in sub._actions if a.dest != "help" and a.nargs != 0]


# a valid command line per sub-command: the fuzz changes one option of it
BASE = {
    "atmosphere": ["--msis", "--out", "OUT/a.json"],
    "optimise": ["--shape", "a", "--alpha-t", ".95", "--g", ".95", "--out", "OUT/p.csv"],
    "mesh": ["--ring", "2", "--out", "OUT/b.stl"],
    "dsmc": ["MESH", "--alpha-t", ".95", "--g", ".95", "--particles", "20000", "--seed", "1", "--no-progress",
             "--out", "OUT/r.json"],
    "bench": ["--out", "OUT/b.json"],
    "aero": ["MESH", "--alpha-t", ".95", "--g", ".95", "--out", "OUT/db.csv"],
    "stability": ["MESH", "--alpha-t", ".95", "--g", ".95", "--out", "OUT/s.json"],
    "decay": ["--mass", "5", "--body", "MESH", "--out", "OUT/l.csv"],
    "freeform": ["--alpha-t", ".95", "--g", ".95", "--out", "OUT/f.json"],
    "mesh-check": ["MESH", "--json", "OUT/c.json"],
    "compile": ["--threads", "1"],
}


def _cases():
    rng = random.Random(SEED)
    cases = []
    for cmd, sub in _subparsers().items():
        for action in _valued_actions(sub):
            spec = getattr(action, "vleo_spec", None)
            if spec is None:
                continue  # test_every_option_has_a_spec names it
            for value in dict.fromkeys(spec.fuzz(rng)):  # each distinct bad value once
                cases.append(pytest.param(cmd, preflight.option_name(action), value,
                                          id=f"{cmd} {preflight.option_name(action)}={value!r}"))
    return cases


CASES = _cases()


def test_every_option_has_a_spec():
    """A new option without a spec (vleo.preflight.add_number, add_checked, add_choice, add_input, add_output)
    is neither checked up front nor fuzzed: this names it."""
    missing = [f"vleo {cmd} {preflight.option_name(a)}" for cmd, sub in _subparsers().items()
               for a in _valued_actions(sub) if getattr(a, "vleo_spec", None) is None]
    assert not missing, missing


def test_every_command_has_a_base_and_cases():
    assert set(BASE) == set(_subparsers())
    assert {c.values[0] for c in CASES} == set(BASE)
    assert len(CASES) > 500  # the count is in the report: one test id per case


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("inputs")
    body = trimesh.creation.cylinder(radius=0.05, height=0.5, sections=16)
    body.apply_translation([0, 0, 0.25])
    body.export(d / "ref.stl")
    (d / "garbage.json").write_text("not json at all {")
    (d / "empty.json").write_text("{}")
    (d / "list.json").write_text("[1, 2]")
    (d / "binary.json").write_bytes(bytes(range(256)) * 4)
    (d / "badatm.json").write_text('{"temperature_K": 1000, "velocity_m_s": 7000, "number_density_m3": {"Xe": 1}}')
    return d


@pytest.fixture
def tripwire(monkeypatch):
    """Every command's `run` replaced: reaching it means the bad value passed the up-front checks."""
    calls = []

    def reached(args):
        calls.append(args)
        return 0

    for info in pkgutil.iter_modules(vleo.commands.__path__):
        module = importlib.import_module(f"vleo.commands.{info.name}")
        if hasattr(module, "run"):
            monkeypatch.setattr(module, "run", reached)
    return calls


def _resolve(value, spec, inputs, out):
    """A fuzz placeholder as a path (files in `inputs`; an output's suffix kept so the path check is reached)."""
    suffix = spec.suffixes[0] if isinstance(spec, preflight.Output) and spec.suffixes else ".json"
    if value == "DIRPATH":
        d = inputs / f"adir{suffix}"
        d.mkdir(exist_ok=True)
        return str(d)
    return {"MISSING": str(inputs / "missing.json"), "GARBAGE": str(inputs / "garbage.json"),
            "EMPTY": str(inputs / "empty.json"), "LIST": str(inputs / "list.json"),
            "BINARY": str(inputs / "binary.json"), "BADATM": str(inputs / "badatm.json"),
            "FILEPATH": str(inputs / "empty.json"), "UNDERFILE": str(inputs / "empty.json" / f"x{suffix}"),
            "PROC": f"/proc/vleo-fuzz{suffix}", "wrong.txt": str(out / "wrong.txt")}.get(value, value)


def _argv(cmd, inputs, out):
    return [cmd] + [str(inputs / "ref.stl") if t == "MESH" else t.replace("OUT", str(out)) for t in BASE[cmd]]


def _without(argv, sub, action):
    """argv less the base's value of `action` and of any option that excludes it (a mutually exclusive group)."""
    drop = {action}
    for group in sub._mutually_exclusive_groups:
        if action in group._group_actions:
            drop.update(group._group_actions)
    out, i = [], 0
    while i < len(argv):
        a = next((x for x in drop if argv[i] in x.option_strings), None)
        if a is None:
            out.append(argv[i])
            i += 1
        else:
            i += 1 + (a.nargs if isinstance(a.nargs, int) else 0 if a.nargs == 0 else 1)
    return out


def _run(argv, capsys):
    try:
        rc = main(argv)
    except SystemExit as exc:  # argparse: an unknown choice, a missing value
        rc = exc.code
    return rc, capsys.readouterr().err


@pytest.mark.parametrize("cmd, option, value", CASES)
def test_cli_bad_value_exit_2_one_line(inputs, tmp_path, monkeypatch, capsys, tripwire, cmd, option, value):
    out = tmp_path / "out"
    out.mkdir()
    monkeypatch.chdir(out)  # a relative path would land here
    sub = _subparsers()[cmd]
    action = next(a for a in _valued_actions(sub) if preflight.option_name(a) == option)
    bad = _resolve(value, action.vleo_spec, inputs, out)
    argv = _argv(cmd, inputs, out)
    if action.option_strings:
        argv = _without(argv, sub, action)
        if isinstance(action.nargs, int) and action.nargs > 1:  # the bad value first, valid ones after it
            argv += [option, bad] + ["0.1"] * (action.nargs - 1)
        else:
            argv += [f"{option}={bad}"]
    else:  # the positional MESH
        argv[argv.index(str(inputs / "ref.stl"))] = bad
    before = sorted(p.name for p in inputs.iterdir())
    rc, err = _run(argv, capsys)
    assert not tripwire, f"the command ran with {option}={value!r}"
    assert rc == 2, (argv, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and option in lines[0], err
    assert "Traceback" not in err and "np.float64" not in err
    assert not any(out.iterdir())
    assert sorted(p.name for p in inputs.iterdir()) == before


@pytest.mark.parametrize("cmd", list(BASE))
def test_cli_base_command_lines_pass_the_checks(inputs, tmp_path, capsys, tripwire, cmd):
    """The fuzz's refusals come from its bad values: every base command line passes the same checks."""
    out = tmp_path / "out"
    out.mkdir()
    rc, err = _run(_argv(cmd, inputs, out), capsys)
    assert rc == 0 and len(tripwire) == 1, err


HEAVY = ("numpy", "numba", "scipy", "pandas", "matplotlib", "trimesh")
# every argv is run by main() in ONE process, and the heavy modules are looked for in sys.modules at its end
_IMPORTS_AT_EXIT = """import json, sys
from vleo.cli import main
codes = []
for argv in json.loads(sys.argv[1]):
    try:
        codes.append(main(argv))
    except SystemExit as e:
        codes.append(e.code)
print(json.dumps([codes, sorted(m for m in json.loads(sys.argv[2]) if m in sys.modules)]))
"""


def _imports_at_exit(argvs, tmp_path) -> tuple[list, list]:
    import json

    res = subprocess.run([sys.executable, "-c", _IMPORTS_AT_EXIT, json.dumps(argvs), json.dumps(HEAVY)],
                         capture_output=True, text=True, cwd=tmp_path,
                         env={"PYTHONPATH": str(ROOT / "src"), "PATH": "/usr/bin:/bin"})
    assert res.returncode == 0, res.stderr
    return tuple(json.loads(res.stdout.strip().splitlines()[-1]))


def test_help_imports_no_numeric_stack(tmp_path):
    """`vleo --help` and every `vleo CMD --help` build the parser (every option's limits included) without
    importing numpy, numba, scipy, pandas, matplotlib or trimesh: each command imports those in its run."""
    commands = sorted(_subparsers())
    assert {"dsmc", "aero", "mesh", "optimise", "compile"} <= set(commands)
    codes, heavy = _imports_at_exit([["--help"]] + [[c, "--help"] for c in commands], tmp_path)
    assert codes == [0] * (len(commands) + 1)
    assert heavy == []


def test_argument_errors_import_no_numeric_stack(tmp_path):
    """A bad command line (argparse's own errors and the options' declared limits) is refused, exit 2, before
    any heavy import."""
    mesh = tmp_path / "body.stl"
    mesh.write_text("solid x\nendsolid x\n")  # never read: the option errors come first
    out = str(tmp_path / "r.json")
    argvs = [["dsmc", str(mesh), "--seed", "1", "--out", out],  # --particles missing
             ["dsmc", str(mesh), "--particles", "0", "--seed", "1", "--out", out],
             ["dsmc", str(mesh), "--particles", "10", "--seed", "-1", "--out", out],
             ["dsmc", str(mesh), "--particles", "10", "--seed", "1", "--alpha-t", "2", "--g", "1", "--out", out],
             ["dsmc", str(tmp_path / "missing.stl"), "--particles", "10", "--seed", "1", "--out", out],
             ["aero", str(mesh), "--alpha-t", "1", "--g", "-1", "--out", str(tmp_path / "db.csv")],
             ["optimise", "--shape", "z", "--alpha-t", "1", "--g", "1", "--out", str(tmp_path / "p.csv")],
             ["mesh", "--reference", "--n-around", "3", "--out", str(tmp_path / "b.stl")],
             ["atmosphere", "--f107", "-1"],
             ["compile", "--bogus"]]
    codes, heavy = _imports_at_exit(argvs, tmp_path)
    assert codes == [2] * len(argvs)
    assert heavy == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["body.stl"]


@pytest.fixture
def no_work(monkeypatch):
    def boom(*a, **k):
        raise AssertionError("work started: the bad value was not rejected up front")
    monkeypatch.setattr(vleo.dsmc, "run_dsmc", boom)
    import vleo.design.optimise as opt
    import vleo.dsmc.bench as bench
    import vleo.geometry.build as build
    import vleo.physics.atmosphere as atm
    monkeypatch.setattr(opt, "optimise_profile", boom)
    monkeypatch.setattr(bench, "run_benchmark", boom)
    monkeypatch.setattr(build, "reference_body", boom)  # the commands import their work functions when they run
    monkeypatch.setattr(build, "ring_body", boom)
    monkeypatch.setattr(atm.Atmosphere, "from_msis", classmethod(boom))


@pytest.mark.parametrize("cmd", ["atmosphere", "optimise", "mesh", "dsmc", "bench"])
def test_cli_bad_output_path(inputs, tmp_path, capsys, no_work, cmd):
    out = tmp_path / "out"
    out.mkdir()
    (out / "afile").write_text("")
    for bad in (out, out / "afile" / "x.json"):
        argv = _argv(cmd, inputs, out)
        i = argv.index("--out")
        argv[i + 1] = str(bad) if bad == out or cmd not in ("optimise", "mesh") else str(bad.with_suffix(
            ".csv" if cmd == "optimise" else ".stl"))
        rc, err = _run(argv, capsys)
        assert rc == 2 and "--out" in err and "Traceback" not in err, err
        assert sorted(p.name for p in out.iterdir()) == ["afile"]


@pytest.mark.parametrize("extra, named", [
    (["--wall-model", "cll"], "--alpha-n"),  # base has --alpha-t/--g: they name themselves first
    (["--alpha-n", ".5"], "--alpha-n"),
    (["--sigma-t", "0"], "--sigma-t"),
])
def test_dsmc_wall_options_mixed(inputs, tmp_path, capsys, no_work, extra, named):
    """maxwell options with cll, or cll options with maxwell: exit 2 naming an offending option."""
    out = tmp_path / "out"
    out.mkdir()
    rc, err = _run(_argv("dsmc", inputs, out) + extra, capsys)
    assert rc == 2 and "Traceback" not in err, err
    assert named in err or "--alpha-t" in err, err
    assert not any(out.iterdir())


@pytest.mark.parametrize("argv_wall, named", [
    (["--wall-model", "cll", "--alpha-n", ".5"], "--sigma-t"),
    (["--wall-model", "cll", "--sigma-t", ".5"], "--alpha-n"),
    (["--wall-model", "cll", "--alpha-n", "1.5", "--sigma-t", ".5"], "--alpha-n"),
    (["--wall-model", "cll", "--alpha-n", ".5", "--sigma-t", "-0.1"], "--sigma-t"),
    (["--alpha-t", ".5"], "--g"),
])
def test_dsmc_wall_options_missing(inputs, tmp_path, capsys, no_work, argv_wall, named):
    out = tmp_path / "out"
    out.mkdir()
    argv = ["dsmc", str(inputs / "ref.stl"), *argv_wall, "--particles", "20000", "--seed", "1", "--no-progress",
            "--out", str(out / "r.json")]
    rc, err = _run(argv, capsys)
    assert rc == 2 and named in err and "Traceback" not in err, err
    assert not any(out.iterdir())


def test_dsmc_bad_mesh_files(inputs, tmp_path, capsys):
    (tmp_path / "t.stl").write_text("solid nothing\nendsolid\n")
    (tmp_path / "t.txt").write_text("hello")
    for mesh in (tmp_path / "missing.stl", tmp_path / "t.stl", tmp_path / "t.txt", tmp_path):
        rc, err = _run(["dsmc", str(mesh), "--alpha-t", ".9", "--g", ".9", "--particles", "20000", "--seed", "1",
                        "--out", str(tmp_path / "r.json")], capsys)
        assert rc == 2 and str(mesh) in err and "Traceback" not in err, err
    assert not (tmp_path / "r.json").exists()


# --- config keys ---------------------------------------------------------------------------------

@functools.cache
def _validated_config():
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    # one user body (the shipped example's), so that every per-body key is fuzzed as well
    cfg["custom_bodies"] = yaml.safe_load((ROOT / "config/examples/cubesat.yaml").read_text())["custom_bodies"]
    validate(cfg, SCHEMA)  # fills every default: every key of the schema is present
    return cfg


def _full_config():
    """A fresh copy of config/config.yaml with every default filled (read and validated once: each case
    mutates its own copy)."""
    return copy.deepcopy(_validated_config())


def _leaves(node, path=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, path + (k,))
    elif isinstance(node, list) and node and not isinstance(node[0], (dict, list)):
        yield path, node
        for i, v in enumerate(node):
            yield path + (i,), v
    else:
        yield path, node


# lists that may legitimately be empty: no ring bodies, no beyond-the-paper designs, no DSMC stability checks,
# no free-form resolution study
EMPTY_ALLOWED = {("grid", "rings"), ("grid", "ring_surfaces"), ("better_designs", "objectives"),
                 ("stability", "dsmc_bodies"), ("appendages", "fly"), ("dsmc", "variance_reduction"),
                 ("appendages", "variance_reduction"),
                 ("freeform", "resolution_surfaces"), ("custom_bodies", "cubesat-3u", "aoa_deg")}


# keys whose any non-empty text is valid at config level: a label, and a mesh path (which may be a file the
# workflow makes; its existence and contents are checked at the dry run, tests/geometry/test_user_bodies.py)
FREE_TEXT = {"label", "mesh"}


def _bad_values(rng, value, path):
    if isinstance(value, bool):
        return ["yes please"]
    if isinstance(value, (int, float)):
        vals = [float("nan"), float("inf"), float("-inf"), -1e300, "abc", None]
        return rng.sample(vals, 4)
    if isinstance(value, str):
        if path[-1] in FREE_TEXT:
            return [""]
        return ["notadate" if path[-1] == "date" else "zzz-not-a-choice", ""]
    if isinstance(value, list):
        if path[-1] == "field":
            return [["nonsense"]]
        if tuple(path) in EMPTY_ALLOWED:
            return ["abc"]
        return [[], "abc"]
    return []


def _config_cases():
    rng = random.Random(SEED + 1)
    cases = []
    for path, value in _leaves(_full_config()):
        for bad in _bad_values(rng, value, path):
            cases.append((path, bad))
    return cases


@pytest.mark.parametrize("path, bad", _config_cases(), ids=lambda v: repr(v)[:40])
def test_config_bad_value_names_key(path, bad):
    cfg = _full_config()
    node = cfg
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = bad
    key = next(k for k in reversed(path) if isinstance(k, str))
    try:
        validate(cfg, SCHEMA)
    except Exception as exc:  # schema violation: snakemake prints this message
        assert key in str(exc), (path, bad, str(exc)[:500])
        return
    errors = check_config(cfg)
    assert errors, (path, bad)
    assert any(key in e for e in errors), (path, bad, errors)
