"""Flow field around the body: number density and mean velocity on an x-y grid (slab |z - z_c| < dz),
from the track-length estimator, written as a legacy VTK file (ParaView); vleo.plots.field draws its PNG maps."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vleo.errors import VleoInputError
from vleo.io import atomic_path


@dataclass(frozen=True)
class FieldSpec:
    """Grid request. The injection box grows by `margin_m` on every side so that the grid covers free
    stream around the body; `half_thickness_m` (default: one cell) is the slab half-width about z = z_c
    (the body's mid-plane)."""

    nx: int = 200
    ny: int = 80
    margin_m: float = 0.1
    half_thickness_m: float | None = None

    def __post_init__(self):
        if self.nx < 2 or self.ny < 2:
            raise VleoInputError(f"field grid needs at least 2 x 2 cells, got {self.nx} x {self.ny}")
        if not np.isfinite(self.margin_m) or self.margin_m < 0:
            raise VleoInputError(f"field margin must be >= 0 m, got {self.margin_m!r}")


@dataclass
class FlowField:
    """Cell-centred maps: number_density (1/m^3, ny x nx after .T), velocity (m/s, 3 components)."""

    x: np.ndarray  # cell centres, m
    y: np.ndarray
    z_range: tuple[float, float]
    number_density: np.ndarray  # (nx, ny)
    velocity: np.ndarray  # (nx, ny, 3)
    free_stream_density: float

    @classmethod
    def from_tally(cls, raw, glo, gcell, zlo, zhi, n_batches, free_stream_density):
        cell_volume = gcell[0] * gcell[1] * (zhi - zlo)
        dwell = raw[..., 0]
        n = dwell / (cell_volume * n_batches)
        with np.errstate(invalid="ignore", divide="ignore"):
            vel = np.where(dwell[..., None] > 0, raw[..., 1:4] / dwell[..., None], np.nan)
        nx, ny = raw.shape[:2]
        x = glo[0] + (np.arange(nx) + 0.5) * gcell[0]
        y = glo[1] + (np.arange(ny) + 0.5) * gcell[1]
        return cls(x, y, (zlo, zhi), n, vel, free_stream_density)

    def write_vtk(self, path) -> None:
        """Legacy VTK STRUCTURED_POINTS (ASCII), cell centres as points: number_density, velocity."""
        nx, ny = self.number_density.shape
        dx = self.x[1] - self.x[0]
        dy = self.y[1] - self.y[0]
        zc = 0.5 * (self.z_range[0] + self.z_range[1])
        lines = ["# vtk DataFile Version 3.0", "vleo dsmc flow field (number density 1/m^3, velocity m/s)",
                 "ASCII", "DATASET STRUCTURED_POINTS", f"DIMENSIONS {nx} {ny} 1",
                 f"ORIGIN {self.x[0]:.9g} {self.y[0]:.9g} {zc:.9g}", f"SPACING {dx:.9g} {dy:.9g} 1",
                 f"POINT_DATA {nx * ny}", "SCALARS number_density double 1", "LOOKUP_TABLE default"]
        # VTK point order: x fastest, then y
        lines += [f"{v:.6e}" for v in self.number_density.T.ravel()]
        lines.append("VECTORS velocity double")
        vel = np.nan_to_num(self.velocity, nan=0.0).transpose(1, 0, 2).reshape(-1, 3)
        lines += [f"{a:.6e} {b:.6e} {c:.6e}" for a, b, c in vel]
        with atomic_path(path) as tmp:
            tmp.write_text("\n".join(lines) + "\n")


def mid_plane_outline(mesh, z: float):
    """Body cross-section at z as a list of (k, 2) polylines (for drawing over the maps)."""
    if hasattr(mesh, "to_trimesh"):  # a ClosedMesh (vleo.geometry.closed_mesh): trimesh draws the section
        mesh = mesh.to_trimesh()
    try:
        sec = mesh.section(plane_origin=[0.0, 0.0, z], plane_normal=[0.0, 0.0, 1.0])
    except Exception:
        return None
    if sec is None:
        return None
    return [sec.vertices[e.points][:, :2] for e in sec.entities]
