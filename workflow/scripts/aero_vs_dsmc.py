"""Adapter: every DSMC result + its mesh -> panel model (piclas, appendix_b) vs DSMC drag (CSV + Markdown)."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.io import read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.runtime.adapter import setup
from vleo.study.aero_vs_dsmc import aero_vs_dsmc_table, agreement_summary
from vleo.study.tables import write_table

log = setup(snakemake)
p = snakemake.params
inp = snakemake.input
cases = [(case_id, body, stl, float(read_json(meta)["a_ref_m2"]), read_json(res))
         for case_id, body, stl, meta, res in zip(p.case_ids, p.bodies, inp.meshes, inp.metas, inp.dsmc)]
table = aero_vs_dsmc_table(cases, Atmosphere.from_table(read_json(inp.atmosphere)), p.wall_temperature_K)
summary = agreement_summary(table)
write_table(
    table,
    snakemake.output.csv,
    snakemake.output.md,
    "Exact panel model (vleo aero, the DSMC's own wall kernel) vs DSMC, every case",
    "diff_sigma = (panel − DSMC) / DSMC standard error; diff_pct and appendix_b_diff_pct = 100 (model − DSMC) / "
    "DSMC; same free stream (results/atmosphere.json), same triangles, same A_ref. " + summary,
)
log.info("%d cases. %s", len(table), summary)
