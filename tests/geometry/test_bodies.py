"""3D bodies from profiles: watertight, L and V met, A_ref from the mesh = analytic, resolution-converged
Sentman drag, clear errors for unmeshable profiles, STL/JSON/PNG output and the CLI."""

import json

import numpy as np
import pytest
import trimesh

from vleo.cli import main
from vleo.errors import VleoInputError
from vleo.geometry import (
    MeshResolution,
    body_from_profile,
    profile_a_ref,
    profile_volume,
    reference_cylinder,
    revolve_profile,
    synthetic_profile,
    validate_profile,
)
from vleo.geometry.build import profile_body, reference_body
from vleo.geometry.meshinfo import mesh_info, write_body
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.sentman import mesh_forces
from vleo.walls import Surface

L, V = 0.5, 4e-3
CONTRACT = 5e-3  # the bar: 0.5 % on V, L and A_ref
# Vertices leave manifold3d as float32 (relative rounding 6e-8 per coordinate): with the equal-area
# facets the remaining volume/area error is rounding only, so 1e-6 is a generous "far better" bound.
MESH_TOL = 1e-6
GRID = [(s, t) for s in "abc" for t in (0, 25, 50, 75)]


def check_body(mesh, volume, length, a_ref, genus=0):
    info = mesh_info(mesh)
    assert info["watertight"] and info["winding_consistent"]
    assert info["genus"] == genus
    assert info["volume_m3"] > 0  # outward orientation
    assert info["min_face_area_m2"] > 1e-9 * info["area_m2"]  # no degenerate faces
    assert abs(info["x_min_m"]) < 1e-9  # nose at x = 0
    assert info["volume_m3"] == pytest.approx(volume, rel=MESH_TOL)
    assert info["length_m"] == pytest.approx(length, rel=MESH_TOL)
    assert info["a_ref_m2"] == pytest.approx(a_ref, rel=MESH_TOL)
    return info


@pytest.mark.parametrize("shape,tail", GRID)
def test_synthetic_grid_bodies_meet_constraints(shape, tail):
    x, f = synthetic_profile(shape, tail)
    assert profile_volume(x, f, shape) == pytest.approx(V, rel=1e-10)
    info = check_body(body_from_profile(x, f, shape), V, L, profile_a_ref(f, shape))
    assert abs(info["volume_m3"] / V - 1) < CONTRACT and abs(info["length_m"] / L - 1) < CONTRACT


def test_reference_cylinder_constraint_and_paper_radius():
    r = np.sqrt(V / (np.pi * L))
    check_body(reference_cylinder(), V, L, np.pi * r**2)
    mesh, info = reference_body(radius="paper")
    check_body(mesh, np.pi * 0.05**2 * L, L, np.pi * 0.05**2)
    # the paper's A_ref 7.9e-3 m^2 is the r = 0.05 m cylinder rounded to two digits
    assert round(info["a_ref_m2"], 4) == 7.9e-3


def test_equal_area_facets_make_coarse_revolutions_exact():
    x, f = synthetic_profile("a", 25)
    coarse = revolve_profile(x, f, MeshResolution(n_around=16, n_along=1))
    # a plain 16-gon would lose 1 - 16 sin(2pi/16)/(2pi) = 2.6 % of the volume
    assert coarse.volume == pytest.approx(V, rel=MESH_TOL)


def test_sentman_drag_converged_with_resolution():
    """Shape (a): Sentman drag changes < 0.1 % from the default to double resolution."""
    atm, surface = Atmosphere.paper_350km(), Surface(0.95, 0.95)
    for tail in (0, 25):
        x, f = synthetic_profile("a", tail)
        res = MeshResolution()
        d1 = mesh_forces(revolve_profile(x, f, res), atm, surface)["drag_N"]
        d2 = mesh_forces(revolve_profile(x, f, res.doubled()), atm, surface)["drag_N"]
        assert abs(d2 / d1 - 1) < 1e-3


@pytest.mark.parametrize("x,f,match", [
    ([0, 0.2, 0.5], [0.05, np.nan, 0.05], "not finite"),
    ([0, 0.3, 0.2, 0.5], [0.05, 0.06, 0.06, 0.05], "self-intersecting"),
    ([0, 0.25, 0.5], [0.05, 0.0, 0.05], "zero radius"),
    ([0, 0.25, 0.5], [0.05, -0.01, 0.05], "crosses the axis"),
    ([0, 0.5], [0.0, 0.0], "zero radius everywhere"),
    ([0.1, 0.5], [0.05, 0.05], "nose"),
    ([0.0], [0.05], "at least 2"),
])
def test_unmeshable_profiles_raise_clear_errors(x, f, match):
    with pytest.raises(VleoInputError, match=match):
        validate_profile(x, f)
    for shape in "abc":
        with pytest.raises(VleoInputError):
            body_from_profile(x, f, shape)


