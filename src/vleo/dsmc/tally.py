"""Surface tallies after tracing: per-triangle pressure, shear and heat flux, and drag force per area
along the body (the paper's F_d/A-over-x figure)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io import atomic_path


@dataclass
class SurfaceTally:
    """Per mesh triangle (mesh face order): force (N, 3), pressure and shear (Pa), heat flux (W/m^2,
    energy delivered to the wall), hit rate (molecules/s)."""

    centroids: np.ndarray
    normals: np.ndarray
    areas: np.ndarray
    force: np.ndarray
    heat_W: np.ndarray
    hit_rate: np.ndarray

    @property
    def pressure_Pa(self) -> np.ndarray:
        return -(self.force * self.normals).sum(axis=1) / self.areas  # push into the wall is positive

    @property
    def shear_Pa(self) -> np.ndarray:
        fn = (self.force * self.normals).sum(axis=1)
        return np.linalg.norm(self.force - fn[:, None] * self.normals, axis=1) / self.areas

    @property
    def heat_flux_W_m2(self) -> np.ndarray:
        return self.heat_W / self.areas

    def columns(self) -> dict[str, np.ndarray]:
        c, n = self.centroids, self.normals
        return {"cx_m": c[:, 0], "cy_m": c[:, 1], "cz_m": c[:, 2], "nx": n[:, 0], "ny": n[:, 1], "nz": n[:, 2],
                "area_m2": self.areas, "fx_N": self.force[:, 0], "fy_N": self.force[:, 1],
                "fz_N": self.force[:, 2], "pressure_Pa": self.pressure_Pa, "shear_Pa": self.shear_Pa,
                "heat_flux_W_m2": self.heat_flux_W_m2, "hit_rate_1_s": self.hit_rate}

    def write(self, path) -> None:
        """`.npz` (arrays) or `.csv` (one row per triangle)."""
        cols = self.columns()
        with atomic_path(path) as tmp:
            if str(path).endswith(".npz"):
                with open(tmp, "wb") as fh:
                    np.savez_compressed(fh, **cols)
            else:
                head = ",".join(cols)
                np.savetxt(tmp, np.column_stack(list(cols.values())), delimiter=",", header=head,
                           comments="", fmt="%.9e")

    def drag_profile(self, flow_dir, n_bins: int = 50):
        """Drag force per surface area in slices along the flow: bin edges x (m, along flow_dir from the
        nose), F_d/A (Pa) = sum of drag on the slice's triangles / their area."""
        u = np.asarray(flow_dir, float)
        s = self.centroids @ u
        edges = np.linspace(s.min(), s.max(), n_bins + 1)
        idx = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, n_bins - 1)
        drag = np.bincount(idx, self.force @ u, n_bins)
        area = np.bincount(idx, self.areas, n_bins)
        with np.errstate(invalid="ignore", divide="ignore"):
            fd_a = np.where(area > 0, drag / area, np.nan)
        return edges - edges[0], fd_a, area

    def write_profile(self, path, flow_dir, n_bins: int = 50) -> None:
        edges, fd_a, area = self.drag_profile(flow_dir, n_bins)
        with atomic_path(path) as tmp:
            np.savetxt(tmp, np.column_stack([edges[:-1], edges[1:], 0.5 * (edges[:-1] + edges[1:]), fd_a, area]),
                       delimiter=",", header="x_lo_m,x_hi_m,x_mid_m,fd_per_area_Pa,area_m2", comments="",
                       fmt="%.9e")
