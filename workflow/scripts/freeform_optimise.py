"""Adapter: one free-form design (config freeform, one surface and tail constraint) -> optimum JSON."""

import json
import resource
import time

from vleo.design.freeform import FreeformSpec, optimise_freeform
from vleo.io import read_json, write_json
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.surface import Surface
from vleo.study.adapter import setup

log = setup(snakemake, numba=True)
p = snakemake.params
spec = FreeformSpec.from_config(p.spec)
surface = Surface(float(p.surface), float(p.surface), p.wall_temperature_K)
atm = Atmosphere.from_table(read_json(snakemake.input.atmosphere))
cpu0, wall0 = resource.getrusage(resource.RUSAGE_SELF).ru_utime, time.perf_counter()
result = optimise_freeform(spec, atm, surface)
cpu_s = resource.getrusage(resource.RUSAGE_SELF).ru_utime - cpu0
text = result.to_json()
data = json.loads(text) if isinstance(text, str) else dict(text)
data.setdefault("workflow", {}).update(
    alpha_t=float(p.surface), g=float(p.surface), cpu_s=cpu_s, wall_s=time.perf_counter() - wall0, spec=p.spec
)
write_json(snakemake.output.json, data)
log.info("%s: spec %s, %.1f s CPU", snakemake.output.json, p.spec, cpu_s)
