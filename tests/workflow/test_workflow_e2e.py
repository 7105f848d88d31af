"""The whole workflow on config/test.yaml in a temporary directory: every case present, no NaN, error bars."""
import json
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from snakemake.utils import validate
from workflow_study import ROOT, SNAKEMAKE, copy_finished_study

from vleo.study.grid import study_cases


def _merged_config():
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    test = yaml.safe_load((ROOT / "config/test.yaml").read_text())
    for key, block in test.items():
        cfg.setdefault(key, {}).update(block)
    validate(cfg, str(ROOT / "workflow/schemas/config.schema.yaml"))
    return cfg


@pytest.fixture(scope="module")
def workdir(test_study):
    """The session's one run of config/test.yaml (tests/conftest.py): these tests only read it; the ones that
    rerun something work on a copy (copy_finished_study)."""
    return test_study


def test_all_cases_table_complete(workdir):
    cfg = _merged_config()
    df = pd.read_csv(workdir / "results/tables/all_cases.csv")
    expected = {c.case_id for c in study_cases(cfg["grid"], cfg["better_designs"])}
    assert set(df["case"]) == expected
    # the body-objective design is an ordinary case, with the target-error budget of every other case
    body_obj = df[df["objective"] == "body"]
    assert list(body_obj["body_id"]) == ["opt-a-t25-s0.95-body"]
    assert list(df[df["objective"] == "piclas"]["body_id"]) == ["opt-a-t25-s0.95-piclas"]
    assert (df.loc[df["body"] == "optimised", "objective"].isin(["paper", "body", "piclas"])).all()
    assert (workdir / "results/profiles/a-t25-s0.95-body.csv").exists()
    assert (workdir / "results/profiles/a-t25-s0.95-piclas.csv").exists()
    contract = ["case", "body", "shape", "tail_pct", "ring", "alpha_t", "g", "aoa_deg", "a_ref_m2", "cd",
                "cd_stderr", "drag_N", "drag_stderr_N", "lift_N", "beta_kg_m2", "lifetime_d", "dlifetime_pct",
                "volume_m3", "length_m", "n_particles", "wall_s"]
    assert list(df.columns[: len(contract)]) == contract
    numeric = df[["a_ref_m2", "cd", "cd_stderr", "drag_N", "drag_stderr_N", "beta_kg_m2", "lifetime_d",
                  "dlifetime_pct", "volume_m3", "length_m"]]
    assert not numeric.isna().any().any()
    assert (df["cd_stderr"] > 0).all() and (df["drag_stderr_N"] > 0).all()
    # every body meets the constraints of the study
    np.testing.assert_allclose(df["volume_m3"], cfg["body"]["volume_m3"], rtol=5e-3)
    np.testing.assert_allclose(df["length_m"], cfg["body"]["length_m"], rtol=5e-3)
    # lifetime is consistent with beta and Cd: beta = m / (Cd A_ref)
    np.testing.assert_allclose(df["beta_kg_m2"], cfg["body"]["mass_kg"] / (df["cd"] * df["a_ref_m2"]), rtol=1e-9)


def test_paper_tables_have_reference_columns(workdir):
    tables = workdir / "results/tables"
    t6 = pd.read_csv(tables / "table6_reference.csv")
    assert {"cd", "paper_cd", "cd_stderr"} <= set(t6.columns) and len(t6) == 2
    t9 = pd.read_csv(tables / "table9_ring2.csv")
    assert len(t9) == 2 and not t9["dlifetime_pct"].isna().any()
    # ring (2) is worse than the reference at 0.95 and much better when fully specular (paper's sign pattern)
    by_s = t9.set_index(t9["alpha_t=g"].map(lambda v: f"{float(v):.2f}"))
    assert by_s.loc["0.95", "dlifetime_pct"] < 0 < by_s.loc["0.00", "dlifetime_pct"]
    for name in ("table7_best_no_tail", "table8_best_tail25", "angle_of_attack", "optimised_grid"):
        assert (tables / f"{name}.md").read_text().count("|") > 10


