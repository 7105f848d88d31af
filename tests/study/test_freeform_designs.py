"""freeform_designs table (vleo.study.freeform_designs): which rows it compares, and that its Δt_L, gains and
error bars follow from the lifetime records exactly as all_cases.csv's do."""

import numpy as np
import pytest

from vleo.runtime.config_check import check_config, payload_fit_errors
from vleo.study.aggregate import all_cases_table
from vleo.study.case_rows import case_record
from vleo.study.freeform_designs import freeform_designs_table, payload_text, select_cases, verdict
from vleo.study.grid import freeform_body, freeform_cases, parse_body

MESH = {"volume_m3": 4e-3, "length_m": 0.5}


def _record(body, s, cd, cd_err=0.01, a_ref=0.008):
    dsmc = {"cd": cd, "cd_stderr": cd_err, "a_ref_m2": a_ref, "alpha_t": s, "g": s, "aoa_deg": 0.0,
            "drag_N": cd * 3e-6, "drag_stderr_N": cd_err * 3e-6, "lift_N": 0.0, "n_particles": 20000, "wall_s": 1.0}
    stem = f"at{s:.2f}_g{s:.2f}_aoa0"
    return case_record(f"{body}_{stem}", body, dsmc, MESH, 4.0, 350.0)


@pytest.fixture
def df():
    recs = [_record("reference", 0.95, 3.8), _record("opt-a-t25-s0.95", 0.95, 2.4),
            _record("opt-c-t25-s0.95", 0.95, 2.5), _record("opt-a-t25-s0.95-body", 0.95, 2.3),
            _record("opt-a-t25-s0.65", 0.95, 2.0),  # optimised for another surface: never compared at 0.95
            _record("ring2", 0.95, 3.5, a_ref=0.0128), _record("ring2", 0.00, 0.03, 5e-4, a_ref=0.0128),
            _record(freeform_body(0, 0.95), 0.95, 2.2), _record(freeform_body(25, 0.95), 0.95, 2.25),
            _record(freeform_body(0, 0.00), 0.00, 3.9)]
    return all_cases_table(recs)


def test_body_ids_parse():
    assert parse_body("freeform-t25-s0.80") == {"body": "freeform", "shape": "", "tail_pct": 25, "ring": "",
                                                "design_surface": 0.80, "objective": "freeform"}
    with pytest.raises(ValueError):
        parse_body("freeform-t10-s0.80")
    cases = freeform_cases({"surfaces": [0.95, 0.2], "tails": [0, 25]})
    assert [c.case_id for c in cases][:2] == ["freeform-t0-s0.95_at0.95_g0.95_aoa0",
                                              "freeform-t25-s0.95_at0.95_g0.95_aoa0"]
    assert {c.group for c in cases} == {"optimised"}  # the designs' particle budget
    assert freeform_cases({"enabled": False, "surfaces": [0.95], "tails": [0]}) == []


def test_rows_are_the_best_of_each_kind(df):
    picked = {(s, role): r.body_id for s, role, r in select_cases(df, [0.95, 0.0])}
    assert picked[(0.95, "best paper objective")] == "opt-a-t25-s0.95"  # lower Cd than (c), same A_ref
    assert picked[(0.95, "best body objective")] == "opt-a-t25-s0.95-body"
    assert (0.95, "best piclas objective") not in picked  # not flown: no row
    assert picked[(0.0, "best ring")] == "ring2" and (0.0, "best paper objective") not in picked
    table = freeform_designs_table(df, [0.95, 0.0], panel={"freeform-t0-s0.95_at0.95_g0.95_aoa0": 6.5e-6},
                                   payloads={"freeform-t0-s0.95": payload_text({"box": [0.3, 0.06, 0.06]})})
    ff = table[table["role"] == "free-form optimum"]
    assert list(ff["payload"]) == ["box 0.3 x 0.06 x 0.06 m", "", ""]
    assert payload_text({"cylinder": [0.3, 0.03]}) == "cylinder 0.3 x r 0.03 m" and payload_text(None) == ""
    assert list(ff["design"]) == ["freeform-t0-s0.95", "freeform-t25-s0.95", "freeform-t0-s0.00"]
    assert "opt-a-t25-s0.65" not in set(table["design"])


