"""results/tables/freeform_designs.{csv,md}: per surface, the free-form optimum (config `freeform`) beside the
best design of every other kind flown there: the best paper-, body- and piclas-objective designs (optimised for
and flown at that surface), the best ring and the reference.

Every number comes from the same DSMC, lifetime and Δt_L pipeline (vleo.study.case_rows / aggregate): the
free-form bodies' case records join the compared cases' records in `all_cases_table`, so their Δt_L and
its error bar are computed exactly as for every other body. The panel model (the DSMC's own wall kernel,
vleo.aero) is given beside the DSMC drag; on a convex body the two must agree within the DSMC's error bar."""

from __future__ import annotations

import numpy as np
import pandas as pd

from vleo.study.aggregate import _is_baseline, baseline_lifetime
from vleo.study.grid import FREEFORM_OBJECTIVE, PAPER_OBJECTIVE, fmt_surface

# the kinds of design compared at each surface, in the table's order: (role, selector of all_cases rows)
ROLES = ("free-form optimum", "best paper objective", "best body objective", "best piclas objective", "best ring",
         "reference")
COLUMNS = ["alpha_t", "g", "role", "design", "objective", "shape", "tail_pct", "payload", "dlifetime_pct",
           "dlifetime_stderr_pct", "cd", "cd_stderr", "a_ref_m2", "cda_m2", "drag_dsmc_N", "drag_dsmc_stderr_N",
           "drag_panel_N", "panel_minus_dsmc_sigma", "freeform_gain_pp", "freeform_gain_stderr_pp",
           "freeform_gain_sigma", "verdict", "volume_m3", "length_m", "n_particles", "lifetime_d",
           "lifetime_stderr_d"]


def _candidates(df: pd.DataFrame, surface: float) -> dict[str, pd.DataFrame]:
    """Aligned rows at alpha_T = g = surface, per role (designs: those optimised for that surface)."""
    at = df[np.isclose(df["alpha_t"], surface) & np.isclose(df["g"], surface) & np.isclose(df["aoa_deg"], 0.0)]
    own = at["design_surface"].astype(float).round(2) == round(float(surface), 2)
    out = {"free-form optimum": at[(at["body"] == "freeform") & own]}
    for obj in (PAPER_OBJECTIVE, "body", "piclas"):
        out[f"best {obj} objective"] = at[(at["body"] == "optimised") & (at["objective"] == obj) & own]
    out["best ring"] = at[at["body"].astype(str).str.startswith("ring")]
    out["reference"] = at[at["body"] == "reference"]
    return out


def select_cases(df: pd.DataFrame, surfaces) -> list[tuple[float, str, pd.Series]]:
    """(surface, role, all_cases row) of every row of the table: each free-form optimum (one per tail
    constraint) and, of every other role, the longest-lived row at that surface (none if not flown)."""
    picked = []
    for s in surfaces:
        for role, cand in _candidates(df, float(s)).items():
            if cand.empty:
                continue
            if role == "free-form optimum":
                picked += [(float(s), role, r) for _, r in cand.sort_values("tail_pct").iterrows()]
            else:
                picked.append((float(s), role, cand.loc[cand["lifetime_d"].idxmax()]))
    return picked


def _gain(a: pd.Series, b: pd.Series, t0: float, e0_rel: float) -> tuple[float, float]:
    """Δt_L(a) − Δt_L(b) in percentage points and its standard error: both lifetimes' errors, and the
    baseline's, which scales the difference (it enters both Δt_L) instead of adding twice."""
    gain = 100.0 * (a.lifetime_d - b.lifetime_d) / t0
    return gain, float(np.hypot(100.0 * np.hypot(a.lifetime_stderr_d, b.lifetime_stderr_d) / t0, gain * e0_rel))


def verdict(gain_pp: float, stderr_pp: float, k: float = 1.0) -> str:
    """The issue's goal, free-form against the best other design: `better` beyond k standard errors,
    `worse` below −k, else `equal within kσ`."""
    if not np.isfinite(gain_pp):
        return ""
    if gain_pp > k * stderr_pp:
        return "better"
    if gain_pp < -k * stderr_pp:
        return "worse"
    return f"equal within {k:g}σ"


