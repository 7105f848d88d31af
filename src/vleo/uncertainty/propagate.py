"""Sampled lifetimes through the noise-free panel model and the decay, each sample a few array look-ups.

The decay obeys da/dt = -sqrt(mu a) rho C_D A / m (`vleo.orbit.decay`). With the inputs of `inputs`:

* density scale s, mass m and an accommodation factor f = C_D(alpha_T, g) / C_D(nominal) enter only as the
  ballistic factor m / (s f): in an atmosphere frozen in time the lifetime is exactly
  T = m / (s f) * G(h0),  G(h0) = int_{h_reentry}^{h0} da / (sqrt(mu a) rho C_D A),
  so one cumulative integral per design and solar level serves every sample (no new table);
* start altitude h0 reads G at another altitude (no new table);
* F10.7 (and Ap with it) changes the atmosphere: a new orbit-mean NRLMSISE-00 profile, and the panel C_D A
  along it, per solar level. Those are tabulated at `n_f107` levels and ln G is interpolated between
  them by cubic Lagrange polynomials (the one input that needs new tables; its interpolation error is
  measured in tests/uncertainty/test_propagate.py);
* alpha_T and g change the panel model: C_D at the study free stream is exactly linear in g (the Maxwell wall
  is diffuse with probability g, else specular), and the diffuse part is smooth in alpha_T, tabulated at
  Chebyshev nodes (wall tables at one free stream, ~10 ms each). The factor f is applied at every altitude:
  the altitude shape of C_D A is the nominal surface's (an approximation, docs/uncertainty.md);
* the attitude error theta (pitch) changes the incidences: f_att(theta) = C_D A(theta) / C_D A(0) of the same
  panel model at the nominal surface and the study free stream, evaluated exactly at Chebyshev nodes of
  [0, theta_max] and interpolated. It multiplies f (m / (s f f_att)) at every altitude, the same approximation
  as alpha_T's, and neglects the cross-effect of attitude and accommodation.

The frozen profile is the orbit mean at the start epoch. The time-resolved decay (season, cycle) differs from it
by a factor, so each design's model is anchored to its own decay lifetime at the nominal inputs
(`anchor = decay / frozen` there; `decay_lifetimes.csv`, moderate activity): at the nominal point the model
returns the decay study's lifetime exactly, and the inputs move it by the frozen model's response."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vleo.uncertainty.inputs import ap_of_f107

DH_MSIS_KM = 2.0  # orbit-mean MSIS every 2 km (the decay's own fine grid, vleo.orbit.msis.MsisGrid.dh_km)
DH_FINE_KM = 0.25  # the cumulative integral's grid (ln rho C_D A linear in between)
_TABLES: dict = {}  # (species, alpha_t, g, T_w, T, V) -> single-species wall table at the study free stream


def _species_table(species, alpha_t, g, t_w, atm):
    from vleo.orbit.aero_drag import NODE_TABLE
    from vleo.physics.atmosphere import Atmosphere
    from vleo.walls import Surface
    from vleo.walls.maxwell_table import wall_table

    key = (species, float(alpha_t), float(g), float(t_w), float(atm.temperature_K), float(atm.velocity_m_s))
    if key not in _TABLES:
        _TABLES[key] = wall_table(Atmosphere(atm.temperature_K, atm.velocity_m_s, {species: 1.0}),
                                  Surface(float(alpha_t), float(g), float(t_w)), **NODE_TABLE)
    return _TABLES[key]


def _cheb(n: int, lo: float, hi: float) -> np.ndarray:
    return lo + 0.5 * (hi - lo) * (1.0 - np.cos(np.pi * np.arange(n) / (n - 1)))


@dataclass
class AccommodationFactor:
    """f(alpha_T, g) = C_D(alpha_T, g) / C_D(nominal) of one body's panel model at the study free stream `atm`:
    C_D = (1 - g) C_specular + g C_diffuse(alpha_T), C_diffuse at `n_alpha` Chebyshev nodes of alpha_range."""

    panel: object  # vleo.orbit.aero_drag.AeroPanel (its incidence classes)
    atm: object
    nominal: tuple
    alpha_range: tuple
    wall_temperature_K: float = 300.0
    n_alpha: int = 7
    _interp: object = field(default=None, init=False, repr=False)

    def _cd(self, alpha_t, g_diffuse: float) -> float:
        dens = dict(zip(self.atm.species, self.atm.number_densities, strict=True))
        drag = sum(dens[s] * self.panel.drag_N(_species_table(s, alpha_t, g_diffuse, self.wall_temperature_K,
                                                              self.atm)) for s in self.atm.species)
        return drag / self.atm.dynamic_pressure_Pa

    def __post_init__(self):
        from scipy.interpolate import BarycentricInterpolator

        lo, hi = map(float, self.alpha_range)
        self.c_spec = self._cd(0.5, 0.0)  # specular: alpha_T plays no part
        if hi > lo:
            nodes = _cheb(self.n_alpha, lo, hi)
            self._interp = BarycentricInterpolator(nodes, [self._cd(a, 1.0) for a in nodes])
        else:
            c = self._cd(lo, 1.0)
            self._interp = lambda a: np.full(np.shape(a), c)
        self.c_nominal = float(self.cd(*self.nominal))

    def cd(self, alpha_t, g):
        """Panel C_D A (m^2) at the study free stream."""
        return (1.0 - np.asarray(g)) * self.c_spec + np.asarray(g) * self._interp(np.asarray(alpha_t, float))

    def __call__(self, alpha_t, g):
        return self.cd(alpha_t, g) / self.c_nominal


def _pitched(theta_deg: float):
    t = np.radians(float(theta_deg))
    return np.array([np.cos(t), 0.0, np.sin(t)])  # flow direction in the body frame, tilted in x-z (pitch)


def pitched_panel(aero_mesh, theta_deg: float, shading_samples: int = 1):
    """The panel model (`AeroPanel.from_state`, no wall yet) of `aero_mesh` (vleo.aero.loads.AeroMesh) with the
    flow tilted by theta_deg in the body's x-z plane: the incidence classes of AeroPanel at that flow direction,
    first-hit shading on a non-convex mesh as AeroPanel's."""
    from vleo.aero.shading import lit_panels
    from vleo.orbit.aero_drag import AeroPanel

    u = _pitched(theta_deg)
    gamma = -(aero_mesh.normals @ u)
    lit = np.ones(len(aero_mesh.areas))
    if not aero_mesh.convex:
        front = np.nonzero(gamma > 0.0)[0]
        frac, _ = lit_panels(aero_mesh.samples(int(shading_samples)), u, front, aero_mesh.intersector)
        lit[front] = frac
    _, first, inverse = np.unique(np.round(gamma, 12), return_index=True, return_inverse=True)
    state = {"gamma": gamma[first], "area": np.bincount(inverse.ravel(), aero_mesh.areas * lit),
             "convex": np.array(bool(aero_mesh.convex))}
    return AeroPanel.from_state(state, None)


