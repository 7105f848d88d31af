"""Adapter: one (shape, tail, surface, objective) -> optimised profile CSV + JSON + PNG, then its watertight
STL + JSON facts + PNG rendering. One process for both steps (the start-up and imports cost more than the
work); the mesh is built from the profile CSV as written, as a separate mesh step would read it."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.design.optimise import optimise_profile
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import profile_file_body
from vleo.io import read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.plots.bodies import write_with_png
from vleo.plots.profile import plot_profile
from vleo.runtime.adapter import setup
from vleo.walls import Surface

log = setup(snakemake)
w, p, out = snakemake.wildcards, snakemake.params, snakemake.output
surface = Surface(float(w.design), float(w.design), p.wall_temperature_K)
result = optimise_profile(
    w.shape,
    float(w.tail),
    surface,
    atm=Atmosphere.from_table(read_json(snakemake.input.atmosphere)),
    n_sections=p.n_sections,
    volume_m3=p.volume_m3,
    length_m=p.length_m,
    objective=p.objective,
    gas_model=p.gas_model,
    tail_angle_deg=p.tail_angle_deg,
)
meta = result.metadata
log.info(
    "shape %s tail %s surface %s objective %s: D = %.6g (reference %.6g), A_ref = %.5g m^2, converged = %s, %s",
    w.shape,
    w.tail,
    w.design,
    p.objective,
    meta["D"],
    meta["D_reference"],
    meta["a_ref_m2"],
    meta["converged"],
    meta["message"],
)
result.write(out.profile_csv)
plot_profile(result, out.profile_png)

mesh, info = profile_file_body(out.profile_csv, w.shape, MeshResolution(**p.mesh))
info["objective"] = p.objective
title = f"shape ({w.shape}), tail {w.tail} %, alpha_T = g = {w.design}, objective {p.objective}"
info = write_with_png(mesh, info, out.stl, png=out.png, title=title)
log.info(
    "%s: %d faces, V = %.6g m^3, L = %.6g m, A_ref = %.6g m^2",
    out.stl,
    info["n_faces"],
    info["volume_m3"],
    info["length_m"],
    info["a_ref_m2"],
)
