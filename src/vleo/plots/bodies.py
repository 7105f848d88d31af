"""PNG renderings of body meshes (matplotlib 3D, Lambert-shaded facets) and ring sections."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from vleo.geometry.meshinfo import write_body
from vleo.io import atomic_path

_LIGHT = np.array([-0.6, -0.5, 0.9]) / np.linalg.norm([-0.6, -0.5, 0.9])
_BASE = np.array([0.55, 0.65, 0.85])
_VIEW = (22.0, -58.0)  # elevation, azimuth in degrees


def draw_mesh(ax, mesh, title: str | None = None, color=_BASE):
    """Draw `mesh` on a 3D axis with per-facet Lambert shading; equal axis scales (x is the flow)."""
    elev, azim = np.radians(_VIEW)
    towards_camera = np.array([np.cos(elev) * np.cos(azim), np.cos(elev) * np.sin(azim), np.sin(elev)])
    normals = np.asarray(mesh.face_normals)
    front = normals @ towards_camera > 0.0  # back-face culling: matplotlib's painter sort fails otherwise
    tri = np.asarray(mesh.vertices)[np.asarray(mesh.faces)[front]]
    light = towards_camera + _LIGHT  # a headlight raised and to the left: every visible facet is lit
    light /= np.linalg.norm(light)
    shade = 0.3 + 0.7 * np.clip(normals[front] @ light, 0.0, 1.0)
    colors = np.clip(shade[:, None] * np.asarray(color)[None, :], 0, 1)
    ax.add_collection3d(Poly3DCollection(tri, facecolors=colors, edgecolors=colors, linewidths=0.2))
    lo, hi = mesh.bounds
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(np.maximum(hi - lo, 1e-6))
    ax.view_init(elev=_VIEW[0], azim=_VIEW[1])
    ax.set_xlabel("x / m (flow)")
    ax.set_ylabel("y / m")
    ax.set_zlabel("z / m")
    ax.tick_params(labelsize=6)
    if title:
        ax.set_title(title, fontsize=9)


# Fixed borders, in inches (left, bottom, right, top), cut off matplotlib's default subplot layout
# (left 0.125, right 0.9, bottom 0.11, top 0.88 of the figure): what savefig(bbox_inches="tight") cropped, less
# ~0.09 in of padding. savefig(bbox_inches="tight") draws every figure twice (once to measure, once to write),
# and the 3D facets are most of a mesh job's CPU. A 3D axes' extent is set by its box, not by the body, so the
# crop is the same for every body: measured over all 73 bodies, 3 rings and 14 shape figures of the full study
# (content margins varied by < 0.13 in, on the right only; a render_shapes of n bodies crops the same). That
# holds for bodies elongated along the flow (_fits_fixed); others fall back to bbox_inches="tight".
_TRIM_BODY = (1.15, 0.30, 0.62, 0.14)  # with a title (centred over the axes, it sets the left edge)
_TRIM_BODY_UNTITLED = (1.42, 0.30, 0.62, 0.33)
_TRIM_RING = (1.58, 0.30, 0.96, 0.14)
_TRIM_SHAPES = (1.56, 0.28, 0.49, 0.0)


def _fits_fixed(*meshes) -> bool:
    """Whether the fixed trims hold for these bodies (x: the flow). Swept over boxes of extents 1 x y x z (y 0.05-2,
    z 0.05-0.8), render_body and a 3-body render_shapes: every side keeps >= 0.02 in for y <= 1.5 and z <= 0.5,
    as every body of the study does (at most y = 1.0 x, the two-wing at cant 0, and z = 0.36 x); a taller body's
    3D box reaches below its axes (0.2 in cut at z = 0.8 x), and a far wider one (y = 10 x) past the left edge."""
    for mesh in meshes:
        ex, ey, ez = np.asarray(mesh.bounds[1]) - np.asarray(mesh.bounds[0])
        if ey > 1.5 * ex or ez > 0.5 * ex:
            return False
    return True


def _figure(width_in, height_in, trim, wspace=0.2):
    """A figure whose axes keep the size and place (in inches) they had in the default layout of a
    width x height figure, on a canvas with the `trim` borders cut off: the drawing bbox_inches="tight" gave."""
    left, bottom, right, top = trim
    w, h = width_in - left - right, height_in - bottom - top
    fig = plt.figure(figsize=(w, h))
    fig.subplots_adjust(left=(0.125 * width_in - left) / w, right=(0.9 * width_in - left) / w,
                        bottom=(0.11 * height_in - bottom) / h, top=(0.88 * height_in - bottom) / h, wspace=wspace)
    return fig


def _at(width_in, height_in, trim, x, y):
    """The point at fractions (x, y) of the untrimmed width x height figure, as fractions of the trimmed one."""
    left, bottom, right, top = trim
    return (x * width_in - left) / (width_in - left - right), (y * height_in - bottom) / (height_in - bottom - top)


def _save(fig, png_path, fixed: bool = True):
    """Write at 150 dpi; `fixed`: the layout's margins hold (one draw), else crop to the drawing (two draws)."""
    png_path = Path(png_path)
    with atomic_path(png_path) as tmp:
        fig.savefig(tmp, dpi=150, format="png", bbox_inches=None if fixed else "tight")
    plt.close(fig)
    return png_path


