"""Adapter: the aligned bodies' meshes -> their exact panel models' state for the decay study (one npz)."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import time

from vleo.runtime.adapter import setup
from vleo.study.decay_lifetimes import write_panels

log = setup(snakemake)
t0 = time.perf_counter()
n = write_panels(snakemake.params.cases, snakemake.input.meshes, snakemake.output[0],
                 snakemake.params.wall_temperature_K)
log.info("%d panel models -> %s in %.1f s", n, snakemake.output[0], time.perf_counter() - t0)