def test_pointed_tail_and_unknown_shape():
    x = np.array([0.0, 0.25, 0.5])
    f = np.array([0.05, 0.08, 0.0])  # pointed tail is a valid closed solid
    for shape in "abc":
        check_body(body_from_profile(x, f, shape), profile_volume(x, f, shape), L, profile_a_ref(f, shape))
    with pytest.raises(VleoInputError, match="shape"):
        body_from_profile(x, f, "d")


def test_write_body_round_trip(tmp_path):
    x, f = synthetic_profile("c", 25)
    mesh, info = profile_body(x, f, "c", tail_pct=25)
    out = tmp_path / "body.stl"
    write_body(mesh, out, info)
    back = trimesh.load(out)
    assert back.is_watertight and back.volume == pytest.approx(V, rel=MESH_TOL)
    side = json.loads((tmp_path / "body.json").read_text())
    for key in ("area_m2", "volume_m3", "a_ref_m2", "length_m", "n_faces", "watertight", "body", "shape",
                "tail_pct"):
        assert key in side
    assert side["shape"] == "c" and side["tail_pct"] == 25 and side["watertight"] is True


def _write_profile(path, x, f, meta=None):
    path.write_text("x_m,f_m\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(x, f)))
    if meta is not None:
        path.with_suffix(".json").write_text(json.dumps(meta))


def test_cli_mesh_from_profile_file(tmp_path, capsys):
    x, f = synthetic_profile("b", 50)
    prof = tmp_path / "p.csv"
    _write_profile(prof, x, f, {"shape": "b", "tail_pct": 50, "a_ref_m2": profile_a_ref(f, "b")})
    out = tmp_path / "body.stl"
    assert main(["mesh", "--profile", str(prof), "--out", str(out), "--png", "--n-around", "64"]) == 0
    info = json.loads(out.with_suffix(".json").read_text())
    assert info["shape"] == "b" and info["tail_pct"] == 50
    assert info["a_ref_m2"] == pytest.approx(info["a_ref_profile_sidecar_m2"], rel=MESH_TOL)
    assert out.with_suffix(".png").stat().st_size > 1000


def test_cli_bad_profile_exits_2_without_output(tmp_path, capsys):
    prof = tmp_path / "profile_bad.csv"
    _write_profile(prof, [0.0, 0.25, 0.5], [0.05, 0.0, 0.05], {"shape": "a"})
    out = tmp_path / "bad.stl"
    assert main(["mesh", "--profile", str(prof), "--out", str(out)]) == 2
    assert "zero radius" in capsys.readouterr().err
    assert not list(tmp_path.glob("bad.stl*")) and not (tmp_path / "bad.json").exists()
    prof.write_text("x,f\n0,0.05\n0.5,0.05\n")
    assert main(["mesh", "--profile", str(prof), "--out", str(out)]) == 2
    assert main(["mesh", "--reference", "--n-around", "4", "--out", str(out)]) == 2
    assert not out.exists()


@pytest.mark.slow
def test_optimiser_grid_bodies_meet_constraints():
    """The real 36-case grid (3 surfaces x 3 shapes x 4 tails) from the optimiser, when it is present."""
    optimise = pytest.importorskip("vleo.design.optimise")
    for surface in (0.95, 0.80, 0.65):
        for shape, tail in GRID:
            prof = optimise.optimise_profile(shape, tail, surface)
            mesh, info = profile_body(prof.x, prof.f, shape, MeshResolution(n_around=96, n_along=1), tail)
            check_body(mesh, profile_volume(prof.x, prof.f, shape), L, profile_a_ref(prof.f, shape))
            assert abs(info["volume_m3"] / V - 1) < CONTRACT, (surface, shape, tail)
            assert abs(info["length_m"] / L - 1) < CONTRACT, (surface, shape, tail)


def test_cli_combined_three_shapes_figure(tmp_path):
    paths = []
    for shape in "abc":
        x, f = synthetic_profile(shape, 25)
        paths.append(tmp_path / f"{shape}.csv")
        _write_profile(paths[-1], x, f, {"shape": shape, "tail_pct": 25})
    out = tmp_path / "shapes.png"
    assert main(["mesh", "--combined", *map(str, paths), "--out", str(out), "--n-around", "48"]) == 0
    assert out.stat().st_size > 1000
