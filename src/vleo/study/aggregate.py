"""Per-case records -> the canonical results table and the paper's tables (ours beside the paper's)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from vleo import paper

# the per-case records live in vleo.study.case_rows (no pandas: the lifetime step imports only that)
from vleo.study.case_rows import CONTRACT_COLUMNS, EXTRA_COLUMNS, case_record, write_case_record  # noqa: F401
from vleo.study.grid import BASELINE, PAPER_OBJECTIVE, fmt_surface, optimised_body


def _is_baseline(df: pd.DataFrame) -> pd.Series:
    return ((df["body_id"] == BASELINE[0]) & np.isclose(df["alpha_t"], BASELINE[1])
            & np.isclose(df["g"], BASELINE[2]) & np.isclose(df["aoa_deg"], BASELINE[3]))


def all_cases_table(records: list[dict]) -> pd.DataFrame:
    """The canonical table; dlifetime_pct against the reference at alpha_T = g = 0.95, aoa 0."""
    df = pd.DataFrame.from_records(records, columns=CONTRACT_COLUMNS + EXTRA_COLUMNS)
    base = df[_is_baseline(df)]
    if len(base) != 1:
        raise ValueError("all_cases needs exactly one baseline case (reference, alpha_T = g = 0.95, aoa 0)")
    t0, e0 = float(base["lifetime_d"].iloc[0]), float(base["lifetime_stderr_d"].iloc[0])
    ratio = df["lifetime_d"] / t0
    df["dlifetime_pct"] = 100.0 * (ratio - 1.0)
    df["dlifetime_stderr_pct"] = 100.0 * ratio * np.hypot(df["lifetime_stderr_d"] / df["lifetime_d"], e0 / t0)
    df.loc[_is_baseline(df), "dlifetime_stderr_pct"] = 0.0
    return df


def _at(df, body_id=None, surface=None, aoa=0.0, **eq):
    m = np.isclose(df["aoa_deg"], aoa)
    if body_id is not None:
        m &= df["body_id"] == body_id
    if surface is not None:
        m &= np.isclose(df["alpha_t"], surface) & np.isclose(df["g"], surface)
    for k, v in eq.items():
        m &= df[k] == v
    return df[m]


def paper_rows(df, table: dict, body_id: str):
    """(surface, paper values, our aligned row) for each surface of a paper table that the run has."""
    for s, ref in table.items():
        r = _at(df, body_id, s)
        if not r.empty:
            yield s, ref, r.iloc[0]


def baseline_lifetime(df) -> float:
    return float(df[_is_baseline(df)]["lifetime_d"].iloc[0])


def table6_reference(df) -> pd.DataFrame:
    rows = []
    for s, ref, r in paper_rows(df, paper.TABLE6_REFERENCE, "reference"):
        rows.append({"alpha_t=g": fmt_surface(s), "a_ref_m2": r.a_ref_m2, "paper_a_ref_m2": ref["a_ref_m2"],
                     "cd": r.cd, "cd_stderr": r.cd_stderr, "paper_cd": ref["cd"],
                     "cda_m2": r.cda_m2, "paper_cda_m2": ref["cd"] * ref["a_ref_m2"],
                     "cda_diff_pct": 100 * (r.cda_m2 / (ref["cd"] * ref["a_ref_m2"]) - 1),
                     "drag_N": r.drag_N, "paper_drag_N": ref.get("drag_N", np.nan),
                     "beta_kg_m2": r.beta_kg_m2, "paper_beta_kg_m2": ref["beta_kg_m2"],
                     "lifetime_d": r.lifetime_d, "paper_lifetime_d": ref["lifetime_d"],
                     "dlifetime_pct": r.dlifetime_pct, "dlifetime_stderr_pct": r.dlifetime_stderr_pct,
                     "paper_dlifetime_pct": ref["dlifetime_pct"]})
    return pd.DataFrame(rows)


def best_design(df, surface: float, tail: int):
    """Our longest-lived optimised body (paper objective) at one surface and tail (None if the grid lacks it)."""
    cands = _at(df, surface=surface, body="optimised", tail_pct=tail, objective=PAPER_OBJECTIVE)
    cands = cands[cands["design_surface"].round(2) == round(surface, 2)]
    return None if cands.empty else cands.loc[cands["lifetime_d"].idxmax()]


def table_best(df, tail: int) -> pd.DataFrame:
    """Table 7 (tail 0) or Table 8 (tail 25): best optimised body per surface, and ours for the paper's shape."""
    ref_table = paper.TABLE7_BEST_NO_TAIL if tail == 0 else paper.TABLE8_BEST_TAIL25
    t0 = baseline_lifetime(df)
    rows = []
    for s, ref in ref_table.items():
        best = best_design(df, s, tail)
        if best is None:
            continue
        same = _at(df, f"opt-{ref['shape']}-t{tail}-s{fmt_surface(s)}", s)
        same = same.iloc[0] if not same.empty else best
        rows.append({"alpha_t=g": fmt_surface(s), "best_shape": best["shape"], "paper_shape": ref["shape"],
                     "a_ref_m2": best.a_ref_m2, "paper_a_ref_m2": ref["a_ref_m2"],
                     "cd": best.cd, "cd_stderr": best.cd_stderr, "paper_cd": ref["cd"],
                     "beta_kg_m2": best.beta_kg_m2, "paper_beta_kg_m2": ref["beta_kg_m2"],
                     "dlifetime_pct": best.dlifetime_pct, "dlifetime_stderr_pct": best.dlifetime_stderr_pct,
                     "paper_dlifetime_pct": ref["dlifetime_pct"],
                     "dlifetime_d": best.lifetime_d - t0, "paper_dlifetime_d": ref["dlifetime_d"],
                     "paper_shape_dlifetime_pct": same.dlifetime_pct})
    return pd.DataFrame(rows)


