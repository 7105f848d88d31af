"""The exact panel model of the DSMC's wall (`vleo.aero`) as a decay drag model: C_D A_ref at the local
composition, temperature and speed, and its DSMC-scaled variant for non-convex bodies (docs/orbit.md).

Zero attitude only (the study's aligned bodies). The drag of a closed mesh is a sum over species k:

    drag = sum_k n_k * sum_j A_j lit_j [p_k(gamma_j) gamma_j + tau_k(gamma_j) (1 - gamma_j^2)]

with p_k, tau_k the per-unit-density wall tables of `vleo.walls.maxwell_table.wall_table` (force per area
-p n + tau (u + gamma n), docs/aero.md Eq. 1), gamma_j = -u.n_j and lit_j the first-hit lit fraction of a
front panel (1 on convex bodies). Each species' share C_k = drag_k / (n_k m_k V^2 / 2) depends on the free
stream only through (T, V). Tabulating a wall table per decay node (~0.2-0.8 s each, hundreds of nodes per
scenario) would cost minutes, so C_k is computed exactly at a tensor grid of Chebyshev nodes in (ln T, V)
(shared by every body of a surface, `species_nodes`) and interpolated barycentrically; a free stream outside
the grid is evaluated exactly. The interpolation error is measured in tests/orbit/test_aero_drag.py.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vleo.physics.atmosphere import SPECIES_MASS_KG, Atmosphere

# The interpolation box: orbit-mean NRLMSISE-00 temperatures from 120 km at low activity (~360 K) to
# 1000 km at high activity (~1500 K) and circular speeds from 1000 km with co-rotation (~6.9 km/s) to 60 km.
T_RANGE_K = (150.0, 2000.0)
V_RANGE_M_S = (6.6e3, 8.0e3)
N_T, N_V = 11, 4  # Chebyshev nodes in ln T and V (accuracy: tests/orbit/test_aero_drag.py, docs/orbit.md)
# Wall tables at the nodes: a 1025-point gamma grid and lower quadrature orders than vleo.aero's defaults
# (which aim at 1e-13); the decay needs ~1e-5 (its MSIS grid alone contributes 6.5e-4 to a lifetime).
NODE_TABLE = {"n_grid": 1025, "n_radial": 24, "n_angle": 32}

_NODES: dict = {}  # (species, alpha_t, g, T_w) -> list over (T, V) nodes of (pressure, shear) tables


def _cheb(n: int, lo: float, hi: float) -> np.ndarray:
    """Chebyshev points of the second kind mapped onto [lo, hi] (ascending)."""
    return lo + 0.5 * (hi - lo) * (1.0 - np.cos(np.pi * np.arange(n) / (n - 1)))


def _bary_weights(n: int) -> np.ndarray:
    w = np.ones(n)
    w[1::2] = -1.0
    w[0] *= 0.5
    w[-1] *= 0.5
    return w


def _bary_matrix(nodes: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(len(x), len(nodes)) barycentric interpolation matrix at Chebyshev points of the second kind."""
    d = x[:, None] - nodes[None, :]
    exact = d == 0.0
    d[exact] = 1.0
    c = _bary_weights(len(nodes)) / d
    c /= c.sum(axis=1, keepdims=True)
    rows = np.nonzero(exact.any(axis=1))[0]
    c[rows] = exact[rows].astype(float)
    return c


def node_grid():
    """(T nodes in K, V nodes in m/s) of the interpolation."""
    lt = _cheb(N_T, np.log(T_RANGE_K[0]), np.log(T_RANGE_K[1]))
    return np.exp(lt), _cheb(N_V, *V_RANGE_M_S)


def species_nodes(species: str, surface) -> list:
    """Per-unit-number-density wall tables of one species at every (T, V) node (index iT * N_V + iV);
    cached for the process."""
    key = (species, float(surface.alpha_t), float(surface.g), float(surface.wall_temperature_K))
    if key not in _NODES:
        from vleo.walls.maxwell_table import wall_table

        t_nodes, v_nodes = node_grid()
        out = []
        for t in t_nodes:
            for v in v_nodes:
                tab = wall_table(Atmosphere(float(t), float(v), {species: 1.0}), surface, **NODE_TABLE)
                out.append(tab)
        _NODES[key] = out
    return _NODES[key]