def render_body(mesh, png_path, title: str | None = None):
    """One body, one PNG (the paper's 3D-shape figures)."""
    trim = _TRIM_BODY if title else _TRIM_BODY_UNTITLED
    fig = _figure(6.0, 3.6, trim)
    draw_mesh(fig.add_subplot(projection="3d"), mesh)
    if title:
        # a figure text hung from where the axes title's top was (0.19 in above the axes box), not an axes title:
        # matplotlib lifts an axes title clear of its axes, so a long title that wraps would grow off the canvas;
        # this one grows down into the empty band above the 3D box
        fig.text(*_at(6.0, 3.6, trim, (0.125 + 0.9) / 2, 0.88 + 0.19 / 3.6), title, fontsize=9, ha="center", va="top",
                 wrap=True)
    return _save(fig, png_path, _fits_fixed(mesh))


def render_shapes(meshes: dict, png_path, title: str | None = None):
    """Side-by-side figure of several bodies, e.g. {'(a) rotated': m_a, '(b) extruded': m_b, '(c) overlap': m_c}."""
    fig = _figure(4.2 * len(meshes), 3.4, _TRIM_SHAPES)
    for i, (label, mesh) in enumerate(meshes.items()):
        draw_mesh(fig.add_subplot(1, len(meshes), i + 1, projection="3d"), mesh, label)
    if title:
        x, y = _at(4.2 * len(meshes), 3.4, _TRIM_SHAPES, 0.5, 0.98)  # the default suptitle place
        fig.suptitle(title, fontsize=10, x=x, y=y)
    return _save(fig, png_path, _fits_fixed(*meshes.values()))


def render_ring(design, mesh, png_path, n_rays: int = 9):
    """A ring: the 3D body and its meridional section with traced specular rays (dashed red), as in the
    paper's ring figure."""
    from vleo.geometry.rings import trace_meridional_rays

    # 0.6 in wider than the old 10 in, all of it between the panels (wspace 0.2 -> 0.37 keeps both axes' widths):
    # the section's y label and ticks used to overlap the 3D panel's z tick labels
    fig = _figure(10.6, 3.6, _TRIM_RING, wspace=0.37)
    draw_mesh(fig.add_subplot(1, 2, 1, projection="3d"), mesh, f"ring ({design.kind})")
    ax = fig.add_subplot(1, 2, 2)
    x, r = design.contour()
    R, L = design.outer_radius_m, x[-1]
    for s in (1.0, -1.0):
        ax.fill(np.append(x, [L, 0.0]), s * np.append(r, [R, R]), color="0.7", ec="k", lw=0.8)
    # rays through the mirrored annulus only (the bore's core passes untouched)
    _, hits, _, paths = trace_meridional_rays(design, n_rays=40 * n_rays + 1, paths=True)
    mirrored = [p for p, h in zip(paths, hits) if h > 0]
    for i in np.linspace(0, len(mirrored) - 1, n_rays).round().astype(int)[1:-1]:
        ax.plot(mirrored[i][:, 0], mirrored[i][:, 1], "r--", lw=0.7)
    ax.axhline(0.0, color="k", lw=0.4, ls=":")
    ax.set_aspect("equal")
    ax.set_xlabel("x / m (flow)")
    ax.set_ylabel("r / m")
    ax.set_title(f"meridional section, theta = {design.mirror_angle_deg:.2f} deg", fontsize=9)
    return _save(fig, png_path, _fits_fixed(mesh))  # the section keeps its aspect inside its axes: never cut


def write_with_png(mesh, info, stl_path, png=None, title=None, design=None):
    """Write STL + JSON (and a PNG if `png` is a path or True: beside the STL)."""
    info = write_body(mesh, stl_path, info)
    if png:
        png_path = Path(stl_path).with_suffix(".png") if png is True else Path(png)
        if design is not None:
            render_ring(design, mesh, png_path)
        else:
            render_body(mesh, png_path, title)
    return info
