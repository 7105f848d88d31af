"""Constant-volume 2D profile optimisation (paper Sec. 4.1, Appendix C), with scipy's SLSQP.

Unknowns: the nose height f_0 and the slope decrements d_1 .. d_n >= 0 of the n front sections,
    m_n = d_n,  m_i = m_{i+1} + d_i,  f_j = f_0 + dx (m_1 + ... + m_j).
With f_0 >= 0 and every d_i >= 0 (simple bounds, which SLSQP never leaves) the paper's linear
inequalities hold by construction: no shaded section (m_i >= 0) and convexity (m_i >= m_{i+1}); the
maximum is the last front node f_n, which is therefore the radius of shapes (b), (c) and sets A_ref.
Remaining constraints: the volume equality (nonlinear, tail included), f_end = f_n - tan(8 deg) L_tail
>= min_end_height and, optionally, f_n <= max_radius. The start is the reference outline: a flat front
at the height that holds the volume (a linear ramp where the tail forces a higher end).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import brentq, minimize

from vleo import paper
from vleo.design.choices import GAS_MODELS, OBJECTIVES
from vleo.design.layout import ProfileLayout, characteristic_points
from vleo.design.profile_drag import DragModel, GasFlow
from vleo.design.profile_io import write_profile_csv
from vleo.design.volume import SHAPES, projected_area, volume_cut, volume_revolved, volume_square
from vleo.errors import VleoInputError
from vleo.io import atomic_path, write_json
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface

VOLUME_RTOL = 1e-6                 # acceptance: volume equality, relative
CONSTRAINT_ATOL = 1e-9             # acceptance: convexity / non-shading, absolute on f differences
OBJECTIVE_SCALE = 1.0


# --- volume of a front profile (tail included), gradient with respect to the front nodes -------------
def front_volume(shape: str, layout: ProfileLayout, f_front):
    """Volume of the 3D shape and dV/df_front; the tail end node follows f_n, r = f_n for (b), (c)."""
    x, f = layout.full_nodes(f_front)
    n1 = len(f_front)
    if shape == "a":
        V, g = volume_revolved(x, f)
        g_r = 0.0
    elif shape == "b":
        V, g, g_r = volume_square(x, f, f[n1 - 1])
    elif shape == "c":
        V, g, g_r = volume_cut(x, f, f[n1 - 1])
    else:
        raise VleoInputError(f"unknown shape {shape!r} (use a, b or c)")
    gf = g[:n1].copy()
    gf[-1] += g[n1:].sum() + g_r
    return V, gf


def reference_radius(shape: str, volume_m3: float, length_m: float) -> float:
    """Radius (half-height) of the reference cylinder profile of that shape's volume:
    (a), (c) pi r^2 L = V; (b) 4 r^2 L = V."""
    return float(np.sqrt(volume_m3 / ((4.0 if shape == "b" else np.pi) * length_m)))


# --- the parametrisation ----------------------------------------------------------------------------------
def _z_to_f(z, dx):
    m = np.cumsum(z[:0:-1])[::-1]                        # m_i = d_i + ... + d_n
    return z[0] + dx * np.concatenate(([0.0], np.cumsum(m)))


def _grad_f_to_z(gf, dx):
    gm = dx * np.cumsum(gf[:0:-1])[::-1]                 # dF/dm_i = dx sum_{j >= i} dF/df_j
    return np.concatenate(([gf.sum()], np.cumsum(gm)))   # dF/dd_k = sum_{i <= k} dF/dm_i


def _f_to_z(f, dx):
    m = np.diff(f) / dx
    return np.concatenate(([f[0]], m - np.append(m[1:], 0.0)))


# --- result ---------------------------------------------------------------------------------------------
@dataclass
class ProfileResult:
    """An optimised profile: all nodes (nose to tail end) and its metadata (see `metadata`)."""

    x: np.ndarray
    f: np.ndarray
    metadata: dict = field(default_factory=dict)

    def write(self, csv_path) -> dict:
        """Profile CSV and JSON sidecar (same stem), each written atomically; {"csv": path, "json": path}. Its
        figure is vleo.plots.profile.plot_profile's."""
        csv_path = Path(csv_path)
        paths = {"csv": csv_path, "json": csv_path.with_suffix(".json")}
        with atomic_path(paths["csv"]) as tmp:
            write_profile_csv(tmp, self.x, self.f)
        write_json(paths["json"], self.metadata)
        return paths


