"""Adapter: one body with the CLL wall of results/cll/equivalent_s{design}.json -> DSMC result JSON."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.dsmc import run_dsmc
from vleo.dsmc.precision import run_dsmc_to_precision
from vleo.geometry.mesh_io import read_dsmc_mesh
from vleo.io import read_json, write_json
from vleo.physics.atmosphere import Atmosphere
from vleo.runtime.adapter import rule_threads, setup
from vleo.walls import CllSurface

log = setup(snakemake, numba=True)
w, p, i = snakemake.wildcards, snakemake.params, snakemake.input
wall = read_json(i.wall)
surface = CllSurface(float(wall["alpha_n"]), float(wall["sigma_t"]), float(wall["wall_temperature_K"]))
mesh = read_dsmc_mesh(i.mesh)
atm = Atmosphere.from_table(read_json(i.atmosphere))
common = dict(seed=int(p.seed), aoa_deg=0.0, threads=rule_threads(snakemake), batches=int(p.batches),
              a_ref_m2=float(read_json(i.meta)["a_ref_m2"]))
b = p.budget
if b["target_cd_rel_stderr"] > 0:
    res, budget = run_dsmc_to_precision(mesh, atm, surface, b["target_cd_rel_stderr"], int(b["pilot_particles"]),
                                        int(b["min_particles"]), int(b["max_particles"]), **common)
else:
    res = run_dsmc(mesh, atm, surface, int(p.particles), **common)
    budget = {"fixed_particles": int(p.particles)}
out = res.to_dict()
out.update(body=w.body, mesh=str(i.mesh), particle_budget=budget, maxwell_surface=w.design)
if budget.get("pilot_particles", res.n_particles) != res.n_particles:
    out["wall_s"] += budget["pilot_wall_s"]
log.info("%s, CLL alpha_n %.4f sigma_t %.3f (Maxwell %s): Cd = %.4f +- %.4f, drag = %.5g N, %.1f s", w.body,
         surface.alpha_n, surface.sigma_t, w.design, res.cd, res.cd_stderr, res.drag_N, res.wall_s)
write_json(snakemake.output.json, out)
