"""Bring your own satellite: a user's mesh file (STL, OBJ, PLY) checked, normalised to the study's body frame
and written like the study's own bodies (binary STL in metres + JSON facts), so that it goes through the same
DSMC, lifetime and tables.

Orientation convention (the study's body frame, `vleo.physics.frames`): after normalisation the body lies
along +x with its nose at x = 0, and at zero attitude the free stream moves along +x (the body flies towards
-x). `axis` names the axis *of the user's file* that points from the nose to the tail, i.e. the direction
in which the gas streams over the body (the opposite of the flight direction). The mesh is first turned by
`rotate_deg` = [rx, ry, rz] (degrees, about the file's x, then y, then z axis, through the file's origin),
then scaled to metres (`units`), then turned so that `axis` becomes +x, then shifted along x so that its
most upstream point is at x = 0 (y and z are kept). `cg` (in the file's frame and units) follows the same
transformation and becomes the moment reference point of the DSMC.

The axis turn is the smallest rotation that takes `axis` to +x (about z for +-y and -x, about y for +-z); it
only permutes coordinates and flips signs, so it is exact in floating point: a file turned by a signed
permutation and described by the matching `axis` gives bit-identical vertices, and therefore bit-identical
DSMC numbers with the same seed.

Hygiene (each a `VleoInputError` naming the body and the file, exit 2 in the workflow before any job runs):
missing or unreadable file, no triangles, non-finite coordinates, a size that looks like the wrong unit,
degenerate (zero-area) triangles, open edges (count and where), edges shared by more than two triangles,
winding that cannot be made consistent and outward, zero volume. Inconsistent winding and inside-out meshes
are repaired when that is unambiguous (closed and orientable), with a note. Meshes of more than
`FINE_MESH_FACES` triangles are accepted with a warning that gives the expected memory.
"""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh

from vleo.errors import VleoInputError
from vleo.geometry.mesh_checks import DEGENERATE_REL_AREA, ZERO_VOLUME_REL  # the rules of every command's meshes
from vleo.geometry.meshinfo import mesh_info

USER_PREFIX = "user-"
NAME_RE = re.compile(r"^[a-z0-9]+(-[a-z0-9]+)*$")
# metres per file unit
UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "in": 0.0254}
UNIT_DIVISORS = {"mm": 1000.0, "cm": 100.0}  # divide (correctly rounded) rather than multiply by 1e-3
MAX_SIZE_M = 50.0  # a larger satellite is almost certainly a file in millimetres
MIN_SIZE_M = 5e-3  # a smaller one is almost certainly a file in metres read as millimetres
FINE_MESH_FACES = 1_000_000
BYTES_PER_FACE = 1200  # about: trimesh's arrays and caches, the BVH and the DSMC's per-slot triangle tallies
FORMATS = (".stl", ".obj", ".ply")
# signed permutations (new coordinate i = sign_i * old[index_i]): the smallest turn taking `axis` to +x
AXIS_TURNS = {
    "+x": ((0, 1, 2), (1, 1, 1)),
    "-x": ((0, 1, 2), (-1, -1, 1)),  # 180 deg about z
    "+y": ((1, 0, 2), (1, -1, 1)),  # -90 deg about z: (x, y, z) -> (y, -x, z)
    "-y": ((1, 0, 2), (-1, 1, 1)),  # +90 deg about z: (x, y, z) -> (-y, x, z)
    "+z": ((2, 1, 0), (1, 1, -1)),  # +90 deg about y: (x, y, z) -> (z, y, -x)
    "-z": ((2, 1, 0), (-1, 1, 1)),  # -90 deg about y: (x, y, z) -> (-z, y, x)
}


def body_id(name: str) -> str:
    return f"{USER_PREFIX}{name}"