def _as_surface(surface) -> Surface:
    if isinstance(surface, Surface):
        return surface
    if np.isscalar(surface):
        return Surface(float(surface), float(surface))
    a, g = surface
    return Surface(float(a), float(g))


def optimise_profile(shape: str, tail_pct: float, surface, atm: Atmosphere | None = None,
                     n_sections: int = 40, volume_m3: float = paper.VOLUME_M3, length_m: float = paper.LENGTH_M,
                     max_radius_m: float | None = None, objective: str = "paper",
                     gas_model: str = "mixture", tail_angle_deg: float = paper.TAIL_ANGLE_DEG,
                     min_end_height_m: float = 1e-3, molar_mass_kg_mol: float = paper.MOLAR_MASS_KG_MOL,
                     ftol: float = 1e-12, maxiter: int = 500, f_start=None) -> ProfileResult:
    """Minimum-drag profile of fixed length and 3D-shape volume (paper Sec. 4.1).

    shape: 'a' revolved, 'b' square extrusion, 'c' extrusion cut by the cylinder r = f_max.
    tail_pct: 0, 25, 50, 75 (any value in [0, 100)): rear share of L that is the fixed 8-deg tail.
    surface: vleo.walls.Surface (alpha_T, g, wall temperature), or alpha_T = g as one number.
    objective: 'paper' (the 2D drag function D), 'body' (the Sentman drag of the 3D body) or 'piclas' (the
        3D body's drag under the DSMC's own wall kernel, `vleo.aero`; the whole atmosphere, gas_model unused).
    gas_model: 'mixture' (B summed over the species) or 'single' (one gas of molar_mass_kg_mol).
    f_start: optional n + 1 front heights to start from (default: the reference outline, see above;
    for objective='body' or 'piclas' the paper-objective optimum).
    Raises VleoInputError for bad or infeasible requests (naming the values).
    """
    t0 = time.perf_counter()
    surface = _as_surface(surface)
    atm = Atmosphere.paper_350km() if atm is None else atm
    if shape not in SHAPES:
        raise VleoInputError(f"unknown shape {shape!r} (use a, b or c)")
    if objective not in OBJECTIVES:
        raise VleoInputError(f"unknown objective {objective!r} (use {', '.join(OBJECTIVES)})")
    if gas_model not in GAS_MODELS:
        raise VleoInputError(f"unknown gas model {gas_model!r} (use {', '.join(GAS_MODELS)})")
    if not np.isfinite(volume_m3) or volume_m3 <= 0:
        raise VleoInputError(f"volume must be > 0 m^3, got {volume_m3!r}")
    if max_radius_m is not None and (not np.isfinite(max_radius_m) or max_radius_m <= 0):
        raise VleoInputError(f"maximum radius must be > 0 m, got {max_radius_m!r}")
    if not np.isfinite(min_end_height_m) or min_end_height_m < 0:
        raise VleoInputError(f"minimum tail end height must be >= 0 m, got {min_end_height_m!r}")
    layout = ProfileLayout(int(n_sections), float(length_m), float(tail_pct), float(tail_angle_deg))
    gas = GasFlow.from_atmosphere(atm, surface.wall_temperature_K, gas_model, molar_mass_kg_mol)
    model = DragModel(gas, surface, layout)
    obj_model = DragModel(gas, surface, layout, "piclas", atm) if objective == "piclas" else model
    n, dx, V_t = layout.n_sections, layout.dx, float(volume_m3)
    xf = layout.front_x

    # feasibility: the smallest body the tail allows and the largest one a radius cap allows
    f_n_min = layout.tail_drop_m + (min_end_height_m if layout.has_tail else 0.0)
    if layout.has_tail:
        V_min = front_volume(shape, layout, f_n_min * xf / layout.front_length_m)[0]
        if V_t < V_min:
            raise VleoInputError(
                f"volume {V_t:.4g} m^3 cannot be held with a {tail_pct:g} % tail at {tail_angle_deg:g} deg over "
                f"L = {length_m:g} m: the tail drops {layout.tail_drop_m:.4g} m, so f_max >= {f_n_min:.4g} m "
                f"(tail end >= {min_end_height_m:g} m) and the smallest such body has V = {V_min:.4g} m^3")
    if max_radius_m is not None:
        if max_radius_m < f_n_min:
            raise VleoInputError(
                f"maximum radius {max_radius_m:g} m is below the {f_n_min:.4g} m the {tail_pct:g} % tail needs")
        V_max = front_volume(shape, layout, np.full(n + 1, float(max_radius_m)))[0]
        if V_t > V_max:
            raise VleoInputError(
                f"maximum radius {max_radius_m:g} m is too small for the volume {V_t:.4g} m^3: shape {shape} "
                f"with a {tail_pct:g} % tail holds at most {V_max:.4g} m^3 over L = {length_m:g} m")

    if f_start is None and objective in ("body", "piclas"):
        # start from the paper-objective optimum: for shape (c) the reference outline is a stationary
        # point of the body drag (the cut's area changes only as (r - f)^1.5), and elsewhere it helps too
        f_start = optimise_profile(shape, tail_pct, surface, atm, n_sections, volume_m3, length_m, max_radius_m,
                                   "paper", gas_model, tail_angle_deg, min_end_height_m, molar_mass_kg_mol,
                                   ftol, maxiter).f[: n + 1]
    # start: the reference outline (flat front) at the height holding the volume, else a ramp
    def vol_flat(c):
        return front_volume(shape, layout, np.full(n + 1, c))[0] - V_t
    lo = max(f_n_min, 1e-9)
    if f_start is not None:
        pass
    elif vol_flat(lo) <= 0:
        hi = 2.0 * max(lo, reference_radius(shape, V_t, length_m))
        while vol_flat(hi) < 0:
            hi *= 2.0
        f_start = np.full(n + 1, brentq(vol_flat, lo, hi, xtol=1e-15, rtol=1e-14))
    else:
        ramp = lambda f0: f0 + (f_n_min - f0) * xf / layout.front_length_m  # noqa: E731
        f0 = brentq(lambda f0: front_volume(shape, layout, ramp(f0))[0] - V_t, 0.0, f_n_min, xtol=1e-15)
        f_start = ramp(f0)
    if f_start is not None:
        f_start = np.asarray(f_start, dtype=float)
        if f_start.shape != (n + 1,) or not np.all(np.isfinite(f_start)):
            raise VleoInputError(f"f_start must hold n_sections + 1 = {n + 1} finite heights")
    z0 = _f_to_z(f_start, dx)
    z0 = np.maximum(z0, 0.0)

    obj_fn = model.paper_D if objective == "paper" else body_drag_function(obj_model, shape)
    scale = OBJECTIVE_SCALE / obj_fn(np.full(n + 1, reference_radius(shape, V_t, length_m)))
    counter = {"nfev": 0}

    def fun(z):
        counter["nfev"] += 1
        val, g = obj_fn(_z_to_f(z, dx), gradient=True)
        return val * scale, _grad_f_to_z(g, dx) * scale

    memo = {}

    def vol_eval(z):                                     # SLSQP asks for value and jacobian separately
        key = z.tobytes()
        if key not in memo:
            memo.clear()
            V, gV = front_volume(shape, layout, _z_to_f(z, dx))
            memo[key] = (V / V_t - 1.0, _grad_f_to_z(gV, dx) / V_t)
        return memo[key]

    def vol_con(z):
        return vol_eval(z)[0]

    def vol_jac(z):
        return vol_eval(z)[1]

    # f_n = f_0 + dx sum_k k d_k: linear in z
    fn_row = np.concatenate(([1.0], dx * np.arange(1, n + 1)))
    cons = [{"type": "eq", "fun": vol_con, "jac": vol_jac}]
    if layout.has_tail:
        cons.append({"type": "ineq", "fun": lambda z: (fn_row @ z - f_n_min) / f_n_min,
                     "jac": lambda z: fn_row / f_n_min})
    if max_radius_m is not None:
        cons.append({"type": "ineq", "fun": lambda z: (max_radius_m - fn_row @ z) / max_radius_m,
                     "jac": lambda z: -fn_row / max_radius_m})
    res = minimize(fun, z0, jac=True, method="SLSQP", bounds=[(0.0, None)] * (n + 1), constraints=cons,
                   options={"ftol": ftol, "maxiter": maxiter})
    z = np.maximum(res.x, 0.0)
    f_front = _z_to_f(z, dx)
    f_front = _polish_volume(shape, layout, f_front, V_t, f_n_min, max_radius_m)
    wall = time.perf_counter() - t0
    result = _build_result(shape, layout, model, f_front, V_t, res, counter["nfev"], wall, objective,
                           max_radius_m, f_n_min, atm)
    if objective == "piclas":
        # the piclas body drag of the design and of the reference outline (0 % tail), beside Sentman's
        ref_layout = ProfileLayout(layout.n_sections, layout.length_m, 0.0)
        ref_fn = body_drag_function(DragModel(gas, surface, ref_layout, "piclas", atm), shape)
        Dp = obj_fn(f_front)
        Dp_ref = ref_fn(np.full(n + 1, reference_radius(shape, V_t, length_m)))
        result.metadata.update({"D_body_piclas_m2": Dp, "D_body_piclas_reference_m2": Dp_ref,
                                "D_body_piclas_reduction_pct": 100.0 * (1.0 - Dp / Dp_ref),
                                "drag_body_piclas_N": atm.dynamic_pressure_Pa * Dp,
                                "kernel_quadrature_rel_error": obj_model.B_gamma.table.quadrature_rel_error})
    result.metadata["objective_value"] = obj_fn(f_front)
    result.metadata["objective_start"] = obj_fn(_z_to_f(z0, dx))
    return result


