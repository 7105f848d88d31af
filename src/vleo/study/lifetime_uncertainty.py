"""The study's lifetimes as distributions (workflow rule `lifetime_uncertainty`, docs/uncertainty.md): every
aligned body of the decay study at its surface, its lifetime sampled over the uncertain inputs of
`vleo.uncertainty.inputs` (quasi-Monte Carlo), P5/P50/P95 with their order-statistic intervals, censoring at the
decay's horizon, the probability that a design outlives the reference and is the longest-lived at its surface,
and first-order and total Sobol indices of every input."""

from __future__ import annotations

import numpy as np

from vleo.study.decay_lifetimes import _kind, _md, body_mass

HORIZON_YEARS = 30.0  # the decay study's horizon (decay_lifetimes.scenario_rows' max_years)
NOMINAL_SCENARIO = "moderate"  # the decay row that anchors each design (F10.7 = 140 sfu, the nominal level)
QS = (0.05, 0.50, 0.95)
COLUMNS = ["body", "kind", "alpha_t", "g", "mass_kg", "start_km", "n_samples", "confidence", "horizon_d",
           *[f"p{round(q * 100)}_{k}" for q in QS for k in ("d", "low_d", "high_d", "censored")],
           "censored_fraction", "decay_nominal_d", "frozen_nominal_d", "anchor", "panel_over_dsmc",
           "p_outlives_reference", "p_outlives_reference_se", "p_longest_at_surface"]
SENS_COLUMNS = ["body", "kind", "alpha_t", "g", "input", "S1", "S1_conf", "ST", "ST_conf", "n_base",
                "n_evaluations", "dominant"]


def _anchor_row(decay_df, body, alpha_t, g, start_km):
    if decay_df is None or not len(decay_df):
        return None
    m = ((decay_df["body"] == body) & np.isclose(decay_df["alpha_t"], alpha_t) & np.isclose(decay_df["g"], g)
         & (decay_df["scenario"] == NOMINAL_SCENARIO) & np.isclose(decay_df["start_km"], start_km))
    rows = decay_df[m]
    return rows.iloc[0] if len(rows) else None


