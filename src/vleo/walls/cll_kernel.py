"""Cercignani-Lampis-Lord (CLL) wall kernel: translational part, one hit at a time (docs/cll.md).

Sources: C. Cercignani & M. Lampis, Transp. Theory Stat. Phys. 1, 101 (1971) (the kernel);
R. G. Lord, Phys. Fluids A 3, 706 (1991) (its DSMC sampling); G. A. Bird, Molecular Gas Dynamics and the
Direct Simulation of Gas Flows (1994), Chapter 12; the SPARTA manual page of `surf_collide cll`. The
equations below are derived in docs/cll.md; no code was taken from any of them.

With c_w = sqrt(2 k T_w / m), incoming normal speed w = -v.n > 0 (n: outward unit normal) and incoming
tangential velocity u_t = v - (v.n) n, the re-emitted velocity is v' = v_n' n + u_t' with
    normal:      v_n' = sqrt(r^2 + v_m^2 + 2 r v_m cos(2 pi R2)),  r = c_w sqrt(-alpha_n ln R1),
                 v_m = sqrt(1 - alpha_n) w
                 (a Rice variate: the modulus of a 2D Gaussian of per-component variance alpha_n c_w^2/2
                 displaced by v_m; its density is the CLL normal kernel with the Bessel function I0),
    tangential:  u_t' = (1 - sigma_t) u_t + c_w sqrt(-alpha_t ln R3) (cos(2 pi R4) t1 + sin(2 pi R4) t2),
                 alpha_t = sigma_t (2 - sigma_t), so sqrt(1 - alpha_t) = 1 - sigma_t,
alpha_n: normal energy accommodation, sigma_t: tangential momentum accommodation (alpha_t the tangential
energy accommodation). Lord writes the tangential part in the frame of the incoming tangential direction
(component along u_t with mean (1 - sigma_t)|u_t|, the perpendicular one with mean 0); the added 2D
Gaussian is isotropic, so any orthonormal tangent frame (t1, t2) gives the same distribution, and the
wall frame needs no division by |u_t| (no special case at normal incidence).

alpha_n = sigma_t = 1: diffuse re-emission at T_w; alpha_n = sigma_t = 0: specular (to rounding).
Internal energy is left alone (forces do not depend on it; Lord's rotational/vibrational parts are not
modelled). The (r, theta) pairs are drawn by Marsaglia's polar method (same law, no sin/cos; on average
5.1 uniforms per hit from the particle's own stream, so results stay independent of threads).
"""

import numpy as np
from numba import njit

from vleo.rng import next_uniform
from vleo.walls.maxwell_kernel import tangent_basis


@njit(cache=True, inline="always")
def _unit_disk(state):
    """(p, q) uniform in the unit disk and S = p^2 + q^2 (Marsaglia's polar method), and the counter.

    S is uniform on (0, 1) and independent of the direction (p, q)/sqrt(S), which is uniform on the circle:
    sqrt(-ln S) and that direction are exactly the (r, theta) of r = sqrt(-ln R1), theta = 2 pi R2, without
    the trigonometric functions (acceptance pi/4: 2.55 uniforms on average)."""
    while True:
        p, state = next_uniform(state)
        q, state = next_uniform(state)
        p = 2.0 * p - 1.0
        q = 2.0 * q - 1.0
        s = p * p + q * q
        if 0.0 < s < 1.0:
            return p, q, s, state


# inline="always": inlined into the tracing kernel, not called per hit, as maxwell_kernel.reflect is
@njit(cache=True, inline="always")
def reflect_cll(vx, vy, vz, nx, ny, nz, alpha_n, sigma_t, c_wall, state):
    """Velocity after one CLL wall hit (n: outward unit normal, v.n < 0 on arrival) and the counter.

    alpha_n, sigma_t in [0, 1]; c_wall = sqrt(2 k T_w / m) of the molecule's species. The pairs
    (r, theta) of the module docstring come from `_unit_disk` (same law, no sin/cos)."""
    vn = vx * nx + vy * ny + vz * nz
    ux, uy, uz = vx - vn * nx, vy - vn * ny, vz - vn * nz  # incoming tangential velocity
    # normal: Rice(v_m, alpha_n c_w^2 / 2), always away from the wall
    p, q, s, state = _unit_disk(state)
    r2 = -alpha_n * np.log(s) * (c_wall * c_wall)  # r^2
    r_cos = np.sqrt(r2 / s) * p  # r cos(theta)
    vm = np.sqrt(1.0 - alpha_n) * vn  # sign irrelevant: theta is uniform
    wn = np.sqrt(r2 + vm * vm + 2.0 * r_cos * vm)
    # tangential: shrink by 1 - sigma_t, add an isotropic 2D Gaussian of variance alpha_t c_w^2 / 2 each
    alpha_t = sigma_t * (2.0 - sigma_t)
    p, q, s, state = _unit_disk(state)
    f = c_wall * np.sqrt(-alpha_t * np.log(s) / s)  # r_t / sqrt(S)
    a1 = f * p  # r_t cos(phi)
    a2 = f * q  # r_t sin(phi)
    t1, t2 = tangent_basis(nx, ny, nz)
    k = 1.0 - sigma_t
    rx = k * ux + a1 * t1[0] + a2 * t2[0] + wn * nx
    ry = k * uy + a1 * t1[1] + a2 * t2[1] + wn * ny
    rz = k * uz + a1 * t1[2] + a2 * t2[2] + wn * nz
    return rx, ry, rz, state
