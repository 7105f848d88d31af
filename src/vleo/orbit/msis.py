"""Orbit-averaged NRLMSISE-00 (pymsis, version 0) on an altitude x epoch grid, one vectorised call per block.

A block covers BLOCK_DAYS of epochs (nodes every EPOCH_STEP_DAYS, aligned to 2000-01-01 UTC so that blocks are
shared between start dates) and the altitude nodes (every dh_km) from the re-entry altitude up to the start
altitude. Blocks are cached in-process per altitude range: every body of a study flown under the same scenario
and inclination from the same start reuses them, and a block is never refitted over a wider range, so a body's
decay does not depend on the bodies flown before it (tests/orbit/test_decay_order.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from vleo.errors import VleoInputError
from vleo.orbit.solar import SolarScenario
from vleo.physics.atmosphere import SPECIES_MASS_KG

SPECIES = ("O", "N2", "He", "N", "O2", "H", "Ar")
MASSES_KG = np.array([SPECIES_MASS_KG[s] for s in SPECIES])
EPOCH_ORIGIN = np.datetime64("2000-01-01T00:00:00", "s")
BLOCK_DAYS = 30


@dataclass(frozen=True)
class MsisGrid:
    """Resolution of the orbit-mean tables (convergence in tests/orbit/test_msis.py):
    MSIS is called every msis_dh_km and every epoch_step_days; a cubic spline in altitude (of ln rho, ln n, T)
    fills the integrator's table every dh_km, in which ln(rho C_D A) is bilinear in (t, h)."""

    dh_km: float = 2.0
    msis_dh_km: float = 10.0
    epoch_step_days: float = 10.0
    samples: tuple = (8, 8)  # (arguments of latitude, local times)

    def __post_init__(self):
        for name in ("dh_km", "msis_dh_km", "epoch_step_days"):
            v = getattr(self, name)
            if not np.isfinite(v) or v <= 0:
                raise VleoInputError(f"MsisGrid.{name} must be > 0, got {v!r}")
        if BLOCK_DAYS % self.epoch_step_days:
            raise VleoInputError(f"epoch_step_days must divide {BLOCK_DAYS}, got {self.epoch_step_days!r}")
        if len(self.samples) != 2 or min(self.samples) < 1:
            raise VleoInputError(f"samples must be two counts >= 1, got {self.samples!r}")


DEFAULT_GRID = MsisGrid()
DEFAULT_SAMPLES = DEFAULT_GRID.samples


def orbit_samples(inclination_deg: float, n_u: int = 8, n_lt: int = 8):
    """Latitude and longitude (deg) and UT offset (s) of n_u x n_lt points of a circular orbit.

    Arguments of latitude u_j = 360 (j + 1/2)/n_u; for column k a UT offset 24 h k/n_lt and an ascending-node
    longitude 360 ((n_lt - 2) k mod n_lt)/n_lt, so that MSIS's local time (UT + longitude/15 h) of the node takes
    the n_lt values 24 h m/n_lt and UT is averaged over the day too (MSIS has UT/longitude terms of ~0.3 %).
    lat = asin(sin i sin u), lon = Omega + atan2(cos i sin u, cos u)  # spherical trigonometry of the orbit"""
    i = np.radians(inclination_deg)
    if np.isclose(np.sin(i), 0.0):
        n_u = 1  # equatorial: latitude 0 everywhere, the columns alone average over local time
    u = 2 * np.pi * (np.arange(n_u) + 0.5) / n_u
    k = np.arange(n_lt)
    node = 2 * np.pi * (((n_lt - 2) * k) % n_lt) / n_lt if n_lt > 2 else 2 * np.pi * k / n_lt
    ut = 86400.0 * k / n_lt if n_lt > 2 else np.zeros(n_lt)
    lat = np.degrees(np.arcsin(np.sin(i) * np.sin(u)))
    dlon = np.arctan2(np.cos(i) * np.sin(u), np.cos(u))
    lon = np.degrees(node[None, :] + dlon[:, None]) % 360.0
    return np.repeat(lat, n_lt), lon.reshape(-1), np.tile(ut, n_u)


