"""The `piclas` objective: the section coefficient B(gamma) of the DSMC's exact wall kernel (vleo.aero) in the
optimiser's body drag functions. B against Sentman at alpha_T = 1, its exact derivative against finite
differences, the mesh-free body drag against vleo.aero.panel_loads on the meshed body, and the optimum."""

import numpy as np
import pytest

from vleo.aero import panel_loads
from vleo.design.layout import ProfileLayout
from vleo.design.optimise import OBJECTIVES, body_drag_function, optimise_profile
from vleo.design.profile_drag import DragModel, GasFlow
from vleo.errors import VleoInputError
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import profile_body
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.sentman import sentman_coefficient_vector
from vleo.walls import Surface

ATM = Atmosphere.paper_350km()
GAMMA = np.concatenate(([-1.0, -0.3, 0.0, 0.02, 0.5, 1.0], np.random.default_rng(3).uniform(-1, 1, 40)))


@pytest.fixture(scope="module")
def models():
    """piclas drag models (tables built once per surface)."""
    out = {}
    for a, g in ((1.0, 0.95), (1.0, 0.3), (0.95, 0.95), (0.65, 0.65), (0.0, 0.0)):
        surf = Surface(a, g)
        out[(a, g)] = DragModel(GasFlow.from_atmosphere(ATM, 300.0), surf, ProfileLayout(20, 0.5, 25.0),
                                "piclas", ATM)
    return out


@pytest.mark.parametrize("g", [0.95, 0.3])
def test_B_at_full_energy_accommodation_is_sentman_diffuse_specular_mix(models, g):
    """alpha_T = 1: the PICLas wall is g x diffuse at T_w (sigma = sigma' = 1) + (1 - g) x specular (sigma =
    sigma' = 0), summed over the species with their share of q. (Appendix B's sigma at alpha_T = 1 is not
    this mix, so section_B_gamma is not the reference here.)"""
    B = models[(1.0, g)].B_gamma(GAMMA)
    gam = GAMMA[:, None]
    n_in = np.stack([GAMMA, -np.sqrt(np.clip(1 - GAMMA**2, 0, None)), 0 * GAMMA], -1)[:, None, :]
    s, tw = ATM.speed_ratios[None, :], 300.0 / ATM.temperature_K
    one = np.ones_like(gam * s)
    mix = (g * sentman_coefficient_vector(n_in, np.array([1.0, 0, 0]), s, one, one, tw)
           + (1 - g) * sentman_coefficient_vector(n_in, np.array([1.0, 0, 0]), s, 0 * one, 0 * one, tw))
    ref = mix[..., 0] @ ATM.mass_fractions
    np.testing.assert_allclose(B, ref, rtol=0, atol=1e-9 * np.abs(ref).max())


@pytest.mark.parametrize("key", [(0.95, 0.95), (0.65, 0.65), (0.0, 0.0), (1.0, 0.3)])
def test_dB_dgamma_is_the_derivative_of_B(models, key):
    sec = models[key].B_gamma
    gam = GAMMA[np.abs(GAMMA) < 0.999]
    _, dB = sec(gam, derivative=True)
    h = 1e-6
    fd = (sec(gam + h) - sec(gam - h)) / (2 * h)
    np.testing.assert_allclose(dB, fd, rtol=0, atol=1e-6 * np.abs(dB).max())


@pytest.mark.parametrize("shape", "abc")
def test_body_drag_gradient(models, shape):
    model = models[(0.65, 0.65)]
    fn = body_drag_function(model, shape)
    f = 0.05 + 0.03 * np.sqrt(np.linspace(0, 1, 21)) + 0.002 * np.linspace(0, 1, 21)
    D, g = fn(f, gradient=True)
    assert D == pytest.approx(fn(f))
    h = 1e-8
    fd = np.array([(fn(f + h * e) - fn(f - h * e)) / (2 * h) for e in np.eye(len(f))])
    np.testing.assert_allclose(g, fd, rtol=0, atol=1e-6 * np.abs(g).max())


