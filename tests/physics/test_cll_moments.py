"""CLL panel model (vleo.physics.cll): the kernel's moments against direct integration of the Bessel kernel,
the panel stress against Sentman's closed forms in the diffuse and specular limits, against closed forms
at zero normal drift and against the DSMC kernel itself (Monte-Carlo, 4 standard errors), and the
Maxwell -> CLL drag mapping on a flat plate."""
import numpy as np
import pytest
from numba import njit
from scipy import integrate
from scipy.special import i0e

from vleo.dsmc.injection import _normal, sample_flux_normal
from vleo.errors import VleoInputError
from vleo.physics import cll
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.sentman import sentman_coefficient_vector
from vleo.rng import stream_key
from vleo.walls.cll_kernel import reflect_cll


def _kernel_pdf(v, w, a, c_w):
    """CLL normal kernel, written with i0e:
    I0(z) exp(-(v^2 + (1-a) w^2)/(a c_w^2)) = i0e(z) exp(-(v - nu)^2 / (a c_w^2))."""
    nu = np.sqrt(1 - a) * w
    z = 2 * nu * v / (a * c_w**2)
    return 2 * v / (a * c_w**2) * np.exp(-(v - nu) ** 2 / (a * c_w**2)) * i0e(z)


@pytest.mark.parametrize("a", [1e-3, 0.05, 0.3, 0.7, 0.99, 1.0])
@pytest.mark.parametrize("w", [0.0, 30.0, 600.0, 7500.0])
def test_mean_normal_speed_is_the_kernel_integral(a, w):
    c_w = 560.0
    nu = np.sqrt(1 - a) * w
    span = 12 * c_w * np.sqrt(a / 2)
    lo, hi = max(0.0, nu - span), nu + span
    pts = [nu] if lo < nu < hi else None
    norm = integrate.quad(_kernel_pdf, lo, hi, args=(w, a, c_w), points=pts, epsabs=0, epsrel=1e-12, limit=200)[0]
    m1 = integrate.quad(lambda v: v * _kernel_pdf(v, w, a, c_w), lo, hi, points=pts, epsabs=0, epsrel=1e-12,
                        limit=200)[0]
    m2 = integrate.quad(lambda v: v * v * _kernel_pdf(v, w, a, c_w), lo, hi, points=pts, epsabs=0,
                        epsrel=1e-12, limit=200)[0]
    assert norm == pytest.approx(1.0, rel=1e-9)
    assert float(cll.cll_mean_normal_speed(w, a, c_w)) == pytest.approx(m1, rel=1e-9)
    assert float(cll.cll_mean_square_normal_speed(w, a, c_w)) == pytest.approx(m2, rel=1e-9)


def test_mean_normal_speed_limits():
    c_w = 560.0
    w = np.array([0.0, 10.0, 1000.0, 7500.0])
    assert np.allclose(cll.cll_mean_normal_speed(w, 1.0, c_w), c_w * np.sqrt(np.pi) / 2, rtol=1e-14)
    assert np.array_equal(cll.cll_mean_normal_speed(w, 0.0, c_w), w)
    # alpha_n -> 0 approaches specular continuously (the Rice mean -> nu + sigma^2 / (2 nu))
    a = 1e-8
    assert np.allclose(cll.cll_mean_normal_speed(w[2:], a, c_w),
                       np.sqrt(1 - a) * w[2:] + a * c_w**2 / (4 * np.sqrt(1 - a) * w[2:]), rtol=1e-12)


def _directions():
    th = np.linspace(0.0, np.pi, 181)
    n_in = np.stack([np.cos(th), np.sin(th) * np.cos(0.3), np.sin(th) * np.sin(0.3)], axis=-1)
    return n_in, np.array([1.0, 0.0, 0.0])


@pytest.mark.parametrize("s", [0.2, 1.93, 7.4, 25.0])
@pytest.mark.parametrize("tw_ti", [0.05, 0.3, 1.0, 4.0])
def test_full_accommodation_is_sentman_diffuse_and_zero_is_specular(s, tw_ti):
    n_in, u = _directions()
    for acc in (1.0, 0.0):
        got = cll.cll_coefficient_vector(n_in, u, s, acc, acc, tw_ti)
        ref = sentman_coefficient_vector(n_in, u, s, acc, acc, tw_ti)
        assert np.abs(got - ref).max() <= 1e-8 * np.abs(ref).max()


