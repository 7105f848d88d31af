"""Adapter: appendages table -> drag vs cant per surface, drag per part, shape renders."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import matplotlib.pyplot as plt
import pandas as pd
import trimesh

from vleo.io import atomic_path
from vleo.plots.bodies import render_shapes
from vleo.runtime.adapter import setup
from vleo.study.appendage_study import KINDS

log = setup(snakemake)
p, out = snakemake.params, snakemake.output
df = pd.read_csv(snakemake.input.csv)
aligned = df[df["aoa_deg"] == df["aoa_deg"].min()]


def save(fig, path):
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=150, format="png", bbox_inches="tight")
    plt.close(fig)


# drag vs cant, one panel per configuration, one line per surface: DSMC with error bars, panel model dashed
fig, axes = plt.subplots(1, len(p.fly), figsize=(5.0 * len(p.fly), 3.8), squeeze=False)
for ax, name in zip(axes[0], p.fly, strict=False):
    sub = aligned[aligned["config"] == name]
    for k, (s, grp) in enumerate(sub.groupby("alpha_t")):
        grp = grp.sort_values("cant_deg")
        c = f"C{k}"
        ax.errorbar(grp["cant_deg"], 1e6 * grp["drag_dsmc_N"], yerr=1e6 * grp["drag_dsmc_stderr_N"], color=c,
                    marker="o", capsize=3, label=f"DSMC, α_T = g = {s:.2f}")
        ax.plot(grp["cant_deg"], 1e6 * grp["drag_panel_N"], color=c, ls="--", marker="x",
                label=f"panel (first hits), {s:.2f}")
    ax.set_xlabel("cant / deg")
    ax.set_ylabel("drag / µN")
    ax.set_title(f"{name}, χ = {aligned['aoa_deg'].min():g}°", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6)
save(fig, out.drag)

# drag per kind of part (stacked, DSMC per-part mean with error bars), one bar per configuration/cant/surface
labels = [f"{r.config}\nc{r.cant_deg:g} s{r.alpha_t:.2f}" for r in aligned.itertuples(index=False)]
fig, ax = plt.subplots(figsize=(max(5.0, 0.9 * len(labels)), 3.8))
bottom = [0.0] * len(aligned)
for k, kind in enumerate(KINDS):
    vals = 1e6 * aligned[f"drag_{kind}_N"].to_numpy()
    if not vals.any():
        continue
    ax.bar(labels, vals, bottom=bottom, yerr=1e6 * aligned[f"drag_{kind}_stderr_N"].to_numpy(), capsize=2,
           color=f"C{k}", label=kind)
    bottom = [b + v for b, v in zip(bottom, vals, strict=True)]
ax.set_ylabel("F_d per part / µN")
ax.tick_params(axis="x", labelsize=6)
ax.legend(fontsize=7)
ax.grid(axis="y", alpha=0.3)
save(fig, out.parts)

keyed = list(zip(p.mesh_keys, snakemake.input.stls, strict=True))
for name, png in zip(p.fly, out.shapes, strict=True):
    render_shapes({f"cant {c}°": trimesh.load(path) for (n, c), path in keyed if n == name}, png, name)
log.info("figures: %s, %s, %d shape renders", out.drag, out.parts, len(out.shapes))