@dataclass(frozen=True)
class UserBodySpec:
    """One entry of the config block `custom_bodies` (see workflow/schemas/config.schema.yaml)."""

    name: str
    mesh: str
    units: str = "auto"
    axis: str = "+x"
    rotate_deg: tuple = (0.0, 0.0, 0.0)
    mass_kg: float = 4.0
    cg: tuple | None = None  # None: the volume centroid
    a_ref_m2: float | None = None  # None: the projected area along the flow
    l_ref_m: float | None = None  # None: the length along the flow
    label: str = ""
    surfaces: tuple | None = None  # None: grid.surfaces
    aoa_deg: tuple | None = None  # None: grid.aoa_deg
    repair: bool = True
    notes: tuple = field(default=(), compare=False)

    @property
    def body_id(self) -> str:
        return body_id(self.name)

    @property
    def where(self) -> str:
        return f"custom_bodies.{self.name} ({self.mesh!r})"

    def geometry_params(self) -> dict:
        """What the normalised mesh and its facts depend on (the mesh rule's params; no mass or label, so a new
        mass reruns only the lifetime steps)."""
        return {"units": self.units, "axis": self.axis, "rotate_deg": [float(a) for a in self.rotate_deg],
                "cg": None if self.cg is None else [float(c) for c in self.cg],
                "a_ref_m2": self.a_ref_m2, "l_ref_m": self.l_ref_m, "repair": bool(self.repair)}


def _auto_or_positive(where: str, key: str, value) -> float | None:
    if value is None or value == "auto":
        return None
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise VleoInputError(f"{where}: {key} must be 'auto' or a number > 0, got {value!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise VleoInputError(f"{where}: {key} must be 'auto' or a number > 0, got {value!r}")
    return v


def _floats(where: str, key: str, value, n: int = 3) -> tuple:
    try:
        out = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise VleoInputError(f"{where}: {key} must be a list of {n} numbers, got {value!r}") from None
    if len(out) != n or not all(math.isfinite(v) for v in out):
        raise VleoInputError(f"{where}: {key} must be a list of {n} finite numbers, got {value!r}")
    return out


def parse_custom_bodies(block: dict | None, default_mass_kg: float = 4.0) -> list[UserBodySpec]:
    """The config block `custom_bodies` -> specs, with the checks the schema cannot express (exit 2)."""
    specs = []
    for name, entry in (block or {}).items():
        where = f"custom_bodies.{name}"
        if not isinstance(name, str) or not NAME_RE.match(name) or len(name) > 40:
            raise VleoInputError(f"{where}: a body name is lower-case letters, digits and single '-' "
                                 f"(at most 40 characters), got {name!r}")
        if not isinstance(entry, dict) or not entry.get("mesh"):
            raise VleoInputError(f"{where}: needs `mesh: path/to/file.stl|obj|ply`")
        where = f"{where} ({str(entry['mesh'])!r})"
        units = entry.get("units", "auto")
        if units != "auto" and units not in UNITS:
            raise VleoInputError(f"{where}: units must be auto or one of {sorted(UNITS)}, got {units!r}")
        axis = entry.get("axis", "+x")
        if axis not in AXIS_TURNS:
            raise VleoInputError(f"{where}: axis must be one of {sorted(AXIS_TURNS)}, got {axis!r}")
        mass = entry.get("mass_kg", default_mass_kg)
        try:
            mass = float(mass)
        except (TypeError, ValueError):
            raise VleoInputError(f"{where}: mass_kg must be a number > 0, got {mass!r}") from None
        if not (math.isfinite(mass) and mass > 0):
            raise VleoInputError(f"{where}: mass_kg must be > 0, got {mass!r}")
        cg = entry.get("cg", "centroid")
        cg = None if cg in (None, "centroid") else _floats(where, "cg", cg)
        surfaces = entry.get("surfaces")
        aoa = entry.get("aoa_deg")
        specs.append(UserBodySpec(
            name=name, mesh=str(entry["mesh"]), units=units, axis=axis,
            rotate_deg=_floats(where, "rotate_deg", entry.get("rotate_deg", [0, 0, 0])), mass_kg=mass, cg=cg,
            a_ref_m2=_auto_or_positive(where, "a_ref_m2", entry.get("a_ref_m2", "auto")),
            l_ref_m=_auto_or_positive(where, "l_ref_m", entry.get("l_ref_m", "auto")),
            label=str(entry.get("label") or name),
            surfaces=None if surfaces is None else tuple(float(s) for s in surfaces),
            aoa_deg=None if aoa is None else tuple(float(a) for a in aoa),
            repair=bool(entry.get("repair", True))))
    return specs


# --- reading and hygiene ---


def _fmt_point(p, unit: str) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in p) + f") {unit}"


