"""One pass over the panels for the tabulated PICLas kernel: interpolate the tables, form each panel's
force (Eq. 1), its pressure, shear and heat, and sum the force and the moment (numba: no temporaries)."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def assemble_tabulated(normals, areas, lit, centres, u, ref, p_tab, t_tab, q_tab):
    """Tables on the uniform gamma grid of [-1, 1] (WallTable); 4-point Lagrange cubics as WallTable.evaluate.

    Returns per-panel force (n, 3), pressure (n,), shear (n,), and total force (3,), moment about ref (3,)
    and heat (W)."""
    n = normals.shape[0]
    m = p_tab.shape[0]
    h = 2.0 / (m - 1)
    forces = np.empty((n, 3))
    pressure = np.empty(n)
    shear = np.empty(n)
    total = np.zeros(3)
    moment = np.zeros(3)
    heat = 0.0
    for i in range(n):
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        gam = -(nx * u[0] + ny * u[1] + nz * u[2])  # cos(incidence)
        pos = (min(max(gam, -1.0), 1.0) + 1.0) / h
        j = min(max(int(np.floor(pos)), 1), m - 3)
        t = pos - j
        w0 = -t * (t - 1.0) * (t - 2.0) / 6.0
        w1 = (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0
        w2 = -(t + 1.0) * t * (t - 2.0) / 2.0
        w3 = (t + 1.0) * t * (t - 1.0) / 6.0
        p = w0 * p_tab[j - 1] + w1 * p_tab[j] + w2 * p_tab[j + 1] + w3 * p_tab[j + 2]
        tau = w0 * t_tab[j - 1] + w1 * t_tab[j] + w2 * t_tab[j + 1] + w3 * t_tab[j + 2]
        q = w0 * q_tab[j - 1] + w1 * q_tab[j] + w2 * q_tab[j + 1] + w3 * q_tab[j + 2]
        a = areas[i] * lit[i]
        # force per area -p n + tau (u - (u.n) n)   # docs/aero.md Eq. (1)
        fx = a * (-p * nx + tau * (u[0] + gam * nx))
        fy = a * (-p * ny + tau * (u[1] + gam * ny))
        fz = a * (-p * nz + tau * (u[2] + gam * nz))
        forces[i, 0] = fx
        forces[i, 1] = fy
        forces[i, 2] = fz
        pressure[i] = lit[i] * p
        shear[i] = lit[i] * tau * np.sqrt(max(1.0 - gam * gam, 0.0))
        total[0] += fx
        total[1] += fy
        total[2] += fz
        rx, ry, rz = centres[i, 0] - ref[0], centres[i, 1] - ref[1], centres[i, 2] - ref[2]
        moment[0] += ry * fz - rz * fy
        moment[1] += rz * fx - rx * fz
        moment[2] += rx * fy - ry * fx
        heat += a * q
    return forces, pressure, shear, total, moment, heat
