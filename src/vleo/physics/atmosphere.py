"""Free-stream atmosphere: the paper's 350 km table (Table 3) and NRLMSISE-00 through pymsis."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vleo import paper
from vleo.errors import VleoInputError
from vleo.physics.constants import AMU, K_B, MODERATE_ACTIVITY, MU_EARTH, N_A, R_EARTH, R_GAS  # noqa: F401 - re-exported

# Atomic masses in u (IUPAC standard atomic weights); keys are the species names used throughout.
SPECIES_MASS_U = {
    "O": 15.999,
    "N2": 28.014,
    "He": 4.0026,
    "N": 14.007,
    "O2": 31.998,
    "H": 1.008,
    "Ar": 39.948,
}
SPECIES_MASS_KG = {k: v * AMU for k, v in SPECIES_MASS_U.items()}



def circular_velocity(altitude_m: float) -> float:
    """Inertial speed of a circular orbit, m/s (the paper's v_rel: no winds, no co-rotation)."""
    return float(np.sqrt(MU_EARTH / (R_EARTH + altitude_m)))


@dataclass(frozen=True)
class Atmosphere:
    """A drifting Maxwellian gas mixture seen from the spacecraft (SI units)."""

    temperature_K: float
    velocity_m_s: float
    number_density_m3: dict[str, float] = field(default_factory=dict)
    altitude_km: float | None = None

    def __post_init__(self):
        if not np.isfinite(self.temperature_K) or self.temperature_K <= 0:
            raise VleoInputError(f"atmosphere temperature must be > 0 K, got {self.temperature_K!r}")
        if not np.isfinite(self.velocity_m_s) or self.velocity_m_s <= 0:
            raise VleoInputError(f"relative velocity must be > 0 m/s, got {self.velocity_m_s!r}")
        if not self.number_density_m3:
            raise VleoInputError("atmosphere needs at least one species")
        for name, n in self.number_density_m3.items():
            if name not in SPECIES_MASS_KG:
                raise VleoInputError(f"unknown species {name!r}; known: {', '.join(SPECIES_MASS_KG)}")
            if not np.isfinite(n) or n < 0:
                raise VleoInputError(f"number density of {name} must be >= 0 1/m^3, got {n!r}")
        if sum(self.number_density_m3.values()) <= 0:
            raise VleoInputError("total number density must be > 0")

    # --- constructors -------------------------------------------------------------------------
    @classmethod
    def paper_350km(cls) -> Atmosphere:
        return cls.from_table(paper.TABLE3_ATMOSPHERE)

    @classmethod
    def from_table(cls, table: dict) -> Atmosphere:
        """From a mapping like paper.TABLE3_ATMOSPHERE or the `atmosphere` block of config.yaml."""
        return cls(
            temperature_K=float(table["temperature_K"]),
            velocity_m_s=float(table["velocity_m_s"]),
            number_density_m3={k: float(v) for k, v in table["number_density_m3"].items()},
            altitude_km=table.get("altitude_km"),
        )

    @classmethod
    def from_msis(cls, altitude_km: float, date: str = "2020-06-21T12:00", latitude_deg: float = 0.0,
                  longitude_deg: float = 0.0, f107: float = 140.0, f107a: float = 140.0,
                  ap: float = 15.0, velocity_m_s: float | None = None) -> Atmosphere:
        """NRLMSISE-00 (pymsis version=0) at explicit solar and geomagnetic indices."""
        import pymsis

        if not 0 < altitude_km <= 1000:
            raise VleoInputError(f"MSIS altitude must be in (0, 1000] km, got {altitude_km!r}")
        out = pymsis.calculate(np.datetime64(date), longitude_deg, latitude_deg, altitude_km,
                               f107s=f107, f107as=f107a, aps=[[ap] * 7], version=0)
        out = np.asarray(out).reshape(-1)
        var = pymsis.Variable
        pick = {"O": var.O, "N2": var.N2, "He": var.HE, "N": var.N, "O2": var.O2, "H": var.H, "Ar": var.AR}
        n = {k: float(np.nan_to_num(out[v])) for k, v in pick.items()}
        if velocity_m_s is None:
            velocity_m_s = circular_velocity(altitude_km * 1e3)
        return cls(float(out[var.TEMPERATURE]), float(velocity_m_s), n, altitude_km)

    def subset(self, species) -> Atmosphere:
        """Keep only the listed species, at their densities (the `--species` option)."""
        species = list(species)
        missing = [s for s in species if s not in self.number_density_m3]
        if missing:
            raise VleoInputError(f"species {missing} not in the atmosphere ({', '.join(self.species)})")
        return Atmosphere(self.temperature_K, self.velocity_m_s,
                          {s: self.number_density_m3[s] for s in species}, self.altitude_km)

    # --- derived quantities -------------------------------------------------------------------
    @property
    def species(self) -> tuple[str, ...]:
        return tuple(self.number_density_m3)

    @property
    def masses_kg(self) -> np.ndarray:
        return np.array([SPECIES_MASS_KG[s] for s in self.species])

    @property
    def number_densities(self) -> np.ndarray:
        return np.array([self.number_density_m3[s] for s in self.species])

    @property
    def partial_densities(self) -> np.ndarray:
        return self.masses_kg * self.number_densities

    @property
    def density_kg_m3(self) -> float:
        return float(self.partial_densities.sum())

    @property
    def mass_fractions(self) -> np.ndarray:
        return self.partial_densities / self.density_kg_m3

    @property
    def mean_molar_mass_kg_mol(self) -> float:
        return self.density_kg_m3 / self.number_densities.sum() * N_A

    @property
    def thermal_speeds(self) -> np.ndarray:
        """Most probable speed v_a = sqrt(2kT/m) per species, m/s."""
        return thermal_speed(self.temperature_K, self.masses_kg)

    @property
    def speed_ratios(self) -> np.ndarray:
        return self.velocity_m_s / self.thermal_speeds

    @property
    def mixture_speed_ratio(self) -> float:
        """s of a single gas of the mean molar mass (the paper's M = 0.0174 kg/mol reading)."""
        return self.velocity_m_s / float(np.sqrt(2 * R_GAS * self.temperature_K / self.mean_molar_mass_kg_mol))

    @property
    def dynamic_pressure_Pa(self) -> float:
        return 0.5 * self.density_kg_m3 * self.velocity_m_s**2

    def mean_free_path_m(self, diameter_m: float = 3.5e-10) -> float:
        """Hard-sphere mean free path of the free stream (for the Knudsen number)."""
        n = self.number_densities.sum()
        return float(1.0 / (np.sqrt(2.0) * np.pi * diameter_m**2 * n))

    def as_table(self) -> dict:
        return {
            "altitude_km": self.altitude_km,
            "temperature_K": self.temperature_K,
            "velocity_m_s": self.velocity_m_s,
            "number_density_m3": dict(self.number_density_m3),
        }


def thermal_speed(temperature_K, mass_kg):
    """v_a = sqrt(2 k T / m), the most probable molecular speed (paper Eq. for v_a)."""
    return np.sqrt(2.0 * K_B * temperature_K / np.asarray(mass_kg, dtype=float))


def refill_angle_deg(temperature_K, molar_mass_kg_mol, velocity_m_s):
    """phi_Refill = arctan(sqrt(2RT/M) / v_rel)  # paper Eq. (refill angle, Table 5)"""
    v_a = np.sqrt(2.0 * R_GAS * temperature_K / np.asarray(molar_mass_kg_mol, dtype=float))
    return np.degrees(np.arctan(v_a / velocity_m_s))


def refill_angles(atm: Atmosphere) -> dict[str, float]:
    """Refill (Mach) angle per species of an atmosphere, degrees."""
    molar = atm.masses_kg * N_A
    return dict(zip(atm.species, map(float, refill_angle_deg(atm.temperature_K, molar, atm.velocity_m_s))))
