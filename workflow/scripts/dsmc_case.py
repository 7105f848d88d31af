"""Adapter: one body at one (alpha_T, g, aoa) -> DSMC result JSON + F_d/A along the body."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.dsmc import run_dsmc
from vleo.dsmc.precision import run_dsmc_to_precision
from vleo.geometry.mesh_io import read_dsmc_mesh
from vleo.io import read_json, write_json
from vleo.physics.atmosphere import Atmosphere
from vleo.runtime.adapter import rule_threads, setup
from vleo.walls import Surface

log = setup(snakemake, numba=True)
w, p = snakemake.wildcards, snakemake.params
mesh_meta = read_json(snakemake.input.meta)
surface = Surface(float(w.alpha), float(w.g), p.wall_temperature_K)
mesh = read_dsmc_mesh(snakemake.input.mesh)
atm = Atmosphere.from_table(read_json(snakemake.input.atmosphere))
common = dict(  # A_ref of the aligned body, also at angle of attack
    seed=int(p.seed),
    aoa_deg=float(w.aoa),
    threads=rule_threads(snakemake),
    batches=int(p.batches),
    a_ref_m2=float(mesh_meta["a_ref_m2"]),
    moment_point=mesh_meta.get("moment_point_m"),  # a user body's cg (custom_bodies); else the volume centroid
    variance_reduction=list(p.variance_reduction),  # docs/dsmc.md, Variance reduction
)
b = p.budget
if b["target_cd_rel_stderr"] > 0:
    res, budget = run_dsmc_to_precision(
        mesh,
        atm,
        surface,
        b["target_cd_rel_stderr"],
        int(b["pilot_particles"]),
        int(b["min_particles"]),
        int(b["max_particles"]),
        **common,
    )
else:
    res = run_dsmc(mesh, atm, surface, int(p.particles), **common)
    budget = {"fixed_particles": int(p.particles)}
out = res.to_dict()
out.update(body=w.body, mesh=str(snakemake.input.mesh), particle_budget=budget)
if budget.get("pilot_particles", res.n_particles) != res.n_particles:
    out["wall_s"] += budget["pilot_wall_s"]  # the case's cost includes its pilot run
log.info(
    "%s at %s/%s aoa %s: Cd = %.4f +- %.4f, drag = %.5g N, Kn = %.3g, %.1f s",
    w.body,
    w.alpha,
    w.g,
    w.aoa,
    res.cd,
    res.cd_stderr,
    res.drag_N,
    res.knudsen,
    res.wall_s,
)
res.profile.write(snakemake.output.fdx)
write_json(snakemake.output.json, out)
