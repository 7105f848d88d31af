"""Bring your own satellite: a user's mesh through the study (vleo.geometry.user_mesh, workflow/rules/custom.smk).

Equality checks fly the same particles (same seed): a user copy of the reference cylinder, the same file in
millimetres and the file turned so that another axis points along the flow all normalise to the very same
triangles, so the DSMC numbers are bit-identical, not only within the error bars."""
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import trimesh
import yaml
from snakemake.utils import validate

from vleo.dsmc import run_dsmc
from vleo.errors import VleoInputError
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body
from vleo.geometry.examples import cubesat_3u
from vleo.geometry.mesh_io import load_mesh
from vleo.geometry.meshinfo import write_body
from vleo.geometry.user_mesh import (
    AXIS_TURNS,
    check_user_bodies,
    fine_mesh_warning,
    normalise,
    parse_custom_bodies,
    user_body,
)
from vleo.physics.atmosphere import Atmosphere
from vleo.study.grid import parse_body, study_cases
from vleo.walls import Surface

ROOT = Path(__file__).resolve().parents[2]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
SEED = 20240601
N = 8000


def _spec(path, **kw):
    return parse_custom_bodies({"sat": {"mesh": str(path), **kw}})[0]


def _write(path, vertices, faces):
    path = Path(path)
    mesh = trimesh.Trimesh(np.asarray(vertices, float), np.asarray(faces), process=False)
    data = mesh.export(file_type=path.suffix[1:])
    path.write_bytes(data.encode() if isinstance(data, str) else data)
    return path


@pytest.fixture(scope="module")
def reference_stl(tmp_path_factory):
    """The study's reference cylinder written exactly as rule mesh_reference writes it."""
    mesh, info = reference_body(resolution=MeshResolution(n_around=48, n_along=1))
    path = tmp_path_factory.mktemp("ref") / "reference.stl"
    write_body(mesh, path, info)
    return path


def _fly(stl, a_ref):
    return run_dsmc(load_mesh(stl), Atmosphere.paper_350km(), Surface(0.95, 0.95, 300.0), N, seed=SEED, batches=8,
                    a_ref_m2=a_ref, threads=1)


def _user_stl(spec, tmp_path):
    mesh, info = user_body(spec)
    out = tmp_path / f"user-{spec.name}.stl"
    write_body(mesh, out, info)
    return out, info


@pytest.fixture(scope="module")
def reference_result(reference_stl):
    from vleo.io import read_json

    return _fly(reference_stl, read_json(reference_stl.with_suffix(".json"))["a_ref_m2"])


def _same_triangles(a, b):
    ta = trimesh.load(a, process=False, force="mesh").triangles
    tb = trimesh.load(b, process=False, force="mesh").triangles
    return np.array_equal(ta, tb)


def test_reference_copy_is_bit_identical(reference_stl, reference_result, tmp_path):
    out, info = _user_stl(_spec(reference_stl, units="m"), tmp_path)
    assert _same_triangles(out, reference_stl)
    res = _fly(out, info["a_ref_m2"])
    assert (res.drag_N, res.cd, res.lift_N, res.drag_stderr_N) == (
        reference_result.drag_N, reference_result.cd, reference_result.lift_N, reference_result.drag_stderr_N)
    assert np.array_equal(res.moment_Nm, reference_result.moment_Nm)
    assert info["body"] == "user" and info["watertight"] and info["convex"] and info["notes"] == []


@pytest.mark.parametrize("units", ["mm", "auto"])
def test_millimetres_give_the_same_as_metres(reference_stl, reference_result, tmp_path, units):
    raw = trimesh.load(reference_stl, process=False, force="mesh")
    mm = _write(tmp_path / "ref_mm.stl", raw.vertices * 1000.0, raw.faces)
    out, info = _user_stl(_spec(mm, units=units), tmp_path)
    assert info["transform"]["units"] == "mm"
    # float32(x * 1000) / 1000 rounds back to float32(x) for this mesh: the same triangles, the same numbers
    assert _same_triangles(out, reference_stl)
    res = _fly(out, info["a_ref_m2"])
    assert res.drag_N == reference_result.drag_N and res.cd == reference_result.cd


@pytest.mark.parametrize("axis", sorted(set(AXIS_TURNS) - {"+x"}))
def test_turned_mesh_with_matching_axis_gives_the_same_drag(reference_stl, reference_result, tmp_path, axis):
    raw = trimesh.load(reference_stl, process=False, force="mesh")
    v = np.asarray(raw.vertices)
    idx, sign = AXIS_TURNS[axis]
    turned = np.empty_like(v)
    for i in range(3):  # inverse of the signed permutation: the body's nose-to-tail axis becomes `axis`
        turned[:, idx[i]] = sign[i] * v[:, i]
    path = _write(tmp_path / "turned.stl", turned, raw.faces)
    out, info = _user_stl(_spec(path, axis=axis), tmp_path)
    assert _same_triangles(out, reference_stl)
    res = _fly(out, info["a_ref_m2"])
    assert res.drag_N == reference_result.drag_N


