"""Adapter: one free-form design (config freeform, one surface and tail constraint) -> optimum JSON."""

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
data = result.to_json()
data["workflow"] = {"cpu_s": cpu_s, "wall_s": time.perf_counter() - wall0, "config": p.spec}
write_json(snakemake.output.json, data)
m = data["metrics"]
log.info(
    "%s: drag %.6g N (%+.2f %% vs the constraint cylinder), %d faces, converged %s; starts %s; %.1f s CPU",
    snakemake.output.json,
    m["drag_N"],
    m["drag_vs_cylinder_pct"],
    m["n_faces"],
    m["converged"],
    [(r["start"], r["drag_N"]) for r in result.starts],
    cpu_s,
)
