"""The study's stability table (results/tables/stability.{csv,md}): every body at every surface it is flown
at, the DSMC moment checks, and the roll-orientation sweep of the non-axisymmetric shapes (docs/stability.md).

Everything here is computed from the exact panel model (vleo.aero.stability); the DSMC cases only give
the error bar of C_m_alpha and the panel-vs-DSMC agreement."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from vleo.aero import AeroMesh, panel_loads, wall_table
from vleo.aero.stability import fit_dsmc_slope, roll_sweep, stability, transfer_moment
from vleo.physics.lifetime import ballistic_coefficient, lifetime_days
from vleo.study.grid import fmt_surface, parse_body, study_cases
from vleo.walls import Surface

KIND_ORDER = {"reference": 0, "optimised": 1, "ring": 2}


@dataclass(frozen=True)
class BodyCase:
    """One row of the table: a body flown aligned at one surface (alpha_T = g)."""

    body: str
    surface: float

    @property
    def key(self) -> str:
        return f"{self.body}@{fmt_surface(self.surface)}"


def stability_cases(config: dict) -> list[BodyCase]:
    """Every body of the study at every surface it is flown aligned at (the aligned cases of study_cases),
    users' own bodies (config custom_bodies) included."""
    seen, out = set(), []
    for c in study_cases(config["grid"], config.get("better_designs"), config.get("custom_bodies")):
        if c.aoa_deg == 0.0 and c.alpha_t == c.g and (c.body, fmt_surface(c.alpha_t)) not in seen:
            seen.add((c.body, fmt_surface(c.alpha_t)))
            out.append(BodyCase(c.body, float(c.alpha_t)))
    return out


def _body_at(b: str, s: float) -> str:
    return b if (b == "reference" or b.startswith("ring")) else f"{b}-s{fmt_surface(s)}"


def dsmc_check_cases(config: dict) -> list[tuple[str, float, float]]:
    """(body id, surface, chi) of the DSMC moment checks: config stability.dsmc_* plus the study's own
    angle-of-attack cases (grid.aoa_*), which cost nothing extra and join the fit of their body."""
    stab, grid = config["stability"], config["grid"]
    s = float(stab["dsmc_surface"])
    out = [(_body_at(b, s), s, float(a)) for b in stab["dsmc_bodies"] for a in stab["dsmc_aoa_deg"]]
    s = float(grid["aoa_surface"])
    out += [(_body_at(b, s), s, float(a)) for b in grid["aoa_bodies"] for a in grid["aoa_deg"] if float(a) > 0]
    seen, unique = set(), []
    for b, s, a in out:
        key = (b, fmt_surface(s), f"{a:g}")
        if key not in seen:
            seen.add(key)
            unique.append((b, s, a))
    return sorted(unique)


def _cg_args(cg):
    """config stability.cg: a number (offset along +x from the volume centroid, % L) or a point [x, y, z] m."""
    if isinstance(cg, (list, tuple, np.ndarray)):
        return {"cg": np.asarray(cg, float)}
    return {"offset_pct_L": float(cg)}


def _body_facts(body: str) -> dict:
    p = parse_body(body)
    kind = "ring" if body.startswith("ring") else p["body"]
    return {"kind": kind, "shape": p["shape"], "tail_pct": p["tail_pct"], "ring": p["ring"],
            "objective": p["objective"]}


def _body_cg_args(body: str, metas: dict, cg):
    """A user body's own CG (custom_bodies.<name>.cg, in its mesh sidecar as cg_m with cg_source "config"), else
    config stability.cg (`_cg_args`)."""
    meta = metas.get(body) or {}
    if meta.get("cg_source") == "config" and meta.get("cg_m") is not None:
        return {"cg": np.asarray(meta["cg_m"], float)}
    return _cg_args(cg)


