"""Ring bodies: L and V met, genus-1 watertight meshes, the two-mirror design rules and an exact specular
ray check (with a mis-designed ring to show the check bites), the ring-2 design optimum, CLI."""

import json

import numpy as np
import pytest

from vleo import paper
from vleo.cli import main
from vleo.errors import VleoInputError
from vleo.geometry.build import ring_body
from vleo.geometry.meshinfo import mesh_info
from vleo.geometry.rings import (
    RingDesign,
    ring_design,
    ring_mesh,
    specular_drag_area,
    throat_ratio_caught,
    trace_meridional_rays,
)

L, V = 0.5, 4e-3
MESH_TOL = 1e-6  # float32 vertices; equal-area facets make the polygonal solid exact otherwise


@pytest.fixture(scope="module")
def designs():
    return {k: ring_design(k) for k in (1, 2, 3)}


@pytest.mark.parametrize("kind", [1, 2, 3])
def test_ring_meets_length_volume_and_is_closed_annulus(designs, kind):
    d = designs[kind]
    assert d.length_m == pytest.approx(L, rel=1e-12)
    assert d.volume_m3 == pytest.approx(V, rel=1e-9)
    info = mesh_info(ring_mesh(d))
    assert info["watertight"] and info["winding_consistent"] and info["genus"] == 1
    assert info["min_face_area_m2"] > 1e-9 * info["area_m2"]
    assert abs(info["x_min_m"]) < 1e-9
    assert info["volume_m3"] == pytest.approx(V, rel=MESH_TOL)
    assert info["length_m"] == pytest.approx(L, rel=MESH_TOL)
    # the shadow of a knife-edged ring is the annulus between the rims and the throat
    assert info["a_ref_m2"] == pytest.approx(d.a_ref_annulus_m2, rel=MESH_TOL)


@pytest.mark.parametrize("kind,expected", [(1, 2), (2, 2), (3, 5)])
def test_specular_axial_rays_exit_along_x(designs, kind, expected):
    """Every axial ray meeting the bore walls leaves along +x after the designed number of reflections;
    ring 3 (3 tube crossings) adds 3 tube reflections; rays through the throat are untouched."""
    d = designs[kind]
    y0, hits, final = trace_meridional_rays(d, n_rays=801)
    bore = np.abs(y0) > d.throat_radius_m
    assert np.all(hits[bore] == expected)
    assert np.all(hits[~bore] == 0)
    assert np.abs(final - [1.0, 0.0]).max() < 1e-12


def test_design_rules_hold(designs):
    for k in (1, 3):
        d = designs[k]
        assert d.throat_radius_m / d.outer_radius_m == pytest.approx(throat_ratio_caught(np.tan(d.theta)), rel=1e-12)
    d = designs[2]
    # rays cross the tube without touching it: (l_c + l_t) tan 2theta = R + r_t
    assert (d.cone_length_m + d.tube_length_m) * np.tan(2 * d.theta) == pytest.approx(
        d.outer_radius_m + d.throat_radius_m, rel=1e-9)
    assert d.tube_length_m > 0.05 * L  # a real tubular section, not ring (1) again
    assert d.objective == "specular_drag"


def test_ring2_tube_length_minimises_specular_drag(designs):
    """The chosen tube length beats clearly different ones (+-0.05 m) and rings (1), (3): the estimate's
    sampling noise is ~1 % (Sobol, 8192 points), the margins below are > 20 %."""
    d = designs[2]
    best = specular_drag_area(d)
    for step in (-0.05, 0.05):
        other = ring_design(2, tube_length_m=d.tube_length_m + step)
        assert other.volume_m3 == pytest.approx(V, rel=1e-9) and other.length_m == pytest.approx(L, rel=1e-12)
        assert specular_drag_area(other) > 1.2 * best
    assert specular_drag_area(designs[1]) > 1.2 * best and specular_drag_area(designs[3]) > 1.2 * best


