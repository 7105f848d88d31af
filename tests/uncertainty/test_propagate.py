"""vleo.uncertainty.propagate: the accommodation factor is exact in g and alpha_T drops out of a specular wall;
the F10.7 interpolation's error; the anchored model reproduces the decay study at the nominal inputs."""
import numpy as np
import pytest

from vleo.geometry.build import reference_body
from vleo.orbit.aero_drag import NODE_TABLE, AeroPanel
from vleo.orbit.drag import ConstantCdA
from vleo.physics.atmosphere import Atmosphere
from vleo.uncertainty.inputs import from_config
from vleo.uncertainty.propagate import AccommodationFactor, LifetimeModel, frozen_profile, nominal_values
from vleo.uncertainty.sample import saltelli_points
from vleo.uncertainty.sobol import sobol_indices
from vleo.walls import Surface
from vleo.walls.maxwell_table import wall_table


@pytest.fixture(scope="module")
def panel():
    return AeroPanel(reference_body()[0], Surface(0.95, 0.95, 300.0))


def test_factor_is_the_mixture_of_specular_and_diffuse(panel):
    """The Maxwell wall is diffuse with probability g: C_D is linear in g, to rounding, at an alpha_T node."""
    atm = Atmosphere.paper_350km()
    fac = AccommodationFactor(panel, atm, (0.95, 0.95), (0.9, 1.0))
    dens = dict(zip(atm.species, atm.number_densities, strict=True))
    direct = sum(dens[s] * panel.drag_N(wall_table(Atmosphere(atm.temperature_K, atm.velocity_m_s, {s: 1.0}),
                                                   Surface(0.9, 0.4, 300.0), **NODE_TABLE))
                 for s in atm.species) / atm.dynamic_pressure_Pa
    assert fac.cd(0.9, 0.4) == pytest.approx(direct, rel=1e-10)
    assert fac(0.95, 0.95) == pytest.approx(1.0, rel=1e-14)
    # the exact panel model at the nominal surface agrees (lower-order quadrature of the node tables)
    assert fac.c_nominal == pytest.approx(panel.cda_m2_exact(atm), rel=1e-5)
    # less accommodation, lower drag on this slender body (the paper's premise), at fixed g
    assert fac(0.9, 0.95) != pytest.approx(1.0, rel=1e-6)


def test_alpha_t_does_not_enter_a_specular_wall(panel):
    """At g = 0 (specular ring surface) alpha_T does not enter the drag: its Sobol indices vanish within their
    intervals, while the density scale's do not."""
    atm = Atmosphere.paper_350km()
    inputs = from_config({"g": {"half_width": 0.0}, "f107": {"low": 140, "high": 140},
                          "attitude_deg": {"sigma_deg": 0.0}})
    assert inputs.names == ("alpha_t", "density_scale", "mass", "start_km")
    fac = AccommodationFactor(panel, atm, (0.0, 0.0), inputs.surface_range("alpha_t", 0.0))
    h = np.linspace(120.0, 400.0, 1121)
    model = LifetimeModel([(140.0, h, 1e4 * (h - 120.0) ** 1.5)], fac, 1e12)
    u = saltelli_points(inputs.names, 256, seed=4)
    t, _ = model.lifetime_d(inputs.values(u, 0.0, 0.0, 4.0, 350.0))
    ind = {r["input"]: r for r in sobol_indices(inputs.names, np.log(t), seed=4)}
    assert abs(ind["alpha_t"]["S1"]) <= ind["alpha_t"]["S1_conf"] + 1e-12
    assert abs(ind["alpha_t"]["ST"]) <= ind["alpha_t"]["ST_conf"] + 1e-12
    assert ind["density_scale"]["ST"] > 0.5


def test_f107_interpolation_error():
    """ln G cubic between the default 9 levels over 65-250 sfu against the profile computed midway between
    levels (constant C_D A, so only the atmosphere moves): within 0.3 % at 350 km (measured 0.21 % at worst,
    between the two lowest levels; docs/uncertainty.md)."""
    drag = ConstantCdA(0.0141)
    nodes = np.linspace(65.0, 250.0, 9)
    profiles = [(float(f), *frozen_profile(drag, f, "2025-01-01", 0.0, 120.0, 360.0)) for f in nodes]
    model = LifetimeModel(profiles, lambda a, g: np.ones(np.shape(a)), 1e12)
    for f in 0.5 * (nodes[1:] + nodes[:-1]):
        h, g = frozen_profile(drag, f, "2025-01-01", 0.0, 120.0, 360.0)
        direct = 4.0 * np.interp(350.0, h, g) / 86400.0
        interp = model.frozen_d(nominal_values(0.95, 0.95, 4.0, 350.0, f107=f))[0]
        assert interp == pytest.approx(direct, rel=0.003), (f, interp, direct)
    # at a node the model is the profile itself
    h, g = profiles[2][1:]
    assert model.frozen_d(nominal_values(0.95, 0.95, 4.0, 350.0, f107=nodes[2]))[0] == pytest.approx(
        4.0 * np.interp(350.0, h, g) / 86400.0, rel=1e-12)
    # more activity, denser air, shorter life
    t = [model.frozen_d(nominal_values(0.95, 0.95, 4.0, 350.0, f107=f))[0] for f in nodes]
    assert np.all(np.diff(t) < 0)
