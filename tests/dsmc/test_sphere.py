"""Sphere drag against the closed forms (diffuse, specular; single species and the paper's mixture) and
against Sentman's exact panel integral over the same faceted mesh."""

import pytest
import trimesh

from vleo.dsmc import run_dsmc
from vleo.geometry.flow_facts import projected_area
from vleo.physics.analytic import sphere_cd_diffuse, sphere_cd_specular
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.sentman import mesh_forces
from vleo.walls import Surface

N = 1_000_000
R = 0.1


@pytest.fixture(scope="module")
def sphere():
    return trimesh.creation.icosphere(subdivisions=4, radius=R)


def closed_form_drag(atm, surface, a_ref):
    """Sum over species of q_i Cd_i(s_i) A  (forces add species by species)."""
    tw = surface.wall_temperature_K / atm.temperature_K
    q_i = 0.5 * atm.partial_densities * atm.velocity_m_s**2
    cd = sphere_cd_diffuse(atm.speed_ratios, tw) if surface.g == 1.0 else sphere_cd_specular(atm.speed_ratios)
    return float((q_i * cd).sum() * a_ref)


@pytest.mark.parametrize("species", [["O"], None], ids=["O", "mixture"])
@pytest.mark.parametrize("g", [1.0, 0.0], ids=["diffuse", "specular"])
def test_sphere_drag_matches_closed_form_and_sentman(sphere, species, g):
    atm = Atmosphere.paper_350km()
    if species:
        atm = atm.subset(species)
    surface = Surface(alpha_t=1.0, g=g)
    res = run_dsmc(sphere, atm, surface, N, seed=3, threads=1)
    # the faceted sphere: the closed form on the sphere of the same frontal area (faceting ~ 1e-3)
    a_front = projected_area(sphere, [1.0, 0.0, 0.0])
    exact = closed_form_drag(atm, surface, a_front)
    panel = mesh_forces(sphere, atm, surface, model="sentman")["drag_N"]
    assert res.drag_stderr_N < 1e-3 * res.drag_N  # the test below is then a 0.3 % test
    assert abs(res.drag_N - exact) < 3e-3 * exact
    assert abs(res.drag_N - panel) < 4.0 * res.drag_stderr_N  # Sentman is exact for convex bodies
    assert res.leaked_particles == 0 and res.lost_particles == 0
    assert abs(res.lift_N) < 5.0 * res.lift_stderr_N + 1e-12 * res.drag_N
    # mixture: the species' drags add up to the total
    assert sum(res.species_drag_N.values()) == pytest.approx(res.drag_N, rel=1e-12)


def test_knudsen_number_shows_free_molecular_flow(sphere):
    atm = Atmosphere.paper_350km()
    res = run_dsmc(sphere, atm, Surface(1.0, 1.0), 4000, seed=1, threads=1, batches=4)
    assert res.knudsen == pytest.approx(atm.mean_free_path_m() / (2 * R), rel=1e-6)
    assert res.knudsen > 100  # collisionless: the tracing assumption holds
