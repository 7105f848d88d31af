"""The DSMC's trimesh-free STL reader (vleo.geometry.mesh_io.read_dsmc_mesh) gives bit for bit the mesh the trimesh route
(vleo.geometry.mesh_io.load_mesh) gives, on every kind of body of the study, so the DSMC's numbers cannot change;
bad files fail as clearly as before. (benchmarks/identity/mesh_equality.py runs the same comparison on every mesh
of a study run.)"""

import json
import subprocess
import sys

import numpy as np
import pytest
import trimesh

from vleo.design.profile_io import synthetic_profile
from vleo.errors import VleoInputError
from vleo.geometry.bodies import MeshResolution, body_from_profile, reference_cylinder
from vleo.geometry.closed_mesh import ClosedMesh, merge_vertices
from vleo.geometry.convexity import CONVEX_TOL, is_convex
from vleo.geometry.intake import intake_report
from vleo.geometry.mesh_io import load_mesh, read_dsmc_mesh

ARRAYS = ("vertices", "faces", "face_normals", "area_faces", "triangles_center", "bounds", "centroid",
          "center_mass")
FACTS = ("is_watertight", "is_winding_consistent", "euler_number", "is_volume")
COARSE = MeshResolution(n_around=48, n_along=2)


def _bodies():
    from vleo.geometry.appendages import WingSpec, attach_appendages
    from vleo.geometry.examples import cubesat_3u
    from vleo.geometry.rings import ring_design, ring_mesh

    ref = reference_cylinder(resolution=COARSE)
    out = {"reference": ref, "cubesat-3u": cubesat_3u()}
    for shape, tail in (("a", 25), ("b", 0), ("c", 50)):
        x, f = synthetic_profile(shape, tail)
        out[f"opt-{shape}-t{tail}"] = body_from_profile(x, f, shape, COARSE)
    out["ring2"] = ring_mesh(ring_design(2), COARSE)
    wing = WingSpec(span_m=0.1, chord_m=0.1, thickness_m=0.004, count=2, hinge_x_m=0.25, cant_deg=30.0)
    out["app-wings"] = attach_appendages(ref, [wing])[0]
    return out


@pytest.fixture(scope="module")
def stls(tmp_path_factory):
    d = tmp_path_factory.mktemp("meshes")
    paths = {}
    for name, mesh in _bodies().items():
        paths[name] = d / f"{name}.stl"
        paths[name].write_bytes(trimesh.exchange.stl.export_stl(mesh))
    return paths


@pytest.mark.parametrize("name", ["reference", "cubesat-3u", "opt-a-t25", "opt-b-t0", "opt-c-t50", "ring2",
                                  "app-wings"])
def test_same_mesh_as_trimesh_bit_for_bit(stls, name):
    old, new = load_mesh(stls[name]), read_dsmc_mesh(stls[name])
    assert isinstance(new, ClosedMesh)
    for attr in ARRAYS:
        a, b = np.asarray(getattr(old, attr)), np.asarray(getattr(new, attr))
        assert a.dtype == b.dtype and np.array_equal(a, b), attr
    assert float(old.volume) == float(new.volume)
    for attr in FACTS:
        assert getattr(old, attr) == getattr(new, attr), attr
    # convexity as before (trimesh's hull mesh) and with qhull's hull of the ClosedMesh's vertices
    before = bool(old.euler_number == 2 and old.convex_hull.volume - old.volume <= CONVEX_TOL * old.volume)
    assert is_convex(old) == is_convex(new) == before
    back = new.to_trimesh()
    for attr in ("vertices", "faces", "face_normals"):
        assert np.array_equal(getattr(old, attr), getattr(back, attr)), attr


def test_the_study_kinds_cover_convex_and_not(stls):
    """The comparison above is not vacuous: it meets both outcomes of every check it compares."""
    meshes = {n: read_dsmc_mesh(p) for n, p in stls.items()}
    assert is_convex(meshes["reference"]) and is_convex(meshes["opt-a-t25"])
    assert not is_convex(meshes["ring2"]) and meshes["ring2"].euler_number == 0
    assert not is_convex(meshes["app-wings"]) and meshes["app-wings"].euler_number == 2


def test_vertices_closer_than_the_merge_tolerance_are_one_in_first_occurrence_order():
    d = 1e-10  # far below trimesh's tol.merge (1e-8 m): the same vertex
    corners = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 0], [0, 0, 0 + d], [0, 1, 0], [0, 0, 1]], float)
    v, f = merge_vertices(corners)
    assert np.array_equal(v, corners[[0, 1, 2, 5]]) and np.array_equal(f, [[0, 1, 2], [2, 1, 3]])
    tm = trimesh.Trimesh(corners, np.arange(6).reshape(-1, 3), process=False)
    tm.merge_vertices()
    assert np.array_equal(tm.vertices, v) and np.array_equal(tm.faces, f)