@pytest.mark.parametrize("alpha_n", [0.01, 0.3, 0.8])
@pytest.mark.parametrize("r", [0.2, 1.0, 3.0])
def test_zero_normal_drift_closed_form(alpha_n, r):
    # no normal drift (a = 0): the arriving normal speeds are Rayleigh, and the CLL re-emits them as a
    # flux-weighted Maxwellian at c'^2 = (1 - alpha_n) c^2 + alpha_n c_w^2: mean normal speed c' sqrt(pi)/2
    p, tau = cll.cll_panel_stress(0.0, 7.0, 1.0, r, alpha_n, 0.5)
    flux = 1 / (2 * np.sqrt(np.pi))
    expected = 0.25 + flux * np.sqrt((1 - alpha_n) + alpha_n * r * r) * np.sqrt(np.pi) / 2
    assert float(p) == pytest.approx(expected, rel=1e-12)
    assert float(tau) == pytest.approx(0.5 * 7.0 * flux, rel=1e-14)


@pytest.mark.parametrize("alpha_n", [0.05, 0.5, 0.95])
def test_reciprocity_of_the_mean(alpha_n):
    # detailed balance at T_gas = T_w: E[w^2 v'] = E[w v'^2] = (1 - a) E[w^3] + a c_w^2 E[w] over the
    # flux-weighted Maxwellian 2 w exp(-w^2) (c_w = 1): E[w] = sqrt(pi)/2, E[w^3] = 3 sqrt(pi)/4
    x, wq = cll._nodes(np.array(0.0))
    lhs = np.sum(wq * 2 * x**3 * np.exp(-x * x) * cll.cll_mean_normal_speed(x, alpha_n, 1.0))
    rhs = (1 - alpha_n) * 3 * np.sqrt(np.pi) / 4 + alpha_n * np.sqrt(np.pi) / 2
    assert lhs == pytest.approx(rhs, rel=1e-12)


def test_quadrature_converges():
    a = np.linspace(-15.0, 15.0, 121)
    for alpha_n in (0.01, 0.2, 0.6, 0.95):
        j1 = cll._reemitted_normal_momentum(a, alpha_n, 0.3)
        old = cll._N_SUB
        try:
            cll._N_SUB = 4 * old
            j2 = cll._reemitted_normal_momentum(a, alpha_n, 0.3)
        finally:
            cll._N_SUB = old
        assert np.all(np.abs(j1 - j2) <= 1e-11 * np.abs(j2) + 1e-300)


def test_stress_and_coefficient_vector_agree():
    cos_t = np.cos(np.radians([0.0, 20.0, 60.0, 89.0, 90.0, 120.0, 180.0]))
    s, c, c_w, a_n, s_t = 7.4, 1050.0, 560.0, 0.6, 0.8
    p, tau = cll.cll_panel_stress(cos_t, s, c, c_w, a_n, s_t)
    n_in = np.stack([cos_t, np.sqrt(1 - cos_t**2), 0 * cos_t], axis=-1)
    cv = cll.cll_coefficient_vector(n_in, np.array([1.0, 0, 0]), s, a_n, s_t, (c_w / c) ** 2)
    q = 0.5 * (s * c) ** 2  # per unit (n m)
    t_dir = np.array([1.0, 0, 0]) - cos_t[:, None] * n_in
    assert np.allclose((cv * n_in).sum(1) * q, p, rtol=1e-13, atol=0)
    assert np.allclose((cv * t_dir).sum(1) * q, tau * np.sqrt(1 - cos_t**2), rtol=1e-13, atol=1e-12 * q)


@njit(cache=False)
def _mc_stress(a, sig_t, alpha_n, sigma_t, c_w_over_c, m, seed):
    """Per molecule arriving from a drifting Maxwellian (c = 1, normal drift a, tangential drift sig_t
    along t): momentum delivered to a wall of outward normal +z (normal: into the wall, tangential: along x)."""
    out = np.empty((m, 2))
    for i in range(m):
        state = stream_key(seed, i)
        w, state = sample_flux_normal(a, state)
        z1, z2, state = _normal(state)
        vx = sig_t + np.sqrt(0.5) * z1
        vy = np.sqrt(0.5) * z2
        rx, ry, rz, state = reflect_cll(vx, vy, -w, 0.0, 0.0, 1.0, alpha_n, sigma_t, c_w_over_c, state)
        out[i, 0] = w + rz
        out[i, 1] = vx - rx
    return out


