"""Aggregation and the paper comparison on synthetic cases with known answers."""
import numpy as np
import pytest

from vleo.physics.lifetime import lifetime_days
from vleo.study import aggregate as agg
from vleo.study.paper_comparison import comparison_table, recommendations

A_REF = 8.0e-3
MESH = {"volume_m3": 4e-3, "length_m": 0.5}


def _dsmc(cd, s, aoa=0.0, rel=1e-3):
    return {"cd": cd, "cd_stderr": rel * cd, "a_ref_m2": A_REF, "alpha_t": s, "g": s, "aoa_deg": aoa,
            "drag_N": cd * 1e-3, "drag_stderr_N": rel * cd * 1e-3, "lift_N": 0.0, "lift_stderr_N": 1e-9,
            "n_particles": 1000, "wall_s": 1.0}


def _record(body, cd, s, aoa=0.0):
    return agg.case_record(f"{body}_{s}_{aoa}", body, _dsmc(cd, s, aoa), MESH, 4.0, 350.0)


@pytest.fixture
def table():
    recs = [_record("reference", 4.0, 0.95), _record("reference", 4.2, 0.80),
            _record("reference", 4.1, 0.95, aoa=4.0)]
    # at 0.95 shape a wins over c for both tails; the 25 % tail beats the others
    for shape, tail, cd in [("a", 0, 3.6), ("c", 0, 3.8), ("a", 25, 3.4), ("c", 25, 3.5), ("a", 50, 3.9)]:
        recs.append(_record(f"opt-{shape}-t{tail}-s0.95", cd, 0.95))
    recs += [_record("ring2", 5.0, 0.95), _record("ring2", 0.1, 0.00)]
    return agg.all_cases_table(recs)


def test_dlifetime_against_baseline(table):
    base = table[(table.body_id == "reference") & (table.alpha_t == 0.95) & (table.aoa_deg == 0)]
    assert base["dlifetime_pct"].iloc[0] == 0.0
    # lifetime is proportional to beta = m / (Cd A_ref): half the Cd doubles it
    a25 = table[table.body_id == "opt-a-t25-s0.95"].iloc[0]
    assert a25.dlifetime_pct == pytest.approx(100 * (4.0 / 3.4 - 1), rel=1e-9)
    assert a25.lifetime_d == pytest.approx(lifetime_days(4.0 / (3.4 * A_REF)), rel=1e-12)
    # independent errors add in quadrature: 1e-3 relative each
    assert a25.dlifetime_stderr_pct == pytest.approx(100 * (4.0 / 3.4) * np.hypot(1e-3, 1e-3), rel=1e-9)


def test_all_cases_needs_the_baseline():
    with pytest.raises(ValueError, match="baseline"):
        agg.all_cases_table([_record("ring2", 5.0, 0.95)])


def test_best_design_and_tables(table):
    assert agg.best_design(table, 0.95, 0)["shape"] == "a"
    assert agg.best_design(table, 0.95, 25)["shape"] == "a"
    assert agg.best_design(table, 0.80, 0) is None
    t6 = agg.table6_reference(table)
    assert list(t6["alpha_t=g"]) == ["0.95", "0.80"]
    aoa = agg.aoa_table(table, 0.95)
    assert aoa[aoa.aoa_deg == 4.0]["dlifetime_vs_aligned_pct"].iloc[0] == pytest.approx(100 * (4.0 / 4.1 - 1))


def test_comparison_flags_what_lies_outside_its_band(table):
    t = comparison_table(table).set_index("item")
    assert t.loc["T7 best, no tail 0.95: winning shape", "within_band"] == "yes"
    # the paper's Delta t_L at 0.95 without tail is +8.9 %; ours is 4.0 / 3.6 - 1 = +11.1 %: within -3 .. +10 pp
    assert t.loc["T7 best, no tail 0.95: Δt_L / %", "within_band"] == "yes"
    # 25 % tail: +17.6 % against the paper's +13.0 %: inside; the 50 % tail is worse than 25 %: the claim holds
    assert t.loc["claim 0.95: best tail length / %", "within_band"] == "yes"
    assert t.loc["claim 0.95: 50/75 % tails worse than 25 %", "within_band"] == "yes"
    # reference C_d A_ref at 0.95: 0.032 against 0.0301 (+6.3 %): outside the 5 % band
    assert t.loc["T6 reference 0.95: C_d A_ref / m²", "within_band"] == "NO"
    # ring (2) fully specular: far above +1000 %
    assert t.loc["T9 ring (2) 0.00: Δt_L / %", "within_band"] == "yes"


def test_recommendations_pick_longest_lived(table):
    rec = recommendations(table).set_index("alpha_t=g")
    assert rec.loc["0.95", "vleo_best"] == "opt-a-t25" and rec.loc["0.95", "same"] == "yes"
    assert rec.loc["0.00", "vleo_best"] == "ring2"


def test_objective_column_and_paper_tables_ignore_other_objectives():
    recs = [_record("reference", 4.0, 0.95), _record("opt-a-t25-s0.95", 3.4, 0.95),
            _record("opt-a-t25-s0.95-body", 3.0, 0.95)]
    df = agg.all_cases_table(recs)
    assert list(df["objective"]) == ["", "paper", "body"]
    assert list(df.columns[: len(agg.CONTRACT_COLUMNS)]) == agg.CONTRACT_COLUMNS
    # the paper's tables compare paper-objective designs only, even when another objective wins
    assert agg.best_design(df, 0.95, 25)["body_id"] == "opt-a-t25-s0.95"
    assert list(agg.grid_table(df)["cd"]) == [3.4]
    assert recommendations(df).set_index("alpha_t=g").loc["0.95", "vleo_best"] == "opt-a-t25"


def test_better_designs_table_from_all_cases_rows():
    recs = [_record("reference", 4.0, 0.95), _record("opt-a-t25-s0.95", 3.4, 0.95),
            _record("opt-a-t25-s0.95-body", 3.0, 0.95), _record("opt-c-t0-s0.95-body", 3.9, 0.95)]
    t = agg.better_designs_table(agg.all_cases_table(recs))
    assert list(t["body_id"]) == ["opt-a-t25-s0.95-body", "opt-c-t0-s0.95-body"]
    row = t.iloc[0]
    assert row["dlifetime_pct"] == pytest.approx(100 * (4.0 / 3.0 - 1), rel=1e-9)
    assert row["gain_pp"] == pytest.approx(100 * (4.0 / 3.0 - 4.0 / 3.4), rel=1e-9)
    # 1e-3 relative error on each lifetime; the baseline's scales the difference
    t_b, t_p = 4.0 / 3.0, 4.0 / 3.4
    expected = 100 * np.hypot(np.hypot(1e-3 * t_b, 1e-3 * t_p), (t_b - t_p) * 1e-3)
    assert row["gain_stderr_pp"] == pytest.approx(expected, rel=1e-9)
    # no paper-objective counterpart in the run: the row stays, without a gain
    assert np.isnan(t.iloc[1]["gain_pp"])
