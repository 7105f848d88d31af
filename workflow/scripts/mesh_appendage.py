"""Adapter: one appendage configuration at one cant on its base body -> STL + JSON (part labels) + PNG."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.geometry.mesh_io import load_mesh
from vleo.io import read_json
from vleo.plots.bodies import write_with_png
from vleo.runtime.adapter import setup
from vleo.study.appendage_study import build_mesh

log = setup(snakemake)
w, p, out = snakemake.wildcards, snakemake.params, snakemake.output
base = load_mesh(snakemake.input.stl)
mesh, info = build_mesh(base, read_json(snakemake.input.json), dict(p.spec), float(w.cant))
info = write_with_png(mesh, info, out.stl, png=out.png, title=f"{w.app}, cant {w.cant} deg")
log.info("%s: %d faces, parts %s, A_ref = %.6g m^2, V = %.6g m^3", out.stl, info["n_faces"],
         ", ".join(info["part_names"]), info["a_ref_m2"], info["volume_m3"])
