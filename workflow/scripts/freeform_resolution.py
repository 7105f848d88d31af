"""Adapter: the optimum at every resolution level -> resolution / multi-start table."""

import re

from vleo.io import read_json
from vleo.study.adapter import setup
from vleo.study.freeform_study import resolution_table, result_row
from vleo.study.tables import write_table

log = setup(snakemake)
rows = []
for path in snakemake.input.runs:
    m = re.search(r"t(\d+)-s([01]\.\d\d)_p(\d+)_a(\d+)\.json$", str(path))
    tail, surface, n_polar, n_azimuth = int(m[1]), float(m[2]), int(m[3]), int(m[4])
    rows.append(result_row(read_json(path), surface, tail, (n_polar, n_azimuth)))
table = resolution_table(rows)
out = snakemake.output
write_table(
    table,
    out.csv,
    out.md,
    "Free-form optimum against the polytope's resolution (panel model, no DSMC)",
    "drag_N: the optimum's panel-model drag (the DSMC's wall kernel) at α_T = g, aligned; drag_vs_finest_pct: "
    "against the finest level of the same surface and tail; n_starts, starts_within_0.1pct, worst_start_pct: "
    "the multi-start's local optima (how many reach the best within 0.1 %, how far the worst is).",
    html_path=out.html,
)
log.info("%d rows", len(table))
