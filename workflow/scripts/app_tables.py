"""Adapter: appendage case records -> appendages table, least-drag cant per surface, static margin vs drag cost."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.geometry.mesh_io import load_mesh
from vleo.io import read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.runtime.adapter import setup
from vleo.study import appendage_study as app
from vleo.study.tables import to_markdown, write_table

log = setup(snakemake)
p, out = snakemake.params, snakemake.output
df = app.cases_table([read_json(f) for f in snakemake.input.cases])
least = app.least_drag(df)
meshes = {(name, float(cant)): load_mesh(path) for (name, cant), path in zip(p.mesh_keys, snakemake.input.stls,
                                                                             strict=True)}
margin = app.margin_table(df, meshes, Atmosphere.from_table(read_json(snakemake.input.atmosphere)),
                          p.wall_temperature_K, p.margin_aoa_deg, p.length_m)
write_table(df, out.csv)
write_table(least, out.least)
write_table(margin, out.margin)
show = df[["config", "cant_deg", "alpha_t", "g", "aoa_deg", "drag_dsmc_N", "drag_dsmc_stderr_N", "drag_panel_N",
           "multi_reflection_pct", "multi_reflection_stderr_pct", "panel_diff_pct", "panel_diff_stderr_pct",
           "first_hit_vs_panel_pct", "drag_body_N", "drag_wing_N", "drag_fin_N", "drag_boom_N"]]
text = (
    "# Appendages: DSMC, first-hit split and panel model\n\n"
    "drag_dsmc ± one standard error (batches of one run); multi_reflection_pct: (drag − drag with each "
    "molecule's first hit only) / drag, from paired DSMC runs (same particles); panel_diff_pct: (drag − panel "
    "model) / drag, the panel model (vleo.aero, PICLas wall, straight-line shading, no re-hits) as the no-re-hit "
    "reference; first_hit_vs_panel_pct: DSMC first hits only / panel − 1 (the panel model's shading error). "
    "Per-kind drag ± the standard error of the full run's batch groups (or of appendages.seeds runs). Full columns: appendages.csv.\n\n"
    + to_markdown(show)
    + "\n## Least-drag cant per surface and attitude (DSMC; panel model's choice beside it)\n\n"
    + to_markdown(least)
    + f"\n## Static margin (panel model, χ = {p.margin_aoa_deg:g}°, CG at the volume centroid) vs drag cost "
    "(DSMC at χ = 0, against the bare base body)\n\n"
    + to_markdown(margin)
)
from vleo.io import atomic_path  # noqa: E402

with atomic_path(out.md) as tmp:
    tmp.write_text(text)
log.info("%d appendage cases; leaked %d, lost %d; largest MR share %.3f %%", len(df), df.leaked_particles.sum(),
         df.lost_particles.sum(), df.multi_reflection_pct.abs().max())
for r in least.itertuples(index=False):
    log.info("%s at %.2f/%.2f aoa %g: least drag at cant %g", r.config, r.alpha_t, r.g, r.aoa_deg,
             r.least_drag_cant_deg)