def table9_ring(df, ring: str = "ring2") -> pd.DataFrame:
    t0 = baseline_lifetime(df)
    rows = []
    for s, ref, r in paper_rows(df, paper.TABLE9_RING2, ring):
        rows.append({"alpha_t=g": fmt_surface(s), "a_ref_m2": r.a_ref_m2, "paper_a_ref_m2": ref["a_ref_m2"],
                     "cd": r.cd, "cd_stderr": r.cd_stderr, "paper_cd": ref["cd"],
                     "beta_kg_m2": r.beta_kg_m2, "paper_beta_kg_m2": ref["beta_kg_m2"],
                     "dlifetime_pct": r.dlifetime_pct, "dlifetime_stderr_pct": r.dlifetime_stderr_pct,
                     "paper_dlifetime_pct": ref["dlifetime_pct"],
                     "dlifetime_d": r.lifetime_d - t0, "paper_dlifetime_d": ref["dlifetime_d"]})
    return pd.DataFrame(rows)


def aoa_table(df, surface: float) -> pd.DataFrame:
    """Drag, lift and lifetime change against the same body at chi = 0, per body and angle."""
    rows = []
    at_s = df[np.isclose(df["alpha_t"], surface) & np.isclose(df["g"], surface)]
    for body_id in at_s[at_s["aoa_deg"] > 0]["body_id"].unique():
        zero = _at(at_s, body_id, aoa=0.0)
        if zero.empty:
            continue
        z = zero.iloc[0]
        for _, r in at_s[at_s["body_id"] == body_id].sort_values("aoa_deg").iterrows():
            change = 100 * (r.lifetime_d / z.lifetime_d - 1)
            err = 100 * (r.lifetime_d / z.lifetime_d) * np.hypot(r.drag_stderr_N / r.drag_N, z.drag_stderr_N / z.drag_N)
            rows.append({"body_id": body_id, "aoa_deg": r.aoa_deg, "drag_N": r.drag_N, "drag_stderr_N": r.drag_stderr_N,
                         "lift_N": r.lift_N, "lift_stderr_N": r.lift_stderr_N, "lifetime_d": r.lifetime_d,
                         "dlifetime_vs_aligned_pct": change if r.aoa_deg > 0 else 0.0,
                         "dlifetime_vs_aligned_stderr_pct": err if r.aoa_deg > 0 else 0.0,
                         "dlifetime_vs_reference_pct": r.dlifetime_pct})
    return pd.DataFrame(rows)