@dataclass(frozen=True)
class AtmosphereBlock:
    """Orbit means on a grid: total density rho (kg/m^3), number densities n (1/m^3, SPECIES order) and the
    density-weighted temperature T (K); arrays (n_epochs, n_alts[, n_species])."""

    t0_s: float  # first epoch node, seconds after the decay's start date
    dt_s: float
    h0_km: float  # first altitude node
    dh_km: float
    rho: np.ndarray
    n: np.ndarray
    temperature: np.ndarray
    f107: np.ndarray  # per epoch node
    f107a: np.ndarray
    ap: np.ndarray

    @property
    def t1_s(self) -> float:
        return self.t0_s + self.dt_s * (self.rho.shape[0] - 1)

    @property
    def h1_km(self) -> float:
        return self.h0_km + self.dh_km * (self.rho.shape[1] - 1)

    def shifted(self, offset_s: float) -> AtmosphereBlock:
        return AtmosphereBlock(self.t0_s - offset_s, self.dt_s, self.h0_km, self.dh_km, self.rho, self.n,
                               self.temperature, self.f107, self.f107a, self.ap)

    def sliced(self, i0: int, i1: int) -> AtmosphereBlock:
        """Altitude nodes i0..i1-1."""
        return AtmosphereBlock(self.t0_s, self.dt_s, self.h0_km + i0 * self.dh_km, self.dh_km,
                               self.rho[:, i0:i1], self.n[:, i0:i1], self.temperature[:, i0:i1],
                               self.f107, self.f107a, self.ap)


_CACHE: dict = {}
CALLS = {"pymsis": 0}  # counter for the vectorisation test and the benchmark


_MEANS: dict = {}  # orbit_mean_cached: the C_D A tables' free streams, shared by every body of a study


def clear_cache() -> None:
    _CACHE.clear()
    _MEANS.clear()


def orbit_mean_cached(epoch, alts_km, scen: SolarScenario, inclination_deg: float, samples=DEFAULT_SAMPLES):
    """orbit_mean at one epoch, kept in the process: the decay's C_D A tables (vleo.orbit.decay._CdaTable)
    ask for the same (epoch, altitudes, scenario, inclination) for every body of a study (uncached, the full study's
    78 bodies x 4 scenarios made 7775 pymsis calls, ~100 of them distinct). The arrays are returned read-only."""
    alts_km = np.asarray(alts_km, dtype=float)
    key = (scen.key(), float(inclination_deg), tuple(samples), np.datetime64(epoch, "s").astype(np.int64).item(),
           alts_km.tobytes())
    if key not in _MEANS:
        out = orbit_mean(np.array([epoch]), alts_km, scen, inclination_deg, samples)
        for a in out:
            a.setflags(write=False)
        _MEANS[key] = out
    return _MEANS[key]


def _msis_points(epochs, lat, lon, alt_km, f107, f107a, ap):
    """One vectorised pymsis call over flat, equally long arrays. Returns (N, 11)."""
    import pymsis

    CALLS["pymsis"] += 1
    out = pymsis.calculate(epochs, lon, lat, alt_km, f107s=f107, f107as=f107a,
                           aps=np.repeat(np.asarray(ap, dtype=float)[:, None], 7, axis=1), version=0)
    return np.nan_to_num(np.asarray(out).reshape(len(epochs), -1))


