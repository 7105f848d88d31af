"""Convex bodies at alpha_T = 1, any g: DSMC equals g F_diffuse + (1 - g) F_specular, Sentman's exact
panel integral over the same mesh, within the Monte-Carlo error bar."""

import numpy as np
import pytest
import trimesh

from vleo.dsmc import run_dsmc
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.sentman import mesh_forces
from vleo.walls import Surface


def x_cylinder(r=0.05, length=0.5, sections=32):
    c = trimesh.creation.cylinder(radius=r, height=length, sections=sections)
    c.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    c.apply_translation([-c.bounds[0, 0], 0, 0])
    return c


CASES = [
    ("box", lambda: trimesh.creation.box([0.3, 0.2, 0.1]), 0.3, 25.0),
    ("cylinder", x_cylinder, 0.7, 0.0),
    ("cylinder_aoa", x_cylinder, 0.5, 10.0),
]


@pytest.mark.parametrize("name,make,g,aoa", CASES, ids=[c[0] for c in CASES])
def test_convex_body_matches_sentman_panel_integral(name, make, g, aoa):
    mesh = make()
    atm = Atmosphere.paper_350km()
    surface = Surface(alpha_t=1.0, g=g)
    res = run_dsmc(mesh, atm, surface, 600_000, seed=11, aoa_deg=aoa, threads=1)
    ref = mesh_forces(mesh, atm, surface, aoa_deg=aoa, model="sentman")
    assert res.drag_stderr_N < 3e-3 * res.drag_N
    assert abs(res.drag_N - ref["drag_N"]) < 4.0 * res.drag_stderr_N
    assert abs(res.lift_N - ref["lift_N"]) < 4.0 * res.lift_stderr_N + 1e-3 * abs(ref["lift_N"])
    # the force vector's z component vanishes by symmetry
    assert abs(res.force_N[2]) < 4.0 * res.force_stderr_N[2] + 1e-9 * res.drag_N
    # Cd and CdA are drag over q A_ref and q
    q = atm.dynamic_pressure_Pa
    assert res.cda_m2 == pytest.approx(res.drag_N / q, rel=1e-12)
    assert res.cd == pytest.approx(res.drag_N / (q * res.a_ref_m2), rel=1e-12)


def test_frontal_area_of_convex_cylinder():
    mesh = x_cylinder(sections=64)
    res = run_dsmc(mesh, Atmosphere.paper_350km().subset(["O"]), Surface(1, 1), 2000, seed=0, threads=1, batches=2)
    polygon = 0.5 * 64 * 0.05**2 * np.sin(2 * np.pi / 64)  # the 64-gon's area
    assert res.a_ref_m2 == pytest.approx(polygon, rel=1e-9)


def test_moment_transfers_between_points_and_surface_tallies_add_up():
    body = trimesh.creation.box([0.3, 0.2, 0.1])
    atm, surface = Atmosphere.paper_350km(), Surface(0.9, 0.8)
    p1, p2 = np.zeros(3), np.array([-0.2, 0.1, 0.05])
    r1 = run_dsmc(body, atm, surface, 40_000, seed=3, aoa_deg=15.0, threads=1, batches=4, moment_point=p1)
    r2 = run_dsmc(body, atm, surface, 40_000, seed=3, aoa_deg=15.0, threads=1, batches=4, moment_point=p2)
    # same particles: M(p2) = M(p1) + (p1 - p2) x F
    assert np.allclose(r2.moment_Nm, r1.moment_Nm + np.cross(p1 - p2, r1.force_N), rtol=1e-9, atol=1e-15)
    assert np.allclose(r1.surface.force.sum(axis=0), r1.force_N, rtol=1e-9)
    assert r1.surface.heat_W.sum() == pytest.approx(r1.heat_W, rel=1e-9)
    assert (r1.surface.pressure_Pa >= 0).all() and r1.heat_W > 0
    assert r1.profile.drag_N.sum() == pytest.approx(r1.drag_N, rel=1e-9)
    assert r1.profile.area_m2.sum() == pytest.approx(body.area, rel=1e-9)


def test_flow_field_tally_changes_nothing_else_on_a_convex_body():
    """The field tally only adds track lengths: with a grid over the same injection box (margin 0) every force,
    heat, counter and surface tally is the one of the run without it, bit for bit (a particle leaving a convex
    body skips its last flight's direction when no field needs it, `trace_chunk`)."""
    from vleo.dsmc.field import FieldSpec

    body = trimesh.creation.icosphere(subdivisions=2, radius=0.1)
    atm, surface = Atmosphere.paper_350km(), Surface(0.9, 0.8)
    runs = [run_dsmc(body, atm, surface, 40_000, seed=5, aoa_deg=10.0, threads=2, batches=4, field=f)
            for f in (None, FieldSpec(nx=6, ny=5, margin_m=0.0))]
    off, on = runs
    assert off.convex_shortcut and on.convex_shortcut and on.field is not None
    assert np.array_equal(off.force_N, on.force_N) and np.array_equal(off.moment_Nm, on.moment_Nm)
    assert off.heat_W == on.heat_W and off.hits == on.hits and off.lost_particles == on.lost_particles == 0
    assert off.max_rel_speed_change == on.max_rel_speed_change
    assert np.array_equal(off.surface.force, on.surface.force) and np.array_equal(off.surface.heat_W, on.surface.heat_W)