@dataclass
class AttitudeFactor:
    """f_att(theta) = C_D A(theta) / C_D A(0) of one body's panel model at surface (alpha_t, g) and the study
    free stream `atm`, theta the pitch error (deg): exact at `n_nodes` Chebyshev nodes of [0, theta_max_deg],
    a barycentric interpolant between them (f_att(0) = 1 exactly: 0 is a node)."""

    aero_mesh: object  # vleo.aero.loads.AeroMesh
    atm: object
    surface: tuple  # (alpha_t, g)
    theta_max_deg: float
    wall_temperature_K: float = 300.0
    n_nodes: int = 7
    shading_samples: int = 1
    _interp: object = field(default=None, init=False, repr=False)

    def cda(self, theta_deg: float) -> float:
        """Panel C_D A (m^2) at pitch theta_deg, evaluated directly (no interpolation)."""
        panel = pitched_panel(self.aero_mesh, theta_deg, self.shading_samples)
        a, g = self.surface
        dens = dict(zip(self.atm.species, self.atm.number_densities, strict=True))
        drag = sum(dens[s] * panel.drag_N(_species_table(s, a, g, self.wall_temperature_K, self.atm))
                   for s in self.atm.species)
        return drag / self.atm.dynamic_pressure_Pa

    def __post_init__(self):
        from scipy.interpolate import BarycentricInterpolator

        self.c_aligned = self.cda(0.0)
        hi = float(self.theta_max_deg)
        if hi > 0.0:
            nodes = _cheb(self.n_nodes, 0.0, hi)
            vals = [1.0] + [self.cda(t) / self.c_aligned for t in nodes[1:]]
            self._interp = BarycentricInterpolator(nodes, vals)
        else:
            self._interp = lambda t: np.ones(np.shape(t))

    def __call__(self, theta_deg):
        theta = np.asarray(theta_deg, float)
        out = np.asarray(self._interp(theta), float)
        return np.where(theta == 0.0, 1.0, out)


