"""Adapter: one DSMC result + mesh facts -> ballistic coefficient and lifetime (one all_cases row)."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.runtime.adapter import setup
from vleo.study.case_rows import write_case_record

log = setup(snakemake)
p = snakemake.params
i, w = snakemake.input, snakemake.wildcards
record = write_case_record(i.dsmc, i.meta, snakemake.output.json, w.body, p.mass_kg, p.altitude_km, label=p.label)
log.info("%s: beta = %.3f kg/m^2, t_L = %.3f d", record["case"], record["beta_kg_m2"], record["lifetime_d"])