def freeform_designs_table(df: pd.DataFrame, surfaces, panel: dict | None = None,
                           payloads: dict | None = None) -> pd.DataFrame:
    """The table from `all_cases_table` rows (free-form and compared cases, with the baseline).

    panel: case id -> panel-model drag in N (vleo.aero, piclas kernel) for the rows that have one;
    payloads: free-form body id -> its payload envelope as text (config freeform.payload; '' for none).
    freeform_gain_pp on a compared row: the best free-form optimum's Δt_L at that surface minus this row's;
    on a free-form row: this optimum minus the best other *design* (optimised or ring; not the reference)."""
    panel, payloads = panel or {}, payloads or {}
    t0 = baseline_lifetime(df)
    e0_rel = float(df[_is_baseline(df)]["lifetime_stderr_d"].iloc[0]) / t0
    picked = select_cases(df, surfaces)
    rows = []
    for s in dict.fromkeys(p[0] for p in picked):
        here = [(role, r) for s2, role, r in picked if s2 == s]
        ffs = [r for role, r in here if role == "free-form optimum"]
        others = [r for role, r in here if role not in ("free-form optimum", "reference")]
        best_ff = max(ffs, key=lambda r: r.lifetime_d) if ffs else None
        best_other = max(others, key=lambda r: r.lifetime_d) if others else None
        for role, r in here:
            if role == "free-form optimum":
                gain, err = _gain(r, best_other, t0, e0_rel) if best_other is not None else (np.nan, np.nan)
            else:
                gain, err = _gain(best_ff, r, t0, e0_rel) if best_ff is not None else (np.nan, np.nan)
            drag_panel = float(panel.get(r.case, np.nan))
            rows.append({
                "alpha_t": r.alpha_t, "g": r.g, "role": role, "design": r.body_id, "objective": _objective(r),
                "shape": r["shape"], "tail_pct": r.tail_pct, "payload": payloads.get(r.body_id, ""),
                "dlifetime_pct": r.dlifetime_pct,
                "dlifetime_stderr_pct": r.dlifetime_stderr_pct, "cd": r.cd, "cd_stderr": r.cd_stderr,
                "a_ref_m2": r.a_ref_m2, "cda_m2": r.cda_m2, "drag_dsmc_N": r.drag_N,
                "drag_dsmc_stderr_N": r.drag_stderr_N, "drag_panel_N": drag_panel,
                "panel_minus_dsmc_sigma": (drag_panel - r.drag_N) / r.drag_stderr_N,
                "freeform_gain_pp": gain, "freeform_gain_stderr_pp": err,
                "freeform_gain_sigma": gain / err if err > 0 else np.nan,
                "verdict": verdict(gain, err) if role == "free-form optimum" else "",
                "volume_m3": r.volume_m3, "length_m": r.length_m, "n_particles": int(r.n_particles),
                "lifetime_d": r.lifetime_d, "lifetime_stderr_d": r.lifetime_stderr_d})
    return pd.DataFrame(rows, columns=COLUMNS)


def _objective(r: pd.Series) -> str:
    if r.body == "freeform":
        return FREEFORM_OBJECTIVE
    if r.body == "optimised":
        return r.objective
    return "" if r.body == "reference" else "ring"


def summary_lines(table: pd.DataFrame) -> list[str]:
    """One sentence per free-form optimum: its Δt_L and its gain over the best other design there."""
    lines = []
    for _, r in table[table["role"] == "free-form optimum"].iterrows():
        line = (f"α_T = g = {fmt_surface(r.alpha_t)}: {r.design} Δt_L = {r.dlifetime_pct:+.1f} ± "
                f"{r.dlifetime_stderr_pct:.1f} %")
        if np.isfinite(r.freeform_gain_pp):
            line += (f", {r.freeform_gain_pp:+.2f} ± {r.freeform_gain_stderr_pp:.2f} pp against the best other "
                     f"design ({r.verdict})")
        if np.isfinite(r.panel_minus_dsmc_sigma):
            line += f"; panel model − DSMC drag = {r.panel_minus_dsmc_sigma:+.1f} σ"
        lines.append(line + ".")
    return lines


def payload_text(payload: dict | None) -> str:
    """`box 0.3 x 0.06 x 0.06 m` / `cylinder 0.3 x r 0.03 m` / '' (the envelope that had to fit inside)."""
    if not payload:
        return ""
    kind, dims = next(iter(payload.items()))
    if kind == "cylinder":
        return f"cylinder {dims[0]:g} x r {dims[1]:g} m"
    return f"{kind} " + " x ".join(f"{float(d):g}" for d in dims) + " m"
