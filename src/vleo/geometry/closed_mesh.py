"""A closed triangle mesh without trimesh: a binary STL reader and the few mesh facts the DSMC uses (numpy
only: the DSMC reads its meshes with it, `vleo.geometry.mesh_io.read_dsmc_mesh`, and the mesh steps evaluate the DSMC's
convex test with it on the STL they write).

Why: `import trimesh` costs a DSMC job ~0.6-0.9 s CPU (it imports scipy, networkx, PIL, rtree), more than
the rest of its start-up; the DSMC needs only vertices, faces and a handful of derived arrays.

Bit-identity with the trimesh route (`vleo.geometry.mesh_io.load_mesh`: `trimesh.load_mesh(process=False)`, then
`process(validate=False)`) is the contract, since every DSMC number follows from these arrays:
- vertices that agree after rounding to 1e-8 m (trimesh's `tol.merge`) are one vertex, kept in the order
  of their first occurrence with that occurrence's coordinates; faces index them (int64);
- the face normals are the normalised edge cross products (zero where shorter than 1e-13), not the file's
  float32 normals, which trimesh's `load_mesh` does not keep either;
- areas, centres, bounds, volume and centre of mass are evaluated with the same numpy operations in the
  same order (the volume integrals are the divergence-theorem ones of D. Eberly, "Polyhedral mass
  properties", with the body first shifted to its sampled bounding-box centre);
- closedness and winding: every edge shared by exactly two faces, in opposite directions.
benchmarks/identity/mesh_equality.py checks all of this against trimesh on every mesh of a study run;
tests/geometry/test_closed_mesh.py on a set built in the test. Other formats (ASCII STL, OBJ, PLY, ...) keep
the trimesh route (`vleo.geometry.mesh_io.read_dsmc_mesh` falls back to it)."""

from __future__ import annotations

from functools import cached_property
from pathlib import Path

import numpy as np

MERGE_DIGITS = 8  # trimesh's tol.merge = 1e-8 (m): vertex positions are compared after rounding to it
_ZERO = 1e-13  # trimesh.util.TOL_ZERO: a cross product shorter than this has no normal
_STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("vertices", "<f4", (3, 3)), ("attributes", "<u2")])


def read_binary_stl(path) -> np.ndarray | None:
    """Corner coordinates (3n, 3) float64 of a binary STL file's n triangles; None if the file is not one
    (its header's triangle count does not match its length, or it has no triangles)."""
    return binary_stl_corners(Path(path).read_bytes())


def binary_stl_corners(data: bytes) -> np.ndarray | None:
    """read_binary_stl of a file's bytes."""
    if len(data) < 84:
        return None
    n = int.from_bytes(data[80:84], "little")
    if n == 0 or len(data) != 84 + _STL_RECORD.itemsize * n:
        return None
    rec = np.frombuffer(data, _STL_RECORD, count=n, offset=84)
    return np.asarray(rec["vertices"].reshape(-1, 3), np.float64, order="C")


