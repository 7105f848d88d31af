"""The workflow's appendage study (vleo.study.appendage_study): specs from the config, labelled meshes, one
case with the DSMC's first-hit split and the panel model as the no-re-hit reference."""
import numpy as np
import pytest

from vleo.errors import VleoInputError
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.study import appendage_study as app
from vleo.walls import Surface

WINGS = {"wings": {"span_m": 0.2, "chord_m": 0.1, "thickness_m": 0.002, "count": 2, "hinge_x_m": 0.4}}


@pytest.fixture(scope="module")
def body():
    return reference_body(resolution=MeshResolution(n_around=32, n_along=1))


def test_specs_apply_the_cant_to_wings_and_fins():
    (w,) = app.specs_for(WINGS, 30)
    assert w.cant_deg == 30.0 and w.count == 2
    (f,) = app.specs_for({"fins": {"count": 4, "length_m": 0.1, "width_m": 0.05}}, 60)
    assert f.flare_deg == 30.0
    booms = app.specs_for({"booms": [{"length_m": 0.1, "diameter_m": 0.01, "direction": [0, 0, 1]}] * 2}, 0)
    assert [b.name for b in booms] == ["boom0", "boom1"] and booms[0].direction == (0.0, 0.0, 1.0)
    with pytest.raises(VleoInputError):
        app.specs_for({}, 0)
    assert app.app_body("two-wing", 60) == "app-two-wing-c60" and app.part_kind("wing1") == "wing"


def test_one_case_splits_drag_and_compares_the_panel_model(body):
    mesh, info = app.build_mesh(body[0], body[1], WINGS, 0)
    assert info["part_names"] == ["body", "wing0", "wing1"] and len(info["face_part"]) == len(mesh.faces)
    atm = Atmosphere.paper_350km()
    row = app.run_case(mesh, info["face_part"], info["part_names"], atm, Surface(0.0, 0.0, 300.0), 0.0, 16000, 0,
                       3, 4, 1, info["a_ref_m2"], base_mesh=body[0], base_a_ref_m2=body[1]["a_ref_m2"])
    assert row["leaked_particles"] == 0 and row["lost_particles"] == 0
    assert all(np.isfinite(v) for v in row.values())
    assert row["drag_dsmc_stderr_N"] > 0 and row["multi_reflection_stderr_pct"] > 0
    # the panel model is the no-re-hit reference of multiple_reflection_share(single_hit=...)
    assert row["panel_diff_pct"] == pytest.approx(100 * (row["drag_dsmc_N"] - row["drag_panel_N"]) / row["drag_dsmc_N"])
    # specular walls: re-hits raise the drag (wings catch molecules that graze the body)
    assert row["multi_reflection_pct"] > 3 * row["multi_reflection_stderr_pct"]
    # per-kind drag from the full run's batch groups (4 batches -> 4 samples) adds up to that run's total;
    # the panel's per-kind drag to its total; one run tallied all reflections and the first hits
    assert row["n_seeds"] == 4 and row["n_runs"] == 1 and row["drag_wing_stderr_N"] > 0
    assert row["drag_body_N"] + row["drag_wing_N"] == pytest.approx(row["drag_dsmc_N"], rel=1e-10)
    # paired per-sample differences: the wings' re-hit drag carries an error bar
    assert row["mr_drag_wing_stderr_N"] > 0
    assert row["drag_panel_body_N"] + row["drag_panel_wing_N"] == pytest.approx(row["drag_panel_N"], rel=1e-9)
    assert row["drag_fin_N"] == 0.0 and row["drag_boom_N"] == 0.0
    # the bare base body from a given result (the workflow's dsmc case): taken as it is, no run
    given = {"drag_N": 1.5e-5, "drag_stderr_N": 2e-8, "n_particles": 123}
    row2 = app.run_case(mesh, info["face_part"], info["part_names"], atm, Surface(0.0, 0.0, 300.0), 0.0, 16000, 0,
                        3, 4, 1, info["a_ref_m2"], base_mesh=body[0], base_result=given)
    assert (row2["drag_base_dsmc_N"], row2["drag_base_dsmc_stderr_N"], row2["n_base_particles"]) == (1.5e-5, 2e-8, 123)
    assert row2["drag_dsmc_N"] == row["drag_dsmc_N"] and row2["n_runs"] == 1
    m = app.static_margin(mesh, atm, Surface(0.95, 0.95, 300.0), 2.0, 0.5)
    assert m["static_margin"] > 0  # wings aft of the CG: statically stable
