"""Adapter: F_d/A along x of the reference and shape (a) with every tail -> figure."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import pandas as pd

from vleo.plots.study import plot_fd_over_x
from vleo.runtime.adapter import setup

log = setup(snakemake)
curves = [("reference", pd.read_csv(snakemake.input.reference))]
for tail, path in zip(snakemake.params.tails, snakemake.input.bodies, strict=True):
    curves.append((f"shape (a), tail {tail} %", pd.read_csv(path)))
plot_fd_over_x(curves, snakemake.output.png, f"alpha_T = g = {snakemake.wildcards.design}")
log.info("%s: %d curves", snakemake.output.png, len(curves))
