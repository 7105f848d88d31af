"""Adapter: optimised profiles of one surface -> figure."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import numpy as np

from vleo.io import read_json
from vleo.plots.study import plot_profiles
from vleo.runtime.adapter import setup

log = setup(snakemake)
profiles = []
for (shape, tail), path in zip(snakemake.params.profiles, snakemake.input.profiles, strict=True):
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    profiles.append((shape, int(tail), data[:, 0], data[:, 1]))
ref = read_json(snakemake.input.reference)
radius = float(np.sqrt(ref["a_ref_m2"] / np.pi))
plot_profiles(
    profiles,
    radius,
    snakemake.params.length_m,
    snakemake.output.png,
    f"optimised profiles, alpha_T = g = {snakemake.wildcards.design}",
)
log.info("%s: %d profiles", snakemake.output.png, len(profiles))
