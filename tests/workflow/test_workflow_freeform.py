"""The free-form part of the workflow, from the session's one run of config/test.yaml (tests/conftest.py):
optimise -> mesh -> the study's dsmc and lifetime rules -> freeform_designs table, figure and resolution table;
the DSMC is the judge of the panel model the optimiser used. Bad freeform config stops `snakemake -n` naming
the value, before any job."""
import json
import subprocess

import numpy as np
import pandas as pd
import pytest
import trimesh
from workflow_study import SNAKEMAKE, copy_study

from vleo.study.freeform_designs import ROLES

# config/test.yaml's free-form block: bodies at a diffuse and a fully specular surface, each holding this payload
# box, and a two-level resolution study per symmetry (the test's grid around them is the study's reduced grid).
PAYLOAD = [0.3, 0.06, 0.06]
# The panel model is the DSMC's own wall kernel integrated exactly, and a convex body has no re-hits, so the two
# drags differ only by the DSMC's noise: |panel - DSMC| < K_SIGMA standard errors (two cases: a false alarm at
# 4 sigma has probability ~1e-4).
K_SIGMA = 4.0


def _inside_hull(mesh, points, tol=1e-9):
    """Points on or inside a convex mesh: below every face plane (to tol metres)."""
    n, c = mesh.face_normals, mesh.triangles_center
    return bool(((points[:, None, :] - c[None]) * n[None]).sum(axis=2).max() <= tol)


@pytest.fixture(scope="module")
def workdir(test_study):
    return test_study  # read only


def test_freeform_table_rows_and_columns(workdir):
    table = pd.read_csv(workdir / "results/tables/freeform_designs.csv")
    for col in ("alpha_t", "g", "design", "objective", "dlifetime_pct", "dlifetime_stderr_pct", "cd", "a_ref_m2",
                "drag_panel_N", "drag_dsmc_N", "panel_minus_dsmc_sigma"):
        assert col in table.columns, col
    ff = table[table["objective"] == "freeform"].set_index("design")
    assert set(ff.index) == {"freeform-t0-s0.95", "freeform-t0-s0.00"}
    # at 0.95 every role is flown: each non-free-form row is the longest-lived aligned case of its kind there
    at95 = table[table["alpha_t"] == 0.95].set_index("role")["design"]
    assert list(at95.index) == list(ROLES)
    cases = pd.read_csv(workdir / "results/tables/all_cases.csv")
    cases = cases[(cases["alpha_t"] == 0.95) & (cases["g"] == 0.95) & (cases["aoa_deg"] == 0)]
    own = cases["body_id"].str.endswith("-s0.95") | cases["body_id"].str.contains("-s0.95-")

    def longest(rows):
        return rows.loc[rows["lifetime_d"].idxmax(), "body_id"]

    opt = cases[(cases["body"] == "optimised") & own]
    assert at95["free-form optimum"] == "freeform-t0-s0.95"
    for obj in ("paper", "body", "piclas"):
        assert at95[f"best {obj} objective"] == longest(opt[opt["objective"] == obj]), obj
    assert at95["best ring"] == longest(cases[cases["body"].astype(str).str.startswith("ring")])
    assert at95["reference"] == "reference"
    assert (table["dlifetime_stderr_pct"] > 0).all() or (table["design"] == "reference").any()
    # the free-form rows are built from the bodies' own DSMC results, as every case record
    dsmc = json.loads((workdir / "results/dsmc/freeform-t0-s0.95/at0.95_g0.95_aoa0.json").read_text())
    assert ff.loc["freeform-t0-s0.95", "cd"] == pytest.approx(dsmc["cd"], rel=1e-12)
    assert ff.loc["freeform-t0-s0.95", "a_ref_m2"] == pytest.approx(dsmc["a_ref_m2"], rel=1e-12)

def test_dsmc_agrees_with_the_panel_model_of_the_optimum(workdir):
    table = pd.read_csv(workdir / "results/tables/freeform_designs.csv")
    ff = table[table["objective"] == "freeform"]
    assert ff["drag_dsmc_stderr_N"].gt(0).all()
    diff = (ff["drag_panel_N"] - ff["drag_dsmc_N"]).abs()
    assert (diff < K_SIGMA * ff["drag_dsmc_stderr_N"]).all(), ff[["design", "panel_minus_dsmc_sigma"]].to_string()
    # and the optimiser's own drag (its JSON) is the panel model of the flown mesh
    for _, r in ff.iterrows():
        design = json.loads((workdir / f"results/freeform/{r.design}.json").read_text())
        assert design["metrics"]["drag_N"] == pytest.approx(r.drag_panel_N, rel=1e-3)


