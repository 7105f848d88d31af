"""Adapter: all_cases.csv + the user bodies' mesh facts -> user_bodies.csv|md and user_bodies.png."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from pathlib import Path

import pandas as pd

from vleo.io import read_json
from vleo.plots.user_bodies import plot_user_bodies
from vleo.runtime.adapter import setup
from vleo.study.tables import write_table
from vleo.study.user_bodies_table import user_bodies_table

log = setup(snakemake)
df = pd.read_csv(snakemake.input.all_cases, keep_default_na=True)
metas = {Path(p).stem: read_json(p) for p in snakemake.input.meta}
table = user_bodies_table(df, metas)
out = snakemake.output
note = ("User bodies (config custom_bodies) beside the reference and the longest-lived optimised design at the "
        "same surface; ± one standard error from independent batches.")
write_table(table, out.csv, out.md, "User bodies", note)
plot_user_bodies(table, df, out.png)
log.info("%d user-body cases of %d bodies", len(table), table["body_id"].nunique())
