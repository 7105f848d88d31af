"""Panel model vs the DSMC it integrates (vleo.dsmc, same wall kernel, same mesh) on convex bodies.

On a convex body no molecule hits twice and every panel sees the undisturbed free stream, so the panel
integral is exact and the DSMC must agree within its Monte-Carlo error: every check is |DSMC - panel| <= 3
standard errors (32 batches, 1e6 particles, fixed seeds). No mesh allowance is needed: both use the same
triangles, and the panel tables are exact to ~1e-12. The 4e6-particle version is
`python benchmarks/timing/bench_aero.py --validate` (docs/aero.md)."""

import numpy as np
import pytest
import trimesh
from bodies import box, cone

from vleo.aero import panel_loads
from vleo.dsmc import run_dsmc
from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.frames import flow_direction, side_direction
from vleo.walls import Surface

ATM = Atmosphere.paper_350km()
N_PARTICLES = 1_000_000
N_SIGMA = 3.0
SURFACES = [(0.95, 0.95), (0.8, 0.8), (0.65, 0.65), (0.5, 1.0), (1.0, 0.3)]
BODIES = {"reference": (lambda: reference_body()[0], 10.0), "box": (box, 25.0), "cone": (cone, 15.0)}


def _within(dsmc, err, panel):
    dsmc, err, panel = (np.atleast_1d(np.asarray(v, float)) for v in (dsmc, err, panel))
    return np.abs(dsmc - panel) <= N_SIGMA * err


@pytest.mark.parametrize("alpha,g", SURFACES)
@pytest.mark.parametrize("body", list(BODIES))
def test_convex_body_agrees_with_dsmc(body, alpha, g):
    make, aoa = BODIES[body]
    mesh = make()
    surface = Surface(alpha, g)
    ref = panel_loads(mesh, ATM, surface, aoa)
    seed = 11 + 7 * list(BODIES).index(body) + SURFACES.index((alpha, g))
    sim = run_dsmc(mesh, ATM, surface, N_PARTICLES, seed=seed, aoa_deg=aoa, threads=1)
    assert ref.convex and sim.convex_shortcut
    np.testing.assert_allclose(sim.moment_point_m, ref.ref_point_m, rtol=0, atol=1e-12)
    assert _within(sim.drag_N, sim.drag_stderr_N, ref.drag_N).all(), (sim.drag_N, sim.drag_stderr_N, ref.drag_N)
    assert _within(sim.lift_N, sim.lift_stderr_N, ref.lift_N).all(), (sim.lift_N, sim.lift_stderr_N, ref.lift_N)
    assert _within(sim.force_N, sim.force_stderr_N, ref.force_N).all(), (sim.force_N, ref.force_N)
    assert _within(sim.moment_Nm, sim.moment_stderr_Nm, ref.moment_Nm).all(), (sim.moment_Nm, ref.moment_Nm)
    # heat (Eq. 4): the DSMC gives no error bar for it; its relative noise is of the order of the drag's
    # (same hits), so 10 x the drag's relative stderr is loose but catches any error in the formula
    assert abs(sim.heat_W - ref.heat_W) <= 10 * sim.drag_stderr_N / sim.drag_N * ref.heat_W, (sim.heat_W, ref.heat_W)


def test_cone_sideslip_by_rotating_the_mesh():
    """Sideslip beta = 10 deg in the DSMC: the cone rotated about +y by +beta flies at zero attitude.
    R_y(beta) u(0, beta) = +x and R_y(beta) s(0, beta) = +z (vleo.physics.frames), so the DSMC's drag is the
    panel drag, its z force the panel side force and R^T M its body-axis moment, within 3 stderr."""
    beta = 10.0
    rot = trimesh.transformations.rotation_matrix(np.radians(beta), [0, 1, 0])
    r3 = rot[:3, :3]
    np.testing.assert_allclose(r3 @ flow_direction(0.0, beta), [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(r3 @ side_direction(0.0, beta), [0, 0, 1], atol=1e-15)
    body = cone()
    turned = body.copy()
    turned.apply_transform(rot)
    surface = Surface(0.8, 0.8)
    ref = panel_loads(body, ATM, surface, 0.0, beta)
    sim = run_dsmc(turned, ATM, surface, N_PARTICLES, seed=5, threads=1)
    np.testing.assert_allclose(sim.moment_point_m, r3 @ ref.ref_point_m, atol=1e-12)
    assert _within(sim.drag_N, sim.drag_stderr_N, ref.drag_N).all(), (sim.drag_N, ref.drag_N)
    assert _within(sim.force_N[2], sim.force_stderr_N[2], ref.side_N).all(), (sim.force_N, ref.side_N)
    assert abs(ref.side_N) > 10 * sim.force_stderr_N[2]  # the side force is resolved, not just zero
    # body-axis vectors: F = R^T F'; the stderr of each rotated component by propagating independent errors
    f_body = r3.T @ sim.force_N
    f_err = np.sqrt((r3.T**2) @ sim.force_stderr_N**2)
    m_body = r3.T @ sim.moment_Nm
    m_err = np.sqrt((r3.T**2) @ sim.moment_stderr_Nm**2)
    assert _within(f_body, f_err, ref.force_N).all(), (f_body, ref.force_N)
    assert _within(m_body, m_err, ref.moment_Nm).all(), (m_body, ref.moment_Nm)
