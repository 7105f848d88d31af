"""Adapter: all_cases.csv -> designs of other objectives beside the paper-objective ones (CSV + Markdown)."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import pandas as pd

from vleo.runtime.adapter import setup
from vleo.study.aggregate import better_designs_table
from vleo.study.tables import write_table

log = setup(snakemake)
table = better_designs_table(pd.read_csv(snakemake.input.all_cases))
write_table(
    table,
    snakemake.output.csv,
    snakemake.output.md,
    "Designs of other objectives ('body': the 3D Sentman drag; 'piclas': the 3D drag under the DSMC's exact wall kernel) vs the paper's D, in DSMC",
    "Δt_L against the reference at α_T = g = 0.95; ± one standard error; gain_pp = other-objective minus "
    "paper-objective lifetime change (percentage points), with its standard error gain_stderr_pp.",
    html_path=snakemake.output.html,
)
log.info("%d designs of other objectives", len(table))