def test_better_designs_from_all_cases(workdir):
    table = pd.read_csv(workdir / "results/tables/better_designs.csv")
    df = pd.read_csv(workdir / "results/tables/all_cases.csv").set_index("body_id")
    assert list(table["objective"]) == ["body", "piclas"]
    for _, row in table.iterrows():
        body = f"opt-a-t25-s0.95-{row['objective']}"
        assert (row["body_id"], row["paper_body_id"]) == (body, "opt-a-t25-s0.95")
        assert row["dlifetime_pct"] == pytest.approx(df.loc[body, "dlifetime_pct"], rel=1e-9)
        assert row["gain_pp"] == pytest.approx(row["dlifetime_pct"] - row["paper_dlifetime_pct"], rel=1e-9)
        assert row["gain_stderr_pp"] > 0
    assert "piclas" in (workdir / "results/tables/better_designs.md").read_text()


def test_panel_model_agrees_with_dsmc_on_every_convex_case(workdir):
    """The exact panel model (vleo aero) is the DSMC's wall kernel: on convex bodies (the reference and every
    design) it must agree with the DSMC within its error bar, at 0 deg and at angle of attack."""
    cfg = _merged_config()
    table = pd.read_csv(workdir / "results/tables/aero_vs_dsmc.csv")
    assert set(table["case"]) == {c.case_id for c in study_cases(cfg["grid"], cfg["better_designs"])}
    conv = table[table["convex"]]
    assert set(conv["body_id"]) >= {"reference", "opt-a-t25-s0.95-piclas", "opt-c-t25-s0.65"}
    assert (conv["aoa_deg"] > 0).any()
    assert (conv["diff_sigma"].abs() < 4).all(), conv[["case", "diff_sigma", "diff_pct"]].to_string()
    rings = table[table["body_id"].str.startswith("ring")]
    assert len(rings) == 2 and not rings["convex"].any() and rings["diff_pct"].notna().all()
    assert table.loc[~table["body_id"].str.startswith("ring"), "convex"].all()  # reference and every design
    assert table[["drag_panel_N", "drag_appendix_b_N", "drag_dsmc_N"]].gt(0).all().all()
    assert "Convex bodies" in (workdir / "results/tables/aero_vs_dsmc.md").read_text()


def test_aero_databases_of_every_aligned_body(workdir):
    """One `vleo aero` database per body and surface of the aligned cases, over config aero's attitudes."""
    cfg = _merged_config()
    aligned = {(c.body, c.alpha_t, c.g) for c in study_cases(cfg["grid"], cfg["better_designs"]) if c.aoa_deg == 0}
    files = sorted((workdir / "results/aero").glob("*.csv"))
    assert len(files) == len(aligned)
    db = pd.read_csv(workdir / "results/aero/opt-a-t25-s0.95-piclas_at0.95_g0.95.csv")
    assert list(db.columns) == ["aoa_deg", "sideslip_deg", "fx_N", "fy_N", "fz_N", "mx_Nm", "my_Nm", "mz_Nm",
                                "drag_N", "lift_N", "side_N", "cd", "cl", "cs", "cx", "cy", "cz", "c_roll",
                                "c_pitch", "c_yaw", "a_ref_m2", "l_ref_m", "cp_x_m", "shaded_fraction", "heat_W"]
    np.testing.assert_allclose(db["aoa_deg"], np.arange(-10, 11))
    meta = json.loads((workdir / "results/aero/opt-a-t25-s0.95-piclas_at0.95_g0.95.json").read_text())
    mesh = json.loads((workdir / "results/meshes/opt-a-t25-s0.95-piclas.json").read_text())
    assert meta["model"] == "maxwell" and meta["a_ref_m2"] == pytest.approx(mesh["a_ref_m2"])
    assert meta["max_shaded_fraction"] == 0.0  # a convex design: nothing shades (see aero_vs_dsmc's convex)
    # the database's drag at 0 deg is the panel column of the comparison table
    cmp = pd.read_csv(workdir / "results/tables/aero_vs_dsmc.csv").set_index("case")
    zero = db[db["aoa_deg"] == 0].iloc[0]
    assert zero["drag_N"] == pytest.approx(cmp.loc["opt-a-t25-s0.95-piclas_at0.95_g0.95_aoa0", "drag_panel_N"],
                                           rel=1e-12)


