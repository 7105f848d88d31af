"""PICLas' Maxwell wall (docs/design.md, "The wall model"): per hit, diffuse with probability g, else specular.

Diffuse: a wall-temperature sample in the wall frame (tangential speed Rayleigh, normal speed from the
flux-weighted half-Maxwellian, c_w = sqrt(2 k T_w / m)), kept in direction and rescaled to the energy
E_new = E_old + alpha_T (E_w - E_old)   # paper Eq. (alpha_T), solved for E_r
"""

import math

import numpy as np
from numba import njit

from vleo.rng import next_uniform


@njit(cache=True, inline="always")
def tangent_basis(nx, ny, nz):
    """Two unit tangents completing the unit normal n to an orthonormal frame (branch-free, Duff 2017)."""
    sign = 1.0 if nz >= 0.0 else -1.0
    a = -1.0 / (sign + nz)
    b = nx * ny * a
    return (1.0 + sign * nx * nx * a, sign * b, -sign * nx), (b, sign + ny * ny * a, -ny)


# inline="always": inlined into the tracing kernel, not called per hit, as bvh.closest_hit is (icosphere 6's tracing
# after the first flights: 131.9 against 138.6 ms in one A/B, 123.7 against 121.7 ms in another: within the noise)
@njit(cache=True, inline="always")
def reflect(vx, vy, vz, nx, ny, nz, g, alpha_t, c_wall, state):
    """Velocity after one wall hit (n: outward unit normal, v.n < 0 on arrival) and the counter."""
    u, state = next_uniform(state)
    if u >= g:  # specular: v - 2 (v.n) n, energy unchanged
        vn = vx * nx + vy * ny + vz * nz
        return vx - 2.0 * vn * nx, vy - 2.0 * vn * ny, vz - 2.0 * vn * nz, state
    r1, state = next_uniform(state)
    r2, state = next_uniform(state)
    r3, state = next_uniform(state)
    vt = c_wall * np.sqrt(-np.log(r1))  # Rayleigh tangential speed
    phi = 2.0 * np.pi * r3
    vn = c_wall * np.sqrt(-np.log(r2))  # flux-weighted half-Maxwellian normal speed
    t1, t2 = tangent_basis(nx, ny, nz)
    a1 = vt * np.cos(phi)
    a2 = vt * np.sin(phi)
    wx = a1 * t1[0] + a2 * t2[0] + vn * nx
    wy = a1 * t1[1] + a2 * t2[1] + vn * ny
    wz = a1 * t1[2] + a2 * t2[2] + vn * nz
    w2 = wx * wx + wy * wy + wz * wz
    v2 = vx * vx + vy * vy + vz * vz
    e_new = v2 + alpha_t * (w2 - v2)  # energies per m/2
    scale = np.sqrt(e_new / w2)
    return wx * scale, wy * scale, wz * scale, state


_SQRT_PI = np.sqrt(np.pi)


@njit(cache=True, inline="always")
def _erfcx(r):
    """exp(r^2) erfc(r), r >= 0: libm's erfc times exp below r = 25 (relative error ~1e-13), the
    asymptotic series (terms to r^-15, truncation < 1e-16) above, where exp(r^2) would overflow."""
    if r <= 25.0:
        return np.exp(r * r) * math.erfc(r)
    t = 1.0 / (2.0 * r * r)
    s, term = 1.0, 1.0
    for k in range(1, 8):
        term *= -(2.0 * k - 1.0) * t
        s += term
    return s / (r * _SQRT_PI)


@njit(cache=True, inline="always")
def mean_diffuse_speed(v2, alpha_t, c_wall):
    """E|v_out| of a diffuse hit: E_G sqrt((1 - alpha_T) v^2 + alpha_T c_w^2 G), G ~ Gamma(2, 1) (the wall
    sample's |w|^2 / c_w^2), in closed form sqrt(b) H(lam), b = alpha_T c_w^2, lam = (1 - alpha_T) v^2 / b,
    H(lam) = 3/2 sqrt(lam) + (3/2 - lam) sqrt(pi)/2 erfcx(sqrt(lam))  # one home: vleo.walls.maxwell_flux.gamma2_sqrt_mean"""
    if alpha_t == 0.0:
        return np.sqrt(v2)
    b = alpha_t * c_wall * c_wall
    lam = (1.0 - alpha_t) * v2 / b
    r = np.sqrt(lam)
    return np.sqrt(b) * (1.5 * r + (1.5 - lam) * 0.5 * _SQRT_PI * _erfcx(r))


@njit(cache=True, inline="always")
def expected_reflection(vx, vy, vz, v2, nx, ny, nz, g, alpha_t, c_wall):
    """E[v_out | v_in, n] and E[|v_out|^2 | v_in, n] of `reflect` (the conditional mean the Rao-Blackwellised
    tally uses in place of the sampled v_out; docs/dsmc.md, *Variance reduction*).

    Specular (probability 1 - g): v - 2 (v.n) n, |v|^2. Diffuse (g): the kept direction w/|w| has a tangential
    part of zero mean and a normal cosine w_n/|w| = sqrt(U), U uniform and independent of |w| (w_n^2 and the
    tangential |w_t|^2 are independent Exp(1) c_w^2), so E[cos] = 2/3 and E[v_out] = 2/3 E|v_out| n;
    E|v_out|^2 = (1 - alpha_T) v^2 + alpha_T E|w|^2 = (1 - alpha_T) v^2 + 2 alpha_T c_w^2."""
    vn = vx * nx + vy * ny + vz * nz
    sp = 1.0 - g
    dn = g * (2.0 / 3.0) * mean_diffuse_speed(v2, alpha_t, c_wall) - sp * 2.0 * vn
    ex = sp * vx + dn * nx
    ey = sp * vy + dn * ny
    ez = sp * vz + dn * nz
    e2 = v2 + g * alpha_t * (2.0 * c_wall * c_wall - v2)
    return ex, ey, ez, e2
