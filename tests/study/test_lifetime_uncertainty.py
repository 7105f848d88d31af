"""vleo.study.lifetime_uncertainty: the study's distributions on two bodies (no decay run: the decay table's
nominal row is given), anchored to the decay lifetime, ranked under common inputs, never inf in the tables."""
import io
import json

import numpy as np
import pandas as pd
import pytest

from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.study.decay_lifetimes import decay_models
from vleo.study.lifetime_uncertainty import (
    COLUMNS,
    SENS_COLUMNS,
    sensitivity_markdown,
    uncertainty_markdown,
    uncertainty_study,
)
from vleo.uncertainty.inputs import from_config


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("uq")
    mesh = reference_body()[0]
    rows = []
    for body, scale in (("reference", 1.0), ("opt-a-t0-s0.95", 0.8)):
        stl = tmp / f"{body}.stl"
        mesh.copy().apply_scale([1.0, scale, scale]).export(stl)
        res = tmp / f"{body}.json"
        res.write_text(json.dumps({"cda_m2": 0.03044 * scale**2, "alpha_t": 0.95, "g": 0.95}))
        rows.append((body, 0.95, 0.95, str(res), str(stl)))
    atm = Atmosphere.paper_350km()
    models = decay_models(rows, atm)
    decay_df = pd.DataFrame([{"body": "reference", "alpha_t": 0.95, "g": 0.95, "scenario": "moderate",
                              "start_km": 350.0, "lifetime_d": 147.9, "reentered": True, "censored": False},
                             # a censored decay row is only a lower bound: it cannot anchor
                             {"body": "opt-a-t0-s0.95", "alpha_t": 0.95, "g": 0.95, "scenario": "moderate",
                              "start_km": 350.0, "lifetime_d": 10957.5, "reentered": False, "censored": True}])
    inputs = from_config({})
    df, sens, samples = uncertainty_study(models, inputs, atm, mass_kg=4.0, start_km=350.0,
                                          start_date="2025-01-01", inclination_deg=0.0, reentry_km=120.0,
                                          decay_df=decay_df, n_samples=256, n_sobol=64, n_bootstrap=50)
    return df, sens, samples, inputs


def test_anchor_reproduces_the_decay_at_the_nominal_inputs(study):
    df, _, _, _ = study
    assert list(df.columns) == COLUMNS
    ref, opt = df.iloc[0], df.iloc[1]
    assert ref["anchor"] * ref["frozen_nominal_d"] == pytest.approx(147.9, rel=1e-12)
    assert 0.8 < ref["anchor"] < 1.25  # the frozen atmosphere at the start epoch is close to the decay
    assert np.isnan(opt["decay_nominal_d"]) and opt["anchor"] == 1.0  # censored row: the frozen model alone
    # the median near the nominal; P5 < P50 < P95 with their intervals around them
    assert 0.7 * 147.9 < ref["p50_d"] < 1.3 * 147.9
    for k in ("p5", "p50", "p95"):
        assert ref[f"{k}_low_d"] <= ref[f"{k}_d"] <= ref[f"{k}_high_d"]
    assert ref["p5_d"] < ref["p50_d"] < ref["p95_d"]
    assert ref["panel_over_dsmc"] == pytest.approx(1.0, abs=0.01)  # the fake DSMC result is the panel value


def test_ranking_and_sensitivity(study):
    df, sens, _, _ = study
    # the slimmer body (0.64 of the cross-section) outlives the reference in every sample of common inputs
    assert df.iloc[1]["p_outlives_reference"] == 1.0 and np.isnan(df.iloc[0]["p_outlives_reference"])
    assert df["p_longest_at_surface"].tolist() == [0.0, 1.0]
    assert list(sens.columns) == SENS_COLUMNS and set(sens["input"]) == set(from_config({}).names)
    # the solar activity (65-250 sfu: an order of magnitude in density at 350 km) dominates both bodies
    assert set(sens[sens["dominant"]]["input"]) == {"f107"}
    assert (sens.groupby("body")["dominant"].sum() == 1).all()


def test_tables_never_write_inf(study):
    df, sens, _, inputs = study
    buf = io.StringIO()
    df.to_csv(buf, index=False, float_format="%.9g")
    sens.to_csv(buf, index=False, float_format="%.9g")
    text = buf.getvalue() + uncertainty_markdown(df, inputs) + sensitivity_markdown(sens)
    assert "inf" not in text.lower()
    assert "f107" in sensitivity_markdown(sens)