def test_general_rotation_undone_by_rotate_deg(reference_stl, reference_result, tmp_path):
    raw = trimesh.load(reference_stl, process=False, force="mesh")
    rot = trimesh.transformations.rotation_matrix(np.radians(30.0), [0, 0, 1])[:3, :3]
    path = _write(tmp_path / "rot30.stl", raw.vertices @ rot.T, raw.faces)
    out, info = _user_stl(_spec(path, rotate_deg=[0, 0, -30]), tmp_path)
    assert info["length_m"] == pytest.approx(0.5, rel=1e-6)
    res = _fly(out, info["a_ref_m2"])
    err = np.hypot(res.drag_stderr_N, reference_result.drag_stderr_N)
    assert abs(res.drag_N - reference_result.drag_N) < 3 * err


def test_cg_follows_the_transformation(reference_stl, tmp_path):
    raw = trimesh.load(reference_stl, process=False, force="mesh")
    v = np.asarray(raw.vertices) * 1000.0
    path = _write(tmp_path / "y_mm.stl", np.stack([-v[:, 1], v[:, 0] + 100.0, v[:, 2]], 1), raw.faces)
    _, info = user_body(_spec(path, axis="+y", units="mm", cg=[0.0, 300.0, 10.0], a_ref_m2=0.01, l_ref_m=0.4))
    # file y from 100 mm (nose) to 600 mm; cg at y = 300 mm -> x = 0.2 m, file z 10 mm -> z = 0.01 m
    np.testing.assert_allclose(info["cg_m"], [0.2, 0.0, 0.01], atol=1e-9)
    assert info["moment_point_m"] == info["cg_m"]
    assert (info["a_ref_m2"], info["l_ref_m"]) == (0.01, 0.4)
    assert info["a_ref_projected_m2"] == pytest.approx(np.pi * 0.0504626**2, rel=2e-3)


# --- hygiene: every bad mesh names the body and the file ---


def _box(**kw):
    return trimesh.creation.box(extents=kw.get("extents", [0.3, 0.1, 0.1]))


def _raises(path, match, **kw):
    with pytest.raises(VleoInputError, match=match) as exc:
        normalise(_spec(path, **kw))
    assert "custom_bodies.sat" in str(exc.value) and str(path) in str(exc.value)
    return str(exc.value)


def test_missing_and_unreadable_files(tmp_path):
    _raises(tmp_path / "nope.stl", "does not exist")
    garbage = tmp_path / "garbage.stl"
    garbage.write_bytes(b"solid nonsense\n this is not a mesh \x00\x01")
    _raises(garbage, "cannot read|no triangles")
    other = tmp_path / "sat.step"
    other.write_text("ISO-10303-21;")
    _raises(other, "unsupported mesh format")


def test_open_mesh_reports_the_open_edges(tmp_path):
    b = _box()
    path = _write(tmp_path / "open.stl", b.vertices, b.faces[1:])
    msg = _raises(path, "not watertight: 3 open edges")
    assert "between (" in msg and "first at" in msg


def test_winding_fixed_with_a_note_and_inside_out_turned(tmp_path):
    b = _box()
    faces = b.faces.copy()
    faces[0] = faces[0][::-1]
    mesh, _, notes = normalise(_spec(_write(tmp_path / "wound.obj", b.vertices, faces)))
    assert mesh.is_winding_consistent and mesh.volume > 0 and any("winding" in n for n in notes)
    mesh, _, notes = normalise(_spec(_write(tmp_path / "inside_out.ply", b.vertices, b.faces[:, ::-1])))
    assert mesh.volume == pytest.approx(0.003) and any("inside out" in n for n in notes)
    _raises(tmp_path / "inside_out.ply", "winding", repair=False)


def test_degenerate_nan_zero_volume_and_wrong_units(tmp_path):
    b = _box()
    v = np.vstack([b.vertices, [[0.0, 0.0, 0.0]]])
    faces = np.vstack([b.faces, [[0, 0, 1]]])
    _raises(_write(tmp_path / "degenerate.obj", v, faces), "1 degenerate")
    v = np.asarray(b.vertices, float).copy()
    v[3] = np.nan
    obj = tmp_path / "nan.obj"
    obj.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in v)
                   + "".join(f"f {i + 1} {j + 1} {k + 1}\n" for i, j, k in b.faces))
    _raises(obj, "NaN or infinite")
    flat = _write(tmp_path / "flat.stl", [[0, 0, 0], [0.3, 0, 0], [0, 0.1, 0]], [[0, 1, 2], [0, 2, 1]])
    _raises(flat, "no volume")
    big = _box(extents=[500.0, 100.0, 100.0])
    big_path = _write(tmp_path / "big.stl", big.vertices, big.faces)
    _raises(big_path, "looks like millimetres", units="m")
    mesh, tr, notes = normalise(_spec(big_path))  # auto: millimetres
    assert tr.units == "mm" and mesh.bounds[1, 0] == pytest.approx(0.5) and mesh.bounds[0, 0] == 0.0
    small = _write(tmp_path / "small.stl", b.vertices, b.faces)
    _raises(small, "looks like a file in metres", units="mm")


