"""Drag models: constant (DSMC result), Sentman on a mesh, scaled."""

import json

import pytest

from vleo.errors import VleoInputError
from vleo.geometry.build import reference_body
from vleo.orbit import (
    ConstantCdA,
    DragModel,
    Scaled,
    SentmanMesh,
    cda_from_result,
    constant_from_json,
    dsmc_scaled_panel,
    scaled,
)
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.sentman import mesh_forces
from vleo.walls import Surface


@pytest.fixture(scope="module")
def mesh():
    return reference_body()[0]


def test_constant_from_result_keys(tmp_path):
    assert cda_from_result({"cda_m2": 0.03}) == 0.03
    assert cda_from_result({"cd": 3.0, "a_ref_m2": 0.01}) == pytest.approx(0.03)
    with pytest.raises(VleoInputError, match="cda_m2"):
        cda_from_result({"cd": 3.0})
    with pytest.raises(VleoInputError, match="cda_m2"):
        cda_from_result({"cda_m2": -1.0})
    p = tmp_path / "r.json"
    p.write_text(json.dumps({"cd": 3.81, "a_ref_m2": 7.9e-3}))
    model = constant_from_json(p)
    assert isinstance(model, DragModel) and model.cda_m2(None) == pytest.approx(3.81 * 7.9e-3)


def test_sentman_mesh_is_drag_over_q(mesh):
    atm = Atmosphere.paper_350km()
    surface = Surface(0.95, 0.95)
    model = SentmanMesh(mesh, surface, "sentman")
    assert model.cda_m2(atm) == pytest.approx(mesh_forces(mesh, atm, surface, model="sentman")["drag_N"]
                                              / atm.dynamic_pressure_Pa, rel=1e-12)
    with pytest.raises(VleoInputError):
        SentmanMesh(mesh, surface, "cosine")


def test_scaled_panel_matches_dsmc_at_study_point(mesh):
    atm = Atmosphere.paper_350km()
    model = dsmc_scaled_panel(mesh, Surface(0.95, 0.95), 0.0299)
    assert model.cda_m2(atm) == pytest.approx(0.0299, rel=1e-12)
    lower = Atmosphere.from_msis(200.0)
    assert model.cda_m2(lower) != pytest.approx(0.0299, rel=1e-3)  # the composition change still shows
    assert scaled(ConstantCdA(0.02), 1.5).cda_m2(None) == pytest.approx(0.03)
    with pytest.raises(VleoInputError, match="factor"):
        Scaled(ConstantCdA(0.02), float("nan"))


@pytest.mark.parametrize("model", ["sentman", "appendix_b"])
def test_batched_panel_equals_mesh_forces(mesh, model):
    surface = Surface(0.8, 0.65)
    panel = SentmanMesh(mesh, surface, model, aoa_deg=2.0)
    atms = [Atmosphere.paper_350km(), Atmosphere.from_msis(150.0), Atmosphere.from_msis(500.0, f107=250, f107a=250)]
    many = panel.cda_m2_many(atms)
    for atm, c in zip(atms, many):
        assert c == pytest.approx(panel.cda_m2(atm), rel=1e-10)
    assert scaled(panel, 2.0).cda_m2_many(atms) == pytest.approx(2.0 * many, rel=1e-14)


def test_cda_table_convergence(mesh):
    """The panel model's C_D A tabulated every 20 km and 30 days (default) against 5 km and 10 days: lifetime
    within 0.02 % (measured 4e-6 at 300 km, moderate; 90-day epochs would give 9e-4)."""
    from vleo.orbit import decay

    panel = SentmanMesh(mesh, Surface(0.95, 0.95))
    fine = decay(panel, 4.0, 300.0, "moderate", "2025-01-01", cda_dh_km=5.0, cda_epoch_days=10.0)
    default = decay(panel, 4.0, 300.0, "moderate", "2025-01-01")
    assert default.lifetime_s == pytest.approx(fine.lifetime_s, rel=2e-4)
    assert default.cda_m2.max() / default.cda_m2.min() > 1.01  # C_D A does change on the way down