def merge_vertices(corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(vertices, faces) from a triangle soup's corners (3n, 3): positions equal to 1e-8 m are one vertex,
    numbered in order of first occurrence."""
    keys = (corners * 10**MERGE_DIGITS).round().astype(np.int64)
    # equal keys next to each other; lexsort is stable, so each run of equal keys starts at its first occurrence.
    # Three integer columns sort faster than np.unique's rows of bytes (16 against 22-30 ms on a 31k-triangle
    # study body), and the groups are the same, hence the same vertices and faces
    by_key = np.lexsort((keys[:, 2], keys[:, 1], keys[:, 0]))
    sorted_keys = keys[by_key]
    head = np.empty(len(by_key), bool)
    head[:1] = True
    np.any(sorted_keys[1:] != sorted_keys[:-1], axis=1, out=head[1:])
    first = by_key[head]  # each merged vertex's first corner
    group = np.empty(len(by_key), np.int64)
    group[by_key] = np.cumsum(head) - 1
    order = first.argsort()  # vertices numbered in order of first occurrence
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return corners[first[order]], rank[group].reshape((-1, 3))


def _unit_rows(vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors (zero rows where the length is below _ZERO) and the mask of the valid rows."""
    norm = np.sqrt(np.dot(vectors * vectors, [1.0] * vectors.shape[1]))
    valid = norm > _ZERO
    norm[valid] **= -1
    unit = np.zeros_like(vectors)
    unit[valid] = (vectors * norm.reshape((-1, 1)))[valid]
    return unit, valid


def _cross(triangles: np.ndarray) -> np.ndarray:
    edges = triangles[:, 1:, :] - triangles[:, :2, :]  # (b - a, c - b)
    return np.cross(edges[:, 0], edges[:, 1])


class ClosedMesh:
    """A triangle mesh as the DSMC reads it (duck-types the trimesh.Trimesh attributes the DSMC uses).
    Arrays are read-only; derived ones are computed once."""

    hull_convex: bool | None = None  # the convex test's answer recorded beside the STL (read_dsmc_mesh), if known

    def __init__(self, vertices, faces):
        self.vertices = np.asarray(vertices, np.float64)
        self.faces = np.asarray(faces, np.int64)
        for a in (self.vertices, self.faces):
            a.flags.writeable = False

    @classmethod
    def from_corners(cls, corners: np.ndarray) -> ClosedMesh:
        """The mesh of a triangle soup's corners (3n, 3), vertices merged as trimesh merges them."""
        return cls(*merge_vertices(corners))

    def __repr__(self):
        return f"ClosedMesh({len(self.vertices)} vertices, {len(self.faces)} faces)"

    @cached_property
    def triangles(self) -> np.ndarray:
        return self.vertices[self.faces]

    @cached_property
    def triangles_cross(self) -> np.ndarray:
        return _cross(self.triangles)

    @cached_property
    def face_normals(self) -> np.ndarray:
        return _unit_rows(self.triangles_cross)[0]

    @cached_property
    def area_faces(self) -> np.ndarray:
        return np.sqrt((self.triangles_cross**2).sum(axis=1)) / 2.0

    @cached_property
    def triangles_center(self) -> np.ndarray:
        return self.triangles.mean(axis=1)

    @cached_property
    def referenced_vertices(self) -> np.ndarray:
        ref = np.zeros(len(self.vertices), dtype=bool)
        ref[self.faces] = True
        return ref

    @cached_property
    def bounds(self) -> np.ndarray:
        v = self.vertices[self.referenced_vertices]
        return np.array([v.min(axis=0), v.max(axis=0)])

    @cached_property
    def centroid(self) -> np.ndarray:
        return np.average(self.triangles_center, weights=self.area_faces, axis=0)

    @cached_property
    def _volume_and_center(self) -> tuple[float, np.ndarray]:
        tri = self.triangles
        sample = tri[:: len(tri) // 10 + 1].reshape((-1, 3))
        offset = (sample.min(axis=0) + sample.max(axis=0)) / 2.0  # shift first: less cancellation
        tri = tri - offset
        crosses = self.triangles_cross  # of the unshifted triangles (a translation leaves them unchanged)
        f1 = tri[:, 0, :] + tri[:, 1, :] + tri[:, 2, :]
        squares = tri[:, 0, :] ** 2 + tri[:, 1, :] ** 2
        f2 = squares + tri[:, 0, :] * tri[:, 1, :] + tri[:, 2, :] * f1
        integral = np.zeros((4, len(f1)))
        integral[0] = crosses[:, 0] * f1[:, 0]
        integral[1:4] = (crosses * f2).T
        integrated = integral.sum(axis=1) / np.array([6, 24, 24, 24], dtype=np.float64)
        volume = integrated[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            center = integrated[1:4] / volume
        return volume, center + offset

    @property
    def volume(self) -> float:
        return self._volume_and_center[0]

    @property
    def center_mass(self) -> np.ndarray:
        return self._volume_and_center[1]

    @cached_property
    def _edge_facts(self) -> tuple[bool, bool, int]:
        """(watertight, winding consistent, number of unique edges)."""
        edges = self.faces[:, [0, 1, 1, 2, 2, 0]].reshape((-1, 2))
        key = np.sort(edges, axis=1)
        order = np.lexsort((key[:, 1], key[:, 0]))
        k = key[order]
        start = np.flatnonzero(np.r_[True, (k[1:] != k[:-1]).any(axis=1)])
        count = np.diff(np.r_[start, len(k)])
        watertight = bool(len(edges) > 0 and (count == 2).all())
        pairs = start[count == 2]
        a, b = edges[order[pairs]], edges[order[pairs + 1]]
        winding = bool((a[:, 1] == b[:, 0]).all())  # the two faces run along their edge in opposite senses
        return watertight, winding, len(start)

    @property
    def is_watertight(self) -> bool:
        return len(self.faces) > 0 and self._edge_facts[0]

    @property
    def is_winding_consistent(self) -> bool:
        return len(self.faces) > 0 and self._edge_facts[1]

    @property
    def euler_number(self) -> int:
        return int(self.referenced_vertices.sum() - self._edge_facts[2] + len(self.faces))

    @property
    def is_volume(self) -> bool:
        return bool(self.is_watertight and self.is_winding_consistent and np.isfinite(self.center_mass).all()
                    and self.volume > 0.0)

    def to_trimesh(self):
        """The same mesh as a trimesh.Trimesh (imports trimesh: for the steps after the DSMC that need it)."""
        import trimesh

        from vleo.geometry.convexity import remember_convexity

        tm = trimesh.Trimesh(np.array(self.vertices), np.array(self.faces), process=False)
        remember_convexity(tm, self.hull_convex)  # the flag recorded beside the STL, if any, goes along
        return tm