def uncertainty_study(models, inputs, atm, *, mass_kg: float, start_km: float, start_date: str,
                      inclination_deg: float, reentry_km: float, decay_df=None, masses: dict | None = None,
                      n_samples: int = 1024, n_sobol: int = 256, n_bootstrap: int = 200, confidence: float = 0.95,
                      n_f107: int = 9, n_alpha: int = 7, seed: int = 0, wall_temperature_K: float = 300.0,
                      meshes: dict | None = None):
    """models: `decay_lifetimes.decay_models` [(body, alpha_t, g, DSMC-scaled panel model, meta)]; decay_df: the
    decay table (its moderate rows at `start_km` anchor each design; without one the frozen model stands alone,
    anchor 1); meshes: {body: trimesh or mesh file} for the attitude factor where a model has no mesh of its own
    (rebuilt from `decay_panels` states). Returns (lifetime DataFrame with COLUMNS, sensitivity DataFrame with SENS_COLUMNS,
    {(body, alpha_t, g): (lifetimes d, censored)} of the percentile sample)."""
    import pandas as pd

    from vleo.uncertainty.propagate import build_model, nominal_values
    from vleo.uncertainty.sample import saltelli_points, sobol_points
    from vleo.uncertainty.sobol import sobol_indices
    from vleo.uncertainty.stats import censored_percentiles

    names = inputs.names
    horizon_d = HORIZON_YEARS * 365.25
    u = sobol_points(n_samples, len(names), seed) if names else np.full((int(n_samples), 0), 0.5)
    u_sobol = saltelli_points(names, n_sobol, seed) if names else None
    theta_max = max([float(inputs.attitude_deg(p).max(initial=0.0)) for p in (u, u_sobol) if p is not None],
                    default=0.0)  # the attitude factor's nodes cover every sampled pointing error
    rows, sens, samples = [], [], {}
    for body, alpha_t, g, model, meta in models:
        mass = body_mass(masses, body, mass_kg)
        lm = build_model(model, inputs, atm, alpha_t, g, start_km, start_date, inclination_deg, reentry_km,
                         horizon_d, n_f107, n_alpha, wall_temperature_K, (meshes or {}).get(body), theta_max)
        frozen = float(lm.frozen_d(nominal_values(alpha_t, g, mass, start_km))[0])
        ref = _anchor_row(decay_df, body, alpha_t, g, start_km)
        decay_d = np.nan
        if ref is not None and not bool(ref.get("censored", not ref["reentered"])):
            decay_d = float(ref["lifetime_d"])
            lm.anchor = decay_d / frozen
        t, cens = lm.lifetime_d(inputs.values(u, alpha_t, g, mass, start_km))
        samples[(body, float(alpha_t), float(g))] = (t, cens)
        row = {"body": body, "kind": _kind(body), "alpha_t": float(alpha_t), "g": float(g), "mass_kg": mass,
               "start_km": float(start_km), "n_samples": len(t), "confidence": float(confidence),
               "horizon_d": horizon_d, "censored_fraction": float(cens.mean()), "decay_nominal_d": decay_d,
               "frozen_nominal_d": frozen, "anchor": lm.anchor, "panel_over_dsmc": 1.0 / float(meta["scale"])}
        for q, pc in zip(QS, censored_percentiles(t, cens, QS, confidence), strict=True):
            k = f"p{round(q * 100)}"
            row.update({f"{k}_d": pc["value"], f"{k}_low_d": pc["low"], f"{k}_high_d": pc["high"],
                        f"{k}_censored": pc["censored"]})
        rows.append(row)
        if names:
            ts, _ = lm.lifetime_d(inputs.values(u_sobol, alpha_t, g, mass, start_km))
            ind = sobol_indices(names, np.log(ts), n_bootstrap, confidence, seed)
            top = max(ind, key=lambda r: -np.inf if np.isnan(r["ST"]) else r["ST"])["input"]
            for r in ind:
                sens.append({"body": body, "kind": row["kind"], "alpha_t": float(alpha_t), "g": float(g), **r,
                             "n_base": int(n_sobol), "n_evaluations": len(ts),
                             "dominant": r["input"] == top and not np.isnan(r["ST"])})
    df = pd.DataFrame(rows)
    _rankings(df, samples)
    return df[COLUMNS], pd.DataFrame(sens, columns=SENS_COLUMNS), samples


def _rankings(df, samples) -> None:
    """p_outlives_reference (and its binomial standard error) and p_longest_at_surface, in place: over the same
    input samples (common random numbers) per surface."""
    from vleo.uncertainty.stats import p_outlives

    df["p_outlives_reference"] = np.nan
    df["p_outlives_reference_se"] = np.nan
    df["p_longest_at_surface"] = np.nan
    for (a, g), grp in df.groupby(["alpha_t", "g"], sort=False):
        keys = [(r.body, a, g) for r in grp.itertuples()]
        t = np.array([samples[k][0] for k in keys])  # censored samples sit at the horizon
        best = t.max(axis=0)
        ties = (t == best[None, :]).sum(axis=0)
        share = (t == best[None, :]) / ties[None, :]  # a tie for the longest life is shared
        ref = [i for i, r in enumerate(grp.itertuples()) if r.kind == "reference"]
        for j, (i, _) in enumerate(grp.iterrows()):
            df.at[i, "p_longest_at_surface"] = float(share[j].mean())
            if ref and j != ref[0]:  # the reference itself: empty
                p, se = p_outlives(t[j], t[ref[0]])
                df.at[i, "p_outlives_reference"], df.at[i, "p_outlives_reference_se"] = p, se