def stability_table(cases, meshes: dict, metas: dict, atm, stab_cfg: dict, mass_kg: float, altitude_km: float,
                    wall_temperature_K: float = 300.0, dsmc: dict | None = None, masses: dict | None = None):
    """(table, curves, dsmc_rows): one row per BodyCase; curves = pitch/yaw databases (long format);
    dsmc_rows = one row per DSMC check. meshes: body -> mesh (path, trimesh or AeroMesh), metas: body ->
    mesh facts (a_ref_m2; a user body's cg_m); dsmc: (body, surface, chi) -> DSMC result dict (JSON of the dsmc rule);
    masses: {body: kg} of the user bodies (custom_bodies.<name>.mass_kg), overriding `mass_kg` for them."""
    from vleo.study.decay_lifetimes import body_mass

    tables, prepared, rows, curves = {}, {}, [], []
    results = {}
    for case in cases:
        key = fmt_surface(case.surface)
        surface = Surface(case.surface, case.surface, wall_temperature_K)
        if key not in tables:
            tables[key] = wall_table(atm, surface)
        if case.body not in prepared:
            prepared[case.body] = AeroMesh.from_mesh(meshes[case.body])
        am = prepared[case.body]
        a_ref = float(metas[case.body]["a_ref_m2"]) if case.body in metas else None
        st = stability(am, atm, surface, range_deg=stab_cfg["range_deg"], step_deg=stab_cfg["step_deg"],
                       table=tables[key], a_ref_m2=a_ref, **_body_cg_args(case.body, metas, stab_cfg["cg"]))
        results[case.key] = st
        s = st.summary()
        body_kg = body_mass(masses, case.body, mass_kg)
        beta = ballistic_coefficient(body_kg, st.cd0, st.a_ref_m2)
        row = {"body": case.body, **_body_facts(case.body), "alpha_t": case.surface, "g": case.surface,
               "cg_x_m": s["cg_x_m"], "cg_source": s["cg_source"], "centroid_x_m": s["centroid_x_m"],
               "cp_x_m": s["cp_x_m"], "cp_x_yaw_m": s["cp_x_yaw_m"], "static_margin_pct_L": s["static_margin_pct_L"],
               "static_margin_pitch_pct_L": s["static_margin_pitch_pct_L"],
               "static_margin_yaw_pct_L": s["static_margin_yaw_pct_L"],
               "cm_alpha_per_rad": s["cm_alpha_per_rad"], "cm_alpha_stderr_per_rad": np.nan,
               "cm_alpha_dsmc_per_rad": np.nan, "dsmc_fit_chi2": np.nan,
               "cn_beta_per_rad": s["cn_beta_per_rad"], "stiffness_Nm_per_rad": s["stiffness_Nm_per_rad"],
               "stiffness_yaw_Nm_per_rad": s["stiffness_yaw_Nm_per_rad"], "stable": s["stable"],
               "verdict": s["verdict"], "cg_aft_limit_pct_L": s["cg_aft_limit_pct_L"],
               "cg_shift_needed_pct_L": s["cg_shift_needed_pct_L"],
               "trim_aoa_deg": ";".join(f"{v:g}" for v in s["trim_aoa_deg"]),
               "trim_sideslip_deg": ";".join(f"{v:g}" for v in s["trim_sideslip_deg"]),
               "max_abs_c_roll": s["max_abs_c_roll"], "max_abs_mx_Nm": s["max_abs_mx_Nm"], "cd0": s["cd0"],
               "drag0_N": s["drag0_N"], "mass_kg": body_kg, "lifetime_panel_d": float(lifetime_days(beta, altitude_km)),
               "a_ref_m2": s["a_ref_m2"], "l_ref_m": s["l_ref_m"], "length_m": s["length_m"],
               "convex": s["convex"], "warnings": "; ".join(s["warnings"])}
        rows.append(row)
        for sweep, db, ang in (("pitch", st.pitch, "aoa_deg"), ("yaw", st.yaw, "sideslip_deg")):
            curves.append(pd.DataFrame({"body": case.body, "alpha_t": case.surface, "sweep": sweep,
                                        "angle_deg": db[ang], "c_pitch": db["c_pitch"], "c_yaw": db["c_yaw"],
                                        "c_roll": db["c_roll"], "mz_Nm": db["mz_Nm"], "my_Nm": db["my_Nm"],
                                        "cd": db["cd"], "cl": db["cl"], "cs": db["cs"]}))
    table = pd.DataFrame(rows)
    dsmc_rows = []
    for (body, surf, chi), res in sorted((dsmc or {}).items()):
        key = BodyCase(body, surf).key
        st = results.get(key)
        if st is None:
            continue
        am = prepared[body]
        surface = Surface(surf, surf, wall_temperature_K)
        panel = panel_loads(am, atm, surface, chi, 0.0, ref_point=st.cg_m, a_ref_m2=st.a_ref_m2,
                            table=tables[fmt_surface(surf)])
        f, m0 = np.asarray(res["force_N"], float), np.asarray(res["moment_Nm"], float)
        sf, sm = np.asarray(res["force_stderr_N"], float), np.asarray(res["moment_stderr_Nm"], float)
        r0 = np.asarray(res["moment_point_m"], float)
        m = transfer_moment(m0, f, r0, st.cg_m)
        d = r0 - st.cg_m
        # error of (d x F): components treated as independent of the moment's (no batch covariance in the JSON)
        s_cross = np.sqrt(np.array([d[1] ** 2 * sf[2] ** 2 + d[2] ** 2 * sf[1] ** 2,
                                    d[2] ** 2 * sf[0] ** 2 + d[0] ** 2 * sf[2] ** 2,
                                    d[0] ** 2 * sf[1] ** 2 + d[1] ** 2 * sf[0] ** 2]))
        sig = np.sqrt(sm**2 + s_cross**2)
        z = (m - panel.moment_Nm) / np.where(sig > 0, sig, np.nan)
        dsmc_rows.append({"body": body, "alpha_t": surf, "g": surf, "aoa_deg": chi,
                          "mz_dsmc_Nm": m[2], "mz_stderr_Nm": sig[2], "mz_panel_Nm": panel.moment_Nm[2],
                          "z_mz": z[2], "z_mx": z[0], "z_my": z[1], "max_abs_z": float(np.nanmax(np.abs(z))),
                          "drag_dsmc_N": res["drag_N"], "drag_panel_N": panel.drag_N,
                          "n_particles": res["n_particles"], "convex": am.convex,
                          "cg_x_m": st.cg_m[0], "moment_point_x_m": r0[0]})
    dsmc_df = pd.DataFrame(dsmc_rows)
    if len(dsmc_df):
        for (body, surf), grp in dsmc_df.groupby(["body", "alpha_t"]):
            st = results[BodyCase(body, surf).key]
            qal = st.q_Pa * st.a_ref_m2 * st.l_ref_m
            k, ke, chi2 = fit_dsmc_slope(grp["aoa_deg"], grp["mz_dsmc_Nm"], grp["mz_stderr_Nm"], qal)
            sel = (table["body"] == body) & (table["alpha_t"] == surf)
            table.loc[sel, ["cm_alpha_dsmc_per_rad", "cm_alpha_stderr_per_rad", "dsmc_fit_chi2"]] = [k, ke, chi2]
    table = table.sort_values(["alpha_t", "kind", "shape", "tail_pct", "objective", "body"],
                              key=lambda s: s.map(KIND_ORDER) if s.name == "kind" else s,
                              ascending=[False, True, True, True, True, True], kind="stable").reset_index(drop=True)
    curves = pd.concat(curves, ignore_index=True) if curves else pd.DataFrame()
    return table, curves, dsmc_df


