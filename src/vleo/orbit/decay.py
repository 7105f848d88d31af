"""Decay of a circular orbit under orbit-averaged drag: da/dt = -sqrt(mu a) rho C_D A / m, integrated with
scipy's adaptive RK45 in blocks of BLOCK_DAYS (one vectorised, cached NRLMSISE-00 table per block) until the
re-entry event."""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from vleo.errors import VleoInputError
from vleo.orbit import msis
from vleo.orbit.drag import DragModel
from vleo.orbit.solar import SolarScenario, parse_date
from vleo.orbit.solar import scenario as make_scenario
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.constants import MU_EARTH, R_EARTH

OMEGA_EARTH = 7.292115e-5  # Earth's rotation rate, rad/s (IERS / WGS-84)
MAX_START_KM = 1000.0  # NRLMSISE-00's upper range as offered here
MIN_REENTRY_KM = 60.0
DAY_S = 86400.0
YEAR_S = 365.25 * DAY_S


# --- the equations (one home each) -------------------------------------------------------------------------
def circular_speed(a_m):
    """v = sqrt(mu / a)  # circular orbit speed (inertial)"""
    return np.sqrt(MU_EARTH / np.asarray(a_m, dtype=float))


def semi_major_axis_rate(a_m, rho_cda_kg_m, mass_kg):
    """da/dt = -sqrt(mu a) rho C_D A / m  # energy equation d/dt(-mu/2a) = -D v / m with D = rho v^2 C_D A / 2"""
    return -np.sqrt(MU_EARTH * a_m) * rho_cda_kg_m / mass_kg


def drag_power_per_mass(a_m, rho, cda_m2, mass_kg):
    """D v / m = rho v^3 C_D A / (2 m)  # drag power per unit mass, W/kg (inertial speed)"""
    v = circular_speed(a_m)
    return 0.5 * rho * v**3 * cda_m2 / mass_kg


def corotation_factor(a_m, inclination_deg):
    """(1 - omega_E a cos i / v)^2  # Vallado's wind factor: along-track speed of a co-rotating atmosphere"""
    return (1.0 - OMEGA_EARTH * np.asarray(a_m) * np.cos(np.radians(inclination_deg)) / circular_speed(a_m)) ** 2


# --- results -----------------------------------------------------------------------------------------------
@dataclass
class DecayResult:
    """Lifetime (s; inf when there is no re-entry within max_years) and the altitude-vs-time curve."""

    lifetime_s: float
    reentered: bool
    t_s: np.ndarray
    altitude_km: np.ndarray
    density_kg_m3: np.ndarray
    cda_m2: np.ndarray
    temperature_K: np.ndarray
    f107: np.ndarray
    f107a: np.ndarray
    ap: np.ndarray
    inputs: dict = field(default_factory=dict)
    n_blocks: int = 0
    n_rhs: int = 0
    wall_s: float = 0.0

    @property
    def lifetime_d(self) -> float:
        return self.lifetime_s / DAY_S

    def frame(self):
        """The curve as a pandas.DataFrame (SI units, time in days)."""
        import pandas as pd

        a = R_EARTH + self.altitude_km * 1e3
        mass = self.inputs.get("mass_kg", np.nan)
        return pd.DataFrame({
            "t_d": self.t_s / DAY_S, "altitude_km": self.altitude_km, "density_kg_m3": self.density_kg_m3,
            "temperature_K": self.temperature_K, "velocity_m_s": circular_speed(a), "cda_m2": self.cda_m2,
            "beta_kg_m2": mass / self.cda_m2, "f107": self.f107, "f107a": self.f107a, "ap": self.ap,
        })

    def summary(self) -> dict:
        return {"lifetime_d": self.lifetime_d if self.reentered else None, "lifetime_s": self.lifetime_s
                if self.reentered else None, "reentered": self.reentered, "inputs": self.inputs,
                "n_blocks": self.n_blocks, "n_rhs": self.n_rhs, "wall_s": self.wall_s}


# --- checks ------------------------------------------------------------------------------------------------
def _finite(name, v) -> float:
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise VleoInputError(f"{name} must be a number, got {v!r}") from None
    if not np.isfinite(v):
        raise VleoInputError(f"{name} must be finite, got {v!r}")
    return v