def test_merged_vertices_of_a_shuffled_soup_are_trimeshs():
    """3000 corners drawn from 400 points in random order, each moved by far less than the merge tolerance
    (and some points differing only in their last coordinate): the vertices and faces of trimesh's merge."""
    rng = np.random.default_rng(7)
    pts = rng.normal(size=(400, 3)).round(3)
    pts[200:, :2] = pts[:200, :2]  # equal x and y, another z: the sort must look at every column
    drawn = rng.integers(0, 400, 3000)
    corners = pts[drawn] + rng.uniform(-1e-11, 1e-11, (3000, 3))
    v, f = merge_vertices(corners)
    tm = trimesh.Trimesh(corners, np.arange(3000).reshape(-1, 3), process=False)
    tm.merge_vertices()
    assert len(v) == len(np.unique(pts[drawn], axis=0))  # one vertex per distinct point drawn
    assert np.array_equal(tm.vertices, v) and np.array_equal(tm.faces, f)


def test_other_files_keep_the_trimesh_route(stls, tmp_path):
    ascii_stl = tmp_path / "ascii.stl"
    ascii_stl.write_text(trimesh.exchange.stl.export_stl_ascii(trimesh.load_mesh(stls["reference"])))
    obj = tmp_path / "body.obj"
    trimesh.load_mesh(stls["reference"]).export(obj)
    for path in (ascii_stl, obj):
        assert isinstance(read_dsmc_mesh(path), trimesh.Trimesh)


def _same_error(path):
    with pytest.raises(VleoInputError) as old:
        load_mesh(path)
    with pytest.raises(VleoInputError) as new:
        read_dsmc_mesh(path)
    assert str(new.value) == str(old.value)
    return str(new.value)


def test_bad_files_fail_with_the_same_message(stls, tmp_path):
    ref = trimesh.load_mesh(stls["reference"])
    open_mesh = tmp_path / "open.stl"
    open_mesh.write_bytes(trimesh.exchange.stl.export_stl(trimesh.Trimesh(ref.vertices, ref.faces[1:])))
    flipped = tmp_path / "inside-out.stl"
    flipped.write_bytes(trimesh.exchange.stl.export_stl(trimesh.Trimesh(ref.vertices, ref.faces[:, ::-1])))
    for path in (open_mesh, flipped):  # not refused: both readers clean them the same way (vleo.geometry.intake)
        a, b = load_mesh(path), read_dsmc_mesh(path)
        assert intake_report(a) == intake_report(b) and intake_report(a) is not None
        assert np.array_equal(a.faces, b.faces) and np.array_equal(a.vertices, b.vertices)
    assert intake_report(load_mesh(open_mesh))["open_shells"] == 1
    assert intake_report(load_mesh(flipped))["shells_turned_outward"] == 1
    nan = tmp_path / "nan.stl"
    v = np.array(ref.vertices)
    v[3] = np.nan
    nan.write_bytes(trimesh.exchange.stl.export_stl(trimesh.Trimesh(v, ref.faces, process=False)))
    assert "non-finite" in _same_error(nan)
    tiny = tmp_path / "tiny.stl"
    tiny.write_bytes(trimesh.exchange.stl.export_stl(trimesh.Trimesh(ref.vertices * 1e-5, ref.faces)))
    assert "below" in _same_error(tiny)
    empty = tmp_path / "empty.stl"
    empty.write_bytes(bytes(80) + (0).to_bytes(4, "little"))
    _same_error(empty)
    truncated = tmp_path / "truncated.stl"
    truncated.write_bytes(stls["reference"].read_bytes()[:1000])
    _same_error(truncated)
    garbage = tmp_path / "garbage.stl"
    garbage.write_bytes(b"not a mesh at all\n" * 10)
    _same_error(garbage)
    assert "does not exist" in _same_error(tmp_path / "missing.stl")


