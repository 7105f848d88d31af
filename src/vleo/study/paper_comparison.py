"""Paper vs vleo: every number of Tables 6-9, the angle-of-attack results and the paper's qualitative
claims, each with our value, its error bar, the difference and whether it lies within a stated band."""

from __future__ import annotations

import numpy as np
import pandas as pd

from vleo import paper
from vleo.study.aggregate import _at, aoa_table, best_design, paper_rows
from vleo.study.grid import PAPER_OBJECTIVE, fmt_surface

COLUMNS = ["item", "paper", "vleo", "vleo_stderr", "difference", "band", "within_band"]


def _row(item, paper_value, ours, err, band_text, within, diff=None):
    if diff is None and isinstance(paper_value, (int, float)) and isinstance(ours, (int, float)):
        diff = ours - paper_value
    return dict(item=item, paper=paper_value, vleo=ours, vleo_stderr=err, difference=diff, band=band_text,
                within_band="yes" if within else "NO")


def _rel_row(item, paper_value, ours, err, rel):
    d = 100.0 * (ours / paper_value - 1.0)
    return _row(item, paper_value, ours, err, f"±{100 * rel:g} % rel.", abs(d) <= 100 * rel, f"{d:+.1f} %")


def _pp_row(item, paper_value, ours, err, pp):
    d = ours - paper_value
    return _row(item, paper_value, ours, err, f"±{pp:g} pp", abs(d) <= pp, f"{d:+.1f} pp")


def comparison_table(df: pd.DataFrame, aoa_surface: float = 0.95) -> pd.DataFrame:
    rows = []
    # Table 6: reference body
    for s, ref, r in paper_rows(df, paper.TABLE6_REFERENCE, "reference"):
        rows.append(_rel_row(f"T6 reference {fmt_surface(s)}: C_d A_ref / m²", ref["cd"] * ref["a_ref_m2"],
                             r.cda_m2, r.cda_stderr_m2, 0.05))
        rows.append(_rel_row(f"T6 reference {fmt_surface(s)}: C_d (own A_ref = {r.a_ref_m2:.3g} m²)", ref["cd"],
                             r.cd, r.cd_stderr, 0.05))
        if s == 0.95:
            rows.append(_rel_row("T6 reference 0.95: F_d / N", ref["drag_N"], r.drag_N, r.drag_stderr_N, 0.05))
            rows.append(_rel_row("T6 reference 0.95: t_L / d", ref["lifetime_d"], r.lifetime_d, r.lifetime_stderr_d, 0.05))
        else:
            rows.append(_pp_row(f"T6 reference {fmt_surface(s)}: Δt_L / %", ref["dlifetime_pct"], r.dlifetime_pct,
                                r.dlifetime_stderr_pct, 3.0))
    # Tables 7 and 8: best optimised bodies
    for tail, table in ((0, paper.TABLE7_BEST_NO_TAIL), (25, paper.TABLE8_BEST_TAIL25)):
        tname = "T7 best, no tail" if tail == 0 else "T8 best, 25 % tail"
        for s, ref in table.items():
            best = best_design(df, s, tail)
            if best is None:
                continue
            rows.append(_row(f"{tname} {fmt_surface(s)}: winning shape", ref["shape"], best["shape"], None,
                             "same shape", best["shape"] == ref["shape"]))
            d = best.dlifetime_pct - ref["dlifetime_pct"]
            rows.append(_row(f"{tname} {fmt_surface(s)}: Δt_L / %", ref["dlifetime_pct"], best.dlifetime_pct,
                             best.dlifetime_stderr_pct, "paper − 3 pp … paper + 10 pp (better welcome)",
                             -3.0 <= d <= 10.0, f"{d:+.1f} pp"))
            # the paper's A_ref, C_d and beta belong to its own winning shape: compare that body
            same = _at(df, f"opt-{ref['shape']}-t{tail}-s{fmt_surface(s)}", s)
            if same.empty:
                continue
            same = same.iloc[0]
            label = f"{tname} {fmt_surface(s)}, shape ({ref['shape']})"
            rows.append(_rel_row(f"{label}: A_ref / m²", ref["a_ref_m2"], same.a_ref_m2, None, 0.10))
            rows.append(_rel_row(f"{label}: C_d", ref["cd"], same.cd, same.cd_stderr, 0.10))
            rows.append(_rel_row(f"{label}: β / kg m⁻²", ref["beta_kg_m2"], same.beta_kg_m2,
                                 same.beta_stderr_kg_m2, 0.10))
    # Claim: 25 % tail is the best tail for every surface; longer tails are worse
    for s in paper.TABLE8_BEST_TAIL25:
        bests = {t: best_design(df, s, t) for t in (0, 25, 50, 75)}
        bests = {t: b for t, b in bests.items() if b is not None}
        if len(bests) < 2:
            continue
        winner = max(bests, key=lambda t: bests[t].lifetime_d)
        rows.append(_row(f"claim {fmt_surface(s)}: best tail length / %", 25, winner, None, "= 25", winner == 25))
        long_ = [t for t in (50, 75) if t in bests]
        if 25 in bests and long_:
            worse = all(bests[t].lifetime_d < bests[25].lifetime_d for t in long_)
            rows.append(_row(f"claim {fmt_surface(s)}: 50/75 % tails worse than 25 %", "yes",
                             "yes" if worse else "no", None, "yes", worse))
    # Rings at alpha_T, g >= 0.65: worse than the reference, by up to 33.4 %
    rings = df[(df["body"].str.startswith("ring")) & (df["alpha_t"] >= 0.65 - 1e-9) & np.isclose(df["aoa_deg"], 0)]
    if not rings.empty:
        worst = rings.loc[rings["dlifetime_pct"].idxmin()]
        rows.append(_row("claim rings at ≥ 0.65: all worse than reference", "yes",
                         "yes" if (rings["dlifetime_pct"] < 0).all() else "no", None, "yes",
                         bool((rings["dlifetime_pct"] < 0).all())))
        rows.append(_rel_row(f"claim rings at ≥ 0.65: largest loss / % ({worst.body_id} {worst.alpha_t:.2f})",
                             paper.RINGS_MAX_LOSS_PCT, -worst.dlifetime_pct, worst.dlifetime_stderr_pct, 0.30))
    # Table 9: ring (2)
    for s, ref, r in paper_rows(df, paper.TABLE9_RING2, "ring2"):
        if s == 0.0:
            rows.append(_row("T9 ring (2) 0.00: Δt_L / %", ref["dlifetime_pct"], r.dlifetime_pct,
                             r.dlifetime_stderr_pct, "> +1000 %", r.dlifetime_pct > 1000))
        else:
            rows.append(_rel_row(f"T9 ring (2) {fmt_surface(s)}: Δt_L / %", ref["dlifetime_pct"], r.dlifetime_pct,
                                 r.dlifetime_stderr_pct, 0.30))
        rows.append(_rel_row(f"T9 ring (2) {fmt_surface(s)}: C_d", ref["cd"], r.cd, r.cd_stderr, 0.30))
        if s == 0.95:
            rows.append(_rel_row("T9 ring (2): A_ref / m²", ref["a_ref_m2"], r.a_ref_m2, None, 0.10))
    # Angle of attack
    aoa = aoa_table(df, aoa_surface)
    if not aoa.empty:
        for body_id, value in paper.AOA_MAX_LOSS_PCT.items():
            key = body_id if body_id == "reference" else f"{body_id}-s{fmt_surface(aoa_surface)}"
            b = aoa[(aoa["body_id"] == key) & (aoa["aoa_deg"] > 0)]
            if b.empty:
                continue
            worst = b.loc[b["dlifetime_vs_aligned_pct"].idxmin()]
            rows.append(_pp_row(f"AoA {body_id}: largest lifetime loss over χ / %", value,
                                -worst.dlifetime_vs_aligned_pct, worst.dlifetime_vs_aligned_stderr_pct, 2.0))
        opt4 = aoa[(aoa["aoa_deg"] == aoa["aoa_deg"].max()) & aoa["body_id"].str.startswith("opt-")]
        if not opt4.empty:
            ok = bool((opt4["dlifetime_vs_reference_pct"] > 0).all())
            rows.append(_row(f"claim optimised bodies at χ = {opt4['aoa_deg'].max():g}° beat the aligned reference",
                             "yes", "yes" if ok else "no", None, "yes", ok))
    return pd.DataFrame(rows, columns=COLUMNS)


