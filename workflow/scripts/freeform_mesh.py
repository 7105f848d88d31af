"""Adapter: free-form optimum JSON -> closed convex STL in the study frame + JSON facts + PNG rendering."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.io import read_json
from vleo.plots.bodies import write_with_png
from vleo.runtime.adapter import setup
from vleo.study.freeform_study import freeform_body_mesh

log = setup(snakemake)
p, out = snakemake.params, snakemake.output
mesh, info = freeform_body_mesh(read_json(snakemake.input.design), p.length_m, p.volume_m3)
info["design"] = str(snakemake.input.design)
title = f"free-form optimum, alpha_T = g = {info['alpha_t']:.2f}, tail {info['tail_pct']} %"
info = write_with_png(mesh, info, out.stl, png=out.png, title=title)
log.info(
    "%s: %d faces, V = %.6g m^3, L = %.6g m, A_ref = %.6g m^2, convex hull excess %.2g",
    out.stl,
    info["n_faces"],
    info["volume_m3"],
    info["length_m"],
    info["a_ref_m2"],
    info["hull_volume_excess"],
)
