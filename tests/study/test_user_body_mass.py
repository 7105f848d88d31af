"""A user body's own mass (custom_bodies.<name>.mass_kg) and CG reach the decay and stability tables: their rows
carry that mass, not the study's body.mass_kg (4 kg), and the ballistic coefficients and lifetimes follow it."""
import json

import numpy as np
import pytest

from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.lifetime import ballistic_coefficient, lifetime_days

ATM = Atmosphere.paper_350km()
STUDY_KG, USER_KG = 4.0, 12.5
USER = "user-sat"


def test_decay_rows_carry_the_user_bodys_mass(tmp_path):
    """The same body twice, once as the reference at the study's mass and once as a user body at its own: the same
    C_D A, a ballistic coefficient in the ratio of the masses and a longer life for the heavier one."""
    from vleo.study.decay_lifetimes import decay_models, decay_table, scenario_rows

    stl = tmp_path / "body.stl"
    reference_body()[0].export(stl)
    res = tmp_path / "body.json"
    res.write_text(json.dumps({"cda_m2": 0.0141, "alpha_t": 0.95, "g": 0.95}))
    rows = [(body, 0.95, 0.95, str(res), str(stl)) for body in ("reference", USER)]
    models = decay_models(rows, ATM, "aero")
    out, _ = scenario_rows(models, STUDY_KG, "moderate", [230.0], "2025-01-01", 120.0, 0.0, eq4_altitude_km=230.0,
                           masses={USER: USER_KG})
    t = decay_table(out, [230.0], ["moderate"]).set_index("body")
    assert t.loc[USER, "mass_kg"] == USER_KG and t.loc["reference", "mass_kg"] == STUDY_KG
    assert t.loc[USER, "cda_start_m2"] == t.loc["reference", "cda_start_m2"]
    assert t.loc[USER, "beta_start_kg_m2"] / t.loc["reference", "beta_start_kg_m2"] == pytest.approx(USER_KG / STUDY_KG)
    assert t.loc[USER, "lifetime_d"] > 2 * t.loc["reference", "lifetime_d"]
    assert t.loc[USER, "lifetime_eq4_d"] == pytest.approx(float(lifetime_days(USER_KG / 0.0141, 230.0)))


def test_stability_rows_carry_the_user_bodys_mass_and_cg():
    """Without `masses` the user body would get 4 kg and the study's CG (stability.cg); with them its row has its own
    mass, the lifetime of that mass, and its CG from the mesh sidecar (cg_source "config")."""
    from vleo.study.stability_table import BodyCase, roll_table, stability_table

    mesh, info = reference_body()
    user_cg = [0.1, 0.0, 0.0]
    meshes = {"reference": mesh, USER: mesh}
    metas = {USER: {"a_ref_m2": info["a_ref_m2"], "cg_m": user_cg, "cg_source": "config"}}  # the mesh sidecar
    cfg = {"cg": 0.0, "range_deg": 2.0, "step_deg": 1.0, "roll_total_deg": [0], "roll_deg": [0]}
    cases = [BodyCase("reference", 0.95), BodyCase(USER, 0.95)]
    t, _, _ = stability_table(cases, meshes, metas, ATM, cfg, STUDY_KG, 350.0, masses={USER: USER_KG})
    t = t.set_index("body")
    assert t.loc[USER, "mass_kg"] == USER_KG and t.loc["reference", "mass_kg"] == STUDY_KG
    for body, kg in (("reference", STUDY_KG), (USER, USER_KG)):
        beta = ballistic_coefficient(kg, t.loc[body, "cd0"], t.loc[body, "a_ref_m2"])
        assert t.loc[body, "lifetime_panel_d"] == pytest.approx(float(lifetime_days(beta, 350.0)), rel=1e-12)
    assert t.loc[USER, "lifetime_panel_d"] > 2 * t.loc["reference", "lifetime_panel_d"]
    assert t.loc[USER, "cg_x_m"] == user_cg[0] and t.loc[USER, "cg_source"] == "point"
    assert t.loc["reference", "cg_source"] == "volume centroid"
    assert not np.isclose(t.loc["reference", "cg_x_m"], user_cg[0])
    # roll_table takes the same masses (no non-axisymmetric body here: an empty table, but no 4 kg either)
    roll = roll_table(cases, meshes, metas, ATM, cfg, STUDY_KG, 350.0, masses={USER: USER_KG})
    assert roll.empty
