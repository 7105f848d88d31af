"""Adapter: a user's mesh (config custom_bodies) -> checked, normalised watertight STL + JSON facts + PNG."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.geometry.user_mesh import spec_from_params, user_body
from vleo.plots.bodies import write_with_png
from vleo.runtime.adapter import setup

log = setup(snakemake)
name, out = snakemake.wildcards.name, snakemake.output
spec = spec_from_params(name, snakemake.input.mesh, snakemake.params.geometry)
mesh, info = user_body(spec)
for note in info["notes"] + info.get("warnings", []):
    log.warning("%s: %s", spec.where, note)
info = write_with_png(mesh, info, out.stl, png=out.png, title=f"user-{name} ({spec.mesh})")
log.info("%s: %d faces, V = %.6g m^3, A_ref = %.6g m^2, L = %.6g m, convex %s", out.stl, info["n_faces"],
         info["volume_m3"], info["a_ref_m2"], info["length_m"], info["convex"])
