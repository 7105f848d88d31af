"""Adapter: the reference cylinder -> watertight STL + JSON facts + PNG rendering."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body
from vleo.plots.bodies import write_with_png
from vleo.runtime.adapter import setup

log = setup(snakemake)
p, out = snakemake.params, snakemake.output
mesh, info = reference_body(p.length_m, p.volume_m3, p.reference_radius, MeshResolution(**p.mesh))
info = write_with_png(mesh, info, out.stl, png=out.png, title="reference cylinder")
log.info("%s: %d faces, radius %.6g m, A_ref = %.6g m^2", out.stl, info["n_faces"], info["radius_m"], info["a_ref_m2"])
