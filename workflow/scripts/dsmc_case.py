"""Adapter: one body at one (alpha_T, g, aoa) -> DSMC result JSON + F_d/A along the body."""
from vleo.atmosphere import Atmosphere
from vleo.dsmc import load_mesh, run_dsmc
from vleo.io import read_json, write_json
from vleo.snakemake_support import setup
from vleo.surface import Surface

log = setup(snakemake)
w, p = snakemake.wildcards, snakemake.params
mesh_meta = read_json(snakemake.input.meta)
surface = Surface(float(w.alpha), float(w.g), p.wall_temperature_K)
res = run_dsmc(load_mesh(snakemake.input.mesh), Atmosphere.from_table(read_json(snakemake.input.atmosphere)), surface,
               n_particles=int(p.particles), seed=int(p.seed), aoa_deg=float(w.aoa),
               a_ref_m2=float(mesh_meta["a_ref_m2"]),  # A_ref of the aligned body, also at angle of attack
               threads=snakemake.threads, batches=int(p.batches), progress=False)
out = res.to_dict()
out.update(body=w.body, mesh=str(snakemake.input.mesh))
log.info("%s at %s/%s aoa %s: Cd = %.4f +- %.4f, drag = %.5g N, Kn = %.3g, %.1f s",
         w.body, w.alpha, w.g, w.aoa, res.cd, res.cd_stderr, res.drag_N, res.knudsen, res.wall_s)
res.profile.write(snakemake.output.fdx)
write_json(snakemake.output.json, out)
