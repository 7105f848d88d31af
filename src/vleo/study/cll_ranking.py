"""The workflow's CLL section (workflow/rules/cll.smk, config `cll:`, docs/cll.md "The study's CLL section"):
the CLL wall equivalent in drag to a Maxwell surface on the reference body, and the ranking table of the
designs under both walls.

- `equivalent_wall`: target = the reference's Maxwell DSMC drag at alpha_T = g = s; alpha_n at the
  configured sigma_t from `vleo.physics.cll.equivalent_cll` on the reference mesh's panels (exact for the
  convex cylinder).
- `ranking_table`: per surface, each design's lifetime change against the reference flown with the same
  wall (Maxwell: at s; CLL: at its equivalent), Delta t_L = 100 (t_L / t_L,ref - 1) %, with the error bar
  of both C_d; the rank of every design under each wall; and whether the order of shapes (per tail), of
  tails (per shape) and of all designs changes."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from vleo.physics.lifetime import ballistic_coefficient, lifetime_days
from vleo.study.grid import fmt_surface, parse_body


def equivalent_wall(reference_dsmc: dict, mesh, atm, sigma_t: float, wall_temperature_K: float) -> dict:
    """The CLL wall (alpha_n at sigma_t) whose exact panel drag on `mesh` equals the reference's Maxwell
    DSMC drag; the record written to results/cll/equivalent_s{s}.json."""
    from vleo.geometry.convexity import is_convex
    from vleo.geometry.mesh_io import as_trimesh
    from vleo.physics.cll import cll_drag, equivalent_cll

    tm = as_trimesh(mesh)
    target = float(reference_dsmc["drag_N"])
    alpha_n = equivalent_cll(target, tm.face_normals, tm.area_faces, atm, sigma_t=float(sigma_t),
                             wall_temperature_K=wall_temperature_K)
    drag = cll_drag(tm.face_normals, tm.area_faces, atm, alpha_n, sigma_t, wall_temperature_K)
    return {"wall_model": "cll", "alpha_n": float(alpha_n), "sigma_t": float(sigma_t),
            "wall_temperature_K": float(wall_temperature_K), "maxwell_alpha_t": reference_dsmc["alpha_t"],
            "maxwell_g": reference_dsmc["g"], "target_drag_N": target,
            "target_drag_stderr_N": float(reference_dsmc["drag_stderr_N"]), "panel_drag_N": drag,
            "reference_convex": bool(is_convex(tm)), "n_panels": int(len(tm.faces))}


def _lifetime(dsmc: dict, mass_kg: float, altitude_km: float) -> tuple[float, float]:
    """(t_L in days, relative standard error) from a DSMC result (C_d, A_ref)."""
    beta = float(ballistic_coefficient(mass_kg, float(dsmc["cd"]), float(dsmc["a_ref_m2"])))
    return float(lifetime_days(beta, altitude_km)), float(dsmc["cd_stderr"]) / float(dsmc["cd"])


def _ranks(values: pd.Series) -> pd.Series:
    """1 = longest lifetime."""
    return values.rank(ascending=False, method="min").astype(int)


def ranking_table(cases: list[dict], mass_kg: float, altitude_km: float) -> tuple[pd.DataFrame, list[dict]]:
    """cases: {"surface", "body", "maxwell": DSMC dict, "cll": DSMC dict, "wall": equivalent_wall dict}.

    Returns the per-design table and one summary per surface (ranking changes)."""
    rows = []
    for c in cases:
        parts = parse_body(c["body"])
        row = {"surface": fmt_surface(c["surface"]), "body": c["body"], "shape": parts["shape"] or "ref",
               "tail_pct": parts["tail_pct"], "alpha_n": c["wall"]["alpha_n"], "sigma_t": c["wall"]["sigma_t"]}
        for wall in ("maxwell", "cll"):
            d = c[wall]
            t, rel = _lifetime(d, mass_kg, altitude_km)
            row |= {f"cd_{wall}": float(d["cd"]), f"cd_stderr_{wall}": float(d["cd_stderr"]),
                    f"drag_{wall}_N": float(d["drag_N"]), f"lifetime_{wall}_d": t, f"_rel_{wall}": rel}
        rows.append(row)
    df = pd.DataFrame(rows)
    summaries = []
    out = []
    for s, grp in df.groupby("surface", sort=False):
        grp = grp.copy()
        ref = grp[grp["body"] == "reference"]
        if len(ref) != 1:
            raise ValueError(f"surface {s}: need exactly one reference case, got {len(ref)}")
        for wall in ("maxwell", "cll"):
            t0, r0 = float(ref[f"lifetime_{wall}_d"].iloc[0]), float(ref[f"_rel_{wall}"].iloc[0])
            ratio = grp[f"lifetime_{wall}_d"] / t0
            grp[f"dlifetime_{wall}_pct"] = 100.0 * (ratio - 1.0)
            grp[f"dlifetime_stderr_{wall}_pct"] = 100.0 * ratio * np.hypot(grp[f"_rel_{wall}"], r0)
            grp.loc[grp["body"] == "reference", f"dlifetime_stderr_{wall}_pct"] = 0.0
            grp[f"rank_{wall}"] = _ranks(grp[f"dlifetime_{wall}_pct"])
        grp["dlifetime_change_pp"] = grp["dlifetime_cll_pct"] - grp["dlifetime_maxwell_pct"]
        summaries.append(_summary(s, grp))
        out.append(grp)
    table = pd.concat(out, ignore_index=True).drop(columns=["_rel_maxwell", "_rel_cll"])
    return table, summaries


def _order(grp: pd.DataFrame, wall: str) -> list[str]:
    return list(grp.sort_values(f"dlifetime_{wall}_pct", ascending=False, kind="stable")["body"])


def _swaps(grp: pd.DataFrame) -> list[dict]:
    """Pairs of designs whose order differs between the walls, with the CLL difference in standard errors."""
    designs = grp[grp["body"] != "reference"].reset_index(drop=True)
    out = []
    for i in range(len(designs)):
        for j in range(i + 1, len(designs)):
            a, b = designs.iloc[i], designs.iloc[j]
            dm = a["dlifetime_maxwell_pct"] - b["dlifetime_maxwell_pct"]
            dc = a["dlifetime_cll_pct"] - b["dlifetime_cll_pct"]
            if dm * dc < 0:
                err_m = math.hypot(a["dlifetime_stderr_maxwell_pct"], b["dlifetime_stderr_maxwell_pct"])
                err_c = math.hypot(a["dlifetime_stderr_cll_pct"], b["dlifetime_stderr_cll_pct"])
                out.append({"pair": (a["body"], b["body"]), "maxwell_pp": float(dm), "cll_pp": float(dc),
                            "z_maxwell": float(dm / err_m) if err_m > 0 else math.inf,
                            "z_cll": float(dc / err_c) if err_c > 0 else math.inf})
    return out


def _summary(s: str, grp: pd.DataFrame) -> dict:
    designs = grp[grp["body"] != "reference"]
    shapes_changed, tails_changed = [], []
    for tail, g in designs.groupby("tail_pct"):
        if len(g) > 1 and _order(g, "maxwell") != _order(g, "cll"):
            shapes_changed.append(int(tail))
    for shape, g in designs.groupby("shape"):
        if len(g) > 1 and _order(g, "maxwell") != _order(g, "cll"):
            tails_changed.append(shape)
    return {"surface": s, "alpha_n": float(grp["alpha_n"].iloc[0]), "sigma_t": float(grp["sigma_t"].iloc[0]),
            "order_maxwell": _order(designs, "maxwell"), "order_cll": _order(designs, "cll"),
            "ranking_changed": _order(designs, "maxwell") != _order(designs, "cll"),
            "shape_order_changed_at_tails": shapes_changed, "tail_order_changed_for_shapes": tails_changed,
            "swaps": _swaps(grp)}


COLUMNS_MD = [("body", "design"), ("cd_maxwell", "C_d Maxwell"), ("dlifetime_maxwell_pct", "Δt_L Maxwell / %"),
              ("rank_maxwell", "rank"), ("cd_cll", "C_d CLL"), ("dlifetime_cll_pct", "Δt_L CLL / %"),
              ("rank_cll", "rank"), ("dlifetime_change_pp", "CLL − Maxwell / pp")]


def ranking_markdown(table: pd.DataFrame, summaries: list[dict]) -> str:
    lines = ["# Design ranking under the Maxwell wall and its drag-equivalent CLL wall", "",
             "Per surface α_T = g = s: the CLL wall (α_n at the configured σ_t) that gives the reference body "
             "the reference's Maxwell DSMC drag (exact CLL panel model, `vleo.physics.cll.equivalent_cll`); every "
             "design flown in the DSMC with both walls. Δt_L is each design's lifetime change against the "
             "reference flown with the same wall (± one standard error); rank 1 = longest lifetime.", ""]
    for summ in summaries:
        s = summ["surface"]
        grp = table[table["surface"] == s]
        lines += [f"## α_T = g = {s} → CLL α_n = {summ['alpha_n']:.4f}, σ_t = {summ['sigma_t']:.2f}", ""]
        lines.append("| " + " | ".join(h for _, h in COLUMNS_MD) + " |")
        lines.append("|" + "---|" * len(COLUMNS_MD))
        for _, r in grp.iterrows():
            cells = [r["body"],
                     f"{r['cd_maxwell']:.4f} ± {r['cd_stderr_maxwell']:.4f}",
                     f"{r['dlifetime_maxwell_pct']:+.2f} ± {r['dlifetime_stderr_maxwell_pct']:.2f}",
                     str(r["rank_maxwell"]),
                     f"{r['cd_cll']:.4f} ± {r['cd_stderr_cll']:.4f}",
                     f"{r['dlifetime_cll_pct']:+.2f} ± {r['dlifetime_stderr_cll_pct']:.2f}",
                     str(r["rank_cll"]), f"{r['dlifetime_change_pp']:+.2f}"]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
        verdict = "changes" if summ["ranking_changed"] else "is the same"
        lines.append(f"Ranking of the designs {verdict} under CLL "
                     f"(Maxwell: {', '.join(summ['order_maxwell'])}; CLL: {', '.join(summ['order_cll'])}).")
        lines.append(f"Order of shapes changes at tails: {summ['shape_order_changed_at_tails'] or 'none'}; "
                     f"order of tails changes for shapes: {summ['tail_order_changed_for_shapes'] or 'none'}.")
        for sw in summ["swaps"]:
            lines.append(f"- swapped: {sw['pair'][0]} vs {sw['pair'][1]}: {sw['maxwell_pp']:+.2f} pp under Maxwell "
                         f"({sw['z_maxwell']:+.1f} σ), {sw['cll_pp']:+.2f} pp under CLL ({sw['z_cll']:+.1f} σ)")
        lines.append("")
    return "\n".join(lines)