def orbit_mean(epochs, alts_km, scen: SolarScenario, inclination_deg: float, samples=DEFAULT_SAMPLES):
    """Orbit means over the samples for every (epoch, altitude): (rho, n, T, f107, f107a, ap)."""
    import pymsis

    epochs = np.asarray(epochs, dtype="datetime64[s]")
    alts_km = np.asarray(alts_km, dtype=float)
    lat, lon, ut = orbit_samples(inclination_deg, *samples)
    f107, f107a, ap = scen.indices(epochs)
    ne, na, ns = len(epochs), len(alts_km), len(lat)
    shape = (ne, na, ns)
    idx_e = np.broadcast_to(np.arange(ne)[:, None, None], shape).reshape(-1)
    dates = epochs[idx_e] + np.broadcast_to(ut.astype("timedelta64[s]"), shape).reshape(-1)
    out = _msis_points(dates, np.broadcast_to(lat, shape).reshape(-1),
                       np.broadcast_to(lon, shape).reshape(-1),
                       np.broadcast_to(alts_km[None, :, None], shape).reshape(-1),
                       f107[idx_e], f107a[idx_e], ap[idx_e]).reshape(ne, na, ns, -1)
    var = pymsis.Variable
    cols = [var.O, var.N2, var.HE, var.N, var.O2, var.H, var.AR]
    n_pts = out[..., cols]  # (ne, na, ns, 7)
    rho_pts = n_pts @ MASSES_KG  # total mass density without anomalous O, as vleo.physics.Atmosphere
    rho = rho_pts.mean(axis=2)
    temp = (rho_pts * out[..., var.TEMPERATURE]).mean(axis=2) / rho  # density-weighted (drag-weighted) T
    return rho, n_pts.mean(axis=2), temp, f107, f107a, ap


def block(start: np.datetime64, t_s: float, h_top_km: float, h_floor_km: float, scen: SolarScenario,
          inclination_deg: float, grid: MsisGrid = DEFAULT_GRID) -> AtmosphereBlock:
    """The cached block containing epoch start + t_s, with altitude nodes covering [h_floor, h_top]. The MSIS
    nodes and their spline depend only on that range (a cubic spline is global: refitting it over a wider
    range moves every value a little), so callers pass a fixed range, the decay its start and re-entry
    altitudes, rather than the altitude of the moment."""
    dh = grid.dh_km
    epoch = start + np.timedelta64(int(np.floor(t_s)), "s")
    k = int(np.floor((epoch - EPOCH_ORIGIN).astype(float) / (BLOCK_DAYS * 86400.0)))
    # MSIS nodes (coarse) bracket the request with one node to spare; the fine table lies inside them
    step = grid.msis_dh_km
    m0 = int(np.floor(h_floor_km / step + 1e-9)) - 1
    m1 = int(np.ceil(h_top_km / step - 1e-9)) + 2
    key = (scen.key(), float(inclination_deg), grid, k, m0, m1)
    blk = _CACHE.get(key)
    if blk is None:
        n_e = int(round(BLOCK_DAYS / grid.epoch_step_days)) + 1
        b0 = EPOCH_ORIGIN + np.timedelta64(k * BLOCK_DAYS * 86400, "s")
        epochs = b0 + (np.arange(n_e) * grid.epoch_step_days * 86400).astype("timedelta64[s]")
        coarse = np.maximum(np.arange(m0, m1) * step, 1.0)
        rho, n, temp, f107, f107a, ap = orbit_mean(epochs, coarse, scen, inclination_deg, grid.samples)
        i0, i1 = int(np.ceil(coarse[0] / dh - 1e-9)), int(np.floor(coarse[-1] / dh + 1e-9)) + 1
        fine = np.arange(i0, i1) * dh
        def spline(y):
            return CubicSpline(coarse, y, axis=1)(fine)
        blk = AtmosphereBlock(float((b0 - EPOCH_ORIGIN).astype(float)), grid.epoch_step_days * 86400.0,
                              i0 * dh, dh, np.exp(spline(np.log(rho))),
                              np.exp(spline(np.log(np.maximum(n, 1e-30)))) * (n.min(axis=1, keepdims=True) > 0),
                              spline(temp), f107, f107a, ap)
        _CACHE[key] = blk
    j0 = max(0, int(np.floor((h_floor_km - blk.h0_km) / dh + 1e-9)) - 1)
    j1 = min(blk.rho.shape[1], int(np.ceil((h_top_km - blk.h0_km) / dh - 1e-9)) + 2)
    return blk.sliced(j0, j1).shifted(float((start - EPOCH_ORIGIN).astype(float)))
