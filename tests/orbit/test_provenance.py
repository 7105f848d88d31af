"""Provenance of DSMC results (vleo.orbit.provenance): a result combined with another model or atmosphere must have
flown that atmosphere; results without the record are still checked for their species."""
import json

import pytest
import trimesh

from vleo.errors import VleoInputError
from vleo.orbit.provenance import check_atmosphere
from vleo.orbit.table import load_body
from vleo.physics.atmosphere import Atmosphere

ATM = Atmosphere.paper_350km()


def _result(atm, **extra):
    return {"cda_m2": 0.02, "alpha_t": 0.95, "g": 0.95, "wall_temperature_K": 300.0, "species": list(atm.species),
            "atmosphere": atm.as_table(), "units": {"mesh": "m", "force": "N"}, **extra}


def test_same_atmosphere_passes():
    assert check_atmosphere(json.loads(json.dumps(_result(ATM))), ATM, "r.json", "the atmosphere") == []


def test_o_only_result_is_refused_against_all_species():
    res = _result(ATM.subset(["O"]))
    with pytest.raises(VleoInputError, match="species O.*cannot be combined"):
        check_atmosphere(res, ATM, "r.json", "the atmosphere")


def test_other_temperature_is_refused():
    hot = Atmosphere(ATM.temperature_K * 1.5, ATM.velocity_m_s, dict(ATM.number_density_m3))
    with pytest.raises(VleoInputError, match="temperature_K"):
        check_atmosphere(_result(hot), ATM, "r.json", "the atmosphere")


def test_legacy_result_is_read_with_a_note_and_its_species_checked():
    res = _result(ATM)
    del res["atmosphere"], res["units"]
    notes = check_atmosphere(res, ATM, "r.json", "the atmosphere")
    assert len(notes) == 1 and "records no free stream" in notes[0]
    res["species"] = ["O"]
    with pytest.raises(VleoInputError, match="species"):
        check_atmosphere(res, ATM, "r.json", "the atmosphere")


def test_millimetre_result_is_refused():
    with pytest.raises(VleoInputError, match="units"):
        check_atmosphere(_result(ATM, units={"mesh": "mm"}), ATM, "r.json", "the atmosphere")


def test_decay_refuses_an_o_only_result_scaled_against_the_panel_model(tmp_path):
    """`vleo decay --body R.json --panel-mesh M` (default: the paper's 350 km free stream)."""
    res = tmp_path / "r.json"
    res.write_text(json.dumps(_result(ATM.subset(["O"]))))
    stl = tmp_path / "m.stl"
    stl.write_bytes(trimesh.creation.box([0.5, 0.1, 0.1]).export(file_type="stl"))
    with pytest.raises(VleoInputError, match="r.json.*species O"):
        load_body(res, panel_mesh=stl)
    # alone (a constant C_D A, no other model), the result is read as before
    model, meta = load_body(res)
    assert model.cda == 0.02


def test_dsmc_result_records_its_free_stream_and_units():
    from vleo.dsmc import run_dsmc
    from vleo.walls import Surface

    atm = ATM.subset(["O", "N2"])
    res = run_dsmc(trimesh.creation.box([0.5, 0.1, 0.1]), atm, Surface(0.95, 0.95, 300.0), 2000, seed=1, batches=2,
                   threads=1).to_dict()
    recorded = json.loads(json.dumps(res))
    assert recorded["atmosphere"]["number_density_m3"] == atm.number_density_m3
    assert recorded["units"]["mesh"] == "m" and recorded["species"] == ["O", "N2"]
    assert check_atmosphere(recorded, atm, "r.json", "the atmosphere") == []
    with pytest.raises(VleoInputError, match="species"):
        check_atmosphere(recorded, ATM, "r.json", "the paper's atmosphere")
