"""The paper's printed results: REFERENCE COLUMNS ONLY for comparison tables, never used as results.

Hild et al., Acta Astronautica, Tables 6-9 and the angle-of-attack paragraph.
Columns: a_ref_m2, cd, beta_kg_m2, lifetime_d (Table 6 only), dlifetime_pct, dlifetime_d.
"""

TABLE6_REFERENCE = {  # alpha_T = g -> values
    0.95: dict(a_ref_m2=7.9e-3, cd=3.81, beta_kg_m2=133.7, lifetime_d=167.1, dlifetime_pct=0.0, drag_N=8.11e-6),
    0.80: dict(a_ref_m2=7.9e-3, cd=4.01, beta_kg_m2=125.2, lifetime_d=156.5, dlifetime_pct=-6.3),
    0.65: dict(a_ref_m2=7.9e-3, cd=4.18, beta_kg_m2=121.8, lifetime_d=152.2, dlifetime_pct=-8.9),
}

TABLE7_BEST_NO_TAIL = {
    0.95: dict(shape="a", a_ref_m2=1.05e-2, cd=2.61, beta_kg_m2=145.6, dlifetime_pct=8.9, dlifetime_d=14.9),
    0.80: dict(shape="a", a_ref_m2=1.12e-2, cd=2.20, beta_kg_m2=161.9, dlifetime_pct=21.1, dlifetime_d=35.2),
    0.65: dict(shape="c", a_ref_m2=1.09e-2, cd=1.91, beta_kg_m2=191.0, dlifetime_pct=42.9, dlifetime_d=71.7),
}

TABLE8_BEST_TAIL25 = {
    0.95: dict(shape="a", a_ref_m2=1.10e-2, cd=2.40, beta_kg_m2=151.0, dlifetime_pct=13.0, dlifetime_d=21.7),
    0.80: dict(shape="a", a_ref_m2=1.21e-2, cd=1.99, beta_kg_m2=166.0, dlifetime_pct=24.2, dlifetime_d=40.5),
    0.65: dict(shape="c", a_ref_m2=1.06e-2, cd=1.93, beta_kg_m2=195.5, dlifetime_pct=46.3, dlifetime_d=77.3),
}

TABLE9_RING2 = {
    0.95: dict(a_ref_m2=1.13e-2, cd=3.86, beta_kg_m2=91.6, dlifetime_pct=-31.5, dlifetime_d=-52.6),
    0.80: dict(a_ref_m2=1.13e-2, cd=3.57, beta_kg_m2=99.0, dlifetime_pct=-26.0, dlifetime_d=-43.4),
    0.65: dict(a_ref_m2=1.13e-2, cd=3.17, beta_kg_m2=111.4, dlifetime_pct=-16.6, dlifetime_d=-27.8),
    0.20: dict(a_ref_m2=1.13e-2, cd=1.27, beta_kg_m2=279.5, dlifetime_pct=109.1, dlifetime_d=182.2),
    0.00: dict(a_ref_m2=1.13e-2, cd=0.08, beta_kg_m2=4553.4, dlifetime_pct=3306.3, dlifetime_d=5524.8),
}

# Angle of attack at alpha_T = g = 0.95: largest lifetime loss over chi = 1..4 deg against the body's own chi = 0.
AOA_MAX_LOSS_PCT = {"reference": 5.1, "opt-a-t25": 3.5}

# Ring geometries at alpha_T, g >= 0.65 lose "up to 33.4 %" lifetime against the reference.
RINGS_MAX_LOSS_PCT = 33.4
