"""Panel loads of a triangle mesh in a free-molecular free stream: `panel_loads(...) -> AeroLoads`. Closed shells
as they are; an open sheet (vleo.geometry.intake) is two-sided: each of its triangles is two panels, one per side."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import trimesh

from vleo.aero.shading import lit_panels, panel_samples, ray_intersector
from vleo.errors import VleoInputError
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.frames import flow_direction, lift_direction, side_direction, wind_frame
from vleo.physics.sentman import panel_forces
from vleo.walls import WALL_LAWS, CllSurface, Surface
from vleo.walls.maxwell_table import WallTable
from vleo.walls.panel import panel_totals

# the panel models: every wall law's exact stress (vleo.walls), and Sentman's approximations of the Maxwell wall
# ("sentman": a fraction g diffuse at alpha_T = 1, the rest specular; "appendix_b": the paper's sigma, sigma')
SENTMAN_MODELS = ("sentman", "appendix_b")
MODELS = tuple(WALL_LAWS) + SENTMAN_MODELS
DEPRECATED_MODELS = {"piclas": "maxwell"}  # the Maxwell wall's exact panel model, as it was called before
SHADING = ("auto", "on", "off")
CP_MIN_TRANSVERSE = 1e-9  # |F_transverse| / |F| below this: no line of action across the axis, cp_x = nan


@dataclass
class AeroMesh:
    """A body's panels (closed shells, and both sides of every open sheet) with what every attitude reuses: panel geometry, convexity, default references and
    the ray intersector (built on first use)."""

    mesh: trimesh.Trimesh
    centroids: np.ndarray
    normals: np.ndarray
    areas: np.ndarray
    convex: bool
    volume_centroid_m: np.ndarray
    frontal_area_m2: float  # projected area along +x (the zero-attitude free stream): default A_ref
    length_x_m: float  # extent along x: default L_ref
    _intersector: object = field(default=None, repr=False)
    _samples: dict = field(default_factory=dict, repr=False)
    _local: object = field(default=None, repr=False)

    @property
    def local_mesh(self) -> tuple[trimesh.Trimesh, np.ndarray]:
        """The mesh moved near the origin when it lies far out (`vleo.geometry.mesh_checks.far_offset`), and the
        offset: the ray tests run in float32 (Embree), which a body 1e6 m out loses to rounding."""
        if self._local is None:
            from vleo.geometry.mesh_checks import far_offset

            shift = far_offset(self.mesh.vertices)
            local = self.mesh
            if shift.any():
                local = self.mesh.copy()
                local.apply_translation(-shift)
            self._local = (local, shift)
        return self._local

    @classmethod
    def from_mesh(cls, mesh) -> AeroMesh:
        from vleo.geometry.convexity import is_convex
        from vleo.geometry.flow_facts import projected_area
        from vleo.geometry.intake import accept_body, body_center_mass, doubled_sheets
        from vleo.geometry.mesh_io import as_trimesh

        if isinstance(mesh, AeroMesh):
            return mesh
        body = accept_body(as_trimesh(mesh))
        tm = doubled_sheets(body)  # a two-sided sheet: one panel per side, each seeing the flow on its side
        return cls(tm, np.ascontiguousarray(tm.triangles_center), np.ascontiguousarray(tm.face_normals),
                   np.ascontiguousarray(tm.area_faces), is_convex(body),
                   body_center_mass(body), projected_area(body, [1.0, 0.0, 0.0]),
                   float(np.ptp(tm.vertices[:, 0])))

    @property
    def intersector(self):
        if self._intersector is None:
            self._intersector = ray_intersector(self.local_mesh[0])
        return self._intersector

    def samples(self, per_edge: int):
        """Shading sample points (where the body lies) and lifted ray origins (in the frame of `intersector`,
        `local_mesh`), per panel (cached per sample count)."""
        if per_edge not in self._samples:
            local, shift = self.local_mesh
            pts, lifted = panel_samples(local, per_edge)
            self._samples[per_edge] = (pts + shift if shift.any() else pts, lifted)
        return self._samples[per_edge]

    @property
    def bounds(self) -> np.ndarray:
        return self.mesh.bounds


@dataclass
class AeroLoads:
    """Loads at one attitude (SI; body axes of vleo.physics.frames). Coefficients on q A_ref (forces) and
    q A_ref L_ref (moments); c_roll = M_x, c_pitch = M_z, c_yaw = M_y (frames.py)."""

    model: str
    aoa_deg: float
    sideslip_deg: float
    force_N: np.ndarray
    moment_Nm: np.ndarray
    ref_point_m: np.ndarray
    drag_N: float
    lift_N: float
    side_N: float
    q_Pa: float
    a_ref_m2: float
    l_ref_m: float
    cp_x_m: float
    heat_W: float
    shaded_fraction: float
    convex: bool
    panel_force_N: np.ndarray = field(repr=False)
    pressure_Pa: np.ndarray = field(repr=False)
    shear_Pa: np.ndarray = field(repr=False)
    lit_fraction: np.ndarray = field(repr=False)

    @property
    def cd(self) -> float:
        return self.drag_N / (self.q_Pa * self.a_ref_m2)

    @property
    def cl(self) -> float:
        return self.lift_N / (self.q_Pa * self.a_ref_m2)

    @property
    def cs(self) -> float:
        return self.side_N / (self.q_Pa * self.a_ref_m2)

    @property
    def force_coefficients(self) -> np.ndarray:
        """(cx, cy, cz): body-axis force on q A_ref."""
        return self.force_N / (self.q_Pa * self.a_ref_m2)

    @property
    def moment_coefficients(self) -> np.ndarray:
        """(c_roll, c_yaw, c_pitch) = (M_x, M_y, M_z) / (q A_ref L_ref), in body-axis order."""
        return self.moment_Nm / (self.q_Pa * self.a_ref_m2 * self.l_ref_m)

    def row(self) -> dict:
        """One database row (the CSV contract of `vleo aero`)."""
        cf, cm = self.force_coefficients, self.moment_coefficients
        return {"aoa_deg": self.aoa_deg, "sideslip_deg": self.sideslip_deg,
                "fx_N": self.force_N[0], "fy_N": self.force_N[1], "fz_N": self.force_N[2],
                "mx_Nm": self.moment_Nm[0], "my_Nm": self.moment_Nm[1], "mz_Nm": self.moment_Nm[2],
                "drag_N": self.drag_N, "lift_N": self.lift_N, "side_N": self.side_N,
                "cd": self.cd, "cl": self.cl, "cs": self.cs, "cx": cf[0], "cy": cf[1], "cz": cf[2],
                "c_roll": cm[0], "c_pitch": cm[2], "c_yaw": cm[1],
                "a_ref_m2": self.a_ref_m2, "l_ref_m": self.l_ref_m, "cp_x_m": self.cp_x_m,
                "shaded_fraction": self.shaded_fraction, "heat_W": self.heat_W}


def centre_of_pressure_x(force, moment, ref_point) -> float:
    """x where the resultant's line of action crosses the body axis (the line through ref_point along x).

    About the axis point r0 + xi x the transverse moment is (M_y + xi F_z, M_z - xi F_y); the xi that
    zeroes it (least squares when the line misses the axis) is (M_z F_y - M_y F_z) / (F_y^2 + F_z^2).
    nan when the transverse force vanishes (a purely axial resultant has no such point)."""
    _, fy, fz = force
    ft2 = fy * fy + fz * fz
    if ft2 <= (CP_MIN_TRANSVERSE * np.linalg.norm(force)) ** 2 or ft2 == 0.0:
        return float("nan")
    return float(ref_point[0] + (moment[2] * fy - moment[1] * fz) / ft2)


def canonical_model(model: str) -> str:
    """The panel model's name with the deprecated aliases (DEPRECATED_MODELS) mapped; VleoInputError if unknown."""
    model = DEPRECATED_MODELS.get(model, model)
    _check_choice("model", model, MODELS)
    return model