def roll_table(cases, meshes, metas, atm, stab_cfg, mass_kg, altitude_km, wall_temperature_K=300.0, masses=None):
    """Drag, transverse force and lifetime of the non-axisymmetric shapes (b), (c) at every total angle and
    roll orientation (config stability.roll_total_deg, roll_deg); dlifetime_vs_roll0_pct against roll 0
    at the same total angle. masses: {body: kg} of the user bodies, as in `stability_table`."""
    from vleo.study.decay_lifetimes import body_mass

    frames = []
    tables = {}
    for case in cases:
        f = _body_facts(case.body)
        if f["shape"] not in ("b", "c"):
            continue
        surface = Surface(case.surface, case.surface, wall_temperature_K)
        key = fmt_surface(case.surface)
        if key not in tables:
            tables[key] = wall_table(atm, surface)
        a_ref = float(metas[case.body]["a_ref_m2"]) if case.body in metas else None
        df = roll_sweep(meshes[case.body], atm, surface, stab_cfg["roll_total_deg"], stab_cfg["roll_deg"],
                        table=tables[key], a_ref_m2=a_ref)
        a = a_ref if a_ref is not None else AeroMesh.from_mesh(meshes[case.body]).frontal_area_m2
        df["lifetime_panel_d"] = lifetime_days(ballistic_coefficient(body_mass(masses, case.body, mass_kg), df["cd"].to_numpy(), a), altitude_km)
        base = df[df["roll_deg"] == df["roll_deg"].min()].set_index("total_deg")
        life0 = df["total_deg"].map(base["lifetime_panel_d"])
        df["dlifetime_vs_roll0_pct"] = 100.0 * (df["lifetime_panel_d"] / life0 - 1.0)
        df["ddrag_vs_roll0_pct"] = 100.0 * (df["drag_N"] / df["total_deg"].map(base["drag_N"]) - 1.0)
        df.insert(0, "body", case.body)
        df.insert(1, "alpha_t", case.surface)
        frames.append(df)
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(
        columns=["body", "alpha_t", "total_deg", "roll_deg", "drag_N", "cd", "lifetime_panel_d",
                 "dlifetime_vs_roll0_pct"])


