"""The study's decay lifetimes (workflow rule `decay_lifetimes`, docs/orbit.md): every aligned body of the grid
flown from a start altitude to re-entry through NRLMSISE-00 under each solar scenario, with C_D A from the
exact panel model (vleo.aero) scaled to the body's DSMC C_D A at the study free stream; the reference
comparison, the rank correlation of the designs across scenarios and the altitude curves."""

from __future__ import annotations

import numpy as np

from vleo.study.grid import BASELINE, Case, fmt_surface, parse_body

COLUMNS = ["body", "kind", "alpha_t", "g", "scenario", "start_km", "reentry_km", "start_date", "inclination_deg",
           "mass_kg", "convex", "cda_dsmc_m2", "panel_scale", "cda_start_m2", "beta_start_kg_m2", "lifetime_d",
           "dlifetime_pct", "dlifetime_same_surface_pct", "lifetime_eq4_d", "decay_over_eq4", "reentered", "censored", "horizon_d"]


CYCLE_END_MARGIN_S = 62 * 86400.0  # the last MSIS and C_D A blocks reach up to 60 days past the time reached


def body_mass(masses: dict | None, body: str, default_kg: float) -> float:
    """A body's own mass (`masses`: {body: kg}, the user bodies' custom_bodies.<name>.mass_kg), else the study's."""
    return float((masses or {}).get(body, default_kg))


def decay_cases(cases: list[Case]) -> list[Case]:
    """The aligned (zero-attitude) cases: each design at its surface, the reference at each surface, the rings
    at theirs (the grid's order, without duplicates)."""
    return [c for c in cases if float(c.aoa_deg) == 0.0]


def _kind(body: str) -> str:
    return parse_body(body)["body"]


def panel_key(body: str, alpha_t, g) -> str:
    """Name of a body's entry in the `decay_panels` file."""
    return f"{body}|{float(alpha_t)!r}|{float(g)!r}"


def write_panels(cases, meshes, path, wall_temperature_K: float = 300.0) -> int:
    """The `decay_panels` step: for each (body, alpha_t, g) of `cases` the exact panel model's state
    (`AeroPanel.state`: incidence classes and C_k at the (T, V) nodes) on its mesh, in one npz. This is the
    DSMC-independent part of every body's decay drag; the per-scenario jobs only read it. Returns the count."""
    from vleo.io import atomic_path
    from vleo.orbit.aero_drag import AeroPanel
    from vleo.orbit.table import _load_mesh
    from vleo.walls import Surface

    arrays = {"keys": np.array([panel_key(*c) for c in cases]), "wall_temperature_K": np.array(wall_temperature_K)}
    for i, ((_body, alpha_t, g), stl) in enumerate(zip(cases, meshes, strict=True)):
        panel = AeroPanel(_load_mesh(stl), Surface(float(alpha_t), float(g), float(wall_temperature_K)))
        for k, v in panel.state().items():
            arrays[f"{i}/{k}"] = v
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
    return len(cases)


def read_panels(path) -> dict:
    """{panel_key: (state dict, wall temperature)} of a `write_panels` file."""
    with np.load(path, allow_pickle=False) as z:
        keys = [str(k) for k in z["keys"]]
        t_w = float(z["wall_temperature_K"])
        out = {}
        for i, key in enumerate(keys):
            pre = f"{i}/"
            out[key] = ({k[len(pre):]: z[k] for k in z.files if k.startswith(pre)}, t_w)
    return out


