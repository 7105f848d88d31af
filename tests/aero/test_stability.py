"""Static attitude stability (vleo.aero.stability, vleo.study.stability_table, `vleo stability`): the sign of a
restoring moment, symmetry, r x F, panel vs DSMC moments, bad input."""

import json

import numpy as np
import pandas as pd
import pytest
import trimesh

from vleo.aero import panel_loads, wall_table
from vleo.aero.stability import (
    attitude_range,
    fit_dsmc_slope,
    resolve_cg,
    roll_orientation,
    roll_sweep,
    stability,
    transfer_moment,
)
from vleo.cli import main
from vleo.errors import VleoInputError
from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.frames import flow_direction
from vleo.walls import Surface

ATM = Atmosphere.paper_350km()
WALL = Surface(0.95, 0.95, 300.0)


@pytest.fixture(scope="module")
def table():
    return wall_table(ATM, WALL)


def cone(radius=0.1, length=0.4, sections=64):
    """Apex at x = 0 into the flow, base disc at x = length (a shuttlecock's nose-first cone)."""
    c = trimesh.creation.cone(radius, length, sections=sections)
    c.apply_transform(trimesh.transformations.rotation_matrix(-np.pi / 2, [0, 1, 0]))
    c.apply_translation([length, 0.0, 0.0])
    return c


def box(extents=(0.5, 0.1, 0.1)):
    b = trimesh.creation.box(extents)
    b.apply_translation([extents[0] / 2, 0.0, 0.0])
    return b


def test_positive_rotation_about_z_lowers_the_angle_of_attack(table):
    """The derivation of the restoring sign: the body turned by +theta about +z sees the free stream at
    chi - theta, so M_z > 0 (which turns it that way) at chi > 0 is restoring."""
    theta, chi = 3.0, 8.0
    m = cone()
    turned = m.copy()
    turned.apply_transform(trimesh.transformations.rotation_matrix(np.radians(theta), [0, 0, 1]))
    rot = trimesh.transformations.rotation_matrix(np.radians(theta), [0, 0, 1])[:3, :3]
    # the free stream at chi seen in the turned body's axes is u(chi - theta)
    np.testing.assert_allclose(rot.T @ flow_direction(chi), flow_direction(chi - theta), atol=1e-15)
    a = panel_loads(turned, ATM, WALL, chi, table=table)
    b = panel_loads(m, ATM, WALL, chi - theta, table=table)
    assert a.drag_N == pytest.approx(b.drag_N, rel=1e-9)
    # the same for yaw: +theta about +y raises beta
    rot_y = trimesh.transformations.rotation_matrix(np.radians(theta), [0, 1, 0])[:3, :3]
    np.testing.assert_allclose(rot_y.T @ flow_direction(0, chi), flow_direction(0, chi + theta), atol=1e-15)


def test_cone_with_its_cg_forward_is_stable_and_aft_of_the_neutral_point_is_not(table):
    c = cone()
    nose_heavy = stability(c, ATM, WALL, cg=[0.05, 0, 0], table=table)
    assert nose_heavy.stable and nose_heavy.verdict == "stable"
    assert nose_heavy.cm_alpha_per_rad > 0 and nose_heavy.static_margin_pct_L > 0
    d = nose_heavy.pitch.set_index("aoa_deg")
    assert d.loc[5.0, "mz_Nm"] > 0 > d.loc[-5.0, "mz_Nm"]  # restoring on both sides
    assert nose_heavy.trim_aoa_deg == [0.0] and nose_heavy.trim_sideslip_deg == [0.0]
    # the neutral point does not depend on the CG; a CG there is neutral, behind it unstable
    x_np = nose_heavy.cp_x_m
    at_np = stability(c, ATM, WALL, cg=[x_np, 0, 0], table=table)
    assert abs(at_np.cm_alpha_per_rad) < 1e-6 * nose_heavy.cm_alpha_per_rad
    assert at_np.cp_x_m == pytest.approx(x_np, rel=1e-6)
    tail_heavy = stability(c, ATM, WALL, cg=[x_np + 0.02, 0, 0], table=table)
    assert not tail_heavy.stable and tail_heavy.verdict == "unstable"
    assert tail_heavy.static_margin_pct_L == pytest.approx(-100 * 0.02 / 0.4, rel=1e-6)
    assert tail_heavy.cg_shift_needed_pct_L == pytest.approx(5.0, rel=1e-6)
    # offset in % L from the centroid: margin shifts by exactly the offset
    base = stability(c, ATM, WALL, table=table)
    off = stability(c, ATM, WALL, offset_pct_L=-10.0, table=table)
    assert off.cg_m[0] == pytest.approx(base.cg_m[0] - 0.04)
    assert off.static_margin_pct_L == pytest.approx(base.static_margin_pct_L + 10.0, rel=1e-9)
    # stiffness = C_m_alpha q A L at the study's atmosphere
    assert nose_heavy.stiffness_pitch_Nm_per_rad == pytest.approx(
        nose_heavy.cm_alpha_per_rad * ATM.dynamic_pressure_Pa * nose_heavy.a_ref_m2 * nose_heavy.l_ref_m, rel=1e-12)