def test_figures_and_fields_written(workdir):
    figs = workdir / "results/figures"
    for name in ("profiles_s0.95.png", "fd_over_x_s0.95.png", "shapes_t25_s0.95.png", "angle_of_attack.png"):
        assert (figs / name).stat().st_size > 5000
    assert (workdir / "results/fields/reference/at0.95_g0.95_aoa0.vtk").exists()


def test_stability_table(workdir):
    from vleo.study.stability_table import dsmc_check_cases, stability_cases

    cfg = _merged_config()
    tables = workdir / "results/tables"
    t = pd.read_csv(tables / "stability.csv")
    assert {(r.body, f"{r.alpha_t:.2f}") for r in t.itertuples()} == {
        (c.body, f"{c.surface:.2f}") for c in stability_cases(cfg)}
    for col in ("body", "alpha_t", "g", "cg_x_m", "cp_x_m", "static_margin_pct_L", "cm_alpha_per_rad",
                "cm_alpha_stderr_per_rad", "cn_beta_per_rad", "stiffness_Nm_per_rad", "stable"):
        assert col in t.columns
    assert not t[["cm_alpha_per_rad", "cn_beta_per_rad", "static_margin_pct_L", "lifetime_panel_d"]].isna().any().any()
    # revolved bodies: C_n_beta = C_m_alpha and no roll (shape a, the reference, the rings)
    rev = t[(t["shape"].fillna("") == "a") | (t["kind"] != "optimised")]
    np.testing.assert_allclose(rev["cn_beta_per_rad"], rev["cm_alpha_per_rad"], rtol=1e-4, atol=1e-8)
    # every DSMC check is in the table; on convex bodies panel and DSMC moments agree within 3 sigma
    d = pd.read_csv(tables / "stability_dsmc.csv")
    assert len(d) == len(dsmc_check_cases(cfg))
    convex = d[d["convex"]]
    assert len(convex) and (convex["z_mz"].abs() <= 3).all(), convex.to_string()
    checked = t[t["body"].isin(d["body"]) & (t["alpha_t"] == cfg["stability"]["dsmc_surface"])]
    assert (checked["cm_alpha_stderr_per_rad"] > 0).all()
    assert (workdir / "results/figures/stability_cm.png").stat().st_size > 5000
    roll = pd.read_csv(tables / "stability_roll.csv")
    assert set(roll["body"].map(lambda b: b.split("-")[1])) == {"c"}
    assert "Recommendation" in (tables / "stability.md").read_text()
def test_appendages_table_has_every_case_with_error_bars(workdir):
    cfg = _merged_config()["appendages"]
    tables = workdir / "results/tables"
    df = pd.read_csv(tables / "appendages.csv")
    n_cants = sum(len(cfg["configs"][n]["cant_deg"]) for n in cfg["fly"])
    n_cases = n_cants * len(cfg["surfaces"]) * len(cfg["aoa_deg"])
    assert len(df) == n_cases and set(df["config"]) == set(cfg["fly"])
    contract = ["config", "alpha_t", "g", "aoa_deg", "drag_dsmc_N", "drag_dsmc_stderr_N", "drag_panel_N",
                "multi_reflection_pct", "multi_reflection_stderr_pct", "cant_deg", "drag_body_N", "drag_wing_N",
                "drag_wing_stderr_N", "panel_diff_pct", "panel_diff_stderr_pct"]
    assert set(contract) <= set(df.columns)
    numeric = df.select_dtypes("number")
    assert np.isfinite(numeric.to_numpy()).all()
    for col in ("drag_dsmc_stderr_N", "multi_reflection_stderr_pct", "drag_body_stderr_N", "drag_wing_stderr_N"):
        assert (df[col] > 0).all(), col
    assert (df["leaked_particles"] == 0).all() and (df["lost_particles"] == 0).all()
    least = pd.read_csv(tables / "appendages_least_drag.csv")
    assert len(least) == len(cfg["surfaces"]) * len(cfg["aoa_deg"]) * len(cfg["fly"])
    margin = pd.read_csv(tables / "appendages_margin.csv")
    assert np.isfinite(margin[["static_margin", "drag_cost_N", "drag_cost_stderr_N"]].to_numpy()).all()
    species = pd.read_csv(tables / "appendages_species.csv")
    assert list(species["species"]) == cfg["species"]["species"]
    assert (species["leaked_particles"] == 0).all() and (species["drag_dsmc_stderr_N"] > 0).all()
    md = (tables / "appendages.md").read_text()
    assert "Least-drag cant" in md and "Static margin" in md
    figs = workdir / "results/figures"
    for name in ("appendages_drag_vs_cant.png", "appendages_parts.png", "appendages_shapes_two-wing.png"):
        assert (figs / name).stat().st_size > 5000
    assert (workdir / "results/fields/app-two-wing-c0/at0.95_g0.95_aoa0.vtk").exists()
    meta = pd.read_json(workdir / "results/meshes/app-two-wing-c0.json", typ="series")
    assert len(meta["face_part"]) == meta["n_faces"] and meta["part_names"] == ["body", "wing0", "wing1"]