@pytest.mark.parametrize("theta_deg", [0.0, 45.0, 80.0, 92.0])
@pytest.mark.parametrize("alpha_n,sigma_t", [(0.3, 0.6), (0.85, 0.95)])
def test_panel_stress_matches_dsmc_kernel(theta_deg, alpha_n, sigma_t):
    # p = flux x E[w + v_n'], tau = flux x E[u - u'] over the molecules that reach the panel
    s, r = 7.4, 0.53
    cos_t, sin_t = np.cos(np.radians(theta_deg)), np.sin(np.radians(theta_deg))
    m = 200_000
    dm = _mc_stress(s * cos_t, s * sin_t, alpha_n, sigma_t, r, m, 9)
    flux = cll._flux(s * cos_t)
    p, tau = cll.cll_panel_stress(cos_t, s, 1.0, r, alpha_n, sigma_t)
    for k, ref in ((0, p), (1, tau)):
        mean, se = dm[:, k].mean() * flux, dm[:, k].std() / np.sqrt(m) * flux
        assert abs(mean - float(ref)) <= 4 * se + 1e-12


# --- Maxwell -> CLL mapping -------------------------------------------------------------------------------
def _plate(theta_deg):
    """A one-sided flat plate whose windward face sees the flow at theta from its normal (area 1 m^2)."""
    t = np.radians(theta_deg)
    return np.array([[-np.cos(t), -np.sin(t), 0.0]]), np.array([1.0])


@pytest.mark.parametrize("theta_deg", [0.0, 50.0, 85.0])
def test_equivalent_cll_recovers_alpha_n_on_a_flat_plate(theta_deg):
    atm = Atmosphere.paper_350km()
    normals, areas = _plate(theta_deg)
    target = cll.cll_drag(normals, areas, atm, 0.7, 0.8)
    assert cll.equivalent_cll(target, normals, areas, atm, sigma_t=0.8) == pytest.approx(0.7, abs=1e-10)
    target = cll.cll_drag(normals, areas, atm, 0.55, 0.55)
    assert cll.equivalent_cll(target, normals, areas, atm) == pytest.approx(0.55, abs=1e-10)


def test_equivalent_cll_of_a_maxwell_plate_reproduces_its_drag():
    # a head-on plate with PICLas' Maxwell wall at alpha_T = 1, g = 0.8 (Sentman g-mixture, exact there):
    # the CLL alpha_n (sigma_t = 1: no shear head-on anyway) gives the same drag
    atm = Atmosphere.paper_350km()
    normals, areas = _plate(0.0)
    u = np.array([1.0, 0, 0])
    tw = 300.0 / atm.temperature_K
    q = 0.5 * atm.partial_densities * atm.velocity_m_s**2
    target = sum(qk * (0.8 * sentman_coefficient_vector(-normals, u, sk, 1, 1, tw)
                       + 0.2 * sentman_coefficient_vector(-normals, u, sk, 0, 0, tw))[0] @ u
                 for sk, qk in zip(atm.speed_ratios, q))
    a_n = cll.equivalent_cll(target, normals, areas, atm, sigma_t=1.0)
    assert 0.0 < a_n < 1.0
    assert cll.cll_drag(normals, areas, atm, a_n, 1.0) == pytest.approx(target, rel=1e-12)


def test_equivalent_cll_rejects_unreachable_targets():
    atm = Atmosphere.paper_350km()
    normals, areas = _plate(0.0)
    top = cll.cll_drag(normals, areas, atm, 0.0, 0.0)
    with pytest.raises(VleoInputError, match="reachable"):
        cll.equivalent_cll(1.5 * top, normals, areas, atm, sigma_t=0.5)
    with pytest.raises(VleoInputError):
        cll.equivalent_cll(-1.0, normals, areas, atm)
    with pytest.raises(VleoInputError):
        cll.equivalent_cll(top, normals, areas, atm, sigma_t=1.5)


def test_equivalent_cll_reports_every_root_along_the_diagonal():
    # oblique plate: along alpha_n = sigma_t the drag first rises (shear) then falls (slow re-emission)
    atm = Atmosphere.paper_350km()
    normals, areas = _plate(45.0)
    xs = np.linspace(0, 1, 11)
    d = [cll.cll_drag(normals, areas, atm, x, x) for x in xs]
    assert np.argmax(d) not in (0, 10)  # a genuine interior maximum
    target = 0.5 * (max(d) + d[0]) if d[0] > d[-1] else 0.5 * (max(d) + d[-1])
    roots = cll.equivalent_cll(target, normals, areas, atm, all_roots=True)
    assert len(roots) == 2
    for r in roots:
        assert cll.cll_drag(normals, areas, atm, r, r) == pytest.approx(target, rel=1e-12)
    with pytest.raises(VleoInputError, match="ambiguous"):
        cll.equivalent_cll(target, normals, areas, atm)
    assert cll.equivalent_cll(1.01 * max(d), normals, areas, atm, all_roots=True) == []
