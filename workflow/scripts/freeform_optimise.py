"""Adapter: one free-form design (config freeform, one surface and tail constraint) -> optimum JSON."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.runtime.adapter import setup
from vleo.study.freeform_study import optimise_to_json

log = setup(snakemake)
p = snakemake.params
optimise_to_json(p.spec, snakemake.input.atmosphere, p.surface, p.wall_temperature_K, snakemake.output.json, log)
