"""Conservation and bookkeeping on bodies with multiple reflections (a concave cup and a ring):
specular walls or alpha_T = 0 keep every speed; no particle is lost or ends inside the body; the
reflection cap is reported when reached; open meshes are rejected."""

import numpy as np
import pytest
import trimesh

from vleo.dsmc import run_dsmc
from vleo.errors import VleoInputError
from vleo.geometry.mesh_checks import check_closed
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface

ATM = Atmosphere.paper_350km()


def ring():
    """Annulus with its axis along x (particles fly through it and reflect inside)."""
    r = trimesh.creation.annulus(r_min=0.04, r_max=0.06, height=0.3, sections=48)
    r.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    return r


def cup():
    """Concave body: a box with a pocket open towards the oncoming flow (-x side)."""
    outer = trimesh.creation.box([0.3, 0.2, 0.2])
    pocket = trimesh.creation.box([0.3, 0.12, 0.12])
    pocket.apply_translation([-0.1, 0.0, 0.0])
    body = outer.difference(pocket)
    assert body.is_watertight and not body.is_convex
    return body


BODIES = {"ring": ring, "cup": cup}


@pytest.mark.parametrize("body", BODIES)
@pytest.mark.parametrize("alpha_t,g", [(0.7, 0.0), (0.0, 0.8)], ids=["specular", "alpha0"])
def test_speed_conserved_and_no_particle_lost(body, alpha_t, g):
    res = run_dsmc(BODIES[body](), ATM, Surface(alpha_t, g), 100_000, seed=5, threads=1, batches=8)
    assert res.max_rel_speed_change < 1e-12  # energy unchanged at every reflection
    assert res.heat_W == pytest.approx(0.0, abs=1e-12 * abs(res.drag_N) * ATM.velocity_m_s)
    assert res.leaked_particles == 0  # nobody reached a triangle from inside
    assert res.lost_particles == 0  # every particle left the box
    assert res.reflection_cap_hits == 0
    assert res.hits["multiple_reflection_fraction"] > 0.01  # the bodies do reflect particles repeatedly


@pytest.mark.parametrize("body", BODIES)
def test_accommodating_wall_changes_speed_and_no_leaks(body):
    res = run_dsmc(BODIES[body](), ATM, Surface(0.9, 0.9), 100_000, seed=6, threads=1, batches=8)
    assert res.max_rel_speed_change > 0.5
    assert res.heat_W > 0  # fast gas heats a 300 K wall
    assert res.leaked_particles == 0 and res.lost_particles == 0


def test_reflection_cap_is_reported():
    res = run_dsmc(ring(), ATM, Surface(0.0, 0.0), 50_000, seed=2, threads=1, batches=4, max_reflections=1)
    assert res.reflection_cap == 1
    assert res.reflection_cap_hits > 0
    assert res.reflection_cap_hits == round(res.hits["hitting_fraction"] * res.n_particles)
    assert res.lost_particles == 0


def test_open_mesh_flies_as_a_two_sided_sheet():
    """check_closed refuses an open box; the DSMC takes it as a two-sided sheet (vleo.geometry.intake): molecules
    entering through the hole hit the walls from inside and reflect there, none counts as a leak."""
    box = trimesh.creation.box([1, 1, 1])
    box.update_faces(np.arange(len(box.faces) - 1))
    with pytest.raises(VleoInputError, match="not closed"):
        check_closed(box)
    res = run_dsmc(box, ATM, Surface(1, 1), 4000, threads=1)
    assert res.leaked_particles == 0 and res.hits["multiple_reflection_fraction"] > 0


def test_inside_out_mesh_rejected():
    box = trimesh.creation.box([1, 1, 1])
    box.invert()
    with pytest.raises(VleoInputError, match="inwards"):
        check_closed(box)


@pytest.mark.parametrize("kwargs,match", [({"n_particles": 0}, "n_particles"), ({"batches": 1}, "batches"),
                                          ({"seed": -1}, "seed"), ({"n_particles": 100}, "n_particles")])
def test_bad_arguments(kwargs, match):
    args = {"n_particles": 10_000} | kwargs
    with pytest.raises(VleoInputError, match=match):
        run_dsmc(trimesh.creation.box([0.1, 0.1, 0.1]), ATM, Surface(1, 1), threads=1, **args)
