"""2D satellite profiles (x, f): validation, file I/O, the paper's volume formulas (exact integrals)
and a synthetic convex-plus-tail profile for tests and demos.

A profile is a polyline from the nose x = 0 to the end x = L with half-heights f >= 0; the nose face is
the vertical segment (0, 0)-(0, f_0), the back face (L, 0)-(L, f_end). f is the radius for shape (a).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from vleo import paper
from vleo.design.volume import SHAPES, projected_area, shape_volume
from vleo.errors import VleoInputError


def validate_profile(x, f) -> tuple[np.ndarray, np.ndarray]:
    """Return (x, f) as float arrays or raise VleoInputError naming what makes the profile unmeshable.

    Meshable: >= 2 finite nodes, x strictly increasing from 0 (so the outline cannot fold back and
    self-intersect), f >= 0 with f > 0 at every interior node (a zero radius would pinch the solid into a
    non-manifold point) and max f > 0. The nose and end nodes may be 0 (pointed nose or tail)."""
    x = np.asarray(x, dtype=float).ravel()
    f = np.asarray(f, dtype=float).ravel()
    if x.shape != f.shape:
        raise VleoInputError(f"profile x and f differ in length ({x.size} vs {f.size})")
    if x.size < 2:
        raise VleoInputError(f"profile needs at least 2 nodes, got {x.size}")
    bad = ~(np.isfinite(x) & np.isfinite(f))
    if bad.any():
        i = int(np.argmax(bad))
        raise VleoInputError(f"profile node {i} is not finite: x={float(x[i])!r}, f={float(f[i])!r}")
    if abs(x[0]) > 1e-12:
        raise VleoInputError(f"profile must start at the nose x = 0, got x[0] = {float(x[0])!r}")
    dx = np.diff(x)
    if (dx <= 0).any():
        i = int(np.argmax(dx <= 0))
        raise VleoInputError(
            f"profile x must increase strictly (self-intersecting outline): x[{i}] = {float(x[i])!r}, "
            f"x[{i + 1}] = {float(x[i + 1])!r}")
    if (f < 0).any():
        i = int(np.argmax(f < 0))
        raise VleoInputError(f"profile half-height must be >= 0 (crosses the axis): f[{i}] = {float(f[i])!r}")
    interior = f[1:-1]
    if (interior <= 0).any():
        i = int(np.argmax(interior <= 0)) + 1
        raise VleoInputError(f"profile has zero radius at interior node {i} (x = {float(x[i])!r} m): cannot mesh")
    if f.max() <= 0:
        raise VleoInputError("profile has zero radius everywhere: cannot mesh")
    return x, f


def read_profile_csv(path) -> tuple[np.ndarray, np.ndarray, dict]:
    """Read a profile CSV (header `x_m,f_m`) and its JSON sidecar (same stem, if present)."""
    path = Path(path)
    if not path.is_file():
        raise VleoInputError(f"profile file not found: {path}")
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise VleoInputError(f"profile {path} is not a text CSV (binary content); write it with `vleo optimise`") \
            from None
    header = text.splitlines()[0].strip().replace(" ", "") if text.strip() else ""
    if header != "x_m,f_m":
        raise VleoInputError(f"profile {path} must have the header 'x_m,f_m', got {header!r}")
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (ValueError, UnicodeDecodeError) as exc:
        raise VleoInputError(f"profile {path} is not a numeric 2-column CSV: {exc}") from None
    if data.shape[1] != 2:
        raise VleoInputError(f"profile {path} must have 2 columns, got {data.shape[1]}")
    meta = {}
    side = path.with_suffix(".json")
    if side.is_file():
        import json

        try:
            meta = json.loads(side.read_text())
        except (UnicodeDecodeError, ValueError) as exc:
            raise VleoInputError(f"profile sidecar {side} is not valid JSON ({exc}); fix or delete it") from None
        if not isinstance(meta, dict):
            raise VleoInputError(f"profile sidecar {side} must hold a JSON object, got {type(meta).__name__}")
    x, f = validate_profile(data[:, 0], data[:, 1])
    return x, f, meta


def write_profile_csv(path, x, f) -> None:
    """CSV `x_m,f_m`, one row per node from the nose (0, f_1) to the end (L, f_end)."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["x_m", "f_m"])
        for xi, fi in zip(x, f):
            w.writerow([repr(float(xi)), repr(float(fi))])


def read_profile(csv_path) -> tuple[np.ndarray, np.ndarray]:
    """Read a profile CSV back as validated (x, f) arrays (the sidecar is ignored)."""
    x, f, _ = read_profile_csv(csv_path)
    return x, f


def profile_volume(x, f, shape: str) -> float:
    """Exact volume (m^3) of the 3D shape built from the piecewise-linear profile: the paper's V_a, V_b,
    V_c (Appendix C) as integrated exactly in `vleo.design.volume`, the one home of those equations."""
    x, f = validate_profile(x, f)
    return float(shape_volume(shape, x, f)[0])


def profile_a_ref(f, shape: str) -> float:
    """Analytic projected frontal area (m^2): pi f_max^2 for (a) and (c), (2 f_max)^2 for (b)."""
    return float(projected_area(shape, np.max(f)))


def synthetic_profile(shape: str, tail_pct: float = 0.0, length_m: float = paper.LENGTH_M, volume_m3: float = paper.VOLUME_M3,
                      n_nodes: int = 41, nose_ratio: float = 0.55,
                      tail_angle_deg: float = paper.TAIL_ANGLE_DEG) -> tuple[np.ndarray, np.ndarray]:
    """A convex, ogive-like front (f = f_max (q + (1-q)(1-(1-x/l_f)^2)), q = nose_ratio) followed by a
    straight tail falling at `tail_angle_deg` over tail_pct % of the length, scaled so that the exact
    volume of `shape` equals `volume_m3`. Stands in for optimiser output in tests (same file format)."""
    if shape not in SHAPES:
        raise VleoInputError(f"unknown shape {shape!r} (use a, b or c)")
    if not 0.0 <= tail_pct < 100.0:
        raise VleoInputError(f"tail_pct must be in [0, 100), got {tail_pct!r}")
    l_tail = length_m * tail_pct / 100.0
    l_front = length_m - l_tail
    n_tail = int(round((n_nodes - 1) * tail_pct / 100.0))
    n_front = n_nodes - 1 - n_tail
    xf = np.linspace(0.0, l_front, n_front + 1)
    xt = np.linspace(l_front, length_m, n_tail + 1)[1:]
    x = np.concatenate([xf, xt])
    front_shape = nose_ratio + (1.0 - nose_ratio) * (1.0 - (1.0 - xf / l_front) ** 2)
    drop = (xt - l_front) * np.tan(np.radians(tail_angle_deg))

    def build(fmax):
        return np.concatenate([fmax * front_shape, fmax - drop])

    def excess(fmax):
        return profile_volume(x, np.maximum(build(fmax), 1e-9), shape) - volume_m3

    lo = max(drop.max() if drop.size else 0.0, 1e-4) * 1.0001
    fmax = brentq(excess, lo, 1.0, xtol=1e-15, rtol=1e-14)
    f = build(fmax)
    return validate_profile(x, f)