def test_dlifetime_and_gain_follow_the_records(df):
    table = freeform_designs_table(df, [0.95, 0.0], panel={"freeform-t0-s0.95_at0.95_g0.95_aoa0": 6.5e-6})
    rows = table.set_index(["alpha_t", "design"])
    for (s, design), r in rows.iterrows():  # Δt_L exactly as in all_cases
        ref = df[(df["body_id"] == design) & np.isclose(df["alpha_t"], s)].iloc[0]
        assert r.dlifetime_pct == ref.dlifetime_pct and r.dlifetime_stderr_pct == ref.dlifetime_stderr_pct
    ff, body = rows.loc[(0.95, "freeform-t0-s0.95")], rows.loc[(0.95, "opt-a-t25-s0.95-body")]
    # free-form (Cd 2.2) against the best other design (body objective, Cd 2.3): Δt_L difference in pp
    assert ff.freeform_gain_pp == pytest.approx(ff.dlifetime_pct - body.dlifetime_pct, rel=1e-12)
    assert body.freeform_gain_pp == pytest.approx(ff.freeform_gain_pp, rel=1e-12)
    # its error bar is at least each lifetime's own (in pp of the baseline) and below their plain sum
    assert max(ff.dlifetime_stderr_pct, body.dlifetime_stderr_pct) * 0.9 < ff.freeform_gain_stderr_pp
    assert ff.freeform_gain_stderr_pp < ff.dlifetime_stderr_pct + body.dlifetime_stderr_pct
    assert ff.verdict == verdict(ff.freeform_gain_pp, ff.freeform_gain_stderr_pp)
    assert ff.panel_minus_dsmc_sigma == pytest.approx((6.5e-6 - ff.drag_dsmc_N) / ff.drag_dsmc_stderr_N)
    assert np.isnan(body.drag_panel_N)  # no panel value given: NaN, not a made-up number
    # at the fully specular surface the ring wins by far: the free-form convex body is `worse`
    assert rows.loc[(0.0, "freeform-t0-s0.00")].verdict == "worse"


def test_verdict_thresholds():
    assert verdict(2.0, 1.0) == "better" and verdict(-2.0, 1.0) == "worse"
    assert verdict(0.5, 1.0) == "equal within 1σ" and verdict(np.nan, 1.0) == ""


def test_payload_that_cannot_fit_is_named():
    assert payload_fit_errors({"box": [0.3, 0.08, 0.08]}, 0.5, 4e-3) == []
    (msg,) = payload_fit_errors({"box": [0.4, 0.1, 0.1]}, 0.5, 4e-3)  # 4 dm³ box + pyramids > V
    assert "[0.4, 0.1, 0.1]" in msg and "does not fit" in msg
    (msg,) = payload_fit_errors({"cylinder": [0.6, 0.01]}, 0.5, 4e-3)
    assert "0.6" in msg and "longer" in msg
    # a box holding exactly the bound's volume fits; 1 % more does not
    a = 0.01
    lx = 0.2
    vol = a * (lx + (0.5 - lx) / 3)
    assert payload_fit_errors({"box": [lx, 0.1, 0.1]}, 0.5, vol * 1.0001) == []
    assert payload_fit_errors({"box": [lx, 0.1, 0.1]}, 0.5, vol * 0.99)


def test_config_check_names_freeform_values():
    cfg = {"freeform": {"enabled": True, "surfaces": [0.955, 0.8, 0.80], "tails": [0], "resolutions": [],
                        "payload": {"box": [0.45, 0.12, 0.12]}}, "body": {"length_m": 0.5, "volume_m3": 4e-3}}
    errors = "\n".join(check_config(cfg))
    assert "freeform.surfaces[0] = 0.955" in errors and "freeform.surfaces lists a value twice" in errors
    assert "freeform.resolutions is empty" in errors and "[0.45, 0.12, 0.12]" in errors
    assert check_config({"freeform": {**cfg["freeform"], "enabled": False}}) == []
