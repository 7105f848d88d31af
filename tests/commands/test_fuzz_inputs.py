"""Fuzz: random bad values (seeded generator) for every CLI option and every config key.

CLI: exit code 2, a message naming the option, no traceback, no output file (any computation starting is
itself a failure: the checks come first). Config: the schema or the cross-checks reject the value with a
message naming the key, as `snakemake -n` would show it."""

import copy
import functools
import random
from pathlib import Path

import numba
import pytest
import trimesh
import yaml
from snakemake.utils import validate

import vleo.dsmc
from vleo.cli import main
from vleo.runtime.config_check import check_config

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = str(ROOT / "workflow/schemas/config.schema.yaml")
SEED = 20261215
NUMERIC_JUNK = ["nan", "inf", "-inf", "abc", "", "1e400", "--", "0x1p3"]

# option: (kind, lo, hi, lo_open, hi_open) for numbers; ("str", [bad values]) for the rest
F, INT = "float", "int"
OPTIONS = {
    "atmosphere": {
        "--altitude-km": (F, 0, 1000, True, False), "--lat": (F, -90, 90, False, False),
        "--lon": (F, -360, 360, False, False), "--f107": (F, 0, 1000, True, False),
        "--f107a": (F, 0, 1000, True, False), "--ap": (F, 0, 400, False, False),
        "--date": ("str", ["notadate", "2020-13-45", "", "yesterday", "12:00"]),
        "--out": ("str", ["DIRPATH", "UNDERFILE"]),
    },
    "optimise": {
        "--tail": (F, 0, 100, False, True), "--alpha-t": (F, 0, 1, False, False), "--g": (F, 0, 1, False, False),
        "--wall-temperature": (F, 0, 1e4, True, False), "--n-sections": (INT, 4, 400, False, False),
        "--volume": (F, 0, None, True, False), "--length": (F, 0, None, True, False),
        "--max-radius": (F, 0, None, True, False), "--tail-angle": (F, 0, 45, True, True),
        "--min-end-height": (F, 0, None, True, False), "--molar-mass": (F, 0, 1, True, False),
        "--atmosphere": ("str", ["MISSING", "GARBAGE", "EMPTY"]),
        "--shape": ("str", ["z", "", "ab"]), "--objective": ("str", ["fastest"]), "--gas-model": ("str", ["ideal"]),
        "--out": ("str", ["x.txt", "DIRPATH", "UNDERFILE.csv"]),
    },
    "mesh": {
        "--n-around": (INT, 16, 4096, False, False), "--n-along": (INT, 1, 64, False, False),
        "--length-m": (F, 0, None, True, False), "--volume-m3": (F, 0, None, True, False),
        "--tube-length-m": (F, 0, None, True, False), "--tube-crossings": (F, 0, 1000, True, False),
        "--radius": ("str", ["abc", "-1", "nan", "0", "inf"]),
        "--ring": ("str", ["4", "0", "x"]), "--shape": ("str", ["z"]), "--ring-objective": ("str", ["cheapest"]),
        "--png": ("str", ["DIRPATH", "UNDERFILE"]), "--out": ("str", ["DIRPATH", "UNDERFILE"]),
    },
    "dsmc": {
        "--alpha-t": (F, 0, 1, False, False), "--g": (F, 0, 1, False, False),
        "--alpha-n": (F, 0, 1, False, False), "--sigma-t": (F, 0, 1, False, False),
        "--wall-model": ("str", ["specular", "", "CLL", "maxwell,cll"]),
        "--particles": (INT, 1, 1e12, False, False), "--seed": (INT, 0, 2**64 - 1, False, False),
        "--aoa": (F, -180, 180, False, False), "--a-ref": (F, 0, None, True, False),
        "--wall-temperature": (F, 0, 1e4, True, False), "--threads": (INT, 1, numba.config.NUMBA_NUM_THREADS, False, False),
        "--batches": (INT, 2, 4096, False, False), "--max-reflections": (INT, 1, 1e9, False, False),
        "--profile-bins": (INT, 1, 100000, False, False), "--field-margin": (F, 0, 100, False, False),
        "--species": ("str", ["Xe", ",", "O,Q", " "]),
        "--variance-reduction": ("str", ["fast", "wall,antithetic"]),
        "--field-cells": ("str", ["abc", "0x5", "5", "1x1x1", "99999x10", "x"]),
        "--atmosphere": ("str", ["MISSING", "GARBAGE", "EMPTY"]),
        "--surface-out": ("str", ["DIRPATH", "UNDERFILE"]), "--profile-out": ("str", ["DIRPATH", "UNDERFILE"]),
        "--field-out": ("str", ["FILEPATH", "UNDERFILE"]), "--out": ("str", ["DIRPATH", "UNDERFILE", "MESHPATH"]),
    },
    "bench": {
        "--particles": (INT, 10000, 1e10, False, False), "--threads": (INT, 1, numba.config.NUMBA_NUM_THREADS, False, False),
        "--sphere-subdivisions": (INT, 1, 7, False, False), "--repeats": (INT, 1, 100, False, False),
        "--out": ("str", ["DIRPATH", "UNDERFILE"]),
    },
}


CLL_OPTIONS = ("--alpha-n", "--sigma-t")