def read_raw_mesh(path, where: str) -> trimesh.Trimesh:
    """The file's triangles as they are (no merging, no repair), one Trimesh (a scene's parts concatenated)."""
    path = Path(path)
    if not path.is_file():
        raise VleoInputError(f"{where}: mesh file does not exist")
    if path.suffix.lower() not in FORMATS:
        raise VleoInputError(f"{where}: unsupported mesh format {path.suffix!r} (STL, OBJ or PLY)")
    try:
        loaded = trimesh.load(path, process=False, force="mesh")
    except Exception as exc:  # trimesh raises many types for unreadable files
        raise VleoInputError(f"{where}: cannot read the mesh file: {type(exc).__name__}: {exc}") from exc
    if isinstance(loaded, trimesh.Scene):  # pragma: no cover (force="mesh" concatenates)
        loaded = loaded.to_mesh()
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise VleoInputError(f"{where}: the file has no triangles")
    return loaded


def check_and_repair(raw: trimesh.Trimesh, where: str, unit: str = "file units", repair: bool = True):
    """Hygiene of a raw mesh -> (closed outward trimesh with merged vertices, notes). Raises VleoInputError."""
    notes = []
    v = np.asarray(raw.vertices, dtype=float)
    bad = ~np.isfinite(v).all(axis=1)
    if bad.any():
        used = np.unique(raw.faces[np.isin(raw.faces, np.nonzero(bad)[0]).any(axis=1)].ravel())
        raise VleoInputError(f"{where}: {int(bad.sum())} vertices have NaN or infinite coordinates "
                             f"(used by triangles around vertex ids {used[:5].tolist()})")
    mesh = trimesh.Trimesh(v, np.asarray(raw.faces, dtype=np.int64), process=True)
    lo, hi = mesh.bounds
    diag2 = float(np.sum((hi - lo) ** 2))
    if diag2 == 0.0:
        raise VleoInputError(f"{where}: all vertices coincide (zero size)")
    areas = mesh.area_faces
    degenerate = areas <= DEGENERATE_REL_AREA * diag2
    if degenerate.any():
        c = mesh.triangles_center[np.nonzero(degenerate)[0][0]]
        raise VleoInputError(f"{where}: {int(degenerate.sum())} degenerate (zero-area) triangles, the first at "
                             f"{_fmt_point(c, unit)}; remove them in the CAD/mesh tool and export again")
    edges = mesh.edges_sorted
    _, counts = np.unique(edges, axis=0, return_counts=True)
    uniq = np.unique(edges, axis=0)
    open_edges = uniq[counts == 1]
    if len(open_edges):
        pts = mesh.vertices[open_edges.ravel()]
        raise VleoInputError(
            f"{where}: not watertight: {len(open_edges)} open edges (used by one triangle only) between "
            f"{_fmt_point(pts.min(axis=0), unit)} and {_fmt_point(pts.max(axis=0), unit)}, the first at "
            f"{_fmt_point(pts[:2].mean(axis=0), unit)}; close the holes (the DSMC needs a closed surface)")
    shared = uniq[counts > 2]
    if len(shared):
        p = mesh.vertices[shared[0]].mean(axis=0)
        raise VleoInputError(f"{where}: {len(shared)} edges are shared by more than two triangles (non-manifold), "
                             f"the first at {_fmt_point(p, unit)}; export separate closed solids or their union")
    if not mesh.is_winding_consistent or mesh.volume < 0:
        if not repair:
            raise VleoInputError(f"{where}: inconsistent or inward triangle winding (repair: false)")
        was_consistent = mesh.is_winding_consistent
        trimesh.repair.fix_normals(mesh, multibody=True)
        if not mesh.is_winding_consistent:
            raise VleoInputError(f"{where}: triangle winding is inconsistent and cannot be fixed "
                                 f"(the surface is not orientable)")
        volumes = [b.volume for b in mesh.split(only_watertight=False)] if mesh.body_count > 1 else [mesh.volume]
        if min(volumes) <= 0:
            raise VleoInputError(f"{where}: the mesh is inside out and cannot be turned outward "
                                 f"(a part has volume {min(volumes):.3g} {unit}^3 after repair)")
        notes.append("triangle winding made consistent and outward" if not was_consistent
                     else "mesh was inside out (normals inward): all triangles flipped")
    box_volume = float(np.prod(np.maximum(hi - lo, 0.0)))
    if not abs(mesh.volume) > ZERO_VOLUME_REL * box_volume or mesh.volume <= 0:
        raise VleoInputError(f"{where}: the mesh encloses no volume ({mesh.volume:.3g} {unit}^3): "
                             f"a flat or doubled surface is not a body")
    return mesh, notes


