"""The figure of a `vleo aero` attitude database (vleo.aero.database): C_D and C_pitch against attitude."""

from __future__ import annotations

import numpy as np

from vleo.io import atomic_path


def plot_database(df, png_path, title):
    """C_D and C_pitch over the database's longer angle axis, one line per value of the other (at most 7)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    aoa, beta = np.unique(df["aoa_deg"]), np.unique(df["sideslip_deg"])
    x_name, line_name = ("aoa_deg", "sideslip_deg") if len(aoa) >= len(beta) else ("sideslip_deg", "aoa_deg")
    lines = np.unique(df[line_name])
    if len(lines) > 7:
        lines = lines[np.linspace(0, len(lines) - 1, 7).round().astype(int)]
    # fixed margins: matplotlib's constrained layout costs ~0.2 s per figure (40 % of a database's CPU), and the
    # study's panel-model step draws 78 of these
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    fig.subplots_adjust(left=0.07, right=0.985, bottom=0.13, top=0.88, wspace=0.25)
    for v in lines:
        d = df[df[line_name] == v].sort_values(x_name)
        label = f"{'sideslip' if line_name == 'sideslip_deg' else 'aoa'} {v:g} deg"
        axes[0].plot(d[x_name], d["cd"], marker=".", label=label)
        axes[1].plot(d[x_name], d["c_pitch"], marker=".", label=label)
    for ax, y in zip(axes, ("$C_D$", "$C_{pitch}$ ($M_z$ / q A_ref L_ref)")):
        ax.set_xlabel("angle of attack / deg" if x_name == "aoa_deg" else "sideslip / deg")
        ax.set_ylabel(y)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(title)
    with atomic_path(png_path) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)
