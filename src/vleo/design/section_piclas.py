"""The section coefficient B(gamma) of the DSMC's own wall kernel (PICLas Maxwell wall, `vleo.aero`).

A flat section whose inward normal makes the flow cosine gamma = u . n_in with the free stream feels the
force per area p n_in + tau t (t the unit tangential direction of the flow, tau = the table's shear
coefficient times sin theta; docs/aero.md Eq. 1), so its drag per area on q is

    B(gamma) = (p(gamma) gamma + tau_c(gamma) (1 - gamma^2)) / q          # drag / (q A) of a panel

with p and tau_c the tabulated pressure and shear coefficient of `vleo.aero.wall_table` (tau_c is the
coefficient of u - (u.n) n, whose length is sin theta = sqrt(1 - gamma^2)). p and tau_c are the 4-point
Lagrange cubics on the table's uniform grid that `vleo.aero.panel_loads` uses, and dB/dgamma is the exact
derivative of that same interpolant (no finite differences): the optimiser's B is the panel model's.
"""

from __future__ import annotations

import numpy as np

from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface


def _lagrange_weights(gamma, n: int):
    """Stencil start i and the cubic weights (and their d/dgamma) of WallTable.evaluate on n grid points."""
    from vleo.walls.maxwell_table import lagrange_stencil

    h = 2.0 / (n - 1)
    i, t, w = lagrange_stencil(gamma, n)
    dw = (-(3.0 * t * t - 6.0 * t + 2.0) / 6.0, (3.0 * t * t - 4.0 * t - 1.0) / 2.0,
          -(3.0 * t * t - 2.0 * t - 2.0) / 2.0, (3.0 * t * t - 1.0) / 6.0)
    return i, w, tuple(d / h for d in dw)


def _wall_table(atm: Atmosphere, surface: Surface):
    """vleo.aero.wall_table, kept per (atmosphere, surface) in the process: a free-form optimisation builds
    the same table five times (its coefficients and four revolved starting designs), ~0.5 s CPU each."""
    from vleo.walls.maxwell_table import shared_wall_table

    return shared_wall_table(atm, surface)


class PiclasSection:
    """B(gamma) and dB/dgamma of the exact PICLas wall for one atmosphere and surface (table built once)."""

    def __init__(self, atm: Atmosphere, surface: Surface, table=None):
        self.table = _wall_table(atm, surface) if table is None else table
        self.q_Pa = float(atm.dynamic_pressure_Pa)
        self._p = np.ascontiguousarray(self.table.pressure_Pa) / self.q_Pa
        self._t = np.ascontiguousarray(self.table.shear_Pa) / self.q_Pa

    def __call__(self, gamma, derivative: bool = False):
        gamma = np.atleast_1d(np.asarray(gamma, dtype=float))
        i, w, dw = _lagrange_weights(gamma, len(self._p))
        p_nodes = (self._p[i - 1], self._p[i], self._p[i + 1], self._p[i + 2])
        t_nodes = (self._t[i - 1], self._t[i], self._t[i + 1], self._t[i + 2])
        p = sum(wk * pk for wk, pk in zip(w, p_nodes))
        tau = sum(wk * tk for wk, tk in zip(w, t_nodes))
        one_m = 1.0 - gamma * gamma
        B = p * gamma + tau * one_m
        if not derivative:
            return B
        dp = sum(wk * pk for wk, pk in zip(dw, p_nodes))
        dtau = sum(wk * tk for wk, tk in zip(dw, t_nodes))
        return B, dp * gamma + p + dtau * one_m - 2.0 * gamma * tau