@pytest.mark.parametrize("shape, n_around, tol", [("a", 48, 4e-4), ("a", 192, 2.5e-5), ("b", 48, 1e-6),
                                                  ("c", 48, 4e-4), ("c", 192, 2.5e-5)])
def test_mesh_free_body_drag_equals_panel_model_on_the_meshed_body(models, shape, n_around, tol):
    """The optimiser's piclas body drag is vleo.aero's on the same body; the meshed revolutions (a) and cut
    arcs (c) differ only by the polygon: relative difference measured 1.7e-4 / 2.0e-4 at 48 facets around,
    1.1e-5 / 1.2e-5 at 192 and 7e-7 at 768 (~1/N^2); (b) has flat faces only: 4e-8."""
    surf = Surface(0.95, 0.95)
    r = optimise_profile(shape, 25, surf, ATM, n_sections=20, objective="piclas")
    model = DragModel(GasFlow.from_atmosphere(ATM, 300.0), surf, ProfileLayout(20, 0.5, 25.0), "piclas", ATM)
    D = body_drag_function(model, shape)(r.f[:21])
    assert D == pytest.approx(r.metadata["objective_value"], rel=1e-12)
    mesh, _ = profile_body(r.x, r.f, shape, MeshResolution(n_around=n_around, n_along=1))
    loads = panel_loads(mesh, ATM, surf)
    assert loads.convex
    assert abs(loads.drag_N / loads.q_Pa / D - 1) < tol


@pytest.mark.parametrize("shape, tail", [("a", 0), ("c", 25)])
def test_piclas_optimum_meets_the_constraints_and_beats_the_other_designs(shape, tail):
    assert "piclas" in OBJECTIVES
    surf = Surface(0.8, 0.8)
    kw = dict(n_sections=20)
    r = optimise_profile(shape, tail, surf, ATM, objective="piclas", **kw)
    m = r.metadata
    assert m["converged"] and m["feasible"] and m["objective"] == "piclas"
    assert abs(m["volume_rel_error"]) <= 1e-6 and m["min_rise_m"] >= -1e-9 and m["min_convexity_m"] >= -1e-9
    assert m["length_m"] == pytest.approx(0.5, rel=1e-12)
    assert m["D_body_piclas_m2"] == pytest.approx(m["objective_value"], rel=1e-12)
    model = DragModel(GasFlow.from_atmosphere(ATM, 300.0), surf, ProfileLayout(20, 0.5, float(tail)), "piclas", ATM)
    fn = body_drag_function(model, shape)
    for other in ("paper", "body"):
        f_other = optimise_profile(shape, tail, surf, ATM, objective=other, **kw).f[:21]
        assert m["objective_value"] <= fn(f_other) * (1 + 1e-9)


def test_section_model_checked():
    gas, lay = GasFlow.from_atmosphere(ATM, 300.0), ProfileLayout(20, 0.5, 0.0)
    with pytest.raises(VleoInputError, match="section model"):
        DragModel(gas, Surface(0.9, 0.9), lay, "cll")
    with pytest.raises(VleoInputError, match="atmosphere"):
        DragModel(gas, Surface(0.9, 0.9), lay, "piclas")


def test_cli_objective_piclas(tmp_path):
    from vleo.cli import main
    from vleo.io import read_json

    out = tmp_path / "p.csv"
    rc = main(["optimise", "--shape", "a", "--tail", "25", "--alpha-t", "0.95", "--g", "0.95", "--n-sections", "12",
               "--objective", "piclas", "--no-plot", "--out", str(out)])
    assert rc == 0
    meta = read_json(out.with_suffix(".json"))
    assert meta["objective"] == "piclas" and meta["converged"]
    assert meta["D_body_piclas_m2"] == pytest.approx(meta["objective_value"])