def test_config_checks(tmp_path):
    with pytest.raises(VleoInputError, match="custom_bodies.sat .*mass_kg must be > 0"):
        parse_custom_bodies({"sat": {"mesh": "x.stl", "mass_kg": 0}})
    with pytest.raises(VleoInputError, match="axis"):
        parse_custom_bodies({"sat": {"mesh": "x.stl", "axis": "x"}})
    with pytest.raises(VleoInputError, match="name"):
        parse_custom_bodies({"My_Sat": {"mesh": "x.stl"}})
    spec = parse_custom_bodies({"sat": {"mesh": "x.stl"}}, default_mass_kg=3.0)[0]
    assert (spec.mass_kg, spec.units, spec.axis, spec.cg, spec.a_ref_m2, spec.body_id) == (
        3.0, "auto", "+x", None, None, "user-sat")
    assert "GiB" in fine_mesh_warning(spec, 2_000_000) and fine_mesh_warning(spec, 1000) is None
    assert parse_body("user-sat")["body"] == "user" and parse_body("user-my-sat-2")["shape"] == ""
    grid = {"surfaces": [0.95, 0.65], "shapes": [], "tails": [], "rings": [], "ring_surfaces": [], "aoa_deg": [4],
            "aoa_surface": 0.95, "aoa_bodies": []}
    cases = [c for c in study_cases(grid, None, {"sat": {"mesh": "x.stl"}}) if c.group == "user"]
    assert [(c.body, c.alpha_t, c.aoa_deg) for c in cases] == [("user-sat", 0.95, 0.0), ("user-sat", 0.65, 0.0),
                                                               ("user-sat", 0.95, 4.0)]
    assert check_user_bodies([], ()) == []


def test_cubesat_example_is_a_clean_body():
    mesh = cubesat_3u()
    assert mesh.is_watertight and mesh.is_winding_consistent
    np.testing.assert_allclose(mesh.bounds, [[0, -0.05, -0.25], [0.34, 0.05, 0.25]], atol=1e-9)
    assert mesh.volume == pytest.approx(0.1 * 0.1 * 0.34 + 2 * 0.2 * 0.3 * 1e-3 - 2 * 0.3 * 1e-3 * 0.005, rel=0.2)


# --- the workflow: pre-flight at DAG construction, and the example end to end ---


def _workdir(tmp_path):
    for item in ("Snakefile", "workflow", "config", "profiles"):
        src = ROOT / item
        (shutil.copytree if src.is_dir() else shutil.copy)(src, tmp_path / item)
    return tmp_path


def test_bad_mesh_stops_dry_run_with_exit_2(tmp_path):
    work = _workdir(tmp_path)
    b = _box()
    _write(work / "leaky.stl", b.vertices, b.faces[2:])
    cfg = yaml.safe_load((work / "config/examples/cubesat.yaml").read_text())
    cfg["custom_bodies"] = {"leaky": {"mesh": "leaky.stl"}}
    (work / "config/bad.yaml").write_text(yaml.safe_dump(cfg))
    res = subprocess.run(SNAKEMAKE + ["-n", "--configfile", "config/bad.yaml"], cwd=work, capture_output=True,
                         text=True, timeout=300)
    assert res.returncode == 2, res.stderr[-3000:]
    assert "custom_bodies.leaky ('leaky.stl'): not watertight: 4 open edges" in res.stderr
    assert not (work / "results").exists()
    cfg["custom_bodies"] = {"gone": {"mesh": "gone.stl", "mass_kg": 2.0}}
    (work / "config/bad.yaml").write_text(yaml.safe_dump(cfg))
    res = subprocess.run(SNAKEMAKE + ["-n", "--configfile", "config/bad.yaml"], cwd=work, capture_output=True,
                         text=True, timeout=300)
    assert res.returncode == 2 and "custom_bodies.gone ('gone.stl'): mesh file does not exist" in res.stderr


def test_cubesat_config_is_valid():
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    for key, block in yaml.safe_load((ROOT / "config/examples/cubesat.yaml").read_text()).items():
        cfg.setdefault(key, {}).update(block)
    validate(cfg, str(ROOT / "workflow/schemas/config.schema.yaml"))
    assert cfg["custom_bodies"]["cubesat-3u"]["mesh"] == "results/examples/cubesat-3u.stl"