def grid_table(df) -> pd.DataFrame:
    """All optimised designs of the paper's objective at their own surface, aoa 0."""
    opt = df[(df["body"] == "optimised") & (df["objective"] == PAPER_OBJECTIVE) & np.isclose(df["aoa_deg"], 0.0)
             & np.isclose(df["alpha_t"], df["design_surface"])]
    cols = ["alpha_t", "shape", "tail_pct", "a_ref_m2", "cd", "cd_stderr", "cda_m2", "beta_kg_m2", "lifetime_d",
            "dlifetime_pct", "dlifetime_stderr_pct"]
    return opt.sort_values(["alpha_t", "shape", "tail_pct"], ascending=[False, True, True])[cols].reset_index(drop=True)


def better_designs_table(df) -> pd.DataFrame:
    """Beyond the paper: each design of another objective (`better_designs` in the config) beside the
    paper-objective design of the same shape, tail and surface, both flown aligned at that surface.

    Δt_L is against the baseline (± one standard error); gain_pp = other-objective minus paper-objective
    Δt_L in percentage points. Its error bar combines both designs' lifetime errors and the baseline's
    (which enters both Δt_L, so it scales the difference instead of adding twice)."""
    opt = df[(df["body"] == "optimised") & np.isclose(df["aoa_deg"], 0.0)
             & np.isclose(df["alpha_t"], df["design_surface"]) & np.isclose(df["g"], df["design_surface"])]
    t0 = baseline_lifetime(df)
    e0 = float(df[_is_baseline(df)]["lifetime_stderr_d"].iloc[0]) / t0
    rows = []
    for _, r in opt[opt["objective"] != PAPER_OBJECTIVE].iterrows():
        row = {"alpha_t=g": fmt_surface(r.design_surface), "shape": r["shape"], "tail_pct": int(r.tail_pct),
               "objective": r.objective, "body_id": r.body_id, "a_ref_m2": r.a_ref_m2, "cd": r.cd,
               "cd_stderr": r.cd_stderr, "n_particles": int(r.n_particles), "dlifetime_pct": r.dlifetime_pct,
               "dlifetime_stderr_pct": r.dlifetime_stderr_pct}
        paper_id = optimised_body(r["shape"], r.tail_pct, r.design_surface)
        p = opt[opt["body_id"] == paper_id]
        if not p.empty:
            p = p.iloc[0]
            gain = 100.0 * (r.lifetime_d - p.lifetime_d) / t0
            err = np.hypot(100.0 * np.hypot(r.lifetime_stderr_d, p.lifetime_stderr_d) / t0, gain * e0)
            row.update(paper_body_id=paper_id, paper_a_ref_m2=p.a_ref_m2, paper_cd=p.cd, paper_cd_stderr=p.cd_stderr,
                       paper_dlifetime_pct=p.dlifetime_pct, paper_dlifetime_stderr_pct=p.dlifetime_stderr_pct,
                       gain_pp=gain, gain_stderr_pp=err)
        rows.append(row)
    cols = ["alpha_t=g", "shape", "tail_pct", "objective", "body_id", "a_ref_m2", "cd", "cd_stderr", "n_particles",
            "dlifetime_pct", "dlifetime_stderr_pct", "paper_body_id", "paper_a_ref_m2", "paper_cd", "paper_cd_stderr",
            "paper_dlifetime_pct", "paper_dlifetime_stderr_pct", "gain_pp", "gain_stderr_pp"]
    out = pd.DataFrame(rows, columns=cols)
    return out.sort_values(["objective", "alpha_t=g", "shape", "tail_pct"], ascending=[True, False, True, True],
                           ignore_index=True)