def check_inputs(mass_kg, start_km, reentry_km, inclination_deg=0.0, min_reentry_km=MIN_REENTRY_KM):
    mass_kg = _finite("mass (kg)", mass_kg)
    if mass_kg <= 0:
        raise VleoInputError(f"mass must be > 0 kg, got {mass_kg!r}")
    start_km, reentry_km = _finite("start altitude (km)", start_km), _finite("re-entry altitude (km)", reentry_km)
    if start_km > MAX_START_KM:
        raise VleoInputError(f"start altitude must be <= {MAX_START_KM:g} km, got {start_km!r}")
    if reentry_km < min_reentry_km:
        raise VleoInputError(f"re-entry altitude must be >= {min_reentry_km:g} km, got {reentry_km!r}")
    if start_km <= reentry_km:
        raise VleoInputError(f"start altitude {start_km!r} km must lie above the re-entry altitude {reentry_km!r} km")
    inclination_deg = _finite("inclination (deg)", inclination_deg)
    if not 0.0 <= inclination_deg <= 180.0:
        raise VleoInputError(f"inclination must be in [0, 180] deg, got {inclination_deg!r}")
    return mass_kg, start_km, reentry_km, inclination_deg


# --- the integrator ----------------------------------------------------------------------------------------
def _solve_segment(rate, t0, t1, a0, a_end, rtol, atol, curve_dt_s):
    """Integrate da/dt = rate(t, a) on [t0, t1] with a terminal event at a = a_end. Returns
    (t_event or None, a at the segment end, curve times, curve a, rhs calls)."""
    calls = [0]

    def rhs(t, y):
        calls[0] += 1
        return [rate(t, y[0])]

    def reentry(t, y):
        return y[0] - a_end

    reentry.terminal, reentry.direction = True, -1
    sol = solve_ivp(rhs, (t0, t1), [a0], method="RK45", rtol=rtol, atol=atol, events=reentry,
                    dense_output=True)
    if sol.status == -1:
        raise RuntimeError(f"decay integration failed: {sol.message}")
    hit = sol.t_events[0][0] if len(sol.t_events[0]) else None
    t_end = hit if hit is not None else sol.t[-1]
    k0 = int(np.floor(t0 / curve_dt_s)) + 1
    tc = np.arange(k0, int(np.ceil(t_end / curve_dt_s))) * curve_dt_s
    tc = np.union1d(tc, sol.t)  # the solver's own steps resolve the final plunge
    tc = np.concatenate([tc[(tc > t0) & (tc < t_end)], [t_end]])
    ac = sol.sol(tc)[0]
    if hit is not None:
        ac[-1] = a_end
    return hit, float(ac[-1]), tc, ac, calls[0]


def decay_density(rho_fn, cda_m2: float, mass_kg: float, start_km: float, reentry_km: float = 120.0,
                  max_years: float = 100.0, rtol: float = 1e-10, atol: float = 1e-4, curve_dt_days: float = 1.0):
    """Decay in a given density field rho_fn(h_m, t_s) (kg/m^3) at constant C_D A, inertial speed; for the
    analytic checks (an exponential atmosphere). Re-entry may be 0 km here. Returns DecayResult."""
    mass_kg, start_km, reentry_km, _ = check_inputs(mass_kg, start_km, reentry_km, 0.0, min_reentry_km=0.0)
    t_wall = time.perf_counter()
    a0, a_end = R_EARTH + start_km * 1e3, R_EARTH + reentry_km * 1e3
    def rate(t, a):
        return semi_major_axis_rate(a, rho_fn(a - R_EARTH, t) * cda_m2, mass_kg)
    hit, _, tc, ac, calls = _solve_segment(rate, 0.0, max_years * YEAR_S, a0, a_end, rtol, atol,
                                           curve_dt_days * DAY_S)
    tc, ac = np.concatenate([[0.0], tc]), np.concatenate([[a0], ac])
    h = ac - R_EARTH
    rho = np.array([rho_fn(x, t) for x, t in zip(h, tc)])
    nan = np.full(tc.shape, np.nan)
    return DecayResult(hit if hit is not None else np.inf, hit is not None, tc, h / 1e3, rho,
                       np.full(tc.shape, cda_m2), nan, nan, nan, nan,
                       {"mass_kg": mass_kg, "start_km": start_km, "reentry_km": reentry_km, "cda_m2": cda_m2},
                       1, calls, time.perf_counter() - t_wall)