def body_drag_function(model: DragModel, shape: str):
    """The 3D body's drag / q of `shape` under `model`'s section model (gradient=True gives dD/df too)."""
    return {"a": model.body_D_revolved, "b": model.body_D_square, "c": model.body_D_cut}[shape]


def _polish_volume(shape, layout, f, V_t, f_n_min, max_radius_m):
    """If SLSQP left the volume off by more than 1e-9 relative, shift the whole profile by the tiny
    delta that restores it (a uniform shift keeps every slope, hence convexity and no shading)."""
    V = front_volume(shape, layout, f)[0]
    if abs(V / V_t - 1.0) <= 1e-9:
        return f
    shifted = f.copy()
    for _ in range(20):                                  # Newton on the shift: dV/dshift = sum dV/df
        V, gV = front_volume(shape, layout, shifted)
        if abs(V / V_t - 1.0) <= 1e-12:
            break
        shifted = shifted - (V - V_t) / gV.sum()
    ok = (shifted[0] >= 0 and shifted[-1] >= f_n_min - 1e-15
          and (max_radius_m is None or shifted[-1] <= max_radius_m))
    return shifted if ok else f


def constraint_report(shape, layout: ProfileLayout, f_front, V_t) -> dict:
    """The acceptance quantities: volume error, worst non-shading and convexity margins, length."""
    V = front_volume(shape, layout, f_front)[0]
    df = np.diff(f_front)
    return {
        "volume_rel_error": float(V / V_t - 1.0),
        "min_rise_m": float(df.min()),                                  # non-shading: f_{i+1} - f_i >= 0
        "min_convexity_m": float((df[:-1] - df[1:]).min()) if df.size > 1 else 0.0,  # f_{i+1}-f_i >= f_{i+2}-f_{i+1}
        "length_m": float(layout.full_nodes(f_front)[0][-1]),
    }


