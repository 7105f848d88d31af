"""vleo.uncertainty.inputs: defaults, the unit-cube maps, and one clear error per bad value."""
import numpy as np
import pytest

from vleo.errors import VleoInputError
from vleo.uncertainty.inputs import ATTITUDE_CAP_DEG, DEFAULT_INPUTS, INPUT_NAMES, ap_of_f107, from_config


def test_defaults_and_maps():
    inputs = from_config(None)
    assert inputs.names == INPUT_NAMES and inputs.spec == DEFAULT_INPUTS
    u = np.array([[0.0, 1.0, 0.5, 0.5, 0.5, 1.0, 0.6826894921]])
    v = inputs.values(u, 0.98, 0.0, 4.0, 350.0)
    assert v["alpha_t"][0] == pytest.approx(0.93) and v["g"][0] == pytest.approx(0.05)  # cut to [0, 1]
    assert v["f107"][0] == pytest.approx(157.5)
    assert v["density_scale"][0] == pytest.approx(1.0) and v["mass"][0] == pytest.approx(4.0)  # medians
    assert v["start_km"][0] == pytest.approx(355.0)
    assert v["attitude_deg"][0] == pytest.approx(2.0, rel=1e-8)  # P(|z| < 1) of the half-normal: one sigma
    assert ap_of_f107(np.array([65.0, 140.0, 250.0])).tolist() == [0.0, 15.0, 45.0]  # the ISO 14222 levels


def test_inactive_inputs_are_held_at_nominal():
    inputs = from_config({"alpha_t": {"half_width": 0}, "mass": {"rel_sigma": 0}})
    assert "alpha_t" not in inputs.names and "mass" not in inputs.names
    v = inputs.values(np.full((3, len(inputs.names)), 0.9), 0.65, 0.65, 4.0, 350.0)
    assert np.all(v["alpha_t"] == 0.65) and np.all(v["mass"] == 4.0)
    off = from_config({"attitude_deg": {"sigma_deg": 0}})
    assert "attitude_deg" not in off.names
    assert np.all(off.values(np.full((2, len(off.names)), 0.99), 0.65, 0.65, 4.0, 350.0)["attitude_deg"] == 0.0)


def test_attitude_is_cut_at_the_cap():
    """A pointing error beyond ATTITUDE_CAP_DEG is a failed attitude control, not an error: sampled at the cap."""
    inputs = from_config({"attitude_deg": {"sigma_deg": 10.0}})
    col = np.full((1, len(inputs.names)), 0.5)
    col[0, -1] = 1.0 - 1e-9
    assert inputs.values(col, 0.95, 0.95, 4.0, 350.0)["attitude_deg"][0] == ATTITUDE_CAP_DEG


@pytest.mark.parametrize("cfg, needle", [
    ({"alpha": {}}, "unknown input 'alpha'"),
    ({"mass": {"sigma": 0.1}}, "uncertainty.inputs.mass: unknown key 'sigma'"),
    ({"density_scale": {"sigma_ln": "x"}}, "uncertainty.inputs.density_scale.sigma_ln must be a number, got 'x'"),
    ({"start_km": {"half_width_km": -1}}, "uncertainty.inputs.start_km.half_width_km must be a finite number >= 0"),
    ({"f107": {"low": 200, "high": 100}}, "need 60 <= low <= high <= 400 sfu"),
    ({"attitude_deg": {"sigma_deg": 12}}, "uncertainty.inputs.attitude_deg.sigma_deg must be <= 10 (deg), got 12"),
    ({"attitude_deg": {"sigma": 1}}, "uncertainty.inputs.attitude_deg: unknown key 'sigma'"),
])
def test_bad_values_name_the_key(cfg, needle):
    with pytest.raises(VleoInputError, match=needle.replace("(", r"\(").replace(")", r"\)")):
        from_config(cfg)
