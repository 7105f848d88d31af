import numpy as np
import pytest

from vleo import paper
from vleo.errors import VleoInputError
from vleo.physics.atmosphere import MODERATE_ACTIVITY, Atmosphere, refill_angle_deg, refill_angles


def test_paper_table_density_and_molar_mass():
    atm = Atmosphere.paper_350km()
    assert atm.density_kg_m3 == pytest.approx(9.15e-12, rel=5e-3)
    assert atm.mean_molar_mass_kg_mol == pytest.approx(0.0174, rel=5e-3)
    assert atm.mass_fractions.sum() == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize("species", ["O", "N2", "He", "N", "O2", "Ar"])
def test_refill_angles_table5(species):
    assert refill_angles(Atmosphere.paper_350km())[species] == pytest.approx(paper.TABLE5_REFILL_DEG[species], abs=0.1)


def test_refill_angle_hydrogen_uses_rounded_molar_mass():
    # With H at 1.008 g/mol the refill angle is 28.48 deg; the paper's 28.6 deg follows from M_H = 1.000 g/mol
    # (documented in the README). Both are checked, so a change of either mass would show here.
    atm = Atmosphere.paper_350km()
    assert refill_angles(atm)["H"] == pytest.approx(28.48, abs=0.01)
    assert refill_angle_deg(atm.temperature_K, 1.000e-3, atm.velocity_m_s) == pytest.approx(28.6, abs=0.1)


def test_speed_ratio_definition():
    atm = Atmosphere.paper_350km()
    s = atm.speed_ratios
    assert s[atm.species.index("O")] == pytest.approx(7697.1 / np.sqrt(2 * 1.380649e-23 * 1056.6 / (15.999 * 1.66053906660e-27)))
    assert s[atm.species.index("H")] == pytest.approx(1.84, abs=0.01)


def test_subset_keeps_table_densities():
    atm = Atmosphere.paper_350km().subset(["O", "N2"])
    assert atm.species == ("O", "N2")
    assert atm.number_density_m3["O"] == paper.TABLE3_ATMOSPHERE["number_density_m3"]["O"]
    with pytest.raises(VleoInputError, match="Xe"):
        Atmosphere.paper_350km().subset(["Xe"])


@pytest.mark.parametrize("kwargs, match", [
    (dict(temperature_K=-5.0, velocity_m_s=7000.0, number_density_m3={"O": 1e14}), "-5.0"),
    (dict(temperature_K=1000.0, velocity_m_s=7000.0, number_density_m3={"O": -1e14}), "-1000"),
    (dict(temperature_K=1000.0, velocity_m_s=0.0, number_density_m3={"O": 1e14}), "0.0"),
])
def test_bad_atmosphere_names_value(kwargs, match):
    with pytest.raises(VleoInputError, match=match):
        Atmosphere(**kwargs)


def test_msis_plumbing_same_order_as_table3():
    atm = Atmosphere.from_msis(350.0, "2009-06-21T12:00", 0.0, 0.0, **MODERATE_ACTIVITY)
    paper = Atmosphere.paper_350km()
    assert set(atm.species) == set(paper.species)
    # Same order of magnitude for density, O and N2 (the paper's date and place are unknown).
    for a, b in [(atm.density_kg_m3, paper.density_kg_m3),
                 (atm.number_density_m3["O"], paper.number_density_m3["O"]),
                 (atm.number_density_m3["N2"], paper.number_density_m3["N2"])]:
        assert 0.2 < a / b < 5.0
    assert 700 < atm.temperature_K < 1500
    assert atm.velocity_m_s == pytest.approx(7697.1, rel=2e-3)  # circular orbit speed at 350 km


def test_msis_responds_to_solar_activity():
    low = Atmosphere.from_msis(350.0, f107=70.0, f107a=70.0, ap=4.0)
    high = Atmosphere.from_msis(350.0, f107=250.0, f107a=250.0, ap=15.0)
    assert high.density_kg_m3 > 3 * low.density_kg_m3


def test_msis_rejects_altitude():
    with pytest.raises(VleoInputError, match="2000"):
        Atmosphere.from_msis(2000.0)