@pytest.mark.parametrize("make", [cone, lambda: reference_body()[0]], ids=["cone", "reference"])
def test_axisymmetric_bodies_odd_curve_equal_derivatives_no_roll(make, table):
    st = stability(make(), ATM, WALL, offset_pct_L=-20.0, table=table)
    d = st.pitch.set_index("aoa_deg")["c_pitch"]
    scale = np.abs(d).max()
    np.testing.assert_allclose(d.loc[d.index > 0].to_numpy(), -d.loc[-d.index[d.index > 0]].to_numpy(),
                               atol=1e-9 * scale)
    assert st.cn_beta_per_rad == pytest.approx(st.cm_alpha_per_rad, rel=1e-6)
    y = st.yaw.set_index("sideslip_deg")["c_yaw"]
    np.testing.assert_allclose(-y.to_numpy(), d.to_numpy(), atol=1e-9 * scale)  # C_n(beta) = C_m(chi)
    assert st.max_abs_c_roll < 1e-9 * scale
    assert np.abs(st.pitch["c_roll"]).max() < 1e-9 * scale


def test_reference_cylinder_is_neutral_about_its_centroid(table):
    """Front-face shear and side shear cancel exactly on a cylinder (the uniform side loads act at the
    centroid): the reference is neither stable nor unstable about its centroid."""
    st = stability(reference_body()[0], ATM, WALL, table=table)
    assert st.verdict == "neutral" and not st.stable
    assert abs(st.cm_alpha_per_rad) < 1e-9


def test_square_body_rolls_off_its_symmetry_planes(table):
    """A square pyramid (nose first) rolls at attitudes off its symmetry planes, not in them. (A box does
    not: the shear differences of opposite faces are linear in the incidence, I_1(a) - I_1(-a) = a, and
    cancel exactly, like the cylinder's pitching moment.)"""
    st = stability(cone(sections=4), ATM, WALL, table=table)
    assert st.max_abs_c_roll > 1e-5
    assert np.abs(st.pitch["c_roll"]).max() < 1e-12  # in a symmetry plane: no roll
    assert stability(box(), ATM, WALL, table=table).max_abs_c_roll < 1e-12
    df = roll_sweep(box(), ATM, WALL, [0.0, 10.0], [0.0, 22.5, 45.0], table=table)
    d10 = df[df["total_deg"] == 10.0].set_index("roll_deg")["drag_N"]
    assert abs(d10.loc[45.0] / d10.loc[0.0] - 1) > 1e-4  # the drag of a square body depends on roll
    d0 = df[df["total_deg"] == 0.0]["drag_N"]
    assert np.ptp(d0) < 1e-12 * d0.iloc[0]


