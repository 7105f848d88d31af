"""Physical constants, SI units (CODATA 2018 exact values where defined)."""

K_B = 1.380649e-23  # Boltzmann constant, J/K
N_A = 6.02214076e23  # Avogadro constant, 1/mol
R_GAS = K_B * N_A  # universal gas constant, J/(mol K)
AMU = 1.66053906660e-27  # atomic mass unit, kg
MU_EARTH = 3.986004418e14  # standard gravitational parameter of the Earth, m^3/s^2
R_EARTH = 6378.137e3  # equatorial radius of the Earth (WGS-84), m

# Moderate solar activity preset (ISO 14222): F10.7 = F10.7a = 140 sfu, Ap = 15.
MODERATE_ACTIVITY = {"f107": 140.0, "f107a": 140.0, "ap": 15.0}