def decay_models(rows, atm, panel: str = "aero", panels: dict | None = None) -> list:
    """[(body, alpha_t, g, model, meta)] for rows [(body, alpha_t, g, dsmc RESULT.json, mesh STL)]: the panel
    model on each mesh scaled to the body's DSMC C_D A at `atm` (`vleo.orbit.table.load_body`). With `panels`
    (`read_panels`) the aero panel models are rebuilt from their stored state instead of from the meshes, the
    same in every bit."""
    from vleo.orbit.table import load_body

    models = []
    for body, alpha_t, g, res_json, stl in rows:
        key = panel_key(body, alpha_t, g)
        if panels is not None and panel == "aero" and key in panels:
            from vleo.errors import VleoInputError
            from vleo.orbit.aero_drag import AeroPanel, dsmc_scaled_aero
            from vleo.walls import Surface

            const, meta = load_body(res_json, alpha_t, g)  # the DSMC C_D A (and the checks of its surface)
            state, t_w = panels[key]
            from vleo.io import read_json

            data = read_json(res_json)
            from vleo.orbit.provenance import check_atmosphere

            meta["notes"] = check_atmosphere(data, atm, repr(str(res_json)), "the study's atmosphere")
            t_dsmc = float(data.get("wall_temperature_K", 300.0))  # as load_body's surface
            if t_dsmc != t_w:
                raise VleoInputError(f"{res_json}: wall temperature {t_dsmc!r} K, the decay panels have {t_w!r} K")
            surface = Surface(meta["alpha_t"], meta["g"], t_w)
            model = dsmc_scaled_aero(None, surface, const.cda, atm, panel=AeroPanel.from_state(state, surface))
            meta.update(panel=panel, scale=model.factor, dsmc_cda_m2=const.cda,
                        source=f"{res_json} scaled {panel} panel (decay panels, factor {model.factor:.4f})")
        else:
            model, meta = load_body(res_json, alpha_t, g, panel_mesh=stl, panel=panel, reference_atm=atm)
        models.append((body, float(alpha_t), float(g), model, meta))
    return models


def scenario_rows(models, mass_kg: float, scenario_name: str, start_kms, start_date: str, reentry_km: float,
                  inclination_deg: float, eq4_altitude_km: float = 350.0, masses: dict | None = None,
                  **decay_kw) -> tuple:
    """Every body of `models` (`decay_models`) flown under one scenario from each start altitude. Returns
    (rows: list of dicts, the table's columns without the reference comparisons, in the order start
    altitude, body; {(body, alpha_t, g, scenario, start_km): DecayResult}). `masses` ({body: kg}, the user bodies'
    custom_bodies.<name>.mass_kg) overrides `mass_kg` body by body. The scenarios are independent
    (each has its own atmosphere cache), so a study may run them in separate processes."""
    from vleo.orbit.decay import DAY_S, YEAR_S, decay
    from vleo.orbit.solar import parse_date
    from vleo.orbit.solar import scenario as make_scenario
    from vleo.physics.lifetime import lifetime_days

    scen = make_scenario(scenario_name)
    default_mass = mass_kg
    out, results = [], {}
    max_years = float(decay_kw.pop("max_years", 30.0))
    years = max_years
    if scen.coverage is not None:  # stop (no re-entry) before the solar-cycle model ends
        left = (scen.coverage[1] - parse_date(start_date)) / np.timedelta64(1, "s") - CYCLE_END_MARGIN_S
        years = min(years, left / YEAR_S)
    horizon_d = years * YEAR_S / DAY_S
    for start_km in map(float, start_kms):
        for body, alpha_t, g, model, meta in models:
            mass_kg = body_mass(masses, body, default_mass)
            r = decay(model, mass_kg, start_km, scen, start_date, reentry_km, inclination_deg,
                      max_years=years, **decay_kw)
            results[(body, alpha_t, g, scen.name, start_km)] = r
            beta = mass_kg / meta["dsmc_cda_m2"]
            eq4 = float(lifetime_days(beta, start_km)) if start_km == float(eq4_altitude_km) else np.nan
            out.append({"body": body, "kind": _kind(body), "alpha_t": alpha_t, "g": g, "scenario": scen.name,
                        "start_km": start_km, "reentry_km": float(reentry_km),
                        "start_date": r.inputs["start_date"], "inclination_deg": float(inclination_deg),
                        "mass_kg": float(mass_kg), "convex": getattr(getattr(model, "base", model), "convex", None),
                        "cda_dsmc_m2": meta["dsmc_cda_m2"],
                        "panel_scale": meta["scale"], "cda_start_m2": float(r.cda_m2[0]),
                        "beta_start_kg_m2": mass_kg / float(r.cda_m2[0]),
                        # censored: flown to the horizon without re-entry; the lifetime is at least the horizon
                        "lifetime_d": r.lifetime_d if r.reentered else horizon_d, "lifetime_eq4_d": eq4,
                        "reentered": bool(r.reentered), "censored": not r.reentered, "horizon_d": horizon_d})
    return out, results


