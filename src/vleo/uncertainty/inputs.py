"""The uncertain inputs of a lifetime and their distributions, from config `uncertainty.inputs`.

Every input is a map of a unit-cube coordinate u in (0, 1) to a value (`Inputs.values`), so one sample of the
unit cube gives every design the same environment and the same offsets (common random numbers: the ranking
compares designs, not draws). Default ranges and where they come from:

* accommodation alpha_T, g: uniform within +-0.05 of the design's surface (cut to [0, 1]). In-orbit fits of
  the energy accommodation at 150-300 km scatter by a few hundredths about 0.9-1.0 (Moe & Moe 2005, Planet.
  Space Sci. 53, 793; Pilinski, Argrow & Palo 2013, J. Spacecr. Rockets 50, 556).
* F10.7: uniform 65-250 sfu, the ISO 14222 / ECSS-E-ST-10-04C low-to-high range of `vleo.orbit.solar`; F10.7a
  = F10.7, and Ap follows F10.7 piecewise linearly through the standard's three levels (0, 15, 45).
* atmosphere density scale: lognormal, median 1, sigma_ln 0.15. Empirical models such as NRLMSISE-00 err by
  ~15 % (1 sigma) in mass density at 200-400 km (Vallado & Finkleman 2014, Acta Astronaut. 95, 141; Emmert
  2015, Adv. Space Res. 56, 773; Bruinsma et al. 2017 DTM-2013 vs NRLMSISE-00 comparisons).
* mass: normal, 2 % (1 sigma) of the study's mass (a bus's mass budget late in design).
* start altitude: uniform +-5 km about the study's start altitude (injection dispersion).
* attitude error: the pointing error's magnitude theta half-normal with sigma 2 deg, a typical small-satellite
  pointing budget (no cited source: set `attitude_deg.sigma_deg` to the mission's), cut at 15 deg (beyond it
  the attitude control has failed, not erred). Pitch only: the flow is tilted in the body's x-z plane; for the
  study's bodies of revolution about the flow axis the error's azimuth does not matter."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vleo.errors import VleoInputError

INPUT_NAMES = ("alpha_t", "g", "f107", "density_scale", "mass", "start_km", "attitude_deg")
DEFAULT_INPUTS = {
    "alpha_t": {"half_width": 0.05},
    "g": {"half_width": 0.05},
    "f107": {"low": 65.0, "high": 250.0},
    "density_scale": {"sigma_ln": 0.15},
    "mass": {"rel_sigma": 0.02},
    "start_km": {"half_width_km": 5.0},
    "attitude_deg": {"sigma_deg": 2.0},
}
ATTITUDE_CAP_DEG = 15.0  # sampled pointing errors are cut here (module docstring)
# ISO 14222 levels (vleo.orbit.solar.CONSTANT_SCENARIOS): Ap as a function of F10.7 between them
_ISO_F107 = (65.0, 140.0, 250.0)
_ISO_AP = (0.0, 15.0, 45.0)


def ap_of_f107(f107):
    """Ap tied to F10.7 through the ISO 14222 low, moderate and high levels (linear between, held outside)."""
    return np.interp(f107, _ISO_F107, _ISO_AP)


def _number(where: str, v, lo: float = 0.0) -> float:
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise VleoInputError(f"{where} must be a number, got {v!r}") from None
    if not np.isfinite(v) or v < lo:
        raise VleoInputError(f"{where} must be a finite number >= {lo:g}, got {v!r}")
    return v


@dataclass(frozen=True)
class Inputs:
    """The distributions (config form, `DEFAULT_INPUTS` filled in) and the active inputs: those with a
    non-zero spread, in `INPUT_NAMES` order (the Sobol analysis' variables)."""

    spec: dict

    @property
    def names(self) -> tuple:
        s = self.spec
        spread = {"alpha_t": s["alpha_t"]["half_width"], "g": s["g"]["half_width"],
                  "f107": s["f107"]["high"] - s["f107"]["low"], "density_scale": s["density_scale"]["sigma_ln"],
                  "mass": s["mass"]["rel_sigma"], "start_km": s["start_km"]["half_width_km"],
                  "attitude_deg": s["attitude_deg"]["sigma_deg"]}
        return tuple(n for n in INPUT_NAMES if spread[n] > 0)

    def f107_range(self) -> tuple[float, float]:
        return float(self.spec["f107"]["low"]), float(self.spec["f107"]["high"])

    def attitude_deg(self, u: np.ndarray) -> np.ndarray:
        """Pointing error theta (deg) at unit-cube points u: half-normal sigma |z|, cut at ATTITUDE_CAP_DEG;
        0 when the input is inactive."""
        from scipy.stats import norm

        u = np.atleast_2d(np.asarray(u, float))
        if "attitude_deg" not in self.names:
            return np.zeros(len(u))
        col = u[:, self.names.index("attitude_deg")]
        theta = float(self.spec["attitude_deg"]["sigma_deg"]) * norm.ppf(0.5 * (1.0 + col))
        return np.minimum(theta, ATTITUDE_CAP_DEG)

    def surface_range(self, name: str, nominal: float) -> tuple[float, float]:
        hw = float(self.spec[name]["half_width"])
        return max(0.0, nominal - hw), min(1.0, nominal + hw)

    def values(self, u: np.ndarray, alpha_t: float, g: float, mass_kg: float, start_km: float) -> dict:
        """{input: values} at unit-cube points u (n, len(names)) for a design at surface (alpha_t, g), mass and
        start altitude; an inactive input is held at its nominal value."""
        from scipy.stats import norm

        u = np.atleast_2d(np.asarray(u, float))
        if u.shape[1] != len(self.names):
            raise ValueError(f"unit-cube points have {u.shape[1]} columns, the inputs are {self.names}")
        col = {n: u[:, i] for i, n in enumerate(self.names)}
        n = len(u)
        s = self.spec

        def uniform(name, lo, hi, nominal):
            return lo + col[name] * (hi - lo) if name in col else np.full(n, nominal)

        out = {"alpha_t": uniform("alpha_t", *self.surface_range("alpha_t", alpha_t), alpha_t),
               "g": uniform("g", *self.surface_range("g", g), g),
               "f107": uniform("f107", *self.f107_range(), 140.0)}
        z = {k: norm.ppf(col[k]) if k in col else np.zeros(n) for k in ("density_scale", "mass")}
        out["density_scale"] = np.exp(float(s["density_scale"]["sigma_ln"]) * z["density_scale"])
        out["mass"] = mass_kg * (1.0 + float(s["mass"]["rel_sigma"]) * z["mass"])
        hw = float(s["start_km"]["half_width_km"])
        out["start_km"] = uniform("start_km", start_km - hw, start_km + hw, start_km)
        out["attitude_deg"] = self.attitude_deg(u)
        if np.any(out["mass"] <= 0):
            raise VleoInputError(f"uncertainty.inputs.mass.rel_sigma = {s['mass']['rel_sigma']!r} gives masses <= 0")
        return out


def from_config(cfg: dict | None) -> Inputs:
    """Inputs of config `uncertainty.inputs` (missing keys: `DEFAULT_INPUTS`); one clear error per bad value."""
    cfg = cfg or {}
    unknown = sorted(set(cfg) - set(DEFAULT_INPUTS))
    if unknown:
        raise VleoInputError(f"uncertainty.inputs: unknown input {unknown[0]!r} (known: {', '.join(INPUT_NAMES)})")
    spec = {}
    for name, default in DEFAULT_INPUTS.items():
        given = dict(cfg.get(name) or {})
        bad = sorted(set(given) - set(default))
        if bad:
            raise VleoInputError(f"uncertainty.inputs.{name}: unknown key {bad[0]!r} (known: {', '.join(default)})")
        spec[name] = {k: _number(f"uncertainty.inputs.{name}.{k}", given.get(k, v)) for k, v in default.items()}
    lo, hi = spec["f107"]["low"], spec["f107"]["high"]
    if hi < lo or lo < 60.0 or hi > 400.0:
        raise VleoInputError(f"uncertainty.inputs.f107: need 60 <= low <= high <= 400 sfu, got low {lo!r}, high {hi!r}")
    if spec["mass"]["rel_sigma"] >= 0.2:
        raise VleoInputError(f"uncertainty.inputs.mass.rel_sigma must be < 0.2, got {spec['mass']['rel_sigma']!r}")
    if spec["attitude_deg"]["sigma_deg"] > 10.0:
        raise VleoInputError(f"uncertainty.inputs.attitude_deg.sigma_deg must be <= 10 (deg), "
                             f"got {spec['attitude_deg']['sigma_deg']!r}")
    return Inputs(spec)