class _CdaTable:
    """C_D A on coarse nodes (altitudes every dh_km from the floor to the start altitude, epochs every
    epoch_days from the start date), filled lazily; bilinear interpolation in (t, h)."""

    def __init__(self, model, start, scen, inclination_deg, h_floor_km, h_top_km, dh_km, epoch_days, corotating,
                 samples):
        self.model, self.start, self.scen, self.inc = model, start, scen, inclination_deg
        n = max(2, int(np.ceil((h_top_km - h_floor_km) / dh_km)) + 1)
        self.h = np.linspace(h_floor_km - 1.0, h_top_km + 1.0, n)
        self.dt = epoch_days * DAY_S
        self.corotating, self.samples = corotating, samples
        self.rows: dict[int, np.ndarray] = {}
        self.constant = not getattr(model, "varies", True)
        self.const_value = model.cda_m2(None) if self.constant else None

    def _row(self, j: int) -> np.ndarray:
        row = self.rows.get(j)
        if row is None:
            epoch = self.start + np.timedelta64(int(round(j * self.dt)), "s")
            _, n, temp, *_ = msis.orbit_mean_cached(epoch, self.h, self.scen, self.inc, self.samples)
            a = R_EARTH + self.h * 1e3
            v = circular_speed(a)
            if self.corotating:
                v = v * np.sqrt(corotation_factor(a, self.inc))
            atms = [Atmosphere(float(temp[0, i]), float(v[i]), dict(zip(msis.SPECIES, map(float, n[0, i]))),
                               float(self.h[i])) for i in range(len(self.h))]
            many = getattr(self.model, "cda_m2_many", None)
            row = np.asarray(many(atms), dtype=float) if many else np.array([self.model.cda_m2(a) for a in atms])
            if not np.all(np.isfinite(row)) or np.any(row <= 0):
                raise VleoInputError(f"drag model gave C_D A = {row.min()!r} m^2 on the way down (must be > 0)")
            self.rows[j] = row
        return row

    def __call__(self, t_s: np.ndarray, h_km: np.ndarray) -> np.ndarray:
        """C_D A at each (t, h) (broadcast)."""
        t_s, h_km = np.broadcast_arrays(np.asarray(t_s, float), np.asarray(h_km, float))
        if self.constant:
            return np.full(t_s.shape, self.const_value)
        x = t_s / self.dt
        j = np.floor(x).astype(int)
        f = x - j
        out = np.empty(t_s.shape)
        for jj in np.unique(j):
            m = j == jj
            lo = np.interp(h_km[m], self.h, self._row(int(jj)))
            hi = np.interp(h_km[m], self.h, self._row(int(jj) + 1))
            out[m] = (1 - f[m]) * lo + f[m] * hi
        return out


def _bilinear(table, t0, dt, h0, dh):
    ne, na = table.shape

    def f(t, h_km):
        x = (t - t0) / dt
        e = min(max(int(x), 0), ne - 2)
        fx = x - e
        y = min(max((h_km - h0) / dh, 0.0), na - 1.0)  # no extrapolation (trial steps may overshoot)
        i = min(int(y), na - 2)
        fy = y - i
        return ((1 - fx) * ((1 - fy) * table[e, i] + fy * table[e, i + 1])
                + fx * ((1 - fy) * table[e + 1, i] + fy * table[e + 1, i + 1]))

    return f


def _bilinear_vec(table, t0, dt, h0, dh, t, h_km):
    ne, na = table.shape
    x = (np.asarray(t) - t0) / dt
    e = np.clip(np.floor(x).astype(int), 0, ne - 2)
    fx = x - e
    y = (np.asarray(h_km) - h0) / dh
    i = np.clip(np.floor(y).astype(int), 0, na - 2)
    fy = y - i
    return ((1 - fx) * ((1 - fy) * table[e, i] + fy * table[e, i + 1])
            + fx * ((1 - fy) * table[e + 1, i] + fy * table[e + 1, i + 1]))