def comparison_markdown(table: pd.DataFrame, title: str = "Paper vs vleo") -> str:
    def fmt(v):
        if v is None or (isinstance(v, float) and np.isnan(v)):
            return ""
        if isinstance(v, (float, np.floating)):
            return f"{v:.4g}"
        return str(v)
    lines = [f"# {title}", "",
             f"{(table['within_band'] == 'yes').sum()} of {len(table)} rows within band. "
             "vleo values are DSMC results ± one standard error (independent batches); Δt_L against the "
             "reference at α_T = g = 0.95, χ = 0; 'pp' = percentage points.", "",
             "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for row in table.itertuples(index=False):
        lines.append("| " + " | ".join(fmt(v) for v in row) + " |")
    return "\n".join(lines) + "\n"


def recommendations(df: pd.DataFrame) -> pd.DataFrame:
    """Design recommendation per surface from our numbers: the longest-lived aligned body designed for
    (optimised, the paper's objective) or flown at (reference, rings) that surface, beside the paper's
    recommendation."""
    aligned = df[np.isclose(df["aoa_deg"], 0.0) & np.isclose(df["alpha_t"], df["g"])]
    own = aligned[(aligned["body"] != "optimised") | (np.isclose(aligned["design_surface"], aligned["alpha_t"])
                                                      & (aligned["objective"] == PAPER_OBJECTIVE))]
    rows = []
    for s in sorted(own["alpha_t"].round(2).unique(), reverse=True):
        at = own[np.isclose(own["alpha_t"], s)]
        best = at.loc[at["lifetime_d"].idxmax()]
        short = best.body_id.rsplit("-s", 1)[0] if best.body == "optimised" else best.body_id
        paper_pick = paper.RECOMMENDATION.get(round(float(s), 2), "")
        rows.append({"alpha_t=g": fmt_surface(s), "vleo_best": short, "dlifetime_pct": best.dlifetime_pct,
                     "dlifetime_stderr_pct": best.dlifetime_stderr_pct, "candidates": len(at),
                     "paper_recommendation": paper_pick,
                     "same": ("yes" if short == paper_pick else "NO") if paper_pick else ""})
    return pd.DataFrame(rows)
