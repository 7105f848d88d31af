"""Adapter: one appendage configuration and case -> number density and velocity maps (PNG) and VTK."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.dsmc import FieldSpec, run_dsmc
from vleo.dsmc.field import mid_plane_outline
from vleo.geometry.mesh_io import read_dsmc_mesh
from vleo.io import read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.plots.field import write_field_png
from vleo.runtime.adapter import rule_threads, setup
from vleo.walls import Surface

log = setup(snakemake, numba=True)
w, p, out = snakemake.wildcards, snakemake.params, snakemake.output
mesh = read_dsmc_mesh(snakemake.input.mesh)
res = run_dsmc(mesh, Atmosphere.from_table(read_json(snakemake.input.atmosphere)),
               Surface(float(w.alpha), float(w.g), p.wall_temperature_K), n_particles=int(p.particles),
               seed=int(p.seed), aoa_deg=float(w.aoa), threads=rule_threads(snakemake), batches=int(p.batches),
               field=FieldSpec(nx=int(p.cells[0]), ny=int(p.cells[1])))
field = res.field
outline = mid_plane_outline(mesh, 0.5 * sum(field.z_range))
title = f"app-{w.app}-c{w.cant}, alpha_T = {w.alpha}, g = {w.g}, aoa = {w.aoa} deg"
field.write_vtk(out.vtk)
write_field_png(field, out.density, "number_density", outline, title)
write_field_png(field, out.velocity, "velocity", outline, title)
log.info("app-%s-c%s: field %d x %d, Cd = %.4f +- %.4f, leaked %d, lost %d", w.app, w.cant, field.x.size,
         field.y.size, res.cd, res.cd_stderr, res.leaked_particles, res.lost_particles)
