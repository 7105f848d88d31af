"""The PICLas Maxwell wall (vleo.walls.maxwell_kernel) integrated exactly over a drifting Maxwellian, per flat panel.

Per unit area and species (n_inf, m, thermal speed c, drift V u, outward normal n, gamma = -u.n):
    F/A = n_inf m [-(2 - g) M2 n + g M1 U_t - g (2/3) K n]           # force per area, docs/aero.md Eq. (1)
    q/A = n_inf m/2 g alpha_T [E_in - 2 c_w^2 M1]                    # heat flux to the wall, Eq. (5)
M1 = c I_1(a), M2 = c^2 I_2(a), a = s gamma, s = V/c (closed forms in `flux.py`); U_t = V (u - (u.n) n);
K = c^2 Ktilde: the flux-weighted mean of the diffuse re-emission speed S(|v_in|^2), a 2D integral done by
Gauss-Legendre quadrature in polar coordinates of the (normal, tangential-speed) plane, where S is a
smooth function of the radius (no corner at v = 0). All moments depend on gamma only, so they are
tabulated once per atmosphere and surface (`WallTable`) and interpolated per panel.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.polynomial.legendre import leggauss
from scipy.special import i0e

from vleo.physics.atmosphere import Atmosphere
from vleo.physics.constants import K_B
from vleo.walls.maxwell_flux import half_range_moments, reemission_speed

# Quadrature orders and the Gaussian half-width of the radial range, from the convergence study in
# docs/aero.md (error vs a rule with twice the orders < 3e-13 of max Ktilde for H, O, Ar; s = 1.8 ... 11.6).
# The peak of the integrand is ~1/s wide in angle and in gamma, so those orders grow with s.
# `surface` below is a vleo.walls.maxwell.Surface, not imported here: that module imports this one for its
# panel stress
N_RADIAL = 48
RADIAL_HALF_WIDTH = 8.5  # exp(-8.5^2) = 3e-32: the drifting Maxwellian is negligible farther from U
N_GRID = 8193  # uniform gamma grid of the tables (cubic Lagrange interpolation per panel)


def angle_order(s: float) -> int:
    """Gauss-Legendre nodes in the polar angle for speed ratio s."""
    return max(48, int(np.ceil(6.0 * s)))


def chebyshev_order(s: float) -> int:
    """Chebyshev nodes in gamma for speed ratio s (odd, so gamma = 0 is a node)."""
    return int(40 + 8 * np.ceil(s)) | 1


@lru_cache(maxsize=64)
def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """numpy's leggauss(n), computed once per order in a process (read-only arrays): a wall table calls it
    twice per species and Chebyshev node, and the orbit-decay study builds ~1000 tables (~15 % of its time)."""
    x, w = leggauss(n)
    x.flags.writeable = False
    w.flags.writeable = False
    return x, w


def _polar_rule(s: float, n_radial: int, n_angle: int):
    """Nodes and weights in (w, phi): x = w cos phi (normal), t = w sin phi (tangential speed), w in
    [max(0, s - L), s + L], phi in [0, pi/2]; the weights include the Jacobian w."""
    xr, wr = _gauss_legendre(int(n_radial))
    lo, hi = max(0.0, s - RADIAL_HALF_WIDTH), s + RADIAL_HALF_WIDTH
    w = lo + 0.5 * (xr + 1.0) * (hi - lo)
    ww = 0.5 * (hi - lo) * wr * w
    xa, wa = _gauss_legendre(int(n_angle))
    phi = 0.25 * np.pi * (xa + 1.0)
    wphi = 0.25 * np.pi * wa
    return w, ww, phi, wphi


def flux_weighted_mean(gamma, s: float, func_of_energy, n_radial: int = N_RADIAL, n_angle: int | None = None,
                       chunk: int = 64) -> np.ndarray:
    """int int x f_n(x) f_t(t) F(x^2 + t^2) dx dt over x > 0 (units of c), for each gamma = cos(theta).

    f_n(x) = pi^-1/2 exp(-(x - a)^2), f_t(t) = 2 t exp(-(t - b)^2) i0e(2 b t) (speed of the 2D tangential
    Gaussian around b), a = s gamma, b = s sqrt(1 - gamma^2). F = 1 gives I_1 (used as the accuracy check).
    """
    gamma = np.atleast_1d(np.asarray(gamma, dtype=float))
    w, ww, phi, wphi = _polar_rule(s, n_radial, n_angle or angle_order(s))
    f_e = np.asarray(func_of_energy(w * w), dtype=float) * np.ones_like(w)
    x = w[:, None] * np.cos(phi)[None, :]
    t = w[:, None] * np.sin(phi)[None, :]
    base = (ww * f_e)[:, None] * wphi[None, :] * x * (2.0 / np.sqrt(np.pi)) * t
    out = np.empty(gamma.shape)
    for i0 in range(0, gamma.size, chunk):
        g = gamma[i0:i0 + chunk]
        a = (s * g)[:, None, None]
        b = (s * np.sqrt(np.clip(1.0 - g * g, 0.0, None)))[:, None, None]
        expo = -(x[None] - a) ** 2 - (t[None] - b) ** 2
        out[i0:i0 + chunk] = np.einsum("wp,gwp->g", base, np.exp(expo) * i0e(2.0 * b * t[None]))
    return out


def chebyshev_nodes(n: int) -> np.ndarray:
    """Chebyshev points of the second kind on [-1, 1] (they include the end points)."""
    return np.cos(np.pi * np.arange(n) / (n - 1))[::-1]


def barycentric(nodes, values, x) -> np.ndarray:
    """Barycentric Lagrange interpolation at Chebyshev points of the second kind (Berrut & Trefethen 2004)."""
    n = len(nodes)
    wts = np.ones(n)
    wts[1::2] = -1.0
    wts[0] *= 0.5
    wts[-1] *= 0.5
    x = np.asarray(x, dtype=float)
    d = x[:, None] - nodes[None, :]
    exact = d == 0.0
    d[exact] = 1.0
    c = wts / d
    out = (c @ values) / c.sum(axis=1)
    hit_r, hit_c = np.nonzero(exact)
    out[hit_r] = values[hit_c]
    return out


@dataclass
class WallTable:
    """Panel loads per unit area as functions of gamma = cos(incidence) = -u.n, summed over the species.

    pressure_Pa(gamma): normal stress pushing into the wall; shear_Pa(gamma): coefficient of the unit-free
    tangential vector u - (u.n) n (so the shear stress is shear_Pa * sin(theta)); heat_W_m2(gamma): energy
    flux into the wall. Uniform grid on [-1, 1]; `evaluate` interpolates with 4-point Lagrange cubics.
    """

    gamma: np.ndarray
    pressure_Pa: np.ndarray
    shear_Pa: np.ndarray
    heat_W_m2: np.ndarray
    alpha_t: float
    g: float
    wall_temperature_K: float
    quadrature_rel_error: float  # max over species of |I_1(quadrature) - I_1(closed form)| / I_1(gamma = 1)

    def evaluate(self, gamma):
        """(pressure, shear, heat) per unit area at each gamma (cubic Lagrange on the uniform grid)."""
        i, _, w = lagrange_stencil(gamma, len(self.gamma))
        return tuple(interpolate(tab, i, w) for tab in (self.pressure_Pa, self.shear_Pa, self.heat_W_m2))


def lagrange_stencil(gamma, n: int):
    """`WallTable.evaluate`'s 4-point cubic Lagrange stencil at each gamma on a uniform grid of n points over
    [-1, 1]: (i, t, w), the stencil covering grid points i - 1 .. i + 2, gamma's offset t from point i in grid
    steps, and w = (w0, w1, w2, w3), the weights of those four points. It depends on gamma and n only, so one
    stencil serves every table on the same grid (vleo.orbit.aero_drag: 308 node tables over one body's
    incidences)."""
    gamma = np.clip(np.asarray(gamma, dtype=float), -1.0, 1.0)
    h = 2.0 / (n - 1)
    pos = (gamma + 1.0) / h
    i = np.clip(np.floor(pos).astype(np.int64), 1, n - 3)
    t = pos - i  # in [-1, 2] at the clipped ends, [0, 1) inside
    w = (-t * (t - 1.0) * (t - 2.0) / 6.0, (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0,
         -(t + 1.0) * t * (t - 2.0) / 2.0, (t + 1.0) * t * (t - 1.0) / 6.0)
    return i, t, w


def interpolate(column, i, w):
    """A tabulated column at a `lagrange_stencil` (i, w)."""
    w0, w1, w2, w3 = w
    return w0 * column[i - 1] + w1 * column[i] + w2 * column[i + 1] + w3 * column[i + 2]


def wall_table(atm: Atmosphere, surface, n_grid: int = N_GRID, n_chebyshev: int | None = None,
               n_radial: int = N_RADIAL, n_angle: int | None = None) -> WallTable:
    """Tabulate the PICLas wall kernel for `atm` and `surface` (alpha_T, g, T_w) on a uniform gamma grid."""
    alpha, g = float(surface.alpha_t), float(surface.g)
    grid = np.linspace(-1.0, 1.0, int(n_grid))
    check = np.linspace(-1.0, 1.0, 9)
    pressure = np.zeros_like(grid)
    shear = np.zeros_like(grid)
    heat = np.zeros_like(grid)
    worst = 0.0
    c_wall = np.sqrt(2.0 * K_B * surface.wall_temperature_K / atm.masses_kg)
    for n_k, m_k, c_k, cw_k in zip(atm.number_densities, atm.masses_kg, atm.thermal_speeds, c_wall):
        if n_k == 0.0:
            continue
        s = atm.velocity_m_s / c_k
        r = cw_k / c_k
        i_n = half_range_moments(s * grid, 3)
        k_tilde = np.zeros_like(grid)
        if g > 0.0:
            cheb = chebyshev_nodes(n_chebyshev or chebyshev_order(s))
            k_nodes = flux_weighted_mean(cheb, s, lambda e, r=r: reemission_speed(e, alpha, r), n_radial, n_angle)
            k_tilde = barycentric(cheb, k_nodes, grid)
            # the same rule applied to F = 1 must give the closed-form flux I_1: the accuracy we report
            m1_check = flux_weighted_mean(check, s, lambda e: 1.0, n_radial, n_angle)
            exact = half_range_moments(s * check, 1)[1]
            worst = max(worst, float(np.max(np.abs(m1_check - exact)) / exact.max()))
        rho_c2 = n_k * m_k * c_k * c_k
        pressure += rho_c2 * ((2.0 - g) * i_n[2] + g * (2.0 / 3.0) * k_tilde)  # Eq. (1), normal part
        shear += n_k * m_k * c_k * atm.velocity_m_s * g * i_n[1]  # Eq. (1), g M1 U_t = g c I_1 V u_t
        b2 = s * s * (1.0 - grid * grid)
        e_in = i_n[3] + (b2 + 1.0) * i_n[1]  # flux-weighted |v_in|^2 / c^2: normal I_3 + tangential (b^2 + 1) I_1
        heat += 0.5 * n_k * m_k * c_k**3 * g * alpha * (e_in - 2.0 * r * r * i_n[1])  # Eq. (5)
    return WallTable(grid, pressure, shear, heat, alpha, g, float(surface.wall_temperature_K), worst)


_TABLES: dict = {}


def shared_wall_table(atm: Atmosphere, surface) -> WallTable:
    """`wall_table(atm, surface)` with the default quadrature, built once per (free stream, surface) in the
    process and shared (its arrays read-only): ~0.3-0.5 s CPU each, and the study's panel-model step builds 78
    databases over 5 surfaces, a free-form optimisation the same table five times. Same bits as a fresh one."""
    key = (repr(atm.as_table()), type(surface).__name__, surface)
    if key not in _TABLES:
        table = wall_table(atm, surface)
        for a in (table.gamma, table.pressure_Pa, table.shear_Pa, table.heat_W_m2):
            a.flags.writeable = False
        _TABLES[key] = table
    return _TABLES[key]