def recommendation(table: pd.DataFrame) -> dict:
    """Per surface (alpha_T = g, lifetimes compare only there): the longest panel-model lifetime among the
    statically stable rows (None without one), the row needing the least forward CG shift (ties: the longest
    life), and the longest-lived row. {surface: {"stable_longest_life", "least_cg_shift", "longest_life"}}."""
    out = {}
    for surf, grp in table.groupby("alpha_t", sort=False):
        stable = grp[grp["stable"]]
        ranked = grp.sort_values(["cg_shift_needed_pct_L", "lifetime_panel_d"], ascending=[True, False])
        out[float(surf)] = {
            "stable_longest_life": stable.loc[stable["lifetime_panel_d"].idxmax()] if len(stable) else None,
            "least_cg_shift": ranked.iloc[0], "longest_life": grp.loc[grp["lifetime_panel_d"].idxmax()]}
    return out


def _fmt(v, spec=".4g"):
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (float, np.floating)):
        return "" if not np.isfinite(v) else format(float(v), spec)
    return str(v)


def markdown(table: pd.DataFrame, dsmc_df: pd.DataFrame, roll_df: pd.DataFrame, cg_text: str) -> str:
    """results/tables/stability.md: the table, the findings and the recommendation."""
    cols = ["body", "alpha_t", "cg_x_m", "cp_x_m", "static_margin_pct_L", "cm_alpha_per_rad",
            "cm_alpha_stderr_per_rad", "cn_beta_per_rad", "stiffness_Nm_per_rad", "verdict", "cg_aft_limit_pct_L",
            "trim_aoa_deg", "max_abs_c_roll", "lifetime_panel_d"]
    lines = ["# Static attitude stability", "",
             f"Exact panel model (PICLas wall) about the CG ({cg_text}); derivatives per rad in vleo's frames, "
             "positive = restoring (docs/stability.md); static margin = (neutral point − CG)/L; "
             "`cg_aft_limit_pct_L`: the most aft CG (from the nose, % L) that is still stable; lifetime from the "
             "panel drag at zero attitude.", "",
             "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in table.iterrows():
        lines.append("| " + " | ".join(_fmt(r[c]) for c in cols) + " |")
    lines += ["", "## Findings", ""]
    n_stable = int(table["stable"].sum())
    lines.append(f"* {n_stable} of {len(table)} body/surface rows are statically stable about the CG: "
                 + (", ".join(f"{r.body} ({r.alpha_t:.2f})" for r in table[table['stable']].itertuples()) or "none")
                 + ".")
    neutral = table[table["verdict"] == "neutral"]
    if len(neutral):
        lines.append("* neutral (|C_m_alpha| < 1e-9): " + ", ".join(f"{r.body} ({r.alpha_t:.2f})"
                                                                   for r in neutral.itertuples()) + ".")
    opt = table[table["kind"] == "optimised"]
    if len(opt):
        by_tail = opt.groupby("tail_pct")["cp_x_m"].mean() / opt["length_m"].mean() * 100
        lines.append("* tails and the neutral point (mean over shapes and surfaces, % L from the nose): "
                     + ", ".join(f"tail {t} %: {v:.1f}" for t, v in by_tail.items()) + ".")
    rec = recommendation(table)
    if rec:
        lines += ["", "## Recommendation (per surface: lifetimes compare at the same α_T = g)", ""]
    for surf, r3 in rec.items():
        r = r3["stable_longest_life"]
        if r is not None:
            lines.append(f"* α_T = g = {surf:.2f}: longest life among the statically stable designs: **{r['body']}**, "
                         f"{r['lifetime_panel_d']:.2f} d, static margin {r['static_margin_pct_L']:.2f} % L.")
        else:
            lines.append(f"* α_T = g = {surf:.2f}: no body is statically stable about this CG.")
        r = r3["least_cg_shift"]
        lines.append(f"  least CG shift needed: {r['body']}, {r['cg_shift_needed_pct_L']:.2f} % L forward, "
                     f"{r['lifetime_panel_d']:.2f} d.")
        r = r3["longest_life"]
        lines.append(f"  longest life: {r['body']}, {r['lifetime_panel_d']:.2f} d, {r['verdict']}; stable with the CG "
                     f"at most {r['cg_aft_limit_pct_L']:.1f} % L from the nose ({r['cg_shift_needed_pct_L']:.2f} % L "
                     f"forward of the centroid-based CG).")
    if len(dsmc_df):
        lines += ["", "## Panel model vs DSMC moments (about the CG)", "",
                  "| body | α_T = g | χ / ° | M_z DSMC / N m | M_z panel / N m | Δ M_z / σ "
                  "| max \\|Δ M\\| / σ | convex |",
                  "|---|---|---|---|---|---|---|---|"]
        for r in dsmc_df.itertuples():
            lines.append(f"| {r.body} | {r.alpha_t:.2f} | {r.aoa_deg:g} | {r.mz_dsmc_Nm:.4g} ± {r.mz_stderr_Nm:.2g} "
                         f"| {r.mz_panel_Nm:.4g} | {r.z_mz:+.2f} | {r.max_abs_z:.2f} | {_fmt(bool(r.convex))} |")
    if len(roll_df):
        lines += ["", "## Roll orientation of the non-axisymmetric shapes (b), (c)", "",
                  "Total angle θ off the axis at roll orientation φ (φ = 0: pitch plane, 45°: the diagonal); "
                  "changes against φ = 0 at the same θ.", "",
                  "| body | α_T = g | θ / ° | φ / ° | C_D | transverse / N | Δ drag / % | Δ lifetime / % |",
                  "|---|---|---|---|---|---|---|---|"]
        for r in roll_df.itertuples():
            lines.append(f"| {r.body} | {r.alpha_t:.2f} | {r.total_deg:g} | {r.roll_deg:g} | {r.cd:.4f} | "
                         f"{r.transverse_N:.3g} | {r.ddrag_vs_roll0_pct:+.3f} | {r.dlifetime_vs_roll0_pct:+.3f} |")
    return "\n".join(lines) + "\n"
