"""Adapter: the free-form optima's meshes -> one figure, front / side / top view of each."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.geometry.mesh_io import load_mesh
from vleo.geometry.meshinfo import sidecar_path
from vleo.io import read_json
from vleo.plots.freeform import render_views
from vleo.runtime.adapter import setup

log = setup(snakemake)
meshes, notes = {}, {}
for body, stl in zip(snakemake.params.bodies, snakemake.input.stls):
    meshes[body] = load_mesh(stl)
    facts = read_json(sidecar_path(stl))
    notes[body] = f"V {facts['volume_m3'] * 1e3:.3f} dm³, A_ref {facts['a_ref_m2'] * 1e4:.1f} cm²"
render_views(meshes, snakemake.output.png, notes)
log.info("%s: %d bodies", snakemake.output.png, len(meshes))