def test_specular_drag_vanishes_for_a_cold_beam(designs):
    """Two parallel mirrors restore every axial ray: at s -> infinity the drag of each ring vanishes,
    its drag at the paper's s is the thermal spread alone."""
    for d in designs.values():
        warm = specular_drag_area(d)
        assert specular_drag_area(d, speed_ratios=[1e6], weights=[1.0], n_log2=10) < 1e-6 * warm


def test_specular_drag_estimate_is_momentum_balance_of_a_tube():
    """Sanity of the 3D tracer: a straight tube (cone angle -> 0 walls parallel to x) takes no x-momentum
    from specular hits, whatever the thermal spread."""
    d = RingDesign(2, 10.0, 0.08, 0.0799999, 0.5 - 2 * 1e-7 / np.tan(np.radians(10.0)))
    assert specular_drag_area(d, speed_ratios=[2.0], weights=[1.0], n_log2=10) < 1e-4 * d.a_ref_disc_m2


def test_mis_designed_ring_fails_the_ray_check(designs):
    d = designs[1]
    bad = RingDesign(1, d.mirror_angle_deg, d.outer_radius_m, 0.7 * d.throat_radius_m, 0.0)
    y0, hits, final = trace_meridional_rays(bad)
    bore = np.abs(y0) > bad.throat_radius_m
    assert np.any(hits[bore] != 2) or np.abs(final - [1.0, 0.0]).max() > 1e-6


def test_more_tube_crossings_more_reflections():
    for c in (1, 2, 4):
        d = ring_design(3, tube_crossings=c)
        y0, hits, final = trace_meridional_rays(d, n_rays=201)
        assert np.all(hits[np.abs(y0) > d.throat_radius_m] == c + 2)
        assert d.volume_m3 == pytest.approx(V, rel=1e-9)


def test_bad_ring_inputs():
    with pytest.raises(VleoInputError, match="1, 2 or 3"):
        ring_design(4)
    with pytest.raises(VleoInputError, match="throat"):
        RingDesign(2, 10.0, 0.05, 0.06, 0.1)
    with pytest.raises(VleoInputError, match="tube length"):
        ring_design(2, tube_length_m=0.6)
    with pytest.raises(VleoInputError, match="objective"):
        ring_design(2, objective="fastest")
    with pytest.raises(VleoInputError, match="tube_crossings"):
        ring_design(3, tube_crossings=0)


def test_cli_ring(tmp_path, capsys):
    out = tmp_path / "ring2.stl"
    assert main(["mesh", "--ring", "2", "--out", str(out), "--png"]) == 0
    info = json.loads(out.with_suffix(".json").read_text())
    assert info["body"] == "ring2" and info["genus"] == 1 and info["watertight"]
    assert info["ray_check"]["reflections_min"] == info["ray_check"]["reflections_max"] == 2
    assert info["paper_a_ref_m2"] == paper.RING2_A_REF_M2
    assert out.with_suffix(".png").exists()
    mesh, info, _ = ring_body(3)
    assert info["ray_check"]["reflections_min"] == 5


def test_ring_gas_is_the_study_atmosphere():
    # ring (2) is designed in the atmosphere it is given (the workflow passes results/atmosphere.json);
    # the default, the paper's Table 3, is what the table atmosphere of config.yaml gives
    from vleo.geometry.rings import ring_gas
    from vleo.physics.atmosphere import Atmosphere

    assert ring_gas() == ring_gas(Atmosphere.from_table(dict(paper.TABLE3_ATMOSPHERE)))
    speeds, weights = ring_gas(Atmosphere.from_table({**paper.TABLE3_ATMOSPHERE, "number_density_m3": {"O": 1e14}}))
    assert len(speeds) == 1 and weights == (1.0,)
    assert ring_design(1, atm=Atmosphere.paper_350km()) == ring_design(1)  # rings (1), (3) need no gas