def decay(drag: DragModel, mass_kg: float, start_km: float = 350.0, scenario="moderate",
          start_date="2025-01-01", reentry_km: float = 120.0, inclination_deg: float = 0.0,
          corotating: bool = False, max_years: float = 30.0, grid: msis.MsisGrid = msis.DEFAULT_GRID,
          cda_dh_km: float = 20.0, cda_epoch_days: float = 30.0,
          rtol: float = 1e-8, atol: float = 1e-2, curve_dt_days: float = 1.0) -> DecayResult:
    """Lifetime of a circular orbit from start_km to reentry_km in NRLMSISE-00 under a solar scenario
    (`low`, `moderate`, `high`, `cycle`, or {f107, f107a, ap}), orbit-averaged for the inclination.

    drag: any DragModel (`cda_m2(atm)`), tabulated every cda_dh_km x cda_epoch_days on orbit-mean free streams.
    corotating=False: the paper's inertial speed v = sqrt(mu/a); True: along-track co-rotation (Vallado).
    """
    if not callable(getattr(drag, "cda_m2", None)):
        raise VleoInputError(f"drag model must have a cda_m2(atm) method, got {type(drag).__name__}")
    mass_kg, start_km, reentry_km, inclination_deg = check_inputs(mass_kg, start_km, reentry_km, inclination_deg)
    for name, v in (("max_years", max_years), ("cda_dh_km", cda_dh_km),
                    ("cda_epoch_days", cda_epoch_days), ("curve_dt_days", curve_dt_days)):
        if _finite(name, v) <= 0:
            raise VleoInputError(f"{name} must be > 0, got {v!r}")
    scen: SolarScenario = make_scenario(scenario)
    start = parse_date(start_date)
    scen.check_epochs(start, start)
    t_wall = time.perf_counter()
    a0, a_end = R_EARTH + start_km * 1e3, R_EARTH + reentry_km * 1e3
    cda = _CdaTable(drag, start, scen, inclination_deg, reentry_km, start_km, cda_dh_km, cda_epoch_days,
                    corotating, grid.samples)
    t_max = max_years * YEAR_S
    t, a = 0.0, a0
    pieces = [(np.array([0.0]), np.array([a0]), None)]
    n_blocks = n_rhs = 0
    hit = None
    while hit is None and t < t_max:
        # the block holding t (+1 s so that a block boundary starts the next block)
        scen.check_epochs(start + np.timedelta64(int(t), "s"), start + np.timedelta64(int(t), "s"))
        # every block of the flight spans [re-entry, start]: the same block whatever flew before (msis.block)
        blk = msis.block(start, t + 1.0, start_km, reentry_km, scen, inclination_deg, grid)
        t_nodes = blk.t0_s + blk.dt_s * np.arange(blk.rho.shape[0])
        h_nodes = blk.h0_km + blk.dh_km * np.arange(blk.rho.shape[1])
        a_nodes = R_EARTH + h_nodes * 1e3
        k = blk.rho * cda(t_nodes[:, None], np.clip(h_nodes[None, :], cda.h[0], cda.h[-1]))
        if corotating:
            k = k * corotation_factor(a_nodes, inclination_deg)[None, :]
        lnk = _bilinear(np.log(k), blk.t0_s, blk.dt_s, blk.h0_km, blk.dh_km)
        def rate(tt, aa, lnk=lnk):
            return semi_major_axis_rate(aa, np.exp(lnk(tt, (aa - R_EARTH) * 1e-3)), mass_kg)
        t1 = min(blk.t1_s, t_max)
        hit, a, tc, ac, calls = _solve_segment(rate, t, t1, a, a_end, rtol, atol, curve_dt_days * DAY_S)
        pieces.append((tc, ac, blk))
        n_blocks += 1
        n_rhs += calls
        t = tc[-1]
    scen.check_epochs(start, start + np.timedelta64(int(np.ceil(t)), "s"))  # the whole decay in the model
    # curve columns, block by block
    cols = {k: [] for k in ("t", "h", "rho", "T", "f107", "f107a", "ap")}
    first_blk = pieces[1][2]
    for tc, ac, blk in pieces:
        blk = blk or first_blk
        h = (ac - R_EARTH) / 1e3
        args = (blk.t0_s, blk.dt_s, blk.h0_km, blk.dh_km, tc, h)
        cols["t"].append(tc)
        cols["h"].append(h)
        cols["rho"].append(np.exp(_bilinear_vec(np.log(blk.rho), *args)))
        cols["T"].append(_bilinear_vec(blk.temperature, *args))
        te = blk.t0_s + blk.dt_s * np.arange(len(blk.f107))
        for name in ("f107", "f107a", "ap"):
            cols[name].append(np.interp(tc, te, getattr(blk, name)))
    c = {k: np.concatenate(v) for k, v in cols.items()}
    cda_curve = cda(c["t"], np.clip(c["h"], cda.h[0], cda.h[-1]))
    inputs = dict(mass_kg=mass_kg, start_km=start_km, reentry_km=reentry_km, inclination_deg=inclination_deg,
                  scenario=scen.name, f107=scen.f107, f107a=scen.f107a, ap=scen.ap,
                  start_date=str(np.datetime_as_string(start, "s")), corotating=bool(corotating),
                  max_years=max_years, grid=asdict(grid), cda_dh_km=cda_dh_km,
                  cda_epoch_days=cda_epoch_days, rtol=rtol, atol=atol, atmosphere="NRLMSISE-00 (pymsis version 0)")
    return DecayResult(hit if hit is not None else np.inf, hit is not None, c["t"], c["h"], c["rho"], cda_curve,
                       c["T"], c["f107"], c["f107a"], c["ap"], inputs, n_blocks, n_rhs,
                       time.perf_counter() - t_wall)
