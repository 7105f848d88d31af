"""Adapter: the reference's Maxwell DSMC drag at one surface -> the drag-equivalent CLL wall (JSON)."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.geometry.mesh_io import load_mesh
from vleo.io import read_json, write_json
from vleo.physics.atmosphere import Atmosphere
from vleo.runtime.adapter import setup
from vleo.study.cll_ranking import equivalent_wall

log = setup(snakemake)
i, p = snakemake.input, snakemake.params
atm = Atmosphere.from_table(read_json(i.atmosphere))
wall = equivalent_wall(read_json(i.dsmc), load_mesh(i.mesh), atm, float(p.sigma_t), float(p.wall_temperature_K))
log.info("Maxwell %s/%s: target %.6g N -> CLL alpha_n = %.6f at sigma_t = %.3f (panel drag %.6g N)",
         wall["maxwell_alpha_t"], wall["maxwell_g"], wall["target_drag_N"], wall["alpha_n"], wall["sigma_t"],
         wall["panel_drag_N"])
write_json(snakemake.output.json, wall)