def _cell(r, k) -> str:
    if r[f"{k}_censored"]:
        return f"> {r['horizon_d']:.5g}"
    lo = f"> {r['horizon_d']:.5g}" if r[f"{k}_low_d"] is None or np.isnan(r[f"{k}_low_d"]) else f"{r[f'{k}_low_d']:.4g}"
    hi = "> horizon" if r[f"{k}_high_d"] is None or np.isnan(r[f"{k}_high_d"]) else f"{r[f'{k}_high_d']:.4g}"
    return f"{r[f'{k}_d']:.4g} [{lo}, {hi}]"


def uncertainty_markdown(df, inputs) -> str:
    """results/tables/lifetime_uncertainty.md."""
    import pandas as pd

    conf = float(df["confidence"].iloc[0]) if len(df) else 0.95
    n = int(df["n_samples"].iloc[0]) if len(df) else 0
    spec = "; ".join(f"{k}: " + ", ".join(f"{kk} {vv:g}" for kk, vv in v.items()) for k, v in inputs.spec.items())
    lines = ["# Lifetime under uncertain inputs (P5 / P50 / P95)", "",
             f"{n} scrambled Sobol' samples per body of the inputs ({spec}); each percentile with its "
             f"distribution-free {conf:.0%} order-statistic interval in brackets (conservative for quasi-Monte "
             "Carlo points). A body that outlives the horizon is censored; a percentile among the censored "
             "samples is written `> horizon`. The model is anchored to the decay study's lifetime at the "
             "nominal inputs (`anchor` = decay / frozen atmosphere, moderate activity); `panel_over_dsmc` is "
             "the panel model's C_D A over the DSMC's at the study free stream, the factor the samples scale "
             "out. p_outlives_reference: P(lifetime > the reference's at the same surface); "
             "p_longest_at_surface: P(the longest-lived of the bodies at that surface). The countermeasures "
             "budget (propellant, power) is not propagated yet (issue 38 is not built).", ""]
    out = pd.DataFrame({"body": df["body"], "alpha_t": df["alpha_t"], "g": df["g"]})
    for q in QS:
        k = f"p{round(q * 100)}"
        out[f"{k} d [{conf:.0%}]"] = [_cell(r, k) for _, r in df.iterrows()]
    for c in ("censored_fraction", "decay_nominal_d", "anchor", "panel_over_dsmc", "p_outlives_reference",
              "p_longest_at_surface"):
        out[c] = df[c]
    out = out.astype(object).where(out.notna(), "")  # no value (no decay row, the reference itself): empty
    return "\n".join(lines + _md(out)) + "\n"


def sensitivity_markdown(sens) -> str:
    """results/tables/sensitivity.md: total and first-order Sobol indices of ln(lifetime) and the dominant input
    per design."""
    lines = ["# Which input drives the lifetime? (Sobol indices of ln lifetime)", "",
             "S1: first-order, ST: total index of each input for ln(lifetime, capped at the horizon), with the "
             "half-widths of their bootstrap confidence intervals (SALib, Saltelli's scheme).", ""]
    if sens.empty:
        return "\n".join(lines + ["No uncertain input has a spread: nothing to apportion."]) + "\n"
    dom = sens[sens["dominant"]]
    lines += ["Dominant input (largest ST) per design:", ""]
    lines += [f"* {r.body} (alpha_T {r.alpha_t:g}, g {r.g:g}): {r.input} (ST = {r.ST:.3f} ± {r.ST_conf:.3f})"
              for r in dom.itertuples()]
    lines += [""]
    return "\n".join(lines + _md(sens)) + "\n"


def distribution_curves(df, samples, surface=None) -> dict:
    """{label: (lifetimes d, censored)} for the distributions figure: every body, labelled with its surface."""
    out = {}
    for r in df.itertuples():
        out[f"{r.body} ({r.alpha_t:g}/{r.g:g})"] = samples[(r.body, float(r.alpha_t), float(r.g))]
    return out


__all__ = ["COLUMNS", "SENS_COLUMNS", "distribution_curves", "sensitivity_markdown", "uncertainty_markdown",
           "uncertainty_study"]
