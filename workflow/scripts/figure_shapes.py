"""Adapter: for every surface and tail, the three 3D shapes -> side-by-side figure (all figures in one process)."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import trimesh

from vleo.plots.bodies import render_shapes
from vleo.runtime.adapter import setup

log = setup(snakemake)
labels = {"a": "(a) rotated", "b": "(b) extruded", "c": "(c) overlap"}
shapes, paths = snakemake.params.shapes, iter(snakemake.input.meshes)
for (tail, design), png in zip(snakemake.params.figures, snakemake.output.png, strict=True):
    meshes = {labels[shape]: trimesh.load(next(paths)) for shape in shapes}
    render_shapes(meshes, png, f"tail {tail} %, alpha_T = g = {design}")
    log.info("%s: %s", png, ", ".join(meshes))
