"""The PICLas wall kernel integrated per panel: limits (alpha_T = 1, 0; g = 0) and an independent quadrature."""

import numpy as np
import pytest
import trimesh
from bodies import box
from scipy import integrate
from scipy.special import binom, gammaincc, i0e
from scipy.special import gamma as gamma_fn

from vleo.aero import panel_loads, wall_table
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.constants import K_B
from vleo.walls import Surface
from vleo.walls.maxwell_flux import gamma2_sqrt_mean, half_range_moments

ATM = Atmosphere.paper_350km()
SPHERE = trimesh.creation.icosphere(4, radius=0.1)


@pytest.mark.parametrize("mesh", [SPHERE, box()], ids=["sphere", "box"])
@pytest.mark.parametrize("g", [0.0, 0.3, 0.7, 1.0])
@pytest.mark.parametrize("aoa,beta", [(0.0, 0.0), (25.0, 0.0), (25.0, 10.0)])
def test_full_accommodation_equals_sentman_maxwell(mesh, g, aoa, beta):
    """alpha_T = 1: the re-emitted speed is a wall sample, S = c_w Gamma(5/2)/Gamma(2): Sentman's diffuse
    wall at T_w. Agreement of the total force to 1e-9 of |F| (tabulation + quadrature ~1e-12)."""
    s = Surface(1.0, g)
    exact = panel_loads(mesh, ATM, s, aoa, beta, model="piclas")
    sent = panel_loads(mesh, ATM, s, aoa, beta, model="sentman")
    scale = np.linalg.norm(sent.force_N)
    assert np.abs(exact.force_N - sent.force_N).max() < 1e-9 * scale
    assert np.abs(exact.moment_Nm - sent.moment_Nm).max() < 1e-9 * scale * 0.5
    assert np.abs(exact.panel_force_N - sent.panel_force_N).max() < 1e-9 * np.abs(sent.panel_force_N).max()


@pytest.mark.parametrize("alpha", [0.0, 0.4, 0.95])
def test_specular_wall_ignores_alpha(alpha):
    """g = 0: every hit is specular, the force is -2 n m M2 n whatever alpha_T (to 1e-12)."""
    a = panel_loads(box(), ATM, Surface(alpha, 0.0), 30.0, 5.0).force_N
    b = panel_loads(box(), ATM, Surface(1.0, 0.0), 30.0, 5.0, model="sentman").force_N
    assert np.abs(a - b).max() < 1e-12 * np.linalg.norm(b)


def test_gamma2_sqrt_mean_closed_form():
    """H(lam) = E sqrt(lam + G), G ~ Gamma(2): H(0) = 3 sqrt(pi)/4, and direct quadrature to 1e-12."""
    assert gamma2_sqrt_mean(0.0) == pytest.approx(0.75 * np.sqrt(np.pi), rel=1e-15)
    for lam in (1e-3, 0.7, 12.0, 3e3):
        ref, _ = integrate.quad(lambda x, lam=lam: x * np.exp(-x) * np.sqrt(lam + x), 0, np.inf, epsabs=0, epsrel=1e-13)
        assert gamma2_sqrt_mean(lam) == pytest.approx(ref, rel=1e-12)


def _independent_pressure(species, gamma, alpha, g, t_wall=300.0):
    """Normal stress on a panel, Eq. (1), by scipy quadrature in Cartesian (x = normal, t = tangential
    speed) coordinates, the Gamma(2) average by incomplete gamma functions (or its large-lambda series):
    shares no code with vleo.aero."""
    atm = Atmosphere(ATM.temperature_K, ATM.velocity_m_s, {species: 1e14})
    m = atm.masses_kg[0]
    c = atm.thermal_speeds[0]
    cw = np.sqrt(2 * K_B * t_wall / m)
    s, r = ATM.velocity_m_s / c, cw / c
    a, b = s * gamma, s * np.sqrt(1 - gamma**2)

    def speed(e):  # E_G sqrt((1 - alpha) e + alpha r^2 G) = sqrt(alpha) r e^lam [G(5/2, lam) - lam G(3/2, lam)]
        if alpha == 0:
            return np.sqrt(e)
        lam = (1 - alpha) * e / (alpha * r * r)
        if lam < 50:
            h = np.exp(lam) * (gamma_fn(2.5) * gammaincc(2.5, lam) - lam * gamma_fn(1.5) * gammaincc(1.5, lam))
        else:  # sqrt(lam) sum_k binom(1/2, k) E[G^k] / lam^k, E[G^k] = (k + 1)!
            h = np.sqrt(lam) * sum(binom(0.5, k) * gamma_fn(k + 2) / lam**k for k in range(10))
        return np.sqrt(alpha) * r * h

    def f_n(x):
        return np.exp(-(x - a) ** 2) / np.sqrt(np.pi)

    def f_t(t):
        return 2 * t * np.exp(-(t - b) ** 2) * i0e(2 * b * t)

    lim = 9.0
    x_hi, t_lo, t_hi = max(a, 0) + lim, max(0.0, b - lim), b + lim
    k = integrate.dblquad(lambda t, x: x * f_n(x) * f_t(t) * speed(x * x + t * t), 0, x_hi, t_lo, t_hi,
                          epsabs=0, epsrel=1e-9)[0]
    m2 = integrate.quad(lambda x: x * x * f_n(x), 0, x_hi, epsabs=0, epsrel=1e-12)[0]
    p = 1e14 * m * c * c * ((2 - g) * m2 + g * (2.0 / 3.0) * k)
    return atm, p


