"""Altitude-vs-time curves of several decays (matplotlib, Agg canvas; no global pyplot state)."""

from __future__ import annotations

from pathlib import Path


def plot_decay(results, path=None, title: str | None = None):
    """Figure of altitude (km) over time (days) for {label: DecayResult} (or a list / one result);
    written to `path` (PNG, atomically) when given. Returns the matplotlib Figure."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from vleo.io import atomic_path

    if not isinstance(results, dict):
        results = results if isinstance(results, (list, tuple)) else [results]
        results = {f"{r.inputs.get('scenario', '')} {i}".strip(): r for i, r in enumerate(results)}
    fig = Figure(figsize=(7.0, 4.2), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    for label, res in results.items():
        life = f"{res.lifetime_d:.1f} d" if res.reentered else "no re-entry"
        ax.plot(res.t_s / 86400.0, res.altitude_km, label=f"{label} ({life})")
    ax.set_xlabel("time since start (days)")
    ax.set_ylabel("altitude (km)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    if path is not None:
        with atomic_path(Path(path)) as tmp:
            fig.savefig(tmp, format="png")
    return fig