def decay_table(rows, start_kms, scenarios):
    """The decay table (COLUMNS) from the rows of every scenario (`scenario_rows`, any order): ordered by
    start altitude, scenario (as listed), body, with the comparisons against the reference (`decay_study`)."""
    import pandas as pd

    s_order = {float(k): i for i, k in enumerate(start_kms)}
    c_order = {str(n): i for i, n in enumerate(scenarios)}
    rows = sorted(rows, key=lambda r: (s_order[float(r["start_km"])], c_order[r["scenario"]]))  # stable: bodies
    df = pd.DataFrame(rows)
    if "censored" not in df:  # rows written before the censoring columns: re-entry within the horizon or not
        df["censored"] = ~df["reentered"].astype(bool)
        df["horizon_d"] = np.nan
    df["dlifetime_pct"] = np.nan
    df["dlifetime_same_surface_pct"] = np.nan
    ref = df[df["body"] == BASELINE[0]]
    for i, row in df.iterrows():
        same = ref[(ref["scenario"] == row["scenario"]) & (ref["start_km"] == row["start_km"])]
        base = same[(same["alpha_t"] == BASELINE[1]) & (same["g"] == BASELINE[2])]
        # against a censored reference the change is unknown (empty); a censored body's is a lower bound
        if len(base) and not base["censored"].iloc[0]:
            df.at[i, "dlifetime_pct"] = 100.0 * (row["lifetime_d"] / base["lifetime_d"].iloc[0] - 1.0)
        own = same[(same["alpha_t"] == row["alpha_t"]) & (same["g"] == row["g"])]
        if len(own) and not own["censored"].iloc[0]:
            df.at[i, "dlifetime_same_surface_pct"] = 100.0 * (row["lifetime_d"] / own["lifetime_d"].iloc[0] - 1.0)
    df["decay_over_eq4"] = df["lifetime_d"] / df["lifetime_eq4_d"]
    return df[COLUMNS]