def clear_cache() -> None:
    _NODES.clear()


@dataclass
class AeroPanel:
    """C_D A_ref of a closed mesh (flow along +x, zero attitude) from the exact panel model of the DSMC's
    wall (`vleo.aero`, PICLas Maxwell wall at alpha_T, g, T_w). Non-convex meshes get first-hit shading
    (`vleo.aero`'s `shading="auto"`); they lack multiple reflections, which `dsmc_scaled_aero` restores at
    the study free stream.

    cda_m2(atm) / cda_m2_many(atms): interpolated in (ln T, V) per species (module docstring), exact outside
    the box; cda_m2_exact(atm): `vleo.aero.panel_loads(...).drag_N / q` directly."""

    mesh: object
    surface: object  # vleo.walls.Surface
    shading_samples: int = 1
    varies: bool = field(default=True, init=False)

    def __post_init__(self):
        from vleo.aero.loads import AeroMesh
        from vleo.aero.shading import lit_panels

        if isinstance(self.mesh, tuple):
            import trimesh

            self.mesh = trimesh.Trimesh(*(np.asarray(a) for a in self.mesh), process=False)
        self.aero_mesh = AeroMesh.from_mesh(self.mesh)
        am = self.aero_mesh
        u = np.array([1.0, 0.0, 0.0])
        gamma = -(am.normals @ u)
        lit = np.ones(len(am.areas))
        if not am.convex:  # shading "auto" of vleo.aero: front panels only
            front = np.nonzero(gamma > 0.0)[0]
            frac, _ = lit_panels(am.samples(int(self.shading_samples)), u, front, am.intersector)
            lit[front] = frac
        # panels of equal gamma (to 1e-12) summed first: revolved bodies have few distinct incidences
        _, first, inverse = np.unique(np.round(gamma, 12), return_index=True, return_inverse=True)
        self._area = np.bincount(inverse.ravel(), am.areas * lit)
        self._gamma = gamma[first]
        self._node_values: dict[str, np.ndarray] = {}
        self._stencil = None  # (grid size, lagrange_stencil of the incidences): built by the first _drag
        self._convex = bool(am.convex)

    @property
    def convex(self) -> bool:
        return self._convex

    def state(self, species=None) -> dict:
        """What the drag needs, as plain arrays (`from_state` rebuilds the model from them, equal in every
        bit): the incidence classes (gamma, lit area), the convexity and C_k at the (T, V) nodes of each of
        `species` (default: the NRLMSISE-00 species). The workflow's `decay_panels` step writes these once
        per body so that the per-scenario decay jobs skip the mesh and the wall tables."""
        from vleo.orbit.msis import SPECIES

        out = {"gamma": self._gamma, "area": self._area, "convex": np.array(self._convex)}
        for s in species or SPECIES:
            out[f"nodes_{s}"] = self._species_values(s)
        return out

    @classmethod
    def from_state(cls, state: dict, surface) -> AeroPanel:
        """The model of `state()` (a dict or an npz mapping with the same keys) for `surface`; the mesh is
        not kept (`aero_mesh` is None): every drag evaluation needs only the arrays."""
        obj = cls.__new__(cls)
        obj.mesh, obj.surface, obj.shading_samples, obj.varies = None, surface, 1, True
        obj.aero_mesh = None
        obj._gamma = np.asarray(state["gamma"], float)
        obj._area = np.asarray(state["area"], float)
        obj._convex = bool(state["convex"])
        obj._node_values = {k[len("nodes_"):]: np.asarray(state[k], float) for k in state if k.startswith("nodes_")}
        obj._stencil = None
        return obj

    def _drag(self, table) -> float:
        """sum_j A_j lit_j [p gamma + tau (1 - gamma^2)] of one wall table: drag in N (per unit number density
        for the single-species node tables)."""
        from vleo.walls.maxwell_table import interpolate, lagrange_stencil

        n = len(table.gamma)
        if self._stencil is None or self._stencil[0] != n:  # one stencil for all of a body's node tables
            self._stencil = (n, *lagrange_stencil(self._gamma, n))
        _, i, _, w = self._stencil
        p, tau = interpolate(table.pressure_Pa, i, w), interpolate(table.shear_Pa, i, w)  # as table.evaluate
        g = self._gamma
        return float(np.sum(self._area * (p * g + tau * (1.0 - g * g))))

    def drag_N(self, table) -> float:
        """Drag (N) of one wall table (`vleo.walls.maxwell_table.WallTable`) on this body: per unit number
        density for a single-species table. vleo.uncertainty weighs such tables at other surfaces."""
        return self._drag(table)

    def _species_values(self, species: str) -> np.ndarray:
        """C_k at the (T, V) nodes, shape (N_T, N_V): drag per (n_k m_k V^2 / 2)."""
        vals = self._node_values.get(species)
        if vals is None:
            _, v_nodes = node_grid()
            tabs = species_nodes(species, self.surface)
            d = np.array([self._drag(t) for t in tabs]).reshape(N_T, N_V)
            vals = d / (0.5 * SPECIES_MASS_KG[species] * v_nodes[None, :] ** 2)
            self._node_values[species] = vals
        return vals

    def cda_m2_exact(self, atm: Atmosphere) -> float:
        from vleo.walls.maxwell_table import wall_table

        return self._drag(wall_table(atm, self.surface)) / atm.dynamic_pressure_Pa

    def cda_m2(self, atm: Atmosphere) -> float:
        return float(self.cda_m2_many([atm])[0])

    def cda_m2_many(self, atms) -> np.ndarray:
        t_nodes, v_nodes = node_grid()
        temps = np.array([a.temperature_K for a in atms], float)
        speeds = np.array([a.velocity_m_s for a in atms], float)
        inside = ((temps >= T_RANGE_K[0]) & (temps <= T_RANGE_K[1])
                  & (speeds >= V_RANGE_M_S[0]) & (speeds <= V_RANGE_M_S[1]))
        out = np.empty(len(atms))
        idx = np.nonzero(inside)[0]
        if len(idx):
            bt = _bary_matrix(np.log(t_nodes), np.log(temps[idx]))
            bv = _bary_matrix(v_nodes, speeds[idx])
            species = sorted({s for i in idx for s in atms[i].species})
            ck = {s: np.einsum("it,tv,iv->i", bt, self._species_values(s), bv) for s in species}
            for row, i in enumerate(idx):
                atm = atms[i]
                rho_k = atm.partial_densities
                out[i] = sum(r * ck[s][row] for s, r in zip(atm.species, rho_k, strict=True)) / atm.density_kg_m3
        for i in np.nonzero(~inside)[0]:
            out[i] = self.cda_m2_exact(atms[i])
        return out


def dsmc_scaled_aero(mesh, surface, dsmc_cda_m2: float, reference_atm: Atmosphere | None = None,
                     panel: AeroPanel | None = None):
    """The aero panel model scaled so that it equals the DSMC C_D A_ref at the study free stream (default:
    the paper's 350 km Table 3): factor = DSMC / panel there, 1 within the DSMC's error on convex bodies,
    the multiple-reflection correction on rings and other concave bodies."""
    from vleo.orbit.drag import Scaled, _positive

    panel = panel or AeroPanel(mesh, surface)
    atm = reference_atm or Atmosphere.paper_350km()
    return Scaled(panel, _positive("DSMC C_D A_ref", dsmc_cda_m2) / panel.cda_m2(atm))


__all__ = ["AeroPanel", "clear_cache", "dsmc_scaled_aero", "node_grid", "species_nodes"]