@pytest.mark.slow
def test_cubesat_example_end_to_end(tmp_path):
    work = _workdir(tmp_path)
    cmd = SNAKEMAKE + ["-j2", "--configfile", "config/examples/cubesat.yaml"]
    res = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, res.stderr[-4000:]
    df = pd.read_csv(work / "results/tables/all_cases.csv")
    user = df[df["body"] == "user"]
    assert set(user["case"]) == {"user-cubesat-3u_at0.95_g0.95_aoa0", "user-cubesat-3u_at0.95_g0.95_aoa4"}
    assert (user["label"] == "3U CubeSat, 2 panels").all()
    assert (user["user_mesh"] == "results/examples/cubesat-3u.stl").all()
    assert user["tail_pct"].isna().all() and user["shape"].isna().all()
    np.testing.assert_allclose(user["a_ref_m2"], 0.1 * 0.1 + 2 * 0.2 * 1e-3, rtol=1e-6)
    np.testing.assert_allclose(user["volume_m3"], 0.00352, rtol=1e-6)
    np.testing.assert_allclose(user["beta_kg_m2"], 4.0 / (user["cd"] * user["a_ref_m2"]), rtol=1e-9)
    assert (user["cd_stderr"] / user["cd"] < 0.011).all() and not user["dlifetime_pct"].isna().any()
    table = pd.read_csv(work / "results/tables/user_bodies.csv")
    assert len(table) == 2 and table["best_body_id"].iloc[0] == "opt-a-t0-s0.95"
    assert (work / "results/figures/user_bodies.png").stat().st_size > 5000
    assert (work / "results/meshes/user-cubesat-3u.png").exists()
    aoa = pd.read_csv(work / "results/tables/angle_of_attack.csv")
    assert "user-cubesat-3u" in set(aoa["body_id"])

    def dry(configfile):
        out = subprocess.run(SNAKEMAKE + ["-n", "--configfile", configfile], cwd=work, capture_output=True, text=True)
        text = out.stdout + out.stderr
        assert out.returncode == 0, text[-3000:]
        return dict(line.split()[:2] for line in text.splitlines()
                    if len(line.split()) == 2 and line.split()[1].isdigit() and not line.startswith("total"))

    assert dry("config/examples/cubesat.yaml") == {}
    # a new user mass reruns the tables (they build every case's record: beta, lifetime), no mesh or DSMC
    cfg = yaml.safe_load((work / "config/examples/cubesat.yaml").read_text())
    cfg["custom_bodies"]["cubesat-3u"]["mass_kg"] = 5.0
    (work / "config/heavier.yaml").write_text(yaml.safe_dump(cfg))
    jobs = dry("config/heavier.yaml")
    assert {"aggregate_tables", "user_bodies_table"} <= set(jobs), jobs
    assert not {"dsmc", "mesh_user", "mesh_reference", "example_mesh", "lifetime"} & set(jobs), jobs
    # a changed mesh file reruns exactly what depends on it: the user body's mesh and DSMC steps, the tables
    # (Snakemake 9 compares contents: a mere touch reruns nothing)
    stl = work / "results/examples/cubesat-3u.stl"
    sat = trimesh.load(stl, process=False, force="mesh")
    sat.vertices[:, 1] *= 1.01
    stl.write_bytes(trimesh.exchange.stl.export_stl(sat))
    jobs = dry("config/examples/cubesat.yaml")
    assert (jobs["mesh_user"], jobs["dsmc"], jobs["aggregate_tables"]) == ("1", "2", "1"), jobs
    assert not {"mesh_reference", "mesh_optimised", "optimise_profile", "example_mesh"} & set(jobs)

    # the workflow's own reference mesh as a user body: the same DSMC numbers, budget included, bit for bit
    cfg = yaml.safe_load((work / "config/examples/cubesat.yaml").read_text())
    cfg["custom_bodies"]["ref-copy"] = {"mesh": "results/meshes/reference.stl", "units": "m", "aoa_deg": []}
    (work / "config/copy.yaml").write_text(yaml.safe_dump(cfg))
    target = "results/dsmc/user-ref-copy/at0.95_g0.95_aoa0.json"
    res = subprocess.run(SNAKEMAKE + ["-j2", target, "--configfile", "config/copy.yaml"], cwd=work,
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    from vleo.io import read_json

    ours, ref = read_json(work / target), read_json(work / "results/dsmc/reference/at0.95_g0.95_aoa0.json")
    for key in ("drag_N", "drag_stderr_N", "cd", "cd_stderr", "lift_N", "a_ref_m2", "n_particles", "moment_Nm"):
        assert ours[key] == ref[key], key
