"""Adapter: results/benchmarks/**/*.tsv -> runtimes.csv/.html (wall and CPU time per step)."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.runtime.adapter import setup
from vleo.study.tables import runtime_table, write_table

log = setup(snakemake)
table = runtime_table(snakemake.params.benchmarks)
write_table(
    table,
    snakemake.output.csv,
    title="Runtimes of the steps (Snakemake benchmark files)",
    note="Per step: jobs, wall time (total, median, longest), CPU time and the largest resident memory, as "
    "measured by each job's benchmark; 'all steps' sums every job. Read from " + snakemake.params.benchmarks + ".",
    html_path=snakemake.output.html,
)
log.info("%d steps", len(table) - 1)