def test_freeform_meshes_meet_the_constraints(workdir):
    for body in ("freeform-t0-s0.95", "freeform-t0-s0.00"):
        facts = json.loads((workdir / f"results/meshes/{body}.json").read_text())
        assert facts["watertight"] and facts["genus"] == 0
        assert abs(facts["volume_rel_error"]) < 1e-3 and facts["length_m"] <= 0.5 * (1 + 1e-6)
        assert facts["x_min_m"] == pytest.approx(0.0, abs=1e-12)  # the study frame: nose at x = 0
        assert facts["hull_volume_excess"] < 1e-6  # convex: the panel model is exact
        # the payload box (centred on the flow axis, mid-length) lies inside the flown body
        design = json.loads((workdir / f"results/freeform/{body}.json").read_text())
        assert design["spec"]["payload"] == {"box": PAYLOAD}
        mesh = trimesh.load(workdir / f"results/meshes/{body}.stl")
        lx, ly, lz = (0.5 * v for v in PAYLOAD)
        corners = np.array([[x, y, z] for x in (-lx, lx) for y in (-ly, ly) for z in (-lz, lz)])
        corners[:, 0] += 0.5 * facts["length_m"]
        assert _inside_hull(mesh, corners), body  # convex: inside = below every face plane
    table = pd.read_csv(workdir / "results/tables/freeform_designs.csv")
    assert set(table.loc[table["objective"] == "freeform", "payload"]) == {"box 0.3 x 0.06 x 0.06 m"}
    res = pd.read_csv(workdir / "results/tables/freeform_resolution.csv")
    assert set(zip(res["symmetry"], res["n_polar"], res["n_azimuth"])) == {
        (sym, n, 8) for sym in ("axisymmetric", "quad") for n in (3, 4)}
    assert (res["drag_vs_finest_pct"].groupby(res["symmetry"]).last() == 0).all()
    assert res.loc[res["symmetry"] == "axisymmetric", "gain_vs_axisymmetric_pct"].eq(0).all()
    assert (workdir / "results/figures/freeform_views.png").stat().st_size > 10_000


def test_resolution_level_of_the_main_design_is_the_main_design(workdir):
    """The resolution level with the main design's spec (quad, 4 x 8, at 0.95) is that design's optimum, read
    from its file rather than optimised a second time (issue 19); the other levels are their own runs."""
    assert not (workdir / "results/freeform/resolution/t0-s0.95_quad_p4_a8.json").exists()
    for other in ("quad_p3_a8", "axisymmetric_p3_a8", "axisymmetric_p4_a8"):
        assert (workdir / f"results/freeform/resolution/t0-s0.95_{other}.json").exists(), other
    design = json.loads((workdir / "results/freeform/freeform-t0-s0.95.json").read_text())
    assert (design["spec"]["symmetry"], design["spec"]["n_polar"], design["spec"]["n_azimuth"]) == ("quad", 4, 8)
    res = pd.read_csv(workdir / "results/tables/freeform_resolution.csv")
    row = res[(res["symmetry"] == "quad") & (res["n_polar"] == 4)].iloc[0]
    assert row["drag_N"] == pytest.approx(design["metrics"]["drag_N"], rel=1e-8)  # the CSV's 9 digits
    assert row["n_faces"] == design["metrics"]["n_faces"] and row["starts"] == len(design["starts"])


# (a negative size and a payload longer than L: tests/commands/test_fuzz_inputs.py, tests/study/test_freeform_designs.py)
@pytest.mark.parametrize("override, needle, code", [
    ("freeform: {payload: {box: [0.45, 0.12, 0.12]}}", "freeform.payload.box = [0.45, 0.12, 0.12] does not fit", 2),
    ("freeform: {symmetry: hexagonal}", "hexagonal", None),  # the schema (Snakemake's own exit code, 1)
    ("freeform: {symmetry: quad, n_azimuth: 10}", "n_azimuth a multiple of 4, got 10", 2),
])
def test_bad_freeform_config_stops_before_any_job(tmp_path, override, needle, code):
    copy_study(tmp_path)
    (tmp_path / "bad.yaml").write_text(override + "\n")
    res = subprocess.run(SNAKEMAKE + ["-n", "--configfile", "config/test.yaml", "bad.yaml"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=300)
    assert res.returncode != 0 and res.returncode == (code or res.returncode)
    assert needle in res.stdout + res.stderr, (res.stdout + res.stderr)[-2000:]
    assert not (tmp_path / "results").exists()
