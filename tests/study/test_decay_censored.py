"""Censored decay lifetimes: a body that outlives the integration horizon is reported with a flag and the
horizon, never as inf, in the table, the CSV and the Markdown (docs/orbit.md)."""
import io

import numpy as np

from vleo.orbit.drag import ConstantCdA
from vleo.study.decay_lifetimes import decay_markdown, decay_table, scenario_rows


def _models():
    meta = {"dsmc_cda_m2": 0.0141, "scale": 1.0}
    # the reference re-enters within weeks from 200 km; a tiny C_D A (beta ~ 4e5 kg/m^2) stays up for the horizon
    return [("reference", 0.95, 0.95, ConstantCdA(0.0141), dict(meta)),
            ("ring2", 0.95, 0.95, ConstantCdA(1e-5), dict(meta, dsmc_cda_m2=1e-5))]


def test_censored_body_gets_the_horizon_and_a_flag_never_inf():
    rows, results = scenario_rows(_models(), 4.0, "moderate", [200.0], "2025-01-01", 120.0, 0.0,
                                  eq4_altitude_km=350.0, max_years=0.1)
    df = decay_table(rows, [200.0], ["moderate"])
    ref, ring = df.iloc[0], df.iloc[1]
    horizon = 0.1 * 365.25
    assert not ref["censored"] and ref["reentered"] and ref["lifetime_d"] < horizon
    assert ring["censored"] and not ring["reentered"]
    assert ring["horizon_d"] == horizon and ring["lifetime_d"] == horizon  # the horizon: a lower bound
    assert ring["dlifetime_pct"] > 0.0  # a lower bound on the change against the re-entering reference
    assert not results[("ring2", 0.95, 0.95, "moderate", 200.0)].reentered
    buf = io.StringIO()
    df.to_csv(buf, index=False, float_format="%.9g")
    assert "inf" not in buf.getvalue().lower()
    md = decay_markdown(df)
    assert "inf" not in md.lower() and f"> {horizon:.4g}" in md


def test_change_against_a_censored_reference_is_empty():
    models = _models()
    models[0] = ("reference", 0.95, 0.95, ConstantCdA(1e-5), dict(models[0][4], dsmc_cda_m2=1e-5))
    rows, _ = scenario_rows(models, 4.0, "moderate", [200.0], "2025-01-01", 120.0, 0.0, max_years=0.05)
    df = decay_table(rows, [200.0], ["moderate"])
    assert df["censored"].all() and np.isnan(df["dlifetime_pct"]).all()
    assert np.isfinite(df["lifetime_d"]).all()