def units_scale(extent: float, units: str, where: str) -> tuple[str, list]:
    """The unit of a file whose largest extent is `extent` (file units); refuses sizes that look wrong."""
    notes = []
    if units == "auto":
        units = "mm" if extent > MAX_SIZE_M else "m"
        notes.append(f"units auto: largest extent {extent:.6g} -> {units}")
    size_m = extent * UNITS[units]
    if size_m > MAX_SIZE_M:
        raise VleoInputError(f"{where}: the body would be {size_m:.4g} m across (units: {units}): that looks like "
                             f"millimetres; set `units: mm` (or `auto`)")
    if size_m < MIN_SIZE_M:
        raise VleoInputError(f"{where}: the body would be {size_m:.4g} m across (units: {units}): that looks like "
                             f"a file in metres; set `units: m` (or `auto`)")
    return units, notes


def _rotation_matrix(rotate_deg) -> np.ndarray:
    rx, ry, rz = (math.radians(a) for a in rotate_deg)
    cx, sx, cy, sy, cz, sz = math.cos(rx), math.sin(rx), math.cos(ry), math.sin(ry), math.cos(rz), math.sin(rz)
    r_x = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    r_y = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    r_z = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return r_z @ r_y @ r_x  # about x first, then y, then z (fixed axes)


class Transform:
    """File frame -> study body frame: rotate_deg, units, axis turn (exact), nose to x = 0."""

    def __init__(self, rotate_deg, units: str, axis: str, x_shift: float = 0.0):
        self.rotate_deg, self.units, self.axis, self.x_shift = tuple(rotate_deg), units, axis, x_shift

    def _pre_shift(self, p: np.ndarray) -> np.ndarray:
        p = np.array(p, dtype=float, copy=True)
        if any(a != 0.0 for a in self.rotate_deg):
            p = p @ _rotation_matrix(self.rotate_deg).T
        if self.units in UNIT_DIVISORS:
            p = p / UNIT_DIVISORS[self.units]
        elif UNITS[self.units] != 1.0:
            p = p * UNITS[self.units]
        idx, sign = AXIS_TURNS[self.axis]
        if self.axis != "+x":
            p = np.stack([sign[i] * p[..., idx[i]] for i in range(3)], axis=-1)
        return p

    def fit(self, vertices) -> Transform:
        self.x_shift = float(self._pre_shift(vertices)[:, 0].min())
        return self

    def __call__(self, p) -> np.ndarray:
        p = self._pre_shift(p)
        if self.x_shift != 0.0:
            p[..., 0] -= self.x_shift
        return p

    def as_dict(self) -> dict:
        return {"rotate_deg": list(self.rotate_deg), "units": self.units, "scale_to_m": UNITS[self.units],
                "axis": self.axis, "x_shift_m": self.x_shift}


