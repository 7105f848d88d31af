"""Figures of issue 40 (docs/uncertainty.md): sampled lifetime distributions per design and the Sobol indices
(matplotlib, Agg canvas; no global pyplot state)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _finish(fig, ax, path, title):
    """Title, layout and, when `path` is given, the PNG written atomically; the figure back."""
    from vleo.io import atomic_path

    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    if path is not None:
        with atomic_path(Path(path)) as tmp:
            fig.savefig(tmp, format="png")
    return fig


def plot_lifetime_distributions(curves: dict, horizon_d: float, path=None, title: str | None = None):
    """Box plots (P5-P95 whiskers, quartile boxes, median) of {label: (lifetimes d, censored)} on a log axis;
    censored samples sit at the horizon (dashed line) and their share is printed beside each box."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    labels = list(curves)
    fig = Figure(figsize=(7.5, 0.9 + 0.32 * max(len(labels), 1)), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    data = [np.asarray(curves[k][0], float) for k in labels]
    if data:
        ax.boxplot(data, orientation="horizontal", whis=(5, 95), showfliers=False, tick_labels=labels)
        for i, k in enumerate(labels, start=1):
            c = float(np.mean(curves[k][1]))
            if c > 0:
                ax.annotate(f"{c:.0%} censored", (horizon_d, i), xytext=(4, 0), textcoords="offset points",
                            va="center", fontsize=7)
    ax.axvline(horizon_d, ls="--", lw=0.8, color="0.4")
    ax.set_xscale("log")
    ax.set_xlabel("lifetime (days); whiskers P5-P95, dashed: horizon")
    ax.tick_params(axis="y", labelsize=7)
    ax.grid(True, axis="x", alpha=0.3)
    return _finish(fig, ax, path, title)


def plot_sobol(sens, path=None, title: str | None = None):
    """Grouped bars of the total Sobol index ST (with its confidence half-width) per input and design; the
    first-order S1 as a dot on each bar. `sens`: the sensitivity table (vleo.study.lifetime_uncertainty)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    inputs = list(dict.fromkeys(sens["input"]))
    first = sens[sens["input"] == inputs[0]] if inputs else sens
    bodies = [f"{r.body} ({r.alpha_t:g}/{r.g:g})" for r in first.itertuples()]  # one row per design and input
    fig = Figure(figsize=(min(max(6.0, 0.35 * len(bodies) + 2.0), 24.0), 4.6), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    width = 0.8 / max(len(inputs), 1)
    x = np.arange(len(bodies))
    for j, name in enumerate(inputs):
        sub = sens[sens["input"] == name]
        st, err, s1 = (np.asarray(sub[c], float) for c in ("ST", "ST_conf", "S1"))
        pos = x + (j - (len(inputs) - 1) / 2) * width
        bars = ax.bar(pos, st, width, yerr=err, capsize=2, label=name)
        ax.plot(pos, s1, "o", ms=3, color=bars.patches[0].get_facecolor() if bars.patches else None,
                markeredgecolor="k", markeredgewidth=0.4)
    ax.set_xticks(x, bodies, rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("Sobol index of ln lifetime (bar ST, dot S1)")
    ax.set_ylim(0.0, 1.05)
    ax.legend(fontsize=7, ncol=min(len(inputs), 6), loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False)
    ax.grid(True, axis="y", alpha=0.3)
    return _finish(fig, ax, path, title)