def test_roll_orientation_angles():
    chi, beta = roll_orientation(10.0, [0.0, 90.0])
    np.testing.assert_allclose(chi, [10.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(beta, [0.0, 10.0], atol=1e-12)
    chi, beta = roll_orientation(12.0, 37.0)
    u = flow_direction(float(chi), float(beta))
    assert np.degrees(np.arccos(u[0])) == pytest.approx(12.0)
    assert np.degrees(np.arctan2(u[2], u[1])) == pytest.approx(37.0)


def test_sphere_about_its_centre_has_no_moment(table):
    """Zero up to the facets' departure from a sphere (measured 2e-7 |F| R with 5120 panels)."""
    s = trimesh.creation.icosphere(subdivisions=4, radius=0.1)
    for chi, beta in ((0.0, 0.0), (7.0, 0.0), (13.0, 21.0)):
        r = panel_loads(s, ATM, WALL, chi, beta, ref_point=[0, 0, 0], table=table)
        assert np.linalg.norm(r.moment_Nm) < 2e-6 * np.linalg.norm(r.force_N) * 0.1
    st = stability(s, ATM, WALL, range_deg=2.0, table=table)
    assert abs(st.cm_alpha_per_rad) < 1e-5 and abs(st.cn_beta_per_rad) < 1e-5


def test_moving_the_reference_point_changes_the_moment_by_r_cross_f(table):
    m = box((0.4, 0.15, 0.1))
    a, b = np.array([0.1, 0.02, -0.01]), np.array([0.33, -0.05, 0.04])
    ra = panel_loads(m, ATM, WALL, 9.0, 4.0, ref_point=a, table=table)
    rb = panel_loads(m, ATM, WALL, 9.0, 4.0, ref_point=b, table=table)
    np.testing.assert_allclose(transfer_moment(ra.moment_Nm, ra.force_N, a, b), rb.moment_Nm,
                               rtol=1e-12, atol=1e-12 * np.abs(rb.moment_Nm).max())
    np.testing.assert_allclose(rb.moment_Nm - ra.moment_Nm, np.cross(a - b, ra.force_N), rtol=1e-9,
                               atol=1e-12 * np.abs(rb.moment_Nm).max())


def test_panel_moments_agree_with_the_dsmc_about_a_moved_cg(table):
    """Convex cone at chi = 5 deg: the DSMC tallies the moment about the volume centroid; moved to the CG
    by r x F it matches the panel model about the CG within 3 standard errors (the error of r x F from the
    force's error bars, added in quadrature)."""
    from vleo.dsmc import run_dsmc

    c = cone(sections=32)
    cg = np.array([0.1, 0.0, 0.0])
    res = run_dsmc(c, ATM, WALL, 200_000, seed=7, aoa_deg=5.0, threads=1, batches=16)
    m = transfer_moment(res.moment_Nm, res.force_N, res.moment_point_m, cg)
    d = res.moment_point_m - cg
    sig = np.sqrt(res.moment_stderr_Nm**2 + np.array([0.0, d[0] ** 2 * res.force_stderr_N[2] ** 2,
                                                      d[0] ** 2 * res.force_stderr_N[1] ** 2]))
    panel = panel_loads(c, ATM, WALL, 5.0, ref_point=cg, table=table)
    assert abs(m[2] - panel.moment_Nm[2]) <= 3 * sig[2], (m, panel.moment_Nm, sig)
    assert abs(m[1] - panel.moment_Nm[1]) <= 3 * sig[1] + 1e-30


def test_fit_of_dsmc_moments_recovers_the_slope():
    rng = np.random.default_rng(1)
    qal = 2.0e-6
    k1, k3 = 0.7 * qal, -0.3 * qal
    chi = np.array([2.0, 5.0, 10.0])
    x = np.radians(chi)
    sig = np.full(3, 1e-3 * qal)
    pulls = []
    for _ in range(200):
        y = k1 * x + k3 * x**3 + sig * rng.standard_normal(3)
        k, ke, _ = fit_dsmc_slope(chi, y, sig, qal)
        pulls.append((k - 0.7) / ke)
    assert abs(np.mean(pulls)) < 0.3 and 0.8 < np.std(pulls) < 1.2
    k, ke, chi2 = fit_dsmc_slope(chi, k1 * x + k3 * x**3, sig, qal)
    assert k == pytest.approx(0.7, rel=1e-9) and ke > 0


def test_bad_cg_and_range(table):
    c = cone()
    with pytest.raises(VleoInputError, match="nan"):
        resolve_cg(c, [np.nan, 0, 0])
    with pytest.raises(VleoInputError, match="inf"):
        resolve_cg(c, offset_pct_L=np.inf)
    with pytest.raises(VleoInputError, match="nan"):
        attitude_range(np.nan, 1.0)
    with pytest.raises(VleoInputError, match="step"):
        attitude_range(15.0, 0.0)
    with pytest.warns(UserWarning, match="outside the body"):
        st = stability(c, ATM, WALL, cg=[1.0, 0, 0], table=table)
    assert st.warnings and not st.stable  # a legitimate what-if: a result, with the warning


def test_cli(tmp_path, capsys):
    stl = tmp_path / "cone.stl"
    cone().export(stl)
    out = tmp_path / "s.json"
    assert main(["stability", str(stl), "--alpha-t", "0.95", "--g", "0.95", "--cg-offset", "-50",
                 "--range", "10", "--step", "2", "--out", str(out)]) == 0
    s = json.loads(out.read_text())
    assert s["stable"] and s["cm_alpha_per_rad"] > 0 and s["static_margin_pct_L"] > 0
    curves = pd.read_csv(tmp_path / "s.csv")
    assert set(curves["sweep"]) == {"pitch", "yaw"} and len(curves) == 2 * 11
    # CG outside the body: warning and result
    out2 = tmp_path / "w.json"
    assert main(["stability", str(stl), "--alpha-t", "0.95", "--g", "0.95", "--cg", "2,0,0", "--out", str(out2)]) == 0
    assert "outside the body" in capsys.readouterr().err and json.loads(out2.read_text())["warnings"]
    for bad, word in ((["--cg", "nan,0,0"], "nan"), (["--cg-offset", "inf"], "inf"), (["--range", "nan"], "nan"),
                      (["--step", "-1"], "-1")):
        out3 = tmp_path / "bad.json"
        assert main(["stability", str(stl), "--alpha-t", "0.95", "--g", "0.95", *bad, "--out", str(out3)]) == 2
        assert word in capsys.readouterr().err
        assert not out3.exists() and not out3.with_suffix(".csv").exists()


def test_study_table_rows_and_recommendation(tmp_path, table):
    from vleo.study.stability_table import BodyCase, markdown, recommendation, roll_table, stability_table

    meshes = {"reference": reference_body()[0], "opt-c-t0-s0.95": box((0.5, 0.09, 0.09))}
    metas = {}
    cfg = {"cg": -10.0, "range_deg": 5.0, "step_deg": 1.0, "roll_total_deg": [0, 8], "roll_deg": [0, 45]}
    cases = [BodyCase("reference", 0.95), BodyCase("opt-c-t0-s0.95", 0.95)]
    t, curves, dsmc = stability_table(cases, meshes, metas, ATM, cfg, 4.0, 350.0)
    for col in ("body", "alpha_t", "g", "cg_x_m", "cp_x_m", "static_margin_pct_L", "cm_alpha_per_rad",
                "cm_alpha_stderr_per_rad", "cn_beta_per_rad", "stiffness_Nm_per_rad", "stable"):
        assert col in t.columns
    assert len(t) == 2 and t["stable"].all() and len(curves) == 2 * 2 * 11 and dsmc.empty
    roll = roll_table(cases, meshes, metas, ATM, cfg, 4.0, 350.0)
    assert set(roll["body"]) == {"opt-c-t0-s0.95"} and len(roll) == 4
    rec = recommendation(t)[0.95]
    assert rec["stable_longest_life"]["body"] == t.loc[t["lifetime_panel_d"].idxmax(), "body"]
    assert rec["least_cg_shift"]["cg_shift_needed_pct_L"] == 0.0
    assert "Recommendation" in markdown(t, dsmc, roll, "test")