def _build_result(shape, layout, model, f_front, V_t, res, nfev, wall, objective, max_radius_m, f_n_min, atm):
    x, f = layout.full_nodes(f_front)
    r_ref = reference_radius(shape, V_t, layout.length_m)
    ref_model = DragModel(model.gas, model.surface, ProfileLayout(layout.n_sections, layout.length_m, 0.0))
    f_ref = np.full(layout.n_sections + 1, r_ref)
    D, D_ref = model.paper_D(f_front), ref_model.paper_D(f_ref)
    chk = constraint_report(shape, layout, f_front, V_t)
    feasible = (abs(chk["volume_rel_error"]) <= VOLUME_RTOL and chk["min_rise_m"] >= -CONSTRAINT_ATOL
                and chk["min_convexity_m"] >= -CONSTRAINT_ATOL and f_front[0] >= 0
                and (not layout.has_tail or f[-1] >= f_n_min - layout.tail_drop_m - CONSTRAINT_ATOL)
                and (max_radius_m is None or f_front[-1] <= max_radius_m * (1 + 1e-12)))
    body = {"a": (model.body_D_revolved, ref_model.body_D_revolved),
            "b": (model.body_D_square, ref_model.body_D_square),
            "c": (model.body_D_cut, ref_model.body_D_cut)}[shape]
    q = atm.dynamic_pressure_Pa
    meta = {
        "shape": shape, "tail_pct": int(layout.tail_pct) if layout.tail_pct.is_integer() else layout.tail_pct,
        "alpha_t": model.surface.alpha_t, "g": model.surface.g,
        "wall_temperature_K": model.surface.wall_temperature_K, "n_sections": layout.n_sections,
        "length_m": chk["length_m"], "front_length_m": layout.front_length_m,
        "tail_length_m": layout.tail_length_m, "tail_angle_deg": layout.tail_angle_deg,
        "volume_m3": front_volume(shape, layout, f_front)[0], "volume_target_m3": V_t,
        "a_ref_m2": projected_area(shape, f_front[-1]), "f_max_m": float(f_front[-1]),
        "nose_height_m": float(f_front[0]), "f_end_m": float(f[-1]),
        "reference_radius_m": r_ref, "a_ref_reference_m2": projected_area(shape, r_ref),
        "D": D, "D_reference": D_ref, "D_reduction_pct": 100.0 * (1.0 - D / D_ref),
        "D_units": "m (2D drag per unit depth of the half profile / q)",
        "drag_per_depth_N_m": q * D,
        "converged": bool(res.success and feasible), "optimiser_success": bool(res.success),
        "feasible": bool(feasible), "message": str(res.message), "iterations": int(res.nit),
        "function_evaluations": int(nfev), "wall_s": wall, "objective": objective,
        "gas_model": model.gas.model, "max_radius_m": max_radius_m,
        **characteristic_points(x, f, r_ref), **chk,
    }
    Db, Db_ref = body[0](f_front), body[1](f_ref)
    meta.update({"D_body_m2": Db, "D_body_reference_m2": Db_ref,
                 "D_body_reduction_pct": 100.0 * (1.0 - Db / Db_ref),
                 "cd_body": Db / projected_area(shape, f_front[-1]), "drag_body_N": q * Db})
    if model.gas.model == "single":
        meta["gas_speed_ratio"] = float(model.gas.speed_ratios[0])
    return ProfileResult(x=x, f=f, metadata=meta)