def test_decay_lifetimes_every_body_and_scenario(workdir):
    from vleo.study.decay_lifetimes import decay_cases

    cfg = _merged_config()
    dec = cfg["lifetime"]["decay"]
    df = pd.read_csv(workdir / "results/tables/decay_lifetimes.csv")
    cases = decay_cases(study_cases(cfg["grid"], cfg["better_designs"]))
    expected = {(c.body, round(c.alpha_t, 2), s) for c in cases for s in dec["scenarios"]}
    got = set(zip(df["body"], df["alpha_t"].round(2), df["scenario"], strict=True))
    assert got == expected and len(df) == len(expected) * len(dec["start_kms"])
    # finite wherever the body re-enters; only the specular ring (beta ~ 1e4 kg/m^2, Eq. 4: ~33 years) may
    # outlive the 30-year horizon or the solar-cycle model (censored: the horizon as lifetime, never inf)
    fin = df[df["reentered"]]
    assert np.isfinite(fin["lifetime_d"]).all() and (fin["lifetime_d"] > 0).all()
    cens = df[df["censored"]]
    assert (cens["censored"] == ~cens["reentered"]).all() and (df["censored"] == ~df["reentered"]).all()
    assert (cens["lifetime_d"] == cens["horizon_d"]).all() and np.isfinite(df["lifetime_d"]).all()
    assert (fin["lifetime_d"] < fin["horizon_d"]).all()
    assert (df.loc[~df["reentered"], "beta_start_kg_m2"] > 2000).all()
    assert df[df["body"] != "ring2"]["reentered"].all()
    assert not df["dlifetime_pct"].isna().any()  # every body against the reference at 0.95 (paper convention)
    # higher activity, denser air, shorter life, for every body that re-enters
    piv = fin.pivot_table(index=["body", "alpha_t"], columns="scenario", values="lifetime_d").dropna()
    assert len(piv) and (piv["low"] > piv["moderate"]).all() and (piv["moderate"] > piv["high"]).all()
    # convex bodies: DSMC / panel ratio 1 within the reduced run's 1 % target error (3 sigma)
    convex = df[df["convex"]]
    assert set(convex["kind"]) >= {"reference"} and not df.loc[df["kind"] == "ring", "convex"].any()
    assert (abs(convex["panel_scale"] - 1.0) < 0.03).all(), convex["panel_scale"].describe()
    # the reference from 350 km at moderate activity against Eq. (4): MSIS (F10.7 = 140) vs Vallado's
    # exponential row; measured ratio 0.93 (docs/orbit.md); allowed within a factor 1.5
    ref = df[(df["body"] == "reference") & (df["alpha_t"] == 0.95) & (df["scenario"] == "moderate")
             & (df["start_km"] == 350.0)].iloc[0]
    assert 1 / 1.5 < ref["decay_over_eq4"] < 1.5, ref
    assert (workdir / "results/figures/decay_altitude.png").stat().st_size > 5000
    ranking = (workdir / "results/tables/decay_ranking.md").read_text()
    assert "Spearman" in ranking and ranking.count("|") > 20