def frozen_profile(model, f107: float, start_date: str, inclination_deg: float, reentry_km: float,
                   top_km: float) -> tuple[np.ndarray, np.ndarray]:
    """(altitudes km, G s/kg): the cumulative integral of da / (sqrt(mu a) rho C_D A) from re-entry up, in the
    orbit-mean NRLMSISE-00 at the start epoch at constant F10.7 = F10.7a = f107 and Ap(f107), C_D A of `model`
    (any drag model with cda_m2_many, e.g. the DSMC-scaled panel model) on each free stream there."""
    from scipy.integrate import cumulative_trapezoid

    from vleo.orbit import msis
    from vleo.orbit.decay import circular_speed
    from vleo.orbit.solar import parse_date
    from vleo.orbit.solar import scenario as make_scenario
    from vleo.physics.atmosphere import Atmosphere
    from vleo.physics.constants import MU_EARTH, R_EARTH

    scen = make_scenario({"f107": float(f107), "f107a": float(f107), "ap": float(ap_of_f107(f107))})
    h = np.arange(np.floor(reentry_km), np.ceil(top_km) + DH_MSIS_KM, DH_MSIS_KM)
    rho, n, temp, *_ = msis.orbit_mean_cached(parse_date(start_date), h, scen, inclination_deg)
    v = circular_speed(R_EARTH + h * 1e3)
    atms = [Atmosphere(float(temp[0, i]), float(v[i]), dict(zip(msis.SPECIES, map(float, n[0, i]))), float(h[i]))
            for i in range(len(h))]
    many = getattr(model, "cda_m2_many", None)
    cda = np.asarray(many(atms) if many else [model.cda_m2(a) for a in atms], float)
    ln_k = np.log(rho[0] * cda)
    hf = np.arange(float(reentry_km), float(top_km) + DH_FINE_KM, DH_FINE_KM)
    a = R_EARTH + hf * 1e3
    integrand = 1e3 / (np.sqrt(MU_EARTH * a) * np.exp(np.interp(hf, h, ln_k)))  # per km of altitude
    return hf, cumulative_trapezoid(integrand, hf, initial=0.0)


