"""Adapter: aggregated tables -> angle-of-attack and lifetime-change figures."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import pandas as pd

from vleo.plots.study import plot_aoa, plot_lifetime_change
from vleo.runtime.adapter import setup

log = setup(snakemake)
plot_aoa(pd.read_csv(snakemake.input.aoa), snakemake.output.aoa, f"alpha_T = g = {snakemake.params.aoa_surface:.2f}")
plot_lifetime_change(
    pd.read_csv(snakemake.input.all_cases),
    snakemake.output.lifetime,
    "Lifetime change of every aligned case",
)
log.info("%s, %s", snakemake.output.aoa, snakemake.output.lifetime)
