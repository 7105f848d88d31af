"""Adapter: config atmosphere -> results/atmosphere.json and Tables 3, 5."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.io import write_json
from vleo.runtime.adapter import setup
from vleo.study.grid import atmosphere_from_config
from vleo.study.tables import atmosphere_table, refill_table, write_table

log = setup(snakemake)
atm = atmosphere_from_config(snakemake.params.atmosphere)
log.info("atmosphere: %s, rho = %.4g kg/m^3", atm.species, atm.density_kg_m3)
out = snakemake.output
write_table(atmosphere_table(atm), out.table3_csv, out.table3_md, "Table 3: atmosphere at 350 km (vleo vs paper)")
write_table(
    refill_table(atm),
    out.table5_csv,
    out.table5_md,
    "Table 5: refill (Mach) angles (vleo vs paper)",
    note="H: the paper's 28.6 deg follows from M_H = 1.000 g/mol; with 1.008 g/mol it is 28.48 deg.",
)
write_json(out.atmosphere, atm.as_table())