def _out_of_range(rng, spec):
    kind, lo, hi, lo_open, hi_open = spec
    vals = list(NUMERIC_JUNK)
    if kind == INT:
        vals += ["1.5", "1e3", "nan"]
        if lo is not None:
            vals += [str(int(lo) - rng.randint(1, 10**6)), str(int(lo) - 1)] + ([str(int(lo))] if lo_open else [])
        if hi is not None:
            vals += [str(int(hi) + rng.randint(1, 10**6)), str(int(hi) + 1), str(10**rng.randint(25, 60))]
    else:
        if lo is not None:
            vals += [f"{lo - 10 ** rng.uniform(-3, 300):.6g}"] + ([f"{lo:g}"] if lo_open else [])
        if hi is not None:
            vals += [f"{hi + 10 ** rng.uniform(-3, 300):.6g}"] + ([f"{hi:g}"] if hi_open else [])
    return vals


def _cases():
    rng = random.Random(SEED)
    cases = []
    for cmd, opts in OPTIONS.items():
        for opt, spec in opts.items():
            pool = spec[1] if spec[0] == "str" else _out_of_range(rng, spec)
            for v in rng.sample(pool, min(4, len(pool))):
                cases.append((cmd, opt, v))
    return cases


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("inputs")
    body = trimesh.creation.cylinder(radius=0.05, height=0.5, sections=16)
    body.apply_translation([0, 0, 0.25])
    body.export(d / "ref.stl")
    (d / "garbage.json").write_text("not json at all {")
    (d / "empty.json").write_text("{}")
    return d


@pytest.fixture
def no_work(monkeypatch):
    def boom(*a, **k):
        raise AssertionError("work started: the bad value was not rejected up front")
    monkeypatch.setattr(vleo.dsmc, "run_dsmc", boom)
    import vleo.commands.mesh as mesh_cmd
    import vleo.commands.optimise as opt
    import vleo.dsmc.bench as bench
    import vleo.physics.atmosphere as atm
    monkeypatch.setattr(opt, "optimise_profile", boom)
    monkeypatch.setattr(bench, "run_benchmark", boom)
    monkeypatch.setattr(mesh_cmd, "reference_body", boom)
    monkeypatch.setattr(mesh_cmd, "ring_body", boom)
    monkeypatch.setattr(atm.Atmosphere, "from_msis", classmethod(boom))


def _base(cmd, inputs, out):
    return {
        "atmosphere": ["atmosphere", "--msis", "--out", str(out / "a.json")],
        "optimise": ["optimise", "--shape", "a", "--alpha-t", ".95", "--g", ".95", "--out", str(out / "p.csv")],
        "mesh": ["mesh", "--ring", "2", "--out", str(out / "b.stl")],
        "dsmc": ["dsmc", str(inputs / "ref.stl"), "--alpha-t", ".95", "--g", ".95", "--particles", "20000",
                 "--seed", "1", "--no-progress", "--out", str(out / "r.json")],
        "bench": ["bench", "--out", str(out / "b.json")],
    }[cmd]


def _run(argv, capsys):
    try:
        rc = main(argv)
    except SystemExit as exc:  # argparse: bad type or choice
        rc = exc.code
    return rc, capsys.readouterr().err


def _names(opt):
    bare = opt.lstrip("-")
    return (opt, bare, bare.replace("-", "_"))


@pytest.mark.parametrize("cmd, opt, value", _cases())
def test_cli_bad_value_exit_2_names_option(inputs, tmp_path, capsys, no_work, cmd, opt, value):
    value = {"MISSING": str(tmp_path / "missing.json"), "GARBAGE": str(inputs / "garbage.json"),
             "EMPTY": str(inputs / "empty.json"), "DIRPATH": str(inputs), "FILEPATH": str(inputs / "empty.json"),
             "UNDERFILE": str(inputs / "empty.json" / "x.json"), "UNDERFILE.csv": str(inputs / "empty.json" / "x.csv"),
             "MESHPATH": str(inputs / "ref.stl")}.get(value, value)
    out = tmp_path / "out"
    out.mkdir()
    argv = _base(cmd, inputs, out)
    if cmd == "dsmc" and opt == "--field-cells":
        argv = argv + ["--field-out", str(out / "f")]
    if cmd == "dsmc" and opt in CLL_OPTIONS:  # the CLL wall's own options: on a CLL base command
        i = argv.index("--alpha-t")
        argv = argv[:i] + ["--wall-model", "cll", "--alpha-n", ".9", "--sigma-t", ".9"] + argv[i + 4:]
    rc, err = _run(argv + [f"{opt}={value}"], capsys)
    assert rc == 2, (argv, opt, value, err)
    assert any(n in err for n in _names(opt)), err
    assert "Traceback" not in err and "np.float64" not in err
    assert not any(out.iterdir())


@pytest.mark.parametrize("cmd", list(OPTIONS))
def test_cli_bad_output_path(inputs, tmp_path, capsys, no_work, cmd):
    out = tmp_path / "out"
    out.mkdir()
    (out / "afile").write_text("")
    for bad in (out, out / "afile" / "x.json"):
        argv = _base(cmd, inputs, out)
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
    rc, err = _run(_base("dsmc", inputs, out) + extra, capsys)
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
                 ("freeform", "resolution_surfaces")}


def _bad_values(rng, value, path):
    if isinstance(value, bool):
        return ["yes please"]
    if isinstance(value, (int, float)):
        vals = [float("nan"), float("inf"), float("-inf"), -1e300, "abc", None]
        return rng.sample(vals, 4)
    if isinstance(value, str):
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
