"""Adapter: Maxwell and CLL DSMC results of the CLL section's designs -> results/tables/cll_ranking.{csv,md,json}."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.io import atomic_path, read_json, write_json
from vleo.runtime.adapter import setup
from vleo.study.cll_ranking import ranking_markdown, ranking_table

log = setup(snakemake)
i, p = snakemake.input, snakemake.params
walls = dict(zip(p.surfaces, (read_json(f) for f in i.walls)))
cases = [{"surface": s, "body": body, "maxwell": read_json(m), "cll": read_json(c), "wall": walls[s]}
         for (s, body), m, c in zip(p.cases, i.maxwell, i.cll)]
table, summaries = ranking_table(cases, float(p.mass_kg), float(p.altitude_km))
with atomic_path(snakemake.output.csv) as tmp:
    table.to_csv(tmp, index=False, float_format="%.10g")
with atomic_path(snakemake.output.md) as tmp:
    tmp.write_text(ranking_markdown(table, summaries) + "\n")
write_json(snakemake.output.summary, {"surfaces": summaries})
for s in summaries:
    log.info("surface %s: CLL alpha_n %.4f sigma_t %.2f, ranking %s", s["surface"], s["alpha_n"], s["sigma_t"],
             "changed" if s["ranking_changed"] else "unchanged")
