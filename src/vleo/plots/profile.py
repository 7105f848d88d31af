"""PNG of an optimised profile (mirrored about the axis) over the reference cylinder outline, with the
paper's points A (meets the reference), B (profile maximum) and C (end)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from vleo.io import atomic_path

# Fixed layout in inches (instead of tight_layout, a second layout pass per figure): the figure is 8 in wide
# and as tall as the equal-aspect axes needs, so there is no empty band whatever the profile's height.
# Left: y tick labels (up to "-0.050") and label; bottom: x ticks, x label and the legend row; top: the title,
# raised (pad) above the labels of points B and C that sit at the top of the axes.
_WIDTH_IN, _LEFT_IN, _RIGHT_IN, _BOTTOM_IN, _TOP_IN, _LEGEND_IN = 8.0, 0.88, 0.15, 0.72, 0.36, 0.04


def plot_profile(result, png_path) -> None:
    """Write the figure for a ProfileResult (or anything with x, f and metadata) to png_path."""
    x, f, meta = np.asarray(result.x), np.asarray(result.f), result.metadata
    r_ref, L = meta["reference_radius_m"], meta["length_m"]
    fig, ax = plt.subplots(figsize=(_WIDTH_IN, 3.2), dpi=150)
    ref_x = [0, 0, L, L, 0]
    ref_y = [-r_ref, r_ref, r_ref, -r_ref, -r_ref]
    ax.fill(ref_x, ref_y, color="0.85", label=f"reference cylinder, r = {r_ref * 1e3:.1f} mm")
    px = np.concatenate(([0.0], x, x[::-1], [0.0]))
    py = np.concatenate(([0.0], f, -f[::-1], [0.0]))
    ax.plot(px, py, color="tab:blue", lw=1.6, label="optimised profile")
    for key, name, dy in (("point_A", "A", 1), ("point_B", "B", 1), ("point_C", "C", 1)):
        p = meta.get(key)
        if p is None:
            continue
        ax.plot(p[0], p[1], "o", color="tab:red", ms=4)
        ax.annotate(name, (p[0], p[1]), textcoords="offset points", xytext=(3, 5 * dy), fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlabel("x / m (flow along +x)")
    ax.set_ylabel("y / m")
    ax.set_title(f"{meta.get('objective', 'paper')} objective, shape ({meta['shape']}), tail {meta['tail_pct']:g} %, alpha_T = {meta['alpha_t']:g}, "
                 f"g = {meta['g']:g}: D = {meta['D']:.4g} m ({-meta['D_reduction_pct']:+.1f} % vs reference), "
                 f"A_ref = {meta['a_ref_m2']:.3g} m^2", fontsize=8, pad=12)
    ax.grid(alpha=0.3)
    # the axes box takes the data's aspect (limits as autoscaled, no draw needed), the figure height follows
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    w = _WIDTH_IN - _LEFT_IN - _RIGHT_IN
    h = w * (y1 - y0) / (x1 - x0)
    height = _BOTTOM_IN + h + _TOP_IN
    fig.set_size_inches(_WIDTH_IN, height)
    fig.subplots_adjust(left=_LEFT_IN / _WIDTH_IN, right=1 - _RIGHT_IN / _WIDTH_IN,
                        bottom=_BOTTOM_IN / height, top=1 - _TOP_IN / height)
    ax.legend(fontsize=7, loc="lower center", bbox_to_anchor=((_LEFT_IN + w / 2) / _WIDTH_IN, _LEGEND_IN / height),
              bbox_transform=fig.transFigure, ncol=2, frameon=False)
    with atomic_path(png_path) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
