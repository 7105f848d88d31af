"""Three orthographic views (front, side, top) of free-form bodies, one row per body."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import PolyCollection

from vleo.plots.bodies import _BASE, _save

# view: (towards the viewer, horizontal axis, vertical axis, label); flow along +x, nose at x = 0
VIEWS = (
    (np.array([-1.0, 0.0, 0.0]), 1, 2, "front (from upstream): y, z"),
    (np.array([0.0, -1.0, 0.0]), 0, 2, "side: x, z"),
    (np.array([0.0, 0.0, 1.0]), 0, 1, "top: x, y"),
)
MAX_HEIGHT_IN = 6.6  # the report's window


def draw_view(ax, mesh, towards, iu: int, iv: int, color=_BASE, bounds=None):
    """Orthographic view: the facets facing the viewer, shaded by the cosine to the view direction;
    `bounds` ((3,), (3,)) sets the axis limits (default: the mesh's own)."""
    n = np.asarray(mesh.face_normals)
    cos = n @ towards
    front = cos > 1e-9
    tri = np.asarray(mesh.vertices)[np.asarray(mesh.faces)[front]][:, :, [iu, iv]]
    shade = 0.35 + 0.65 * cos[front]
    colors = np.clip(shade[:, None] * np.asarray(color)[None, :], 0, 1)
    ax.add_collection(PolyCollection(tri, facecolors=colors, edgecolors=colors, linewidths=0.3))
    lo, hi = mesh.bounds if bounds is None else bounds
    pad = 0.03 * float(np.max(hi - lo))
    ax.set_xlim(lo[iu] - pad, hi[iu] + pad)
    ax.set_ylim(lo[iv] - pad, hi[iv] + pad)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=6)


def render_views(meshes: dict, png_path, notes: dict | None = None):
    """`meshes`: label -> trimesh (study frame). One row per body: front, side, top; `notes`: label -> text
    under the row's label (e.g. V, A_ref, Δt_L)."""
    notes = notes or {}
    n = max(len(meshes), 1)
    row_h = min(1.3, (MAX_HEIGHT_IN - 0.4) / n)
    fig, axes = plt.subplots(n, 3, figsize=(10.0, 0.4 + row_h * n), squeeze=False,
                             gridspec_kw={"width_ratios": [1.0, 4.2, 4.2]})
    # one scale for every row, so that the bodies compare at a glance
    bounds = (np.min([m.bounds[0] for m in meshes.values()], axis=0),
              np.max([m.bounds[1] for m in meshes.values()], axis=0)) if meshes else None
    for i, (row, (label, mesh)) in enumerate(zip(axes, meshes.items())):
        for ax, (towards, iu, iv, title) in zip(row, VIEWS):
            draw_view(ax, mesh, towards, iu, iv, bounds=bounds)
            if i == 0:
                ax.set_title(title + " / m", fontsize=7)
        row[0].set_ylabel(label + ("\n" + notes[label] if label in notes else ""), fontsize=6)
    fig.tight_layout(pad=0.4)
    return _save(fig, png_path)
