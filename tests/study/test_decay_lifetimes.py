"""vleo.study.decay_lifetimes: reference convention, ranking across scenarios (synthetic lifetimes, no decay run)."""
import numpy as np
import pandas as pd

from vleo.study.decay_lifetimes import best_per_surface, decay_cases, ranking, ranking_markdown
from vleo.study.grid import study_cases


def _frame(lifetimes):
    rows = []
    for (body, kind, a), by_scen in lifetimes.items():
        for scen, t in by_scen.items():
            rows.append({"body": body, "kind": kind, "alpha_t": a, "g": a, "scenario": scen, "start_km": 350.0,
                         "lifetime_d": t})
    return pd.DataFrame(rows)


def test_ranking_detects_a_swap():
    df = _frame({("reference", "reference", 0.95): {"moderate": 150.0, "high": 60.0},
                 ("opt-a", "optimised", 0.95): {"moderate": 170.0, "high": 66.0},
                 ("opt-c", "optimised", 0.95): {"moderate": 165.0, "high": 67.0},
                 ("ring2", "ring", 0.95): {"moderate": 140.0, "high": 55.0}})
    corr, best = ranking(df)
    high = corr[corr["scenario"] == "high"].iloc[0]
    assert not high["same_order"] and abs(high["spearman_vs_moderate"] - 0.8) < 1e-12
    assert list(best.set_index("scenario")["best_body"]) == ["opt-a", "opt-c"]
    assert "changes" in ranking_markdown(df)
    assert best_per_surface(df) == [("opt-a", 0.95, 0.95)]


def test_ranking_unchanged():
    df = _frame({("reference", "reference", 0.65): {"moderate": 150.0, "low": 600.0},
                 ("opt-a", "optimised", 0.65): {"moderate": 170.0, "low": 700.0},
                 ("ring2", "ring", 0.65): {"moderate": 140.0, "low": 500.0}})
    corr, _ = ranking(df)
    assert corr["same_order"].all() and np.allclose(corr["spearman_vs_moderate"], 1.0)
    assert ranking_markdown(df).splitlines()[2].startswith("No:")


def test_decay_cases_are_the_aligned_cases():
    grid = {"surfaces": [0.95], "shapes": ["a"], "tails": [0], "rings": [2], "ring_surfaces": [0.0],
            "aoa_deg": [4], "aoa_surface": 0.95, "aoa_bodies": ["reference"]}
    cases = decay_cases(study_cases(grid))
    assert [(c.body, c.alpha_t) for c in cases] == [("reference", 0.95), ("opt-a-t0-s0.95", 0.95), ("ring2", 0.0)]


def test_scenario_jobs_give_the_one_process_table_exactly(tmp_path):
    """The workflow runs `decay_panels`, one `decay_scenario` job per scenario and merges their files in
    `decay_lifetimes`. The merged table must equal `decay_study`'s (one process, panel models from the meshes)
    in every bit, whatever order the scenario files come in, and the curves must read back unchanged."""
    import json

    from vleo.geometry.build import reference_body
    from vleo.orbit import msis
    from vleo.physics.atmosphere import Atmosphere
    from vleo.study.decay_lifetimes import (
        decay_models,
        decay_study,
        decay_table,
        read_panels,
        read_scenarios,
        scenario_rows,
        write_panels,
        write_scenario,
    )

    mesh = reference_body()[0]
    rows = []
    for body, scale in (("reference", 1.0), ("opt-a-t0-s0.95", 0.8)):
        stl = tmp_path / f"{body}.stl"
        mesh.copy().apply_scale([1.0, scale, scale]).export(stl)
        res = tmp_path / f"{body}.json"
        res.write_text(json.dumps({"cda_m2": 0.0141 * scale, "alpha_t": 0.95, "g": 0.95}))
        rows.append((body, 0.95, 0.95, str(res), str(stl)))
    atm = Atmosphere.paper_350km()
    kw = dict(start_kms=[230.0], start_date="2025-01-01", reentry_km=120.0, inclination_deg=0.0)
    scenarios = ["moderate", "high"]
    msis.clear_cache()  # each job starts with empty atmosphere caches: a block a body extends changes later ones
    whole, _ = decay_study(rows, atm, 4.0, scenarios, eq4_altitude_km=230.0, **kw)

    write_panels([r[:3] for r in rows], [r[4] for r in rows], tmp_path / "panels.npz", 300.0)
    models = decay_models(rows, atm, "aero", read_panels(tmp_path / "panels.npz"))
    files = []
    for name in reversed(scenarios):
        msis.clear_cache()  # a job of its own
        out, res = scenario_rows(models, 4.0, name, eq4_altitude_km=230.0, **kw)
        files.append((tmp_path / f"{name}.json", tmp_path / f"{name}.npz", res))
        write_scenario(out, res, files[-1][0], files[-1][1])
    merged_rows, curves = read_scenarios([f[0] for f in files], [f[1] for f in files])
    merged = decay_table(merged_rows, kw["start_kms"], scenarios)
    pd.testing.assert_frame_equal(merged, whole, check_exact=True)
    assert list(merged["scenario"]) == ["moderate", "moderate", "high", "high"]
    assert (merged[merged["body"] == "reference"]["dlifetime_pct"] == 0.0).all() and merged["reentered"].all()
    for _, _, res in files:
        for key, r in res.items():
            assert np.array_equal(curves[key].t_s, r.t_s) and np.array_equal(curves[key].altitude_km, r.altitude_km)
            assert curves[key].lifetime_d == r.lifetime_d


def test_decay_panels_at_another_wall_temperature_are_refused(tmp_path):
    import json

    import pytest

    from vleo.errors import VleoInputError
    from vleo.geometry.build import reference_body
    from vleo.physics.atmosphere import Atmosphere
    from vleo.study.decay_lifetimes import decay_models, read_panels, write_panels

    stl = tmp_path / "reference.stl"
    reference_body()[0].export(stl)
    res = tmp_path / "reference.json"
    res.write_text(json.dumps({"cda_m2": 0.0141, "alpha_t": 0.95, "g": 0.95, "wall_temperature_K": 350.0}))
    write_panels([("reference", 0.95, 0.95)], [stl], tmp_path / "panels.npz", 300.0)
    with pytest.raises(VleoInputError, match="350.0"):
        decay_models([("reference", 0.95, 0.95, str(res), str(stl))], Atmosphere.paper_350km(), "aero",
                     read_panels(tmp_path / "panels.npz"))
