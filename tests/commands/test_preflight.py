"""CLI reliability: outputs checked before any work and written as a set, inputs never replaced, standard
JSON, umask-respecting modes, impossible values rejected (exit 2) and implausible ones warned about,
clear mesh messages, O(n) per-slice post-processing and a memory refusal for huge meshes."""

import json
import os
import stat
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
import trimesh

import vleo.dsmc
from vleo.cli import main
from vleo.design.profile_io import synthetic_profile, write_profile_csv
from vleo.io import write_json

DSMC = ["--alpha-t", ".95", "--g", ".95", "--particles", "20000", "--seed", "1", "--threads", "1", "--no-progress"]


@pytest.fixture(scope="module")
def stl(tmp_path_factory):
    d = tmp_path_factory.mktemp("mesh")
    body = trimesh.creation.cylinder(radius=0.05, height=0.5, sections=24)
    body.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    body.apply_translation([0.25, 0, 0])
    body.export(d / "ref.stl")
    return d / "ref.stl"


def _files(d: Path) -> set:
    return {str(p.relative_to(d)) for p in d.rglob("*")}


@pytest.fixture
def no_work(monkeypatch):
    """Any computation starting is a failure: the checks must come first."""
    def boom(*a, **k):
        raise AssertionError("work started before the outputs were checked")
    monkeypatch.setattr(vleo.dsmc, "run_dsmc", boom)
    import vleo.design.optimise as opt  # `vleo optimise` imports it when it runs
    monkeypatch.setattr(opt, "optimise_profile", boom)
    import vleo.physics.atmosphere as atm
    monkeypatch.setattr(atm.Atmosphere, "from_msis", classmethod(boom))


def test_unwritable_output_fails_before_work_and_leaves_nothing(stl, tmp_path, capsys, no_work):
    # defect 1: the unwritable --out is found before the DSMC runs; no side output appears
    (tmp_path / "afile").write_text("")
    before = _files(tmp_path)
    argv = ["dsmc", str(stl)] + DSMC + ["--profile-out", str(tmp_path / "p.csv"), "--surface-out",
                                        str(tmp_path / "s.csv"), "--field-out", str(tmp_path / "f"),
                                        "--out", str(tmp_path / "afile" / "r.json")]
    assert main(argv) == 2
    assert "--out" in capsys.readouterr().err
    assert _files(tmp_path) == before
    if Path("/proc/version").exists():  # a directory not even root can write in
        assert main(argv[:-1] + ["/proc/vleo-r.json"]) == 2
        assert "--out '/proc/vleo-r.json'" in capsys.readouterr().err
    assert _files(tmp_path) == before


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes in read-only directories")
def test_readonly_directory_rejected(stl, tmp_path, capsys, no_work):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert main(["dsmc", str(stl)] + DSMC + ["--profile-out", str(tmp_path / "p.csv"),
                                                  "--out", str(ro / "r.json")]) == 2
        assert "not writable" in capsys.readouterr().err
        assert not (tmp_path / "p.csv").exists()
    finally:
        ro.chmod(0o755)


@pytest.mark.parametrize("cmd", ["atmosphere", "optimise", "mesh", "dsmc"])
def test_directory_as_out_is_rejected_in_every_command(stl, tmp_path, capsys, no_work, cmd):
    d = tmp_path / "adir.csv"
    d.mkdir()
    argv = {"atmosphere": ["atmosphere"],
            "optimise": ["optimise", "--shape", "a", "--alpha-t", ".95", "--g", ".95"],
            "mesh": ["mesh", "--reference", "--n-around", "16"],
            "dsmc": ["dsmc", str(stl)] + DSMC}[cmd] + ["--out", str(d)]
    before = _files(tmp_path)
    assert main(argv) == 2
    assert "is a directory" in capsys.readouterr().err
    assert _files(tmp_path) == before


def test_failure_while_writing_leaves_no_output_of_the_set(stl, tmp_path, monkeypatch):
    # all or none: the last output failing takes the profile, surface and field outputs with it
    import vleo.commands.dsmc as cmd

    def fail(path, data):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(cmd, "write_json", fail)
    with pytest.raises(OSError):
        main(["dsmc", str(stl)] + DSMC + ["--profile-out", str(tmp_path / "p.csv"), "--surface-out",
                                          str(tmp_path / "s.csv"), "--field-out", str(tmp_path / "f"),
                                          "--field-cells", "8x4", "--out", str(tmp_path / "r.json")])
    assert _files(tmp_path) == set()


