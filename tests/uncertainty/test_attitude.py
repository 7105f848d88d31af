"""vleo.uncertainty: the attitude error as an input. f_att(theta) = C_D A(theta) / C_D A(0) of the panel model is 1
at theta = 0 exactly, 1 on a sphere-like body (so its Sobol indices vanish), and its interpolant matches a direct
panel evaluation between nodes on the reference cylinder."""
import numpy as np
import pytest
import trimesh

from vleo.geometry.build import reference_body
from vleo.orbit.aero_drag import AeroPanel
from vleo.physics.atmosphere import Atmosphere
from vleo.uncertainty.inputs import from_config
from vleo.uncertainty.propagate import AccommodationFactor, AttitudeFactor, LifetimeModel, nominal_values
from vleo.uncertainty.sample import saltelli_points
from vleo.uncertainty.sobol import sobol_indices
from vleo.walls import Surface

SURFACE = (0.95, 0.95)
THETA_MAX = 10.0


@pytest.fixture(scope="module")
def atm():
    return Atmosphere.paper_350km()


@pytest.fixture(scope="module")
def cylinder(atm):
    panel = AeroPanel(reference_body()[0], Surface(*SURFACE, 300.0))
    return panel, AttitudeFactor(panel.aero_mesh, atm, SURFACE, THETA_MAX)


@pytest.fixture(scope="module")
def sphere(atm):
    panel = AeroPanel(trimesh.creation.icosphere(subdivisions=3, radius=0.05), Surface(*SURFACE, 300.0))
    return panel, AttitudeFactor(panel.aero_mesh, atm, SURFACE, 15.0)


def test_aligned_is_one_exactly(cylinder):
    _, att = cylinder
    assert att(0.0) == 1.0
    assert np.all(att(np.zeros(5)) == 1.0)


def test_aligned_is_the_panel_model_of_the_decay(cylinder, atm):
    """theta = 0 is the aligned body the decay flies: the same C_D A as AeroPanel's exact evaluation."""
    panel, att = cylinder
    assert att.c_aligned == pytest.approx(panel.cda_m2_exact(atm), rel=1e-5)


@pytest.mark.parametrize("theta", [0.7, 2.3, 4.1, 6.6, 9.4])
def test_interpolant_matches_a_direct_evaluation_between_nodes(cylinder, theta):
    """7 Chebyshev nodes on [0, 10 deg]: within 1e-5 of the direct panel evaluation (measured <= 2e-6)."""
    _, att = cylinder
    direct = att.cda(theta) / att.c_aligned
    assert float(att(theta)) == pytest.approx(direct, rel=1e-5)


def test_tilting_the_cylinder_raises_its_drag(cylinder):
    """The slender body presents its side: C_D A grows with the pointing error (by ~22 % at 9 deg)."""
    _, att = cylinder
    f = att(np.array([1.0, 3.0, 6.0, 9.0]))
    assert np.all(np.diff(f) > 0) and f[0] > 1.0 and f[-1] > 1.1


def test_sphere_like_body_does_not_feel_attitude(sphere):
    _, att = sphere
    theta = np.linspace(0.0, 15.0, 61)
    assert np.max(np.abs(att(theta) - 1.0)) < 1e-3
    assert abs(att.cda(7.7) / att.c_aligned - 1.0) < 1e-3


def test_attitude_indices_vanish_on_a_sphere(sphere, cylinder, atm):
    """On the icosphere the attitude input's Sobol indices are zero within their intervals, up to the faceting's
    share of the variance (f_att within ~1e-4 of 1, so at most max|ln f_att|^2 / Var(ln T) ~ 1e-6: the
    bootstrap interval alone resolves that true, tiny index); on the cylinder (same inputs, sigma 4 deg) they
    are not zero: the check can fail."""
    inputs = from_config({"alpha_t": {"half_width": 0}, "g": {"half_width": 0}, "f107": {"low": 140, "high": 140},
                          "mass": {"rel_sigma": 0}, "start_km": {"half_width_km": 0},
                          "attitude_deg": {"sigma_deg": 4.0}})
    assert inputs.names == ("density_scale", "attitude_deg")
    u = saltelli_points(inputs.names, 256, seed=5)
    h = np.linspace(120.0, 400.0, 1121)
    profiles = [(140.0, h, 1e4 * (h - 120.0) ** 1.5)]
    out = {}
    for name, (panel, _) in (("sphere", sphere), ("cylinder", cylinder)):
        theta_max = float(inputs.attitude_deg(u).max())
        att = AttitudeFactor(panel.aero_mesh, atm, SURFACE, theta_max)
        fac = AccommodationFactor(panel, atm, SURFACE, (SURFACE[0], SURFACE[0]))
        model = LifetimeModel(profiles, fac, 1e12, attitude=att)
        t, _ = model.lifetime_d(inputs.values(u, *SURFACE, 4.0, 350.0))
        out[name] = {r["input"]: r for r in sobol_indices(inputs.names, np.log(t), seed=5)}
        out[name]["facet_share"] = np.max(np.log(att(inputs.attitude_deg(u))) ** 2) / np.var(np.log(t))
    s, facets = out["sphere"]["attitude_deg"], out["sphere"]["facet_share"]
    assert facets < 1e-5
    assert abs(s["S1"]) <= s["S1_conf"] + facets and abs(s["ST"]) <= s["ST_conf"] + facets
    c = out["cylinder"]["attitude_deg"]
    assert c["ST"] > c["ST_conf"] and c["ST"] > 0.05


def test_attitude_multiplies_the_ballistic_factor(cylinder, atm):
    """The frozen lifetime at a pointing error theta is the aligned one over f_att(theta)."""
    panel, att = cylinder
    fac = AccommodationFactor(panel, atm, SURFACE, (SURFACE[0], SURFACE[0]))
    h = np.linspace(120.0, 400.0, 1121)
    model = LifetimeModel([(140.0, h, 1e4 * (h - 120.0))], fac, 1e12, attitude=att)
    v = nominal_values(*SURFACE, 4.0, 350.0)
    aligned = model.frozen_d(v)[0]
    v["attitude_deg"] = np.array([5.0])
    assert model.frozen_d(v)[0] == pytest.approx(aligned / float(att(5.0)), rel=1e-12)