def _check_choice(name, value, allowed):
    if value not in allowed:
        raise VleoInputError(f"unknown {name} {value!r} (use one of {', '.join(map(repr, allowed))})")


def _shading_mode(shading) -> str:
    if shading is True:
        return "on"
    if shading is False or shading is None:
        return "off"
    _check_choice("shading", shading, SHADING)
    return shading


def check_model_surface(model, surface) -> None:
    """A wall law's model takes that law's parameters (e.g. "cll" a CllSurface); the Sentman models a Maxwell
    Surface."""
    law = WALL_LAWS.get(model, WALL_LAWS["maxwell"])
    if not isinstance(surface, law.surface_type):
        args = ", ".join(p.name for p in law.parameters)
        raise VleoInputError(f"model {model!r} needs a {law.surface_type.__name__}({args}) (the {law.name} wall; "
                             f"each wall law's parameters go with its own model)")


def panel_loads(mesh, atm: Atmosphere, surface: Surface | CllSurface, aoa_deg: float = 0.0, sideslip_deg: float = 0.0,
                model: str = "maxwell", ref_point=None, a_ref_m2: float | None = None,
                l_ref_m: float | None = None, shading="auto", shading_samples: int = 1,
                table: WallTable | None = None) -> AeroLoads:
    """Free-molecular loads of a closed mesh (trimesh.Trimesh, (vertices, faces), a path or an AeroMesh).

    model: a wall law of vleo.walls, its exact panel stress: "maxwell" (PICLas Maxwell wall, vleo.walls.maxwell;
        "piclas" is its deprecated alias) or "cll" (Cercignani-Lampis-Lord, `surface` a CllSurface; docs/cll.md;
        heat not modelled: nan); or a Sentman approximation of the Maxwell wall: "sentman" (alpha_T = 1) or
        "appendix_b" (Sentman with the paper's Appendix-B sigma, sigma').
    ref_point: moment reference point, m (default: the volume centroid).
    a_ref_m2, l_ref_m: default frontal area along +x and body length along x.
    shading: "auto" (ray-cast unless the mesh is convex), "on" (always), "off" (never).
    shading_samples: sample points per panel edge (1: the centroid; k: k^2 equal-area samples).
    table: a WallTable of (atm, surface) to reuse across attitudes (maxwell only).
    """
    model = canonical_model(model)
    check_model_surface(model, surface)
    mode = _shading_mode(shading)
    for name, v in (("angle of attack", aoa_deg), ("sideslip", sideslip_deg)):
        if not np.isfinite(v):
            raise VleoInputError(f"{name} must be finite, got {v!r}")
    if int(shading_samples) != shading_samples or shading_samples < 1:
        raise VleoInputError(f"shading_samples must be an integer >= 1, got {shading_samples!r}")
    am = AeroMesh.from_mesh(mesh)
    ref = am.volume_centroid_m if ref_point is None else np.asarray(ref_point, dtype=float)
    if ref.shape != (3,) or not np.all(np.isfinite(ref)):
        raise VleoInputError(f"reference point must be 3 finite numbers, got {ref_point!r}")
    a_ref = am.frontal_area_m2 if a_ref_m2 is None else float(a_ref_m2)
    l_ref = am.length_x_m if l_ref_m is None else float(l_ref_m)
    for name, v in (("reference area", a_ref), ("reference length", l_ref)):
        if not np.isfinite(v) or v <= 0:
            raise VleoInputError(f"{name} must be > 0, got {v!r}")

    u = flow_direction(aoa_deg, sideslip_deg)
    lit = np.ones(len(am.areas))
    centres = am.centroids
    shaded = 0.0
    if mode == "on" or (mode == "auto" and not am.convex):
        # only panels facing the drift are shaded; back faces keep their (thermal) flux, see docs/aero.md
        front = np.nonzero(am.normals @ u < 0.0)[0]  # cos(incidence) = -u.n > 0
        frac, lit_centre = lit_panels(am.samples(int(shading_samples)), u, front, am.intersector)
        lit[front] = frac
        centres = centres.copy()
        centres[front] = lit_centre
        front_area = am.areas[front].sum()
        shaded = float((am.areas[front] * (1.0 - frac)).sum() / front_area) if front_area > 0 else 0.0

    rot = wind_frame(aoa_deg, sideslip_deg)  # rot @ u = +x: the free stream of the models that fly along +x only
    if model in WALL_LAWS:
        forces, pressure, shear, force, moment, heat = WALL_LAWS[model].panel_stress(
            am.normals, am.areas, lit, centres, u, ref, rot, atm, surface, table)
    else:
        # vleo.physics.sentman flies along flow_direction(aoa) only: the body turned so the free stream is +x (the
        # models are isotropic about n)
        forces = panel_forces(am.normals @ rot.T, am.areas * lit, atm, surface, 0.0, model) @ rot
        forces, pressure, shear, force, moment, heat = panel_totals(am.normals, am.areas, forces, centres, ref)
    return AeroLoads(model=model, aoa_deg=float(aoa_deg), sideslip_deg=float(sideslip_deg), force_N=force,
                     moment_Nm=moment, ref_point_m=ref, drag_N=float(force @ u),
                     lift_N=float(force @ lift_direction(aoa_deg, sideslip_deg)),
                     side_N=float(force @ side_direction(aoa_deg, sideslip_deg)), q_Pa=atm.dynamic_pressure_Pa,
                     a_ref_m2=a_ref, l_ref_m=l_ref, cp_x_m=centre_of_pressure_x(force, moment, ref),
                     heat_W=float(heat), shaded_fraction=shaded, convex=am.convex, panel_force_N=forces,
                     pressure_Pa=pressure, shear_Pa=shear, lit_fraction=lit)