@dataclass
class LifetimeModel:
    """One design's lifetime as a function of the inputs (module docstring). `profiles`: [(f107, altitudes,
    G)] in ascending f107; `factor`: AccommodationFactor; `anchor`: decay / frozen at the nominal inputs;
    `attitude`: AttitudeFactor (None: the aligned body's drag whatever the sampled attitude)."""

    profiles: list
    factor: object
    horizon_d: float
    anchor: float = 1.0
    attitude: object = None

    def _g(self, f107, h0):
        """G at each sample's (f107, h0): linear in altitude on the fine grid, and ln G a cubic Lagrange
        polynomial through the four nearest F10.7 levels (linear with three, constant with one)."""
        f_nodes = np.array([p[0] for p in self.profiles])
        ln_g = np.array([np.log(np.interp(h0, p[1], p[2])) for p in self.profiles])  # (n_f, n)
        n_f = len(f_nodes)
        if n_f == 1:
            return np.exp(ln_g[0])
        x = np.clip(np.asarray(f107, float), f_nodes[0], f_nodes[-1])
        k = min(n_f, 4)
        j = np.clip(np.searchsorted(f_nodes, x) - k // 2, 0, n_f - k)  # first of the k nodes around x
        cols = np.arange(ln_g.shape[1])
        out = np.zeros(ln_g.shape[1])
        for a in range(k):
            w = np.ones_like(x)
            for b in range(k):
                if b != a:
                    w *= (x - f_nodes[j + b]) / (f_nodes[j + a] - f_nodes[j + b])
            out += w * ln_g[j + a, cols]
        return np.exp(out)

    def frozen_d(self, v: dict) -> np.ndarray:
        """Lifetime (days) of the frozen model, without the anchor or the horizon."""
        h0 = np.atleast_1d(np.asarray(v["start_km"], float))
        f = self.factor(v["alpha_t"], v["g"])
        if self.attitude is not None and "attitude_deg" in v:
            f = f * self.attitude(v["attitude_deg"])
        beta = np.asarray(v["mass"]) / (np.asarray(v["density_scale"]) * f)
        return beta * self._g(v["f107"], h0) / 86400.0

    def lifetime_d(self, v: dict) -> tuple[np.ndarray, np.ndarray]:
        """(lifetime in days, capped at the horizon; censored flags) at input values v (`Inputs.values`)."""
        t = self.anchor * self.frozen_d(v)
        cens = t >= self.horizon_d
        return np.where(cens, self.horizon_d, t), cens


def build_model(model, inputs, atm, alpha_t: float, g: float, start_km: float, start_date: str,
                inclination_deg: float, reentry_km: float, horizon_d: float, n_f107: int = 9, n_alpha: int = 7,
                wall_temperature_K: float = 300.0, mesh=None, attitude_max_deg: float = 0.0) -> LifetimeModel:
    """The LifetimeModel of one aligned body: `model` its DSMC-scaled panel drag (`Scaled(AeroPanel, factor)`,
    vleo.study.decay_lifetimes.decay_models), `inputs` a vleo.uncertainty.inputs.Inputs, `atm` the study free
    stream (where the accommodation and attitude factors are taken). With the attitude input active, the
    attitude factor covers [0, attitude_max_deg] (the samples' largest theta) on the panel model's mesh, or on
    `mesh` (a trimesh or a mesh file) when the panel was rebuilt from its stored state without one."""
    panel = getattr(model, "base", model)
    if not callable(getattr(panel, "drag_N", None)):
        from vleo.errors import VleoInputError

        raise VleoInputError(f"the uncertainty propagation needs the exact panel model (lifetime.decay.panel: aero), "
                             f"got a {type(panel).__name__} drag model")
    lo, hi = inputs.f107_range()
    f_nodes = np.linspace(lo, hi, max(int(n_f107), 2)) if hi > lo else np.array([lo])
    top = start_km + float(inputs.spec["start_km"]["half_width_km"]) + DH_MSIS_KM
    profiles = [(float(f), *frozen_profile(model, f, start_date, inclination_deg, reentry_km, top)) for f in f_nodes]
    fac = AccommodationFactor(panel, atm, (float(alpha_t), float(g)), inputs.surface_range("alpha_t", alpha_t),
                              wall_temperature_K, n_alpha)
    att = None
    if "attitude_deg" in inputs.names and attitude_max_deg > 0.0:
        att = AttitudeFactor(_aero_mesh(panel, mesh), atm, (float(alpha_t), float(g)), float(attitude_max_deg),
                             wall_temperature_K, shading_samples=int(getattr(panel, "shading_samples", 1)))
    return LifetimeModel(profiles, fac, float(horizon_d), attitude=att)


def _aero_mesh(panel, mesh):
    from vleo.aero.loads import AeroMesh

    if getattr(panel, "aero_mesh", None) is not None:
        return panel.aero_mesh
    if mesh is None:
        from vleo.errors import VleoInputError

        raise VleoInputError("uncertainty.inputs.attitude_deg: the attitude factor needs the body's mesh, "
                             "and the panel model was rebuilt without one")
    if not hasattr(mesh, "faces"):
        from vleo.geometry.mesh_io import load_mesh

        mesh = load_mesh(mesh)
    return AeroMesh.from_mesh(mesh)


def nominal_values(alpha_t, g, mass_kg, start_km, f107: float = 140.0) -> dict:
    """The nominal inputs (moderate activity, unit density scale) as one sample."""
    return {"alpha_t": np.array([alpha_t]), "g": np.array([g]), "f107": np.array([f107]),
            "density_scale": np.array([1.0]), "mass": np.array([mass_kg]), "start_km": np.array([start_km]),
            "attitude_deg": np.array([0.0])}