def write_scenario(rows, results, rows_path, curves_path) -> None:
    """The `decay_scenario` step's files: the rows (JSON; floats as Python writes them, so they read back in
    every bit; inf and nan as JSON's Infinity and NaN) with each curve's key, and the curves (npz)."""
    import json

    from vleo.io import atomic_path

    keys = list(results)
    doc = {"rows": rows, "curves": [{"key": list(k), "lifetime_s": float(results[k].lifetime_s),
                                     "reentered": bool(results[k].reentered)} for k in keys]}
    arrays = {}
    for i, k in enumerate(keys):
        arrays[f"{i}/t_s"] = results[k].t_s
        arrays[f"{i}/altitude_km"] = results[k].altitude_km
    with atomic_path(curves_path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
    with atomic_path(rows_path) as tmp:
        tmp.write_text(json.dumps(doc, indent=1) + "\n")


def read_scenarios(rows_paths, curves_paths) -> tuple:
    """(rows of every scenario, {key: DecayResult with the altitude curve}) from `write_scenario` files."""
    import json
    from pathlib import Path

    from vleo.orbit.decay import DecayResult

    rows, results = [], {}
    empty = np.empty(0)
    for rp, cp in zip(rows_paths, curves_paths, strict=True):
        doc = json.loads(Path(rp).read_text())
        rows += doc["rows"]
        with np.load(cp, allow_pickle=False) as z:
            for i, c in enumerate(doc["curves"]):
                body, a, g, scen, start = c["key"]
                results[(body, float(a), float(g), scen, float(start))] = DecayResult(
                    c["lifetime_s"], c["reentered"], z[f"{i}/t_s"], z[f"{i}/altitude_km"], empty, empty, empty,
                    empty, empty, empty)
    return rows, results


def decay_study(rows, atm, mass_kg: float, scenarios, start_kms, start_date: str, reentry_km: float,
                inclination_deg: float, eq4_altitude_km: float = 350.0, panel: str = "aero", panels=None,
                **decay_kw):
    """rows: [(body, alpha_t, g, dsmc RESULT.json, mesh STL)]. Returns (DataFrame with COLUMNS,
    {(body, alpha_t, g, scenario, start_km): DecayResult}); in one process what the workflow runs as
    `decay_panels`, one `decay_scenario` per scenario and `decay_lifetimes`.

    dlifetime_pct: against the reference at alpha_T = g = 0.95 (the paper's convention, study.grid.BASELINE)
    under the same scenario and start altitude; dlifetime_same_surface_pct: against the reference at the
    body's own surface (empty where the grid has none). lifetime_eq4_d: the paper's Eq. (4) at the start
    altitude's Vallado row for the body's DSMC beta (only for start_km == eq4_altitude_km)."""
    models = decay_models(rows, atm, panel, panels)
    out, results = [], {}
    for name in scenarios:
        r, res = scenario_rows(models, mass_kg, name, start_kms, start_date, reentry_km, inclination_deg,
                               eq4_altitude_km, **dict(decay_kw))
        out += r
        results.update(res)
    return decay_table(out, start_kms, [make_name(n) for n in scenarios]), results


def make_name(scenario) -> str:
    """The table's name of a scenario given as in the config."""
    from vleo.orbit.solar import scenario as make_scenario

    return make_scenario(scenario).name


def _surface_label(alpha_t, g) -> str:
    a, gg = fmt_surface(alpha_t), fmt_surface(g)
    return a if a == gg else f"{a}/{gg}"


def ranking(df, reference_scenario: str = "moderate") -> tuple:
    """Per surface (alpha_T = g) and start altitude: Spearman's rank correlation of the bodies' lifetimes
    under each scenario against `reference_scenario`, and the best body (longest lifetime) per scenario.
    Returns (correlations DataFrame, best DataFrame)."""
    import pandas as pd
    from scipy.stats import spearmanr

    corr, best = [], []
    scen_names = list(dict.fromkeys(df["scenario"]))
    ref_scen = reference_scenario if reference_scenario in scen_names else scen_names[0]
    for (a, g, start_km), grp in df.groupby(["alpha_t", "g", "start_km"], sort=True):
        piv = grp.pivot_table(index="body", columns="scenario", values="lifetime_d")
        order_ref = piv[ref_scen].sort_values(ascending=False).index.tolist()
        for s in scen_names:
            col = piv[s]
            rho = float(spearmanr(piv[ref_scen], col).statistic) if len(piv) >= 3 else np.nan
            order = col.sort_values(ascending=False).index.tolist()
            corr.append({"surface": _surface_label(a, g), "start_km": start_km, "scenario": s,
                         "n_bodies": len(piv), "spearman_vs_" + ref_scen: rho,
                         "same_order": order == order_ref})
            best.append({"surface": _surface_label(a, g), "start_km": start_km, "scenario": s,
                         "best_body": order[0], "lifetime_d": float(col[order[0]]),
                         "second_body": order[1] if len(order) > 1 else "",
                         "lifetime_second_d": float(col[order[1]]) if len(order) > 1 else np.nan})
    return pd.DataFrame(corr), pd.DataFrame(best)


def ranking_markdown(df, reference_scenario: str = "moderate") -> str:
    """results/tables/decay_ranking.md: does the ranking of the designs change with solar activity?"""
    corr, best = ranking(df, reference_scenario)
    key = [c for c in corr.columns if c.startswith("spearman_vs_")][0]
    changed = corr[~corr["same_order"]]
    best_changes = best.groupby(["surface", "start_km"])["best_body"].nunique()
    lines = ["# Does the ranking of designs change with solar activity?", ""]
    if changed.empty:
        lines.append(f"No: at every surface the bodies rank in the same order by decay lifetime under every "
                     f"scenario as under `{reference_scenario}` activity.")
    else:
        where = ", ".join(f"{r.surface} ({r.scenario}, rho = {r[key]:.3f})" for _, r in changed.iterrows())
        lines.append(f"The order changes at: {where}. The best body changes with the scenario at "
                     f"{int((best_changes > 1).sum())} of {len(best_changes)} surface(s).")
    lines += ["", f"Spearman rank correlation of the lifetimes against `{reference_scenario}` per surface "
                  "(alpha_T = g; bodies: every aligned design, the reference and the rings at that surface):", ""]
    lines += _md(corr.rename(columns={key: "spearman_rho"}))
    lines += ["", "Best and second-best body per surface and scenario:", ""]
    lines += _md(best)
    return "\n".join(lines) + "\n"


def _md(df) -> list:
    cols = list(df.columns)
    out = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in df.iterrows():
        cells = []
        for c in cols:
            v = r[c]
            cells.append(f"{v:.4g}" if isinstance(v, (float, np.floating)) else str(v))
        out.append("| " + " | ".join(cells) + " |")
    return out


def best_per_surface(df, scenario: str = "moderate", start_km=None) -> list:
    """[(body, alpha_t, g)] of the longest-lived non-reference body per surface under `scenario`."""
    sub = df[(df["scenario"] == scenario) & (df["kind"] != "reference")]
    if start_km is not None:
        sub = sub[sub["start_km"] == float(start_km)]
    out = []
    for (a, g), grp in sub.groupby(["alpha_t", "g"], sort=True):
        r = grp.loc[grp["lifetime_d"].idxmax()]
        out.append((r["body"], float(a), float(g)))
    return out


def altitude_curves(df, results, scenario: str = "moderate") -> tuple[dict, str]:
    """({label: DecayResult}, title) of the altitude figure (vleo.plots.orbit.plot_decay): the reference and the
    best design per surface at the first start altitude."""
    sub = df[df["scenario"] == scenario]
    if sub.empty:
        scenario = df["scenario"].iloc[0]
        sub = df[df["scenario"] == scenario]
    start_km = float(sub["start_km"].iloc[0])
    curves = {}
    refs = sub[(sub["kind"] == "reference") & (sub["start_km"] == start_km)]
    for _, r in refs.iterrows():
        curves[f"reference {_surface_label(r.alpha_t, r.g)}"] = results[(r.body, r.alpha_t, r.g, scenario, start_km)]
    skipped = []
    for body, a, g in best_per_surface(df, scenario, start_km):
        r = results[(body, a, g, scenario, start_km)]
        if r.reentered:
            curves[f"{body} {_surface_label(a, g)}"] = r
        else:  # decades-long curves would flatten the others
            skipped.append(f"{body} {_surface_label(a, g)}")
    title = f"{start_km:g} km, {scenario} activity: reference and best design per α_T = g"
    if skipped:
        title += f"\n(no re-entry, not drawn: {', '.join(skipped)})"
    return curves, title


def decay_markdown(df) -> str:
    cols = ["body", "alpha_t", "g", "scenario", "start_km", "beta_start_kg_m2", "panel_scale", "lifetime_d",
            "dlifetime_pct", "dlifetime_same_surface_pct", "lifetime_eq4_d", "censored"]
    lines = ["# Lifetime through a decaying orbit (NRLMSISE-00, solar scenarios)", "",
             "dlifetime_pct: against the reference at alpha_T = g = 0.95 under the same scenario (the paper's "
             "convention); dlifetime_same_surface_pct: against the reference at the body's own surface. "
             "lifetime_eq4_d: the paper's Eq. (4) for the same DSMC beta. A censored body did not re-enter "
             "within the integration horizon: its lifetime is `> horizon` (and its changes lower bounds); a "
             "change against a censored reference is left empty.", ""]
    out = df[cols].astype(object)
    for i, r in df.iterrows():
        if r["censored"]:
            for c in ("lifetime_d", "dlifetime_pct", "dlifetime_same_surface_pct"):
                if np.isfinite(r[c]):
                    out.at[i, c] = f"> {r[c]:.4g}"
    return "\n".join(lines + _md(out)) + "\n"


__all__ = ["COLUMNS", "altitude_curves", "best_per_surface", "decay_cases", "decay_markdown", "decay_models",
           "decay_study", "decay_table", "panel_key", "read_panels", "read_scenarios", "scenario_rows",
           "write_panels", "write_scenario",
           "ranking", "ranking_markdown"]
