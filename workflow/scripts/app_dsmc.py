"""Adapter: one appendage case -> DSMC (all reflections, first hits only, per part), panel model; the bare
base body's drag from the study's dsmc case (input base_dsmc)."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from pathlib import Path

from vleo.geometry.mesh_io import read_dsmc_mesh
from vleo.io import read_json, write_json
from vleo.physics.atmosphere import Atmosphere
from vleo.runtime.adapter import rule_threads, setup
from vleo.study.appendage_study import run_case
from vleo.walls import Surface

log = setup(snakemake, numba=True)
w, p, inp = snakemake.wildcards, snakemake.params, snakemake.input
meta, base_meta, base_dsmc = read_json(inp.meta), read_json(inp.base_meta), read_json(inp.base_dsmc)
atm = Atmosphere.from_table(read_json(inp.atmosphere))
surface = Surface(float(w.alpha), float(w.g), p.wall_temperature_K)
row = run_case(read_dsmc_mesh(inp.mesh), meta["face_part"], meta["part_names"], atm, surface, float(w.aoa),
               int(p.particles), int(p.seeds), int(p.seed), int(p.batches), rule_threads(snakemake),
               float(meta["a_ref_m2"]), base_mesh=read_dsmc_mesh(inp.base), base_a_ref_m2=float(base_meta["a_ref_m2"]),
               variance_reduction=list(p.variance_reduction),  # docs/appendages.md, Variance reduction
               base_result=base_dsmc)
row = dict(config=w.app, cant_deg=float(w.cant), base=Path(inp.base).stem,
           alpha_t=float(w.alpha), g=float(w.g), aoa_deg=float(w.aoa), a_ref_m2=float(meta["a_ref_m2"]),
           parts=list(meta["part_names"]), variance_reduction=list(p.variance_reduction),
           part_error_source="seeds" if int(p.seeds) else "batches", base_dsmc=str(inp.base_dsmc),
           base_variance_reduction=base_dsmc.get("variance_reduction", {}).get("techniques", []), **row)
log.info("%s c%s at %s/%s aoa %s: drag %.6g +- %.2g N, panel %.6g N, MR %.3f +- %.3f %%, leaked %d, lost %d, %.1f s",
         w.app, w.cant, w.alpha, w.g, w.aoa, row["drag_dsmc_N"], row["drag_dsmc_stderr_N"], row["drag_panel_N"],
         row["multi_reflection_pct"], row["multi_reflection_stderr_pct"], row["leaked_particles"],
         row["lost_particles"], row["wall_s"])
write_json(snakemake.output.json, row)
