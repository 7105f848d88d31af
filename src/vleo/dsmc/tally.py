"""Surface tallies after tracing: per-triangle pressure, shear and heat flux, and drag force per area
along the body (the paper's F_d/A-over-x figure)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vleo.io import atomic_path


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


SLICE_CHUNK_ELEMENTS = 1 << 18  # triangles x edges evaluated at once: about 2 MiB per temporary


def _sorted3(s):
    """The three columns of s (n, 3), sorted per row: (low, middle, high), by a three-comparator network: the
    values np.sort(s, axis=1) gives, without its per-row sorting calls."""
    a, b, c = s[:, 0], s[:, 1], s[:, 2]
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    mid_hi = np.maximum(lo, c)
    return np.minimum(lo, c), np.minimum(hi, mid_hi), np.maximum(hi, mid_hi)


def slice_areas(mesh, flow_dir, edges) -> np.ndarray:
    """Exact surface area of the mesh between consecutive planes s = edges[i] (s = r . flow_dir).

    Per triangle with vertex coordinates s_a <= s_b <= s_c the area below s is the piecewise quadratic
    A (s - s_a)^2 / ((s_b - s_a)(s_c - s_a)) up to s_b and A (1 - (s_c - s)^2 / ((s_c - s_a)(s_c - s_b)))
    beyond it.

    Memory is O(n_triangles + n_edges): the triangles are taken in chunks of SLICE_CHUNK_ELEMENTS /
    n_edges, so the triangles x edges temporaries stay at a few MiB whatever the mesh size."""
    edges = np.asarray(edges, float)
    u = np.asarray(flow_dir, float)
    tris = mesh.triangles
    area_all = mesh.area_faces
    n_edges = len(edges)
    span = max(float(edges[-1] - edges[0]), 1e-300)
    out = np.zeros(n_edges - 1)
    cum = np.zeros(n_edges)
    # row k: 0 below edge k, 1 from it on (the area fraction below each plane of a triangle wholly below edge k)
    step_rows = (np.arange(n_edges)[None, :] >= np.arange(n_edges + 1)[:, None]).astype(float)
    step = max(1, SLICE_CHUNK_ELEMENTS // n_edges)
    for lo in range(0, len(tris), step):
        sa, sb, sc = _sorted3(tris[lo:lo + step] @ u)
        area = area_all[lo:lo + step]
        flat = sc - sa <= 1e-12 * span
        # triangles normal to the flow (nose and tail discs) go whole into the slice that holds them
        idx = np.clip(np.searchsorted(edges, sa[flat], side="right") - 1, 0, n_edges - 2)
        out += np.bincount(idx, area[flat], n_edges - 1)
        keep = ~flat
        sa, sb, sc = sa[keep], sb[keep], sc[keep]
        # The fraction of each triangle's area below each plane: 0 at and below s_a, 1 at and above s_c (edges
        # k_c on), the quadratic pieces only at the edges k_a .. k_c - 1 strictly between. A triangle spans a
        # few of the planes, so the triangles x edges matrix is filled from `step_rows` and the few pieces, not
        # evaluated everywhere: 5-8x less time on the study's bodies, and the same matrix bit for bit, hence the same
        # product.
        k_a = np.searchsorted(edges, sa, side="right")  # the first edge above s_a
        k_c = np.searchsorted(edges, sc, side="left")  # the first edge at or above s_c
        frac = step_rows[k_c]
        n_in = k_c - k_a
        t = np.repeat(np.arange(len(sa)), n_in)
        e = k_a[t] + np.arange(len(t)) - np.repeat(np.cumsum(n_in) - n_in, n_in)
        xe, ta, tb, tc = edges[e], sa[t], sb[t], sc[t]
        with np.errstate(invalid="ignore", divide="ignore"):
            lower = np.where(tb > ta, (xe - ta) ** 2 / ((tb - ta) * (tc - ta)), 1.0)
            upper = np.where(tc > tb, 1.0 - (tc - xe) ** 2 / ((tc - ta) * (tc - tb)), 1.0)
        frac[t, e] = np.clip(np.where(xe < tb, lower, upper), 0.0, 1.0)
        cum += area[keep] @ frac
    return out + np.diff(cum)


@dataclass
class DragProfile:
    """Drag force (N) of the wall hits in slices along the flow, from the nose, and the slices' surface
    area: F_d/A over x, the paper's force-per-area figure."""

    edges_m: np.ndarray
    drag_N: np.ndarray
    area_m2: np.ndarray
    drag_stderr_N: np.ndarray | None = None

    @property
    def fd_per_area_Pa(self) -> np.ndarray:
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.area_m2 > 0, self.drag_N / self.area_m2, np.nan)

    @property
    def fd_per_area_stderr_Pa(self) -> np.ndarray:
        err = np.zeros_like(self.drag_N) if self.drag_stderr_N is None else self.drag_stderr_N
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.area_m2 > 0, err / self.area_m2, np.nan)

    def write(self, path) -> None:
        """CSV: x_lo_m, x_hi_m, x_mid_m, drag_N, drag_stderr_N, area_m2, fd_per_area_Pa, fd_per_area_stderr_Pa."""
        e = self.edges_m
        err = np.zeros_like(self.drag_N) if self.drag_stderr_N is None else self.drag_stderr_N
        cols = [e[:-1], e[1:], 0.5 * (e[:-1] + e[1:]), self.drag_N, err, self.area_m2, self.fd_per_area_Pa,
                self.fd_per_area_stderr_Pa]
        head = "x_lo_m,x_hi_m,x_mid_m,drag_N,drag_stderr_N,area_m2,fd_per_area_Pa,fd_per_area_stderr_Pa"
        with atomic_path(path) as tmp:
            np.savetxt(tmp, np.column_stack(cols), delimiter=",", header=head, comments="", fmt="%.9e")