def test_lifetime_uncertainty_tables(workdir):
    """Issue 40: a distribution per aligned body, anchored to the decay study at the nominal inputs, never inf;
    Sobol indices for every active input (the step's cost is measured by benchmarks/timing/bench_uncertainty.py)."""
    from vleo.study.decay_lifetimes import decay_cases

    cfg = _merged_config()
    cases = decay_cases(study_cases(cfg["grid"], cfg["better_designs"]))
    df = pd.read_csv(workdir / "results/tables/lifetime_uncertainty.csv")
    assert set(zip(df["body"], df["alpha_t"].round(2), strict=True)) == {(c.body, round(c.alpha_t, 2)) for c in cases}
    for name in ("lifetime_uncertainty.csv", "lifetime_uncertainty.md", "sensitivity.csv", "sensitivity.md"):
        assert "inf" not in (workdir / "results/tables" / name).read_text().lower(), name
    fin = df[~df["p95_censored"]]
    assert (fin["p5_d"] < fin["p50_d"]).all() and (fin["p50_d"] < fin["p95_d"]).all()
    decay = pd.read_csv(workdir / "results/tables/decay_lifetimes.csv")
    ref = df[(df["body"] == "reference") & (df["alpha_t"] == 0.95)].iloc[0]
    nominal = decay[(decay["body"] == "reference") & (decay["alpha_t"] == 0.95) & (decay["scenario"] == "moderate")]
    assert ref["anchor"] * ref["frozen_nominal_d"] == pytest.approx(nominal["lifetime_d"].iloc[0], rel=1e-6)
    from vleo.uncertainty.inputs import from_config

    active = from_config(cfg["lifetime"]["uncertainty"]["inputs"]).names  # the inputs with a non-zero spread
    sens = pd.read_csv(workdir / "results/tables/sensitivity.csv")
    for _, rows in sens.groupby(["body", "alpha_t"]):
        assert tuple(rows["input"]) == active
    for png in ("lifetime_distributions.png", "sobol_indices.png"):
        assert (workdir / "results/figures" / png).stat().st_size > 5000


def test_nothing_left_to_do_and_config_change_reruns_only_dependents(workdir, tmp_path):
    dry = subprocess.run(SNAKEMAKE + ["-n", "--configfile", "config/test.yaml"], cwd=workdir,
                         capture_output=True, text=True)
    assert dry.returncode == 0 and "Nothing to be done" in dry.stdout + dry.stderr
    # a new mass changes beta and lifetime, not the drag: no optimisation, mesh or DSMC job reruns
    cfg = yaml.safe_load((workdir / "config/test.yaml").read_text())
    cfg["body"] = {"mass_kg": 5.0}
    changed = tmp_path / "changed.yaml"  # outside the shared study directory
    changed.write_text(yaml.safe_dump(cfg))
    dry = subprocess.run(SNAKEMAKE + ["-n", "--configfile", str(changed)], cwd=workdir,
                         capture_output=True, text=True)
    out = dry.stdout + dry.stderr
    assert dry.returncode == 0, out[-3000:]
    jobs = dict(line.split()[:2] for line in out.splitlines()
                if len(line.split()) == 2 and line.split()[1].isdigit() and not line.startswith("total"))
    cfg = _merged_config()
    # the records (beta, lifetime) are rebuilt by the steps that build them, the tables; nothing upstream
    assert {"aggregate_tables", "freeform_table"} <= set(jobs) and "lifetime" not in jobs, out[-3000:]
    assert not {"dsmc", "dsmc_field", "mesh_optimised", "mesh_ring", "mesh_reference", "optimise_freeform",
                "mesh_freeform"} & set(jobs)


