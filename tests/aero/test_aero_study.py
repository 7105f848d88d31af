"""vleo.study.aero_vs_dsmc: the panel-vs-DSMC table of the workflow (rule aero_vs_dsmc) on synthetic DSMC rows."""

import numpy as np
import pytest
import trimesh

from vleo.aero import panel_loads
from vleo.physics.atmosphere import Atmosphere
from vleo.study.aero_vs_dsmc import COLUMNS, aero_vs_dsmc_table, agreement_summary
from vleo.walls import Surface


def test_table_columns_and_differences():
    atm = Atmosphere.paper_350km()
    box = trimesh.creation.box([0.5, 0.2, 0.1])
    box.apply_translation([0.25, 0, 0])
    cases = []
    for aoa, alpha in ((0.0, 0.95), (5.0, 0.5)):
        ref = panel_loads(box, atm, Surface(alpha, alpha), aoa)
        res = {"alpha_t": alpha, "g": alpha, "aoa_deg": aoa, "drag_N": ref.drag_N * 1.001,
               "drag_stderr_N": ref.drag_N * 1e-3, "cd": 2.0, "cd_stderr": 0.01, "lift_N": ref.lift_N,
               "lift_stderr_N": 1e-9, "n_particles": 1000, "hits": {"multiple_reflection_fraction": 0.0}}
        cases.append((f"box_{aoa:g}", "reference", box, 0.02, res))
    df = aero_vs_dsmc_table(cases, atm, 300.0)
    assert list(df.columns) == COLUMNS and len(df) == 2 and df["convex"].all() and df["convex_strict"].all()
    np.testing.assert_allclose(df["diff_sigma"], -1.0, rtol=1e-9)
    np.testing.assert_allclose(df["diff_pct"], 100 * (1 / 1.001 - 1), rtol=1e-9)
    np.testing.assert_allclose(df["cd_panel"], df["drag_panel_N"] / (atm.dynamic_pressure_Pa * 0.02))
    assert (df["drag_appendix_b_N"] > 0).all()
    assert df.loc[1, "lift_panel_N"] == pytest.approx(cases[1][4]["lift_N"])
    assert "Convex bodies (2 cases)" in agreement_summary(df)


def test_convexity_survives_float32_stl_vertices(tmp_path):
    """A convex design written to STL (float32 vertices) stays convex for the comparison table (the strict
    1e-9 test of vleo.geometry.convexity sees the rounding); the ring stays concave."""
    from vleo.design.optimise import optimise_profile
    from vleo.geometry.bodies import MeshResolution
    from vleo.geometry.build import profile_body, ring_body
    from vleo.geometry.mesh_io import load_mesh
    from vleo.study.aero_vs_dsmc import is_convex_stl

    r = optimise_profile("a", 0, 0.95, n_sections=20)
    mesh, _ = profile_body(r.x, r.f, "a", MeshResolution(n_around=48, n_along=1))
    mesh.export(tmp_path / "a.stl")
    assert is_convex_stl(load_mesh(tmp_path / "a.stl"))
    ring, _ = ring_body(2, resolution=MeshResolution(n_around=192, n_along=1))[:2]
    assert not is_convex_stl(ring)