def _sha256(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def fine_mesh_warning(spec: UserBodySpec, n_faces: int) -> str | None:
    if n_faces <= FINE_MESH_FACES:
        return None
    return (f"{spec.where}: {n_faces} triangles (> {FINE_MESH_FACES:g}): expect about "
            f"{n_faces * BYTES_PER_FACE / 2**30:.1f} GiB of memory per DSMC job and slow BVH builds; "
            f"consider decimating the mesh")


def normalise(spec: UserBodySpec, path=None):
    """Read, check and normalise the body of `spec` -> (mesh in the study frame, transform, notes).
    Raises VleoInputError naming the body and the file."""
    path = Path(path if path is not None else spec.mesh)
    where = spec.where
    raw = read_raw_mesh(path, where)
    v = np.asarray(raw.vertices, dtype=float)
    if not np.isfinite(v).all():
        check_and_repair(raw, where)  # raises with the count of non-finite vertices
    extent = float(np.max(v.max(axis=0) - v.min(axis=0)))
    units, notes = units_scale(extent, spec.units, where)
    mesh, repair_notes = check_and_repair(raw, where, unit=units, repair=spec.repair)
    notes += repair_notes
    transform = Transform(spec.rotate_deg, units, spec.axis).fit(mesh.vertices)
    out = trimesh.Trimesh(transform(mesh.vertices), mesh.faces, process=False)
    if not (out.is_watertight and out.is_winding_consistent and out.volume > 0):  # pragma: no cover
        raise VleoInputError(f"{where}: the normalised mesh is not closed and outward (internal error)")
    return out, transform, notes


def check_user_bodies(specs: list[UserBodySpec], skip_missing=()) -> list[str]:
    """Every check of every user body, for DAG construction (`snakemake -n`): raises VleoInputError on the
    first bad body, returns the notes and warnings (repairs, unit guesses, fine meshes). Files listed in
    `skip_missing` that do not exist yet (made by a rule of the workflow) are checked by their mesh job."""
    messages = []
    skip = {str(Path(p)) for p in skip_missing}
    for spec in specs:
        if str(Path(spec.mesh)) in skip and not Path(spec.mesh).exists():
            continue
        mesh, _, notes = normalise(spec)
        messages += [f"{spec.where}: {n}" for n in notes]
        warn = fine_mesh_warning(spec, len(mesh.faces))
        if warn:
            messages.append(warn)
    return messages


def user_body(spec: UserBodySpec, path=None):
    """The normalised mesh and its facts (the JSON sidecar of results/meshes/user-{name}.stl)."""
    path = Path(path if path is not None else spec.mesh)
    mesh, transform, notes = normalise(spec, path)
    info = mesh_info(mesh)
    cg = mesh.center_mass if spec.cg is None else transform(np.asarray(spec.cg, float)[None, :])[0]
    info.update(
        body="user", user_name=spec.name, shape="", tail_pct="",
        source_mesh=str(spec.mesh), source_sha256=_sha256(path), source_faces=int(len(mesh.faces)),
        transform=transform.as_dict(), units_given=spec.units, notes=notes,
        convex=bool(mesh.is_convex),
        a_ref_projected_m2=info["a_ref_m2"], a_ref_source="auto (projected on y-z)" if spec.a_ref_m2 is None
        else "config",
        l_ref_m=float(spec.l_ref_m if spec.l_ref_m is not None else info["length_m"]),
        l_ref_source="auto (length along x)" if spec.l_ref_m is None else "config",
        cg_m=[float(c) for c in cg], cg_source="volume centroid" if spec.cg is None else "config",
        moment_point_m=[float(c) for c in cg],
    )
    if spec.a_ref_m2 is not None:
        info["a_ref_m2"] = float(spec.a_ref_m2)
    warn = fine_mesh_warning(spec, len(mesh.faces))
    if warn:
        info["warnings"] = [warn]
    return mesh, info


def spec_from_params(name: str, mesh_path: str, params: dict) -> UserBodySpec:
    """The spec the mesh rule gets (its geometry params), back as a UserBodySpec."""
    p = dict(params)
    return parse_custom_bodies({name: {"mesh": mesh_path, **{k: v for k, v in p.items() if v is not None}}})[0]