def test_one_case_record_builds_alone_and_is_the_all_cases_row(workdir, tmp_path):
    """The tables build every case record in one process; the `lifetime` rule still builds one case's record
    as a file of its own, with the same numbers as its all_cases.csv row."""
    work = copy_finished_study(workdir, tmp_path / "study")
    target = "results/lifetime/ring2/at0.95_g0.95_aoa0.json"
    assert not (work / target).exists()  # not part of the study's run
    res = subprocess.run(SNAKEMAKE + ["-j1", target, "--configfile", "config/test.yaml"], cwd=work,
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-3000:]
    assert re.search(r"^lifetime\s+1$", res.stdout + res.stderr, re.M), (res.stdout + res.stderr)[-3000:]
    rec = json.loads((work / target).read_text())
    row = pd.read_csv(work / "results/tables/all_cases.csv").set_index("case").loc[rec["case"]]
    for key in ("cd", "cd_stderr", "a_ref_m2", "beta_kg_m2", "beta_stderr_kg_m2", "lifetime_d", "drag_N",
                "mass_kg", "volume_m3"):
        assert row[key] == pytest.approx(rec[key], rel=1e-14), key


def test_jobs_forked_from_the_warm_process_write_what_their_own_processes_write(workdir, tmp_path):
    """The shared study ran its jobs forked from the workflow's warm process (vleo.runtime.warm_process; each
    forked job's log says so). The same jobs, each in its own interpreter (VLEO_WARM_PROCESS=0), write the same
    files: the same bytes, and for the DSMC JSON the same values except the timings."""
    logs = [p.read_text() for p in (workdir / "results/logs").rglob("*.log")]
    forked = sum("running in a fork of the workflow's warm process" in t for t in logs)
    assert forked >= len(logs) // 2, f"{forked} of {len(logs)} jobs ran in the warm process"
    work = copy_finished_study(workdir, tmp_path / "study")
    targets = ["results/dsmc/ring2/at0.95_g0.95_aoa0.json", "results/dsmc/ring2/at0.95_g0.95_aoa0_fdx.csv",
               "results/meshes/opt-c-t25-s0.95.stl", "results/meshes/opt-c-t25-s0.95.png",
               "results/profiles/c-t25-s0.95.csv", "results/fields/reference/at0.95_g0.95_aoa0.vtk",
               "results/fields/reference/at0.95_g0.95_aoa0_density.png", "results/figures/profiles_s0.95.png"]
    before = {t: (work / t).read_bytes() for t in targets}
    env = dict(os.environ, VLEO_WARM_PROCESS="0")
    res = subprocess.run(SNAKEMAKE + ["-j2", "-f", *targets, "--configfile", "config/test.yaml"], cwd=work,
                         env=env, capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, res.stderr[-3000:]
    assert re.search(r"^dsmc\s+1$", res.stdout + res.stderr, re.M), (res.stdout + res.stderr)[-3000:]
    for t in targets:
        new = (work / t).read_bytes()
        if t.endswith(".json"):
            timing = ("wall_s", "trace_s", "pilot_wall_s", "pilot_s")
            old_d, new_d = json.loads(before[t]), json.loads(new)
            for d in (old_d, new_d):
                for key in timing:
                    d.pop(key, None)
                for sub in ("particle_budget", "variance_reduction"):
                    for key in timing:
                        d.get(sub, {}).pop(key, None)
            assert old_d == new_d, t
        else:
            assert new == before[t], t


def test_single_case_rebuilds_alone(workdir, tmp_path):
    work = copy_finished_study(workdir, tmp_path / "study")
    target = "results/dsmc/ring2/at0.95_g0.95_aoa0.json"
    (work / target).unlink()
    res = subprocess.run(SNAKEMAKE + ["-j1", target, "--configfile", "config/test.yaml"], cwd=work,
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    assert (work / target).exists()
    # the same seed and budget: the rebuilt case is the shared run's, bit for bit
    assert json.loads((work / target).read_text())["drag_N"] == json.loads((workdir / target).read_text())["drag_N"]


def test_typo_in_config_fails_before_any_job(workdir, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("dsmc:\n  particels: {reference: 1000}\n")
    res = subprocess.run(SNAKEMAKE + ["-n", "--configfile", str(bad)], cwd=workdir, capture_output=True, text=True)
    assert res.returncode != 0
    assert "particels" in res.stdout + res.stderr


def test_paper_comparison_bands_that_the_reduced_run_resolves(workdir):
    # The reduced run's error bars (< 1 %) resolve the 5 % band on the reference C_d A_ref and the sign of the
    # ring (2) lifetime change; both must hold.
    table = pd.read_csv(workdir / "results/tables/paper_comparison.csv")
    cda = table[table["item"].str.contains("T6 reference") & table["item"].str.contains("C_d A_ref")]
    assert len(cda) == 2 and (cda["within_band"] == "yes").all(), cda.to_string()
    assert (pd.to_numeric(cda["vleo_stderr"]) / pd.to_numeric(cda["vleo"]) < 0.01).all()
    ring0 = table[table["item"] == "T9 ring (2) 0.00: Δt_L / %"]
    assert len(ring0) == 1 and ring0["within_band"].iloc[0] == "yes"
    md = (workdir / "results/tables/paper_comparison.md").read_text()
    assert "Design recommendations" in md and "within band" in md


def _tables(results: Path) -> dict:
    """Every CSV table, without the timing columns (wall clock differs between runs) and without the table of
    the steps' runtimes (timings only, rows ordered by time)."""
    out = {}
    for p in sorted((results / "tables").glob("*.csv")):
        if p.name == "runtimes.csv":
            continue
        df = pd.read_csv(p)
        out[p.name] = df.drop(columns=[c for c in df.columns if "wall" in c])
    return out


def _running_outputs(work: Path) -> set[str]:
    """Outputs of the jobs running now: Snakemake's incomplete markers (.snakemake/incomplete/, one file per
    output, named by the URL-safe base64 of its path, split into '@'-prefixed folders when long)."""
    import base64

    root, found = work / ".snakemake/incomplete", set()
    for marker in root.rglob("*") if root.is_dir() else ():
        if marker.is_file():
            name = "".join(part.lstrip("@") for part in marker.relative_to(root).parts)
            try:
                found.add(base64.urlsafe_b64decode(name).decode())
            except (ValueError, UnicodeDecodeError):
                pass  # not a marker (Snakemake's own bookkeeping files)
    return found


@pytest.mark.slow
def test_sigkill_mid_dsmc_then_same_command_finishes_like_a_clean_run(workdir, tmp_path):
    """A SIGKILL (or a crashed machine) mid-DSMC leaves Snakemake's lock behind; the README's "run the same
    command again" must finish, with tables identical to the clean run's (README, interrupted runs).

    Starts from a copy of the finished shared run: the killed run recomputes the DSMC cases of the reference and
    ring (2) and everything downstream of them (--forcerun; the same rule, seeds and budgets as every case) and
    is killed mid-DSMC; the README's command then finishes it, and the tables must equal the clean run's bit for
    bit. (Snakemake does not rerun a deleted intermediate file whose dependents are up to date, hence
    --forcerun rather than deleting the records.)"""
    import os
    import signal
    import time

    work = copy_finished_study(workdir, tmp_path / "killed")
    forced = sorted(str(p.relative_to(work)) for body in ("reference", "ring2")
                    for p in (work / "results/dsmc" / body).glob("*.json"))
    assert len(forced) >= 4, forced
    cmd = SNAKEMAKE + ["-j2", "--configfile", "config/test.yaml"]
    start = time.time()
    proc = subprocess.Popen(cmd + ["--forcerun", *forced], cwd=work, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 900
    try:
        while True:
            assert proc.poll() is None, "the run finished before it could be killed"
            assert time.time() < deadline, "no DSMC job started"
            done = [p for p in forced if (work / p).exists() and (work / p).stat().st_mtime > start]
            dsmc_running = {p for p in _running_outputs(work) if p.startswith("results/dsmc/")}
            if len(done) >= 2 and dsmc_running:
                break
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the whole run, jobs included, as a crash would
        proc.wait()
    assert list((work / ".snakemake/locks").glob("*.lock")), "expected the dead run's lock"
    res = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=1500)
    assert res.returncode == 0, res.stderr[-4000:]
    assert "removed a stale Snakemake lock" in res.stderr
    clean, resumed = _tables(workdir / "results"), _tables(work / "results")
    assert clean.keys() == resumed.keys()
    for name in clean:
        pd.testing.assert_frame_equal(resumed[name], clean[name], check_exact=True, obj=name)
    assert not list((work / "results").rglob(".vleo-stage-*"))
