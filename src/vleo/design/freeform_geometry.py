"""Convex polytopes with fixed outward unit normals, P(h) = {p : n_k . p <= h_k}: faces, areas, volume, the
volume Hessian (exact derivatives of the face areas) and a closed triangle mesh (docs/freeform.md).

For fixed normals the face areas are the gradient of the volume (Minkowski): dV/dh_k = A_k, and the second
derivatives are edge terms,

    dA_k/dh_j = l_kj / sin(t_kj)   (j adjacent to k),   dA_k/dh_k = -sum_j cos(t_kj) l_kj / sin(t_kj)      (1)

(l_kj the length of the edge between faces k and j, t_kj the angle between n_k and n_j): moving plane j
outwards by dh widens face k by dh / sin(t_kj) along that edge; moving plane k itself outwards shrinks it
by cot(t_kj) dh along every edge. Faces that do not touch the body (h_k above its support) have zero area
and zero derivatives. Eq. (1) holds wherever the combinatorics is locally constant (every vertex simple);
at a degenerate vertex it is one of the one-sided derivatives.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from scipy.optimize import linprog
from scipy.spatial import HalfspaceIntersection, cKDTree

from vleo.design.freeform_kernels import polytope_faces
from vleo.errors import VleoInputError

REL_TOL = 1e-9  # a vertex lies on plane k when |n_k . v - h_k| < REL_TOL * body size (qhull gives ~1e-15)


@dataclass
class Polytope:
    """Faces of P(h) with what the drag and its derivatives need."""

    normals: np.ndarray  # (K, 3) outward unit normals
    h: np.ndarray  # (K,) support values (plane offsets), m
    vertices: np.ndarray  # (nv, 3) distinct vertices, m
    faces: list  # per plane k: vertex indices of its polygon, counter-clockwise seen from outside ([] if none)
    areas: np.ndarray  # (K,) face areas, m^2
    volume_m3: float
    edges: dict  # (k, j) with k < j -> edge length, m

    @property
    def active(self) -> np.ndarray:
        return np.array([len(f) >= 3 for f in self.faces])

    def hessian(self) -> np.ndarray:
        """d A_k / d h_j, Eq. (1): the (symmetric) Hessian of the volume in h."""
        K = len(self.h)
        H = np.zeros((K, K))
        if not self.edges:
            return H
        kj = np.array(list(self.edges.keys()))
        length = np.array(list(self.edges.values()))
        nk, nj = self.normals[kj[:, 0]], self.normals[kj[:, 1]]
        c = np.einsum("ij,ij->i", nk, nj)
        s = np.linalg.norm(np.cross(nk, nj), axis=1)
        off = length / s
        np.add.at(H, (kj[:, 0], kj[:, 1]), off)
        np.add.at(H, (kj[:, 1], kj[:, 0]), off)
        np.add.at(H, (kj[:, 0], kj[:, 0]), -c * off)
        np.add.at(H, (kj[:, 1], kj[:, 1]), -c * off)
        return H

    def projected_area(self, direction) -> float:
        """Area of the shadow along `direction` (convex: half the sum of |n . d| A)."""
        d = np.asarray(direction, float)
        d = d / np.linalg.norm(d)
        return float(0.5 * np.sum(np.abs(self.normals @ d) * self.areas))

    @property
    def extent(self) -> np.ndarray:
        return np.ptp(self.vertices, axis=0)


def interior_point(normals, h, hint=None):
    """A point strictly inside P(h) and its depth (Chebyshev ball radius); `hint` is used when it is inside
    by more than 1e-6 of the largest |h| (saves the LP)."""
    scale = max(float(np.max(np.abs(h))), 1e-12)
    if hint is not None:
        depth = float(np.min(h - np.einsum("ij,j->i", normals, hint)))
        if depth > 1e-6 * scale:
            return np.asarray(hint, float), depth
    # Chebyshev centre: max r s.t. n_k . p + r <= h_k (|n_k| = 1)
    K = len(h)
    res = linprog(c=[0, 0, 0, -1.0], A_ub=np.hstack([normals, np.ones((K, 1))]), b_ub=h,
                  bounds=[(None, None)] * 3 + [(None, scale * 10)], method="highs")
    if res.status != 0 or res.x[3] <= 1e-9 * scale:
        raise VleoInputError("the planes enclose no body (empty or flat polytope): support values h "
                             f"from {np.min(h):.4g} to {np.max(h):.4g} m")
    return res.x[:3], float(res.x[3])


_FRAMES: dict = {}


def _face_frames(normals):
    """Per plane the in-plane basis (e1, e2) and the normals' cosines, n_k . n_j: they depend on the normals
    only, which an optimisation keeps fixed, so they are kept for the last normal set (one entry)."""
    key = normals.tobytes()
    if key not in _FRAMES:
        ref = np.where(np.abs(normals[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
        basis1 = np.cross(normals, ref)
        basis1 /= np.linalg.norm(basis1, axis=1)[:, None]
        basis2 = np.cross(normals, basis1)  # (e1, e2, n) right-handed: increasing angle = counter-clockwise from outside
        _FRAMES.clear()
        _FRAMES[key] = (basis1, basis2, np.einsum("ij,kj->ik", normals, normals))
    return _FRAMES[key]


def polytope(normals, h, hint=None) -> Polytope:
    """Vertices, face polygons, areas, volume and edges of P(h) = {p : normals @ p <= h}."""
    normals = np.asarray(normals, float)
    h = np.asarray(h, float)
    p0, _ = interior_point(normals, h, hint)
    hs = HalfspaceIntersection(np.hstack([normals, -h[:, None]]), p0)
    pts = hs.intersections
    size = float(np.ptp(pts, axis=0).max())
    tol = REL_TOL * max(size, 1e-12)
    # merge the copies qhull makes of a vertex where more than three planes meet
    pairs = cKDTree(pts).query_pairs(tol, output_type="ndarray")
    label = np.arange(len(pts))
    for _ in range(len(pairs)):  # label propagation to the smallest index of each cluster (few passes)
        lo = np.minimum(label[pairs[:, 0]], label[pairs[:, 1]])
        if np.all(label[pairs[:, 0]] == lo) and np.all(label[pairs[:, 1]] == lo):
            break
        np.minimum.at(label, pairs[:, 0], lo)
        np.minimum.at(label, pairs[:, 1], lo)
    _, first, inverse = np.unique(label, return_index=True, return_inverse=True)
    verts = pts[first]
    on = np.abs(np.einsum("vj,kj->vk", verts, normals) - h[None, :]) < tol  # (nv, K); einsum: no BLAS
    basis1, basis2, cos_nn = _face_frames(normals)
    # per face: vertices ordered by angle about their centroid, shoelace area, and each edge given to the
    # neighbour whose normal differs most from n_k (a plane that merely touches the edge does not bound a
    # face along it), stored once from the lower face index; numba kernel, bit-identical to the numpy loop
    areas, ring_len, rings, edge_k, edge_j, edge_len = polytope_faces(
        np.ascontiguousarray(verts), np.ascontiguousarray(on), basis1, basis2, cos_nn)
    rings, faces, e = rings.tolist(), [], 0
    for n in ring_len.tolist():
        faces.append(rings[e:e + n])
        e += n
    edges = {}
    for k, j, length in zip(edge_k.tolist(), edge_j.tolist(), edge_len.tolist()):
        edges[(k, j)] = edges.get((k, j), 0.0) + length
    volume = float(np.sum(h * areas) / 3.0 - (p0 @ (normals * areas[:, None]).sum(axis=0)) / 3.0)
    return Polytope(normals, h, verts, faces, areas, volume, edges)


def polytope_mesh(poly: Polytope) -> trimesh.Trimesh:
    """Closed, outward-wound triangle mesh: every face fanned from its centroid (no sliver triangles
    where vertices of a face edge are collinear)."""
    verts = [poly.vertices]
    tris = []
    nv = len(poly.vertices)
    for ring in poly.faces:
        if len(ring) < 3:
            continue
        verts.append(poly.vertices[ring].mean(axis=0)[None, :])
        for a, b in zip(ring, np.roll(ring, -1)):
            tris.append((nv, a, b))
        nv += 1
    mesh = trimesh.Trimesh(np.vstack(verts), np.array(tris, dtype=np.int64), process=False)
    return mesh


def freeform_mesh(normals, h) -> trimesh.Trimesh:
    """The closed triangle mesh of P(h) = {p : normals @ p <= h} (metres, as given)."""
    return polytope_mesh(polytope(normals, h))


# --- normal sets and symmetry ---------------------------------------------------------------------------

SYMMETRIES = ("axisymmetric", "quad", "mirror", "none")


def polar_angles(n_polar: int, tail_angle_deg: float | None):
    """Polar angles (degrees from the upstream direction -x) of the rings of normals: windward i 90/n_polar
    (i = 1 .. n_polar - 1), the side ring 90, and either the leeward rings 90 + i 90/n_polar (no tail) or the
    single tail ring 90 + tail angle."""
    wind = [90.0 * i / n_polar for i in range(1, n_polar)]
    lee = [90.0 + tail_angle_deg] if tail_angle_deg is not None else [90.0 + 90.0 * i / n_polar
                                                                       for i in range(1, n_polar)]
    return np.array(wind + [90.0] + lee)


def normal_set(n_polar: int, n_azimuth: int, tail_angle_deg: float | None = None):
    """Outward unit normals: -x (nose), +x (base), then rings (polar angle from -x) x azimuths
    phi_j = 360 j / n_azimuth. Returns normals (K, 3), polar angle (K,) and azimuth index (K,) (-1 for +-x)."""
    theta = np.radians(polar_angles(n_polar, tail_angle_deg))
    phi = 2.0 * np.pi * np.arange(n_azimuth) / n_azimuth
    normals = [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
    pol, az = [0.0, 180.0], [-1, -1]
    for t in theta:
        for j, f in enumerate(phi):
            normals.append([-np.cos(t), np.sin(t) * np.cos(f), np.sin(t) * np.sin(f)])
            pol.append(float(np.degrees(t)))
            az.append(j)
    return np.array(normals), np.array(pol), np.array(az)


def _rot_x(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def symmetry_generators(symmetry: str, n_azimuth: int):
    my = np.diag([1.0, -1.0, 1.0])  # left/right mirror (y -> -y)
    mz = np.diag([1.0, 1.0, -1.0])  # up/down mirror (z -> -z)
    if symmetry == "none":
        return []
    if symmetry == "mirror":
        return [my, mz]
    if symmetry == "quad":
        return [_rot_x(np.pi / 2), my]
    if symmetry == "axisymmetric":
        return [_rot_x(2.0 * np.pi / n_azimuth), my]
    raise VleoInputError(f"unknown symmetry {symmetry!r} (use one of {', '.join(map(repr, SYMMETRIES))})")


def symmetry_groups(normals, symmetry: str, n_azimuth: int) -> np.ndarray:
    """Group index per normal: normals mapped onto each other by the symmetry share one support value.
    The normal set must be closed under the symmetry (e.g. quad needs n_azimuth a multiple of 4)."""
    gens = symmetry_generators(symmetry, n_azimuth)
    K = len(normals)
    parent = np.arange(K)

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for g in gens:
        image = normals @ g.T
        d = np.abs(image[:, None, :] - normals[None, :, :]).max(axis=2)
        match = np.argmin(d, axis=1)
        if np.any(d[np.arange(K), match] > 1e-9):
            raise VleoInputError(f"symmetry {symmetry!r} needs n_azimuth compatible with it "
                                 f"(quad: a multiple of 4, mirror: even), got n_azimuth = {n_azimuth}")
        for i, m in enumerate(match):
            a, b = find(i), find(int(m))
            if a != b:
                parent[max(a, b)] = min(a, b)
    roots = np.array([find(i) for i in range(K)])
    _, groups = np.unique(roots, return_inverse=True)
    return groups
