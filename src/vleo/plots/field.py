"""PNG maps of a DSMC flow field (vleo.dsmc.field.FlowField: number density and mean velocity on an x-y slab),
with the body's mid-plane section drawn over them, and the field's set of outputs (VTK + the two maps)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vleo.dsmc.field import FlowField, mid_plane_outline
from vleo.io import atomic_path

MAX_HEIGHT_IN = 6.6  # figure height limit (the report's figures fit a 1000-px window)


def write_field_png(field: FlowField, path, quantity: str = "number_density", outline=None, title: str = "") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if quantity == "number_density":
        data, label = field.number_density / field.free_stream_density, "n / n$_\\infty$"
    else:
        data, label = np.linalg.norm(field.velocity, axis=-1), "|mean velocity| / m s$^{-1}$"
    ext = [field.x[0] - 0.5 * (field.x[1] - field.x[0]), field.x[-1] + 0.5 * (field.x[1] - field.x[0]),
           field.y[0] - 0.5 * (field.y[1] - field.y[0]), field.y[-1] + 0.5 * (field.y[1] - field.y[0])]
    aspect = (ext[3] - ext[2]) / (ext[1] - ext[0])
    width = min(9.0, (MAX_HEIGHT_IN - 1.2) / aspect)  # a tall field (wings spread in y) fits a 1000-px window
    fig, ax = plt.subplots(figsize=(width, width * aspect + 1.2))
    im = ax.imshow(data.T, origin="lower", extent=ext, cmap="viridis", aspect="equal")
    if outline is not None:
        for seg in outline:
            ax.plot(seg[:, 0], seg[:, 1], color="white", lw=1.0)
    ax.set_xlabel("x / m")
    ax.set_ylabel("y / m")
    ax.set_title(title)
    fig.colorbar(im, ax=ax, label=label, shrink=0.8)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, bbox_inches="tight", format="png")
    plt.close(fig)


def write_field_outputs(field: FlowField, out_dir, mesh=None, title: str = "") -> list[Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    zc = 0.5 * (field.z_range[0] + field.z_range[1])
    outline = mid_plane_outline(mesh, zc) if mesh is not None else None
    paths = [out_dir / "field.vtk", out_dir / "number_density.png", out_dir / "velocity.png"]
    field.write_vtk(paths[0])
    write_field_png(field, paths[1], "number_density", outline, title)
    write_field_png(field, paths[2], "velocity", outline, title)
    return paths