def test_reading_an_stl_for_the_dsmc_imports_no_trimesh_nor_scipy_spatial(stls):
    code = (f"import sys\nfrom vleo.geometry.mesh_io import read_dsmc_mesh\nm = read_dsmc_mesh({str(stls['opt-a-t25'])!r})\n"
            "print(type(m).__name__, 'trimesh' in sys.modules, 'scipy.spatial' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.split() == ["ClosedMesh", "False", "False"]


@pytest.mark.parametrize("name, aoa, a_ref", [("reference", 4.0, None), ("ring2", 0.0, None),
                                              ("app-wings", 4.0, 0.02)])
def test_dsmc_numbers_are_the_same_from_either_reader(stls, name, aoa, a_ref):
    """End to end: the same DsmcResult, every number (to_dict, batch drags, surface tally), whichever reader
    gave the mesh; the reference area from the mesh where none is given (convex and not)."""
    from vleo.dsmc import run_dsmc
    from vleo.physics.atmosphere import Atmosphere
    from vleo.walls import Surface

    atm, surf = Atmosphere.paper_350km(), Surface(0.2, 0.2, 300.0)
    res = [run_dsmc(m, atm, surf, 20_000, seed=3, aoa_deg=aoa, a_ref_m2=a_ref, threads=1, batches=4)
           for m in (load_mesh(stls[name]), read_dsmc_mesh(stls[name]))]
    timing = ("wall_s", "trace_s")
    a, b = ({k: v for k, v in r.to_dict().items() if k not in timing} for r in res)
    assert a == b
    assert np.array_equal(res[0].batch_drag_N, res[1].batch_drag_N)
    assert np.array_equal(res[0].surface.pressure_Pa, res[1].surface.pressure_Pa)


@pytest.mark.parametrize("name", ["reference", "opt-c-t50", "ring2", "app-wings"])
def test_the_mesh_steps_record_the_dsmc_convex_test_for_exactly_those_bytes(tmp_path, name):
    """write_body records `hull_convex` (the DSMC's test on the STL as written) and the STL's sha256;
    read_dsmc_mesh then takes the flag instead of running qhull, and ignores it once the bytes differ."""
    from vleo.geometry.meshinfo import write_body

    mesh = _bodies()[name]
    stl = tmp_path / f"{name}.stl"
    info = write_body(mesh, stl, {"body": name})
    fresh = read_dsmc_mesh(stl)
    assert fresh.hull_convex is info["hull_convex"]
    fresh.hull_convex = None  # the test itself, on the bytes the DSMC reads
    assert is_convex(fresh) is info["hull_convex"]
    assert info["hull_convex"] == (name in ("reference", "opt-c-t50"))

    side = stl.with_suffix(".json")
    facts = json.loads(side.read_text())
    facts["hull_convex"] = not facts["hull_convex"]  # a wrong flag is trusted only while the hash matches...
    side.write_text(json.dumps(facts))
    assert read_dsmc_mesh(stl).hull_convex is (not info["hull_convex"])
    stl.write_bytes(trimesh.exchange.stl.export_stl(_bodies()["ring2" if name != "ring2" else "reference"]))
    assert read_dsmc_mesh(stl).hull_convex is None  # ...and dropped when the STL is another one
    side.write_text("{not json")
    assert read_dsmc_mesh(stl).hull_convex is None


def test_the_trimesh_readers_take_the_recorded_convex_test_too(tmp_path):
    """load_mesh (the aero steps' reader), the decay's reader and a ClosedMesh turned into a trimesh.Trimesh keep
    the recorded flag in trimesh's cache of the mesh, so is_convex skips qhull; only while the hash matches, and
    never once the mesh is changed."""
    from vleo.geometry.meshinfo import write_body
    from vleo.orbit.table import _load_mesh

    stl = tmp_path / "ring2.stl"
    info = write_body(_bodies()["ring2"], stl, {"body": "ring2"})
    assert info["hull_convex"] is False
    side = stl.with_suffix(".json")
    facts = json.loads(side.read_text())
    facts["hull_convex"] = True  # a wrong flag, to see that it is the one taken
    side.write_text(json.dumps(facts))
    for read in (load_mesh, _load_mesh, lambda path: read_dsmc_mesh(path).to_trimesh()):
        mesh = read(stl)
        assert is_convex(mesh) is True
        mesh.vertices = mesh.vertices * 1.0001  # a changed mesh: trimesh drops the flag, the hull decides
        assert is_convex(mesh) is False
    stl.write_bytes(trimesh.exchange.stl.export_stl(_bodies()["reference"]))  # other bytes: the flag is ignored
    assert is_convex(load_mesh(stl)) is True and is_convex(_load_mesh(stl)) is True
    facts["hull_convex"] = False
    side.write_text(json.dumps(facts))
    assert is_convex(load_mesh(stl)) is True


def test_a_worked_out_convex_test_is_kept_until_the_mesh_changes():
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=0.1)
    assert is_convex(sphere) is True
    sphere._cache.cache.pop("convex_hull", None)  # the hull itself gone: the kept answer must not need it
    assert is_convex(sphere) is True and "convex_hull" not in sphere._cache.cache
    v = sphere.vertices.copy()
    v[0] *= 0.5  # one vertex pushed halfway in: a dent
    sphere.vertices = v
    assert is_convex(sphere) is False
