"""The mesh checks every command shares (vleo.geometry.mesh_checks): the same refusals for `vleo dsmc`, the panel
model (aero, stability, decay) and the readers, and tolerances relative to the body's size."""
import numpy as np
import pytest
import trimesh

from vleo.aero import AeroMesh
from vleo.errors import VleoInputError
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body
from vleo.geometry.flow_facts import projected_area
from vleo.geometry.intake import intake_report
from vleo.geometry.mesh_checks import check_closed, check_size, far_offset
from vleo.geometry.mesh_io import load_mesh, read_dsmc_mesh
from vleo.geometry.meshinfo import projected_area as yz_area
from vleo.orbit.table import load_body


def _write(path, mesh):
    data = mesh.export(file_type=path.suffix[1:])
    path.write_bytes(data.encode() if isinstance(data, str) else data)
    return path


def _flat_box():
    """A closed, consistently wound box squashed to zero thickness: every triangle of its flat faces has area,
    the side ones none, and it encloses no volume."""
    box = trimesh.creation.box([0.5, 0.2, 0.2])
    v = box.vertices.copy()
    v[:, 2] = 0.0
    return trimesh.Trimesh(v, box.faces, process=False)


def _collinear():
    """A watertight tetrahedron whose vertices lie on one line: all its triangles degenerate."""
    v = np.array([[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0]], float)
    return trimesh.Trimesh(v, [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]], process=False)


@pytest.mark.parametrize("reader", [load_mesh, read_dsmc_mesh])
def test_degenerate_meshes_are_refused_by_every_reader(tmp_path, reader):
    path = _write(tmp_path / "bad.stl", _collinear())
    with pytest.raises(VleoInputError, match=r"all its 4 triangles are degenerate \(zero area\)"):
        reader(path)


@pytest.mark.parametrize("reader", [load_mesh, read_dsmc_mesh])
def test_a_flat_box_is_a_plate_given_with_both_sides(tmp_path, reader):
    """The squashed box: its 8 side triangles are degenerate and dropped, its top and bottom are one flat shell
    (vleo.geometry.intake: both sides given), 0.5 x 0.2 m seen from either side, no volume."""
    rep = intake_report(reader(_write(tmp_path / "flat.stl", _flat_box())))
    assert rep["degenerate_removed"] == 8 and rep["flat_shells"] == 1 and rep["closed_shells"] == 0
    assert np.isclose(rep["wetted_area_m2"], 2 * 0.5 * 0.2, rtol=1e-9) and rep["volume_m3"] == 0.0


def test_the_panel_model_refuses_them_too():
    with pytest.raises(VleoInputError, match="degenerate"):
        AeroMesh.from_mesh(_collinear())
    assert len(AeroMesh.from_mesh(_flat_box()).areas) == 4  # the flat shell's sides are panels already


def test_decay_meshes_get_the_same_checks(tmp_path):
    path = _write(tmp_path / "bad.stl", _collinear())
    with pytest.raises(VleoInputError, match="degenerate"):
        load_body(path, 0.95, 0.95)


def test_huge_body_is_refused_and_millimetres_warned(tmp_path):
    box = trimesh.creation.box([500.0, 200.0, 200.0])  # a 0.5 m body in millimetres
    warnings = []
    check_size(box, "mesh", warnings)
    assert len(warnings) == 1 and "mm" in warnings[0]
    huge = trimesh.creation.box([5e5, 2e5, 2e5])  # the same body in micrometres
    with pytest.raises(VleoInputError, match="above 100000 m"):
        check_closed(huge)


@pytest.fixture(scope="module")
def reference():
    return reference_body(resolution=MeshResolution(n_around=48, n_along=1))[0]


def test_study_bodies_are_not_moved(reference):
    assert not far_offset(reference.vertices).any()


@pytest.mark.parametrize("shift", [[1e6, 0, 0], [0, 1e6, 0], [1e6, 1e6, 1e6]])
def test_far_body_has_the_facts_of_the_body_at_the_origin(tmp_path, reference, shift):
    """OBJ keeps float64 coordinates: 1e6 m from the origin the body is still resolved to ~1e-10 m, and every fact
    is that of the body at the origin to rounding of that order (relative 1e-6 and better)."""
    far = reference.copy()
    far.apply_translation(shift)
    mesh = load_mesh(_write(tmp_path / "far.obj", far))
    assert mesh.volume == pytest.approx(reference.volume, rel=1e-6)
    a0 = projected_area(reference, [1.0, 0.0, 0.0])
    assert projected_area(mesh, [1.0, 0.0, 0.0]) == pytest.approx(a0, rel=1e-6)
    assert yz_area(mesh) == pytest.approx(yz_area(reference), rel=1e-6)  # float32 inside: needs the re-centring
    assert AeroMesh.from_mesh(mesh).convex


def test_far_stl_names_float32_as_the_reason(tmp_path, reference):
    far = reference.copy()
    far.apply_translation([1e7, 1e7, 1e7])  # float32 resolves 0.6 m there: the 0.1 m cylinder collapses
    with pytest.raises(VleoInputError, match="float32"):
        read_dsmc_mesh(_write(tmp_path / "far.stl", far))