def test_dsmc_writes_all_outputs_readable_by_others(stl, tmp_path):
    # defect 7: modes follow the umask (0644 with umask 022), not mkstemp's 0600
    old = os.umask(0o022)
    try:
        assert main(["dsmc", str(stl)] + DSMC + ["--profile-out", str(tmp_path / "p.csv"), "--surface-out",
                                                 str(tmp_path / "s.npz"), "--out", str(tmp_path / "out" / "r.json")]) == 0
    finally:
        os.umask(old)
    assert _files(tmp_path) == {"p.csv", "s.npz", "out", "out/r.json"}
    for name in ("p.csv", "s.npz", "out/r.json"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == 0o644, name
    r = json.loads((tmp_path / "out/r.json").read_text())
    assert r["profile_out"] == str(tmp_path / "p.csv") and r["warnings"] == []


def test_umask_077_gives_private_files(tmp_path):
    old = os.umask(0o077)
    try:
        write_json(tmp_path / "a.json", {"a": 1})
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.json").stat().st_mode) == 0o600


def test_json_has_null_not_nan(tmp_path):
    # defect 8: RFC 8259 JSON (the lifetime records held bare NaN)
    write_json(tmp_path / "x.json", {"a": float("nan"), "b": [np.float64("inf"), 1.5], "c": np.array([np.nan, 2.0])})
    text = (tmp_path / "x.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    data = json.loads(text, parse_constant=lambda c: pytest.fail(f"non-standard constant {c}"))
    assert data == {"a": None, "b": [None, 1.5], "c": [None, 2.0]}


def test_lifetime_record_is_standard_json(tmp_path):
    from vleo.study.aggregate import write_case_record

    dsmc = {"cd": 2.0, "cd_stderr": 0.01, "a_ref_m2": 0.008, "alpha_t": 0.95, "g": 0.95, "aoa_deg": 0.0,
            "drag_N": 1e-5, "drag_stderr_N": 1e-7, "lift_N": 0.0, "n_particles": 1000, "wall_s": 1.0}
    write_json(tmp_path / "d.json", dsmc)
    write_json(tmp_path / "m.json", {"volume_m3": 4e-3, "length_m": 0.5})
    write_case_record(tmp_path / "d.json", tmp_path / "m.json", tmp_path / "l.json", "reference", 4.0, 350.0)
    text = (tmp_path / "l.json").read_text()
    assert "NaN" not in text and json.loads(text)["dlifetime_pct"] is None


@pytest.mark.parametrize("cmd", ["optimise", "dsmc", "mesh", "aero", "decay"])
def test_output_may_not_replace_an_input(stl, tmp_path, capsys, no_work, cmd):
    # defect 2
    atm = tmp_path / "a.json"
    assert main(["atmosphere", "--out", str(atm)]) == 0
    if cmd == "optimise":  # the CSV's .json sidecar would be the atmosphere
        argv = ["optimise", "--shape", "a", "--alpha-t", ".95", "--g", ".95", "--atmosphere", str(atm),
                "--out", str(tmp_path / "a.csv")]
        needle = "--atmosphere"
    elif cmd == "dsmc":  # the result over the atmosphere it read
        argv = ["dsmc", str(stl)] + DSMC + ["--atmosphere", str(atm), "--out", str(atm)]
        needle = "--atmosphere"
    elif cmd == "aero":  # the CSV's .json sidecar would be the atmosphere (issue 41)
        argv = ["aero", str(stl), "--alpha-t", ".95", "--g", ".95", "--atmosphere", str(atm),
                "--out", str(tmp_path / "a.csv")]
        needle = "--atmosphere"
    elif cmd == "decay":  # the curve's .json sidecar would be the DSMC result it read (issue 41)
        write_json(tmp_path / "r.json", {"cd": 2.0})
        argv = ["decay", "--mass", "5", "--body", str(tmp_path / "r.json"), "--out", str(tmp_path / "r.csv")]
        needle = "--body"
    else:  # the STL's .json sidecar would be the profile's sidecar
        x, f = synthetic_profile("a")
        write_profile_csv(tmp_path / "p.csv", x, f)
        write_json(tmp_path / "p.json", {"shape": "a"})
        argv = ["mesh", "--profile", str(tmp_path / "p.csv"), "--out", str(tmp_path / "p.stl")]
        needle = "--profile"
    snapshot = {p: p.read_bytes() for p in tmp_path.iterdir()}
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "would replace the input" in err and needle in err
    assert {p: p.read_bytes() for p in tmp_path.iterdir()} == snapshot


def test_two_outputs_on_one_path_rejected(stl, tmp_path, capsys, no_work):
    p = str(tmp_path / "same.csv")
    assert main(["dsmc", str(stl)] + DSMC + ["--profile-out", p, "--surface-out", p, "--out",
                                             str(tmp_path / "r.json")]) == 2
    assert "same path" in capsys.readouterr().err


@pytest.mark.parametrize("content", [None, "{}", "garbage", "[1, 2]", '{"temperature_K": 1000, "velocity_m_s": 7000, '
                                                                     '"number_density_m3": {"Xe": 1}}'])
def test_bad_atmosphere_file_exits_2(stl, tmp_path, capsys, content):
    # defect 5
    atm = tmp_path / "atm.json"
    if content is not None:
        atm.write_text(content)
    assert main(["dsmc", str(stl)] + DSMC + ["--atmosphere", str(atm), "--out", str(tmp_path / "r.json")]) == 2
    err = capsys.readouterr().err
    assert "--atmosphere" in err and "Traceback" not in err
    assert not (tmp_path / "r.json").exists()


def test_broken_sidecar_exits_2(tmp_path, capsys):
    x, f = synthetic_profile("a")
    write_profile_csv(tmp_path / "p.csv", x, f)
    (tmp_path / "p.json").write_text("{not json")
    assert main(["mesh", "--profile", str(tmp_path / "p.csv"), "--out", str(tmp_path / "b.stl")]) == 2
    assert "sidecar" in capsys.readouterr().err
    assert not (tmp_path / "b.stl").exists()


@pytest.mark.parametrize("args, needle", [
    (["--msis", "--date", "notadate"], "--date"),
    (["--msis", "--f107a", "nan"], "--f107a"),
    (["--msis", "--f107", "1e6"], "--f107"),
    (["--msis", "--ap", "-1"], "--ap"),
    (["--msis", "--lat", "100"], "--lat"),
    (["--altitude-km", "400"], "--altitude-km needs --msis"),
    (["--altitude-km", "5000"], "--altitude-km must be in (0, 1000] km"),
    (["--msis", "--date", "99999-01-01"], "--date must lie in the years 1950-2100"),
    (["--msis", "--altitude-km", "5000"], "--altitude-km"),
])
def test_atmosphere_rejects_impossible_values(tmp_path, capsys, args, needle):
    # defects 5 and 6
    assert main(["atmosphere"] + args + ["--out", str(tmp_path / "a.json")]) == 2
    assert needle in capsys.readouterr().err
    assert not (tmp_path / "a.json").exists()


def test_atmosphere_warns_on_implausible_flux(tmp_path, capsys):
    assert main(["atmosphere", "--msis", "--f107", "350", "--out", str(tmp_path / "a.json")]) == 0
    err = capsys.readouterr().err
    assert "warning" in err and "[60, 300]" in err
    assert "[60, 300]" in json.loads((tmp_path / "a.json").read_text())["warnings"][0]


@pytest.mark.parametrize("args, needle", [
    (["--aoa", "1e9"], "--aoa"),
    (["--seed", "99999999999999999999999"], "--seed"),
    (["--wall-temperature", "inf"], "--wall-temperature"),
    (["--field-out", "FIELD", "--field-cells", "0x5"], "--field-cells"),
])
def test_dsmc_rejects_impossible_values(stl, tmp_path, capsys, args, needle, no_work):
    args = [str(tmp_path / "f") if a == "FIELD" else a for a in args]
    assert main(["dsmc", str(stl)] + DSMC + args + ["--out", str(tmp_path / "r.json")]) == 2  # last value wins
    err = capsys.readouterr().err
    assert needle in err and "np.float64" not in err
    assert _files(tmp_path) == set()


def test_optimise_n_sections_bounded_like_the_schema(tmp_path, capsys, no_work):
    assert main(["optimise", "--shape", "a", "--alpha-t", ".95", "--g", ".95", "--n-sections", "401",
                 "--out", str(tmp_path / "p.csv")]) == 2
    assert "--n-sections must be in [4, 400]" in capsys.readouterr().err


def test_millimetre_mesh_is_warned_about(stl, tmp_path, capsys):
    # defect 6: a mesh in mm is a 500 m satellite: legal, warned on stderr and in the result JSON
    mm = trimesh.load_mesh(stl)
    mm.apply_scale(1000.0)
    mm.export(tmp_path / "mm.stl")
    assert main(["dsmc", str(tmp_path / "mm.stl")] + DSMC + ["--out", str(tmp_path / "r.json")]) == 0
    err = capsys.readouterr().err
    assert "plausible range [0.01, 50] m" in err
    assert any("[0.01, 50] m" in w for w in json.loads((tmp_path / "r.json").read_text())["warnings"])


def test_huge_profile_is_warned_about(tmp_path, capsys):
    x, f = synthetic_profile("a")
    write_profile_csv(tmp_path / "p.csv", x, f * 1e6 / f.max())
    assert main(["mesh", "--profile", str(tmp_path / "p.csv"), "--shape", "a", "--n-around", "16",
                 "--out", str(tmp_path / "b.stl")]) == 0
    assert "plausible range" in capsys.readouterr().err
    assert "warnings" in json.loads((tmp_path / "b.json").read_text())


def _bad_mesh(tmp_path, kind):
    m = trimesh.creation.icosphere(2)
    if kind == "tiny":
        m.apply_scale(1e-6)
    elif kind == "nan":
        v = m.vertices.copy()
        v[3] = np.nan
        m = trimesh.Trimesh(v, m.faces, process=False)
    path = tmp_path / f"{kind}.stl"
    if kind == "text":
        path.write_text("this is not a mesh\n")
    else:
        m.export(path)
    return path


@pytest.mark.parametrize("kind, needle", [("tiny", "m across"), ("nan", "non-finite"),
                                          ("text", "no triangles could be read")])
def test_mesh_errors_say_what_is_wrong(tmp_path, capsys, kind, needle):
    # defect 8: not "not closed" / "has no triangles" for these
    path = _bad_mesh(tmp_path, kind)
    assert main(["dsmc", str(path)] + DSMC + ["--out", str(tmp_path / "r.json")]) == 2
    err = capsys.readouterr().err
    assert needle in err and "not closed" not in err and "np.float64" not in err


def test_messages_print_plain_numbers(tmp_path, capsys):
    write_profile_csv(tmp_path / "p.csv", np.array([0.0, 0.2, 0.1]), np.array([0.05, 0.05, 0.05]))
    assert main(["mesh", "--profile", str(tmp_path / "p.csv"), "--shape", "a", "--out", str(tmp_path / "b.stl")]) == 2
    err = capsys.readouterr().err
    assert "np.float64" not in err and "0.2" in err


def test_slice_areas_memory_is_linear_with_small_constant():
    # defect 9: the dense triangles x edges arrays took 2.6 GB for 1.31 M triangles
    from vleo.dsmc.tally import slice_areas

    mesh = trimesh.creation.icosphere(7)  # 327680 triangles
    _ = mesh.triangles, mesh.area_faces  # cached inputs, not the step's own memory
    edges = np.linspace(-1.0, 1.0, 51)
    tracemalloc.start()
    areas = slice_areas(mesh, [1.0, 0.0, 0.0], edges)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 32 * 2**20, peak  # the old step: ~650 MiB here
    assert areas.sum() == pytest.approx(mesh.area, rel=1e-12)
    # per slice: the exact sphere-zone area 2 pi r h (Archimedes), to the faceting error
    np.testing.assert_allclose(areas, 2 * np.pi * np.diff(edges), rtol=2e-3)


def test_slice_areas_chunks_agree_with_one_pass(monkeypatch):
    from vleo.dsmc import tally

    mesh = trimesh.creation.capsule(0.5, 0.1, count=[24, 24])
    edges = np.linspace(-0.4, 0.4, 17)
    one = tally.slice_areas(mesh, [0, 0, 1.0], edges)
    monkeypatch.setattr(tally, "SLICE_CHUNK_ELEMENTS", 17 * 7)
    np.testing.assert_allclose(tally.slice_areas(mesh, [0, 0, 1.0], edges), one, rtol=1e-12, atol=1e-15)


def test_slice_areas_are_the_piecewise_quadratics_evaluated_everywhere():
    # slice_areas fills the triangles x edges matrix from 0/1 rows and the few pieces between s_a and s_c: the
    # same matrix, hence the same areas bit for bit, as evaluating the piecewise quadratic at every plane
    from vleo.dsmc import tally
    from vleo.geometry.build import ring_body

    def dense(mesh, u, edges):
        s = np.sort(mesh.triangles @ u, axis=1)
        span = edges[-1] - edges[0]
        flat = s[:, 2] - s[:, 0] <= 1e-12 * span
        out = np.bincount(np.clip(np.searchsorted(edges, s[flat, 0], side="right") - 1, 0, len(edges) - 2),
                          mesh.area_faces[flat], len(edges) - 1)
        sa, sb, sc, x = s[~flat, 0:1], s[~flat, 1:2], s[~flat, 2:3], edges[None, :]
        with np.errstate(invalid="ignore", divide="ignore"):
            lower = np.where(sb > sa, (x - sa) ** 2 / ((sb - sa) * (sc - sa)), 1.0)
            upper = np.where(sc > sb, 1.0 - (sc - x) ** 2 / ((sc - sa) * (sc - sb)), 1.0)
        frac = np.clip(np.where(x <= sa, 0.0, np.where(x >= sc, 1.0, np.where(x < sb, lower, upper))), 0.0, 1.0)
        return out + np.diff(mesh.area_faces[~flat] @ frac)

    for mesh in (ring_body(1)[0], trimesh.creation.capsule(0.5, 0.1, count=[24, 24])):
        for u in (np.array([1.0, 0.0, 0.0]), np.array([np.cos(0.07), np.sin(0.07), 0.0]), np.array([0.0, 0.0, 1.0])):
            proj = mesh.vertices @ u
            for bins in (1, 7, 50):
                edges = np.linspace(0.0, proj.max() - proj.min(), bins + 1) + proj.min()
                assert np.array_equal(tally.slice_areas(mesh, u, edges), dense(mesh, u, edges))


def test_mesh_that_would_not_fit_is_refused(stl, tmp_path, capsys, monkeypatch, no_work):
    from vleo.dsmc import memory

    monkeypatch.setattr(memory, "available_memory_bytes", lambda: 100 * 2**20)
    assert main(["dsmc", str(stl)] + DSMC + ["--out", str(tmp_path / "r.json")]) == 2
    err = capsys.readouterr().err
    assert "GiB per million triangles" in err and "available" in err
    from vleo.errors import VleoInputError

    with pytest.raises(VleoInputError, match="1000000000 triangles"):
        memory.check_memory(10**9, available=64 * 2**30)


def test_stale_lock_of_a_dead_owner_is_reclaimed(tmp_path, monkeypatch):
    """Unit test of the stale-lock rule (the end-to-end SIGKILL test is in test_workflow_e2e.py)."""
    import subprocess
    import sys

    from vleo.runtime import locks

    (tmp_path / ".snakemake/locks").mkdir(parents=True)
    (tmp_path / ".snakemake/locks/0.input.lock").write_text("x\n")
    # no owner record: cannot prove the owner gone -> left alone, with the command to run
    assert locks.reclaim_stale_lock(root=tmp_path) is False
    assert (tmp_path / ".snakemake/locks/0.input.lock").exists()
    # a recorded owner that has exited -> reclaimed
    for p in (tmp_path / locks.OWNERS).glob("*.json"):
        p.unlink()
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    import json
    import socket

    (tmp_path / locks.OWNERS / "dead.json").write_text(json.dumps({"host": socket.gethostname(), "pid": dead.pid,
                                                                     "boot_id": locks._boot_id(), "start": "1"}))
    assert locks.reclaim_stale_lock(root=tmp_path) is True
    assert not locks.lock_files(tmp_path)
    # a live owner (this process) -> kept
    (tmp_path / ".snakemake/locks/0.output.lock").write_text("x\n")
    assert locks.reclaim_stale_lock(root=tmp_path) is False
    assert locks.lock_files(tmp_path)


# issue 41: each probe one line naming the option or file, exit 2, nothing written, no input changed
PROBES = [
    ("aero", ["--aoa", "720"], "--aoa must lie in [-180, 180] deg"),
    ("aero", ["--sideslip", "720"], "--sideslip must lie in [-90, 90] deg"),
    ("aero", ["--aoa=0:1e308:1e-300"], "--aoa must lie in"),
    ("aero", ["--aoa=0:10:1e-300"], "more than 1000000 values"),
    ("aero", ["--shading-samples", "1e6"], "--shading-samples must be in [1, 32]"),
    ("aero", ["--shading-samples", "1e12"], "--shading-samples must be in [1, 32]"),
    ("aero", ["--species="], "--species names no species"),
    ("aero", ["--species", "O,O"], "--species names O more than once"),
    ("aero", ["--wall-temperature", "1e308"], "--wall-temperature must be in (0, 10000] K"),
    ("aero", ["--atmosphere", "MISSING"], "does not exist"),
    ("aero", ["--atmosphere", "BINARY"], "is not valid JSON"),
    ("aero", ["--out", "DIR"], "--out"),
    ("aero", ["--out", "/proc/vleo-db.csv"], "under /proc"),
    ("aero", ["--out", "l.txt"], "--out must name a .csv file"),
    ("stability", ["--step", "1e308"], "--step must be in [0.01, 90) deg"),
    ("stability", ["--cg-offset", "1e308"], "--cg-offset must be in [-100, 100] % of L"),
    ("stability", ["--atmosphere", "MISSING"], "does not exist"),
    ("stability", ["--atmosphere", "BINARY"], "is not valid JSON"),
    ("stability", ["--out", "/proc/vleo-s.json"], "under /proc"),
    ("stability", ["--out", "DIR"], "--out"),
    ("decay", ["--mass", "1e308"], "--mass must be in (0, 1e+06] kg"),
    ("decay", ["--max-years", "1e308"], "--max-years must be in (0, 100] years"),
    ("decay", ["--start-date", "99999-01-01"], "--start-date must lie in the years 1950-2100"),
    ("decay", ["--out", "l.txt"], "--out must name a .csv file"),
    ("decay", ["--atmosphere", "BINARY"], "is not valid JSON"),
    ("lifetime", ["--atmosphere", "MISSING"], "does not exist"),
    ("atmosphere", ["--msis", "--date", "99999-01-01"], "--date must lie in the years 1950-2100"),
    ("optimise", ["--length", "1e308"], "--length must be in (0, 1000] m"),
    ("mesh", ["--volume-m3", "1e308"], "--volume-m3 must be in (0, 1e+06] m^3"),
    ("mesh", ["--profile", "BINARY"], "is not a text file"),
    ("freeform", ["--volume", "1e308"], "--volume must be in (0, 1e+06] m^3"),
]
PROBE_BASE = {
    "aero": ["aero", "MESH", "--alpha-t", ".95", "--g", ".95", "--out", "OUT/db.csv"],
    "stability": ["stability", "MESH", "--alpha-t", ".95", "--g", ".95", "--out", "OUT/s.json"],
    "decay": ["decay", "--mass", "5", "--body", "MESH", "--out", "OUT/l.csv"],
    "lifetime": ["lifetime", "--mass", "5", "--body", "MESH", "--out", "OUT/l.csv"],
    "atmosphere": ["atmosphere", "--out", "OUT/a.json"],
    "optimise": ["optimise", "--shape", "a", "--alpha-t", ".95", "--g", ".95", "--out", "OUT/p.csv"],
    "mesh": ["mesh", "--out", "OUT/b.stl"],
    "freeform": ["freeform", "--alpha-t", ".95", "--g", ".95", "--out", "OUT/f.json"],
}


@pytest.mark.parametrize("cmd, extra, needle", PROBES, ids=[f"{c} {' '.join(e)}" for c, e, _ in PROBES])
def test_issue41_probe_refused_in_one_line(stl, tmp_path, monkeypatch, capsys, no_work, cmd, extra, needle):
    ins, out = tmp_path / "in", tmp_path / "out"
    ins.mkdir()
    out.mkdir()
    (ins / "binary.json").write_bytes(bytes(range(256)) * 8)
    (ins / "d.csv").mkdir()
    monkeypatch.chdir(out)
    names = {"MISSING": str(ins / "missing.json"), "BINARY": str(ins / "binary.json"), "DIR": str(ins / "d.csv")}
    argv = [str(stl) if t == "MESH" else t.replace("OUT", str(out)) for t in PROBE_BASE[cmd]]
    if cmd == "mesh" and "--profile" not in extra:
        argv += ["--reference"]
    argv += [names.get(t, t) for t in extra]
    snapshot = {p: p.read_bytes() for p in ins.iterdir() if p.is_file()}
    mesh_bytes = stl.read_bytes()
    assert main(argv) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], lines
    assert "Traceback" not in lines[0]
    assert not any(out.iterdir())
    assert {p: p.read_bytes() for p in ins.iterdir() if p.is_file()} == snapshot and stl.read_bytes() == mesh_bytes
