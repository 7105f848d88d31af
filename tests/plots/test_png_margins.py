"""The body, ring, shapes and profile PNGs are drawn once with fixed margins (no bbox_inches="tight", no
tight_layout): nothing may reach the canvas edge (a cut label, title, legend or body would), and the drawing
must come within a small border of every edge (no wasted band)."""

import matplotlib.image as mpimg
import numpy as np
import pytest
import trimesh

from vleo.design.optimise import optimise_profile
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import profile_body, ring_body
from vleo.plots.bodies import render_body, render_ring, render_shapes
from vleo.plots.profile import plot_profile

DPI = 150  # every one of these figures is written at 150 dpi
FRAME_PX = 2  # the outermost rows and columns that must be blank
# largest blank border allowed on any side: the layouts leave ~0.1 in, but a 3D axes' extent includes unpainted
# room below the box that varies with the body (up to 0.63 in over the study's bodies, as with the old tight crop);
# the untrimmed default layout would leave 1.2 in on the left
MAX_BORDER_IN = 0.7
RES = MeshResolution(n_around=48, n_along=1)


def _borders_in(png):
    """Blank border on each side (left, bottom, right, top) in inches, and whether the outer frame is blank."""
    img = mpimg.imread(png)[..., :3]
    ink = (img < 0.97).any(axis=-1)  # anything but the white background
    rows, cols = np.flatnonzero(ink.any(axis=1)), np.flatnonzero(ink.any(axis=0))
    h, w = ink.shape
    borders = np.array([cols[0], h - 1 - rows[-1], w - 1 - cols[-1], rows[0]]) / DPI
    frame = np.concatenate([ink[:FRAME_PX].ravel(), ink[-FRAME_PX:].ravel(), ink[:, :FRAME_PX].ravel(),
                            ink[:, -FRAME_PX:].ravel()])
    return borders, not frame.any()


def _check(png, max_border_in=MAX_BORDER_IN):
    borders, frame_blank = _borders_in(png)
    assert frame_blank, f"{png.name}: drawing reaches the canvas edge (cut off); borders {borders} in"
    assert (borders <= max_border_in).all(), f"{png.name}: blank borders {borders} in (left, bottom, right, top)"


@pytest.fixture(scope="module")
def profiles():
    # tail 0 gives the flattest profile figure and tail 75 % the tallest (the profile figure's height follows it)
    return {(s, t): optimise_profile(s, t, 0.8, n_sections=12) for s in "abc" for t in (0, 75)}


def test_profile_png_margins(profiles, tmp_path):
    for (shape, tail), result in profiles.items():
        png = tmp_path / f"{shape}-{tail}.png"
        plot_profile(result, png)
        _check(png)


def test_body_and_shapes_png_margins(profiles, tmp_path):
    meshes = {f"({s})": profile_body(r.x, r.f, s, RES, 75, r.metadata)[0] for (s, t), r in profiles.items() if t == 75}
    for title in ("shape (a), tail 75 %, alpha_T = g = 0.8, objective piclas", None,
                  "a title long enough to wrap: " + "user-body-with-a-long-name " * 3):
        png = tmp_path / "body.png"
        render_body(meshes["(a)"], png, title)
        # untitled, the 3D axes' unpainted top band shows (~0.7 in, as under the old tight crop)
        _check(png, MAX_BORDER_IN if title else 0.9)
    png = tmp_path / "shapes.png"
    render_shapes(meshes, png, "tail 75 %, alpha_T = g = 0.8")
    _check(png)


def test_compact_body_png_not_cut(tmp_path):
    """A body as tall as long overflows the fixed trims: it must take the cropping fallback, not lose its bottom."""
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=0.3)
    for name, render in (("body", lambda p: render_body(sphere, p, "sphere")),
                         ("shapes", lambda p: render_shapes({"(a)": sphere, "(b)": sphere}, p, "spheres"))):
        png = tmp_path / f"{name}.png"
        render(png)
        _check(png)


def test_ring_png_margins(tmp_path):
    mesh, _, design = ring_body(2, resolution=RES)
    png = tmp_path / "ring.png"
    render_ring(design, mesh, png)
    _check(png)
