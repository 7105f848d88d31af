"""Every mesh of a study run read both ways: the DSMC's trimesh-free reader (vleo.geometry.mesh_io.read_dsmc_mesh) against
trimesh's (vleo.geometry.mesh_io.load_mesh). Exits 1 on the first array or fact that is not identical.

    PYTHONPATH=src python benchmarks/identity/mesh_equality.py [DIR or STL ...]   (default: results/meshes)

Compared bit for bit (np.array_equal, same dtype): vertices, faces, face normals, face areas, triangle
centres, bounds, area centroid, volume, centre of mass, and the converted `to_trimesh()`'s vertices, faces
and normals; equal: closed, consistently wound, Euler number, is_volume, and `is_convex` (qhull's volume for a
ClosedMesh, trimesh's hull mesh for a Trimesh, printed side by side). Run once by hand
(docs/speed.md); the unit test (tests/geometry/test_closed_mesh.py) covers a small set built in the test."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ARRAYS = ("vertices", "faces", "face_normals", "area_faces", "triangles_center", "bounds", "centroid",
          "center_mass")
FACTS = ("is_watertight", "is_winding_consistent", "euler_number", "is_volume")


def compare(path: Path) -> list[str]:
    from vleo.geometry.closed_mesh import ClosedMesh
    from vleo.geometry.convexity import CONVEX_TOL, is_convex
    from vleo.geometry.mesh_io import load_mesh, read_dsmc_mesh

    old, new = load_mesh(path), read_dsmc_mesh(path)
    bad = [] if isinstance(new, ClosedMesh) else ["not read by the trimesh-free reader"]
    for name in ARRAYS:
        a, b = np.asarray(getattr(old, name)), np.asarray(getattr(new, name))
        if a.dtype != b.dtype or not np.array_equal(a, b):
            bad.append(f"{name} differs (max |diff| {np.max(np.abs(a - b)) if a.shape == b.shape else 'shape'})")
    if float(old.volume) != float(new.volume):
        bad.append(f"volume {old.volume!r} != {new.volume!r}")
    bad += [f"{n}: {getattr(old, n)} != {getattr(new, n)}" for n in FACTS if getattr(old, n) != getattr(new, n)]
    conv_old = bool(old.euler_number == 2 and old.is_watertight and old.volume > 0
                    and old.convex_hull.volume - old.volume <= CONVEX_TOL * old.volume)
    conv_new = is_convex(new)
    if conv_old != conv_new:
        bad.append(f"is_convex {conv_old} (trimesh hull) != {conv_new} (ClosedMesh hull)")
    back = new.to_trimesh() if isinstance(new, ClosedMesh) else new
    for name in ("vertices", "faces", "face_normals", "area_faces"):
        if not np.array_equal(np.asarray(getattr(old, name)), np.asarray(getattr(back, name))):
            bad.append(f"to_trimesh().{name} differs")
    from vleo.geometry.convexity import convex_hull_volume

    hull_old, hull_new = float(old.convex_hull.volume), convex_hull_volume(new)
    print(f"{path.name:40s} {len(new.faces):7d} faces  convex {conv_new!s:5s}  hull excess "
          f"{hull_old / old.volume - 1:+.3e} (qhull) {hull_new / new.volume - 1:+.3e} (ClosedMesh)  "
          f"{'OK' if not bad else 'DIFFERS: ' + '; '.join(bad)}")
    return bad


def main(argv=None) -> int:
    args = [Path(a) for a in (argv if argv is not None else sys.argv[1:])] or [Path("results/meshes")]
    files = sorted(f for a in args for f in ([a] if a.is_file() else a.glob("*.stl")))
    if not files:
        print("no STL files found", file=sys.stderr)
        return 2
    n_bad = sum(bool(compare(f)) for f in files)
    print(f"{len(files)} meshes, {n_bad} differ")
    return 1 if n_bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
