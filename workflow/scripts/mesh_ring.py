"""Adapter: ring (1), (2) or (3) in the study's atmosphere -> watertight STL + JSON facts + PNG rendering."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import ring_body
from vleo.io import read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.plots.bodies import write_with_png
from vleo.runtime.adapter import setup

log = setup(snakemake)
p, out = snakemake.params, snakemake.output
ring = int(snakemake.wildcards.ring)
atm = Atmosphere.from_table(read_json(snakemake.input.atmosphere))
mesh, info, design = ring_body(ring, p.length_m, p.volume_m3, MeshResolution(**p.mesh), atm=atm)
info = write_with_png(mesh, info, out.stl, png=out.png, title=f"ring ({ring})", design=design)
log.info("%s: %d faces, %s", out.stl, info["n_faces"], info["ring_params"])