@pytest.mark.parametrize("species,gamma,alpha,g", [
    ("O", 1.0, 0.0, 1.0),    # flat plate facing the flow, speed kept (alpha_T = 0)
    ("O", 1.0, 0.5, 0.8),
    ("O", 0.4, 0.0, 1.0),    # oblique
    ("H", 0.2, 0.7, 0.6),    # low speed ratio (s = 1.8): thermal molecules matter
    ("N2", -0.1, 0.3, 1.0),  # facing away slightly: only the thermal tail arrives
])
def test_pressure_against_independent_quadrature(species, gamma, alpha, g):
    """Table pressure vs the independent scipy integral, 1e-7 relative (dblquad tolerance 1e-9)."""
    atm, p_ref = _independent_pressure(species, gamma, alpha, g)
    p, _, _ = wall_table(atm, Surface(alpha, g)).evaluate(np.array([gamma]))
    assert p[0] == pytest.approx(p_ref, rel=1e-7)


def test_flat_plate_facing_flow_energy_conserving():
    """A thin plate (one panel of a box) facing the flow at alpha_T = 0, g = 1: the front-panel force
    equals the independent quadrature (1e-7), and the speed-keeping wall pushes harder than alpha_T = 1
    (molecules come back at ~V instead of ~c_w)."""
    atm, p_ref = _independent_pressure("O", 1.0, 0.0, 1.0)
    plate = box((0.01, 0.3, 0.3))
    res = panel_loads(plate, atm, Surface(0.0, 1.0))
    front = np.nonzero(plate.face_normals[:, 0] < -0.999)[0]
    area = plate.area_faces[front].sum()
    assert res.panel_force_N[front, 0].sum() / area == pytest.approx(p_ref, rel=1e-7)  # pushed along +x
    cold = panel_loads(plate, atm, Surface(1.0, 1.0))
    assert res.drag_N > 1.5 * cold.drag_N


def test_half_range_moments_against_quad():
    """Closed forms vs quad, 1e-10 relative (the a < 0 recurrence loses ~a^(2n) 1e-16)."""
    for a in (-8.0, -3.0, -0.4, 0.0, 1.3, 8.0):
        got = half_range_moments(a, 3)
        for n in range(4):
            ref = integrate.quad(lambda x, n=n, a=a: x**n * np.exp(-(x - a) ** 2) / np.sqrt(np.pi), 0, np.inf,
                                 epsabs=0, epsrel=1e-13)[0]
            assert got[n] == pytest.approx(ref, rel=1e-10, abs=0)


def test_table_reports_quadrature_accuracy():
    t = wall_table(ATM, Surface(0.9, 0.9))
    assert 0 <= t.quadrature_rel_error < 1e-11


def test_panel_loads_builds_one_wall_table_per_free_stream_and_surface(monkeypatch):
    # the PICLas wall table (~0.2 s) is built once per (free stream, surface) in a process and shared: an
    # appendage case asks for the loads of two meshes at one surface; the loads are those of a fresh table
    from vleo.walls import maxwell_table as kernel

    built = []
    fresh = kernel.wall_table

    def counting(atm, surface, **kw):
        built.append(surface)
        return fresh(atm, surface, **kw)

    monkeypatch.setattr(kernel, "wall_table", counting)
    monkeypatch.setattr(kernel, "_TABLES", {})
    atm, wall = Atmosphere.paper_350km(), Surface(0.65, 0.65)
    a = panel_loads(box(), atm, wall, aoa_deg=3.0)
    b = panel_loads(trimesh.creation.icosphere(subdivisions=2, radius=0.1), atm, wall)
    assert built == [wall]
    panel_loads(box(), atm, Surface(0.2, 0.2))
    assert built == [wall, Surface(0.2, 0.2)]
    assert a.drag_N == panel_loads(box(), atm, wall, aoa_deg=3.0, table=fresh(atm, wall)).drag_N
    assert b.drag_N == panel_loads(trimesh.creation.icosphere(subdivisions=2, radius=0.1), atm, wall,
                                   table=fresh(atm, wall)).drag_N
