"""One body, end to end: mesh + the sidecar facts (mesh_info plus what it is and how it compares with
its analytic target). Used by `vleo mesh` and the workflow's mesh step; vleo.plots.bodies.write_with_png writes
a body with its rendering."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vleo import paper
from vleo.design.profile_io import SHAPES, profile_a_ref, profile_volume, read_profile_csv, validate_profile
from vleo.errors import VleoInputError
from vleo.geometry.bodies import MeshResolution, body_from_profile, reference_cylinder
from vleo.geometry.meshinfo import mesh_info
from vleo.geometry.rings import ring_design, ring_gas, ring_mesh, specular_drag_area, trace_meridional_rays


def _common(mesh, resolution, target_volume, target_length, analytic_a_ref, **extra):
    info = mesh_info(mesh)
    info.update(
        n_around=resolution.n_around, n_along=resolution.n_along,
        target_volume_m3=float(target_volume), target_length_m=float(target_length),
        volume_rel_error=info["volume_m3"] / target_volume - 1.0,
        length_rel_error=info["length_m"] / target_length - 1.0,
        a_ref_analytic_m2=float(analytic_a_ref),
        a_ref_rel_error=info["a_ref_m2"] / analytic_a_ref - 1.0,
    )
    info.update(extra)
    return info


def profile_body(x, f, shape: str, resolution: MeshResolution = MeshResolution(), tail_pct=None,
                 meta: dict | None = None):
    """Shape (a), (b) or (c) from profile arrays; the targets are the profile's own exact volume and length."""
    x, f = validate_profile(x, f)
    mesh = body_from_profile(x, f, shape, resolution)
    meta = dict(meta or {})
    info = _common(mesh, resolution, profile_volume(x, f, shape), x[-1], profile_a_ref(f, shape),
                   body="optimised", shape=shape,
                   tail_pct=tail_pct if tail_pct is not None else meta.get("tail_pct"),
                   f_max_m=float(f.max()), n_profile_nodes=int(len(x)),
                   profile_meta={k: v for k, v in meta.items() if isinstance(v, (int, float, str, bool))})
    if "a_ref_m2" in meta:
        info["a_ref_profile_sidecar_m2"] = float(meta["a_ref_m2"])
    return mesh, info


def profile_file_body(csv_path, shape: str | None = None, resolution: MeshResolution = MeshResolution()):
    """Mesh the optimiser's profile file (CSV `x_m,f_m` + JSON sidecar); shape from the sidecar unless given."""
    x, f, meta = read_profile_csv(csv_path)
    shape = shape or meta.get("shape")
    if shape not in SHAPES:
        raise VleoInputError(f"no valid shape for {csv_path}: give --shape a|b|c (sidecar says {shape!r})")
    mesh, info = profile_body(x, f, shape, resolution, meta.get("tail_pct"), meta)
    info["profile"] = Path(csv_path).name
    return mesh, info


def reference_body(length_m: float = paper.LENGTH_M, volume_m3: float = paper.VOLUME_M3, radius="constraint",
                   resolution: MeshResolution = MeshResolution()):
    """The reference cylinder; radius 'constraint' (r = sqrt(V/(pi L))), 'paper' (0.05 m) or metres."""
    if radius == "constraint" or radius is None:
        r = float(np.sqrt(volume_m3 / (np.pi * length_m)))
    elif radius == "paper":
        r = paper.REFERENCE_RADIUS_M
    else:
        try:
            r = float(radius)
        except (TypeError, ValueError):
            raise VleoInputError(f"reference radius must be 'constraint', 'paper' or metres, got {radius!r}") from None
    mesh = reference_cylinder(length_m, volume_m3, r, resolution)
    target_v = np.pi * r**2 * length_m
    info = _common(mesh, resolution, target_v, length_m, np.pi * r**2, body="reference", shape="", tail_pct=0,
                   radius_m=r, radius_rule=str(radius), constraint_volume_m3=float(volume_m3))
    return mesh, info


def ring_body(kind: int, length_m: float = paper.LENGTH_M, volume_m3: float = paper.VOLUME_M3,
              resolution: MeshResolution = MeshResolution(), atm=None, **design_kw):
    """Ring (1), (2) or (3) solved for L and V, with its ray check and the paper's A_ref for comparison.

    atm: the free stream ring (2) is designed for and its specular C_d A_ref computed in (default: the
    paper's Table 3; the workflow passes the study's results/atmosphere.json)."""
    design = ring_design(int(kind), length_m, volume_m3, atm=atm, **design_kw)
    mesh = ring_mesh(design, resolution)
    y0, hits, final = trace_meridional_rays(design)
    bore = np.abs(y0) > design.throat_radius_m
    params = design.as_dict()
    params["specular_cda_m2"] = specular_drag_area(design, *ring_gas(atm))  # Cd A_ref at g = 0 (species >= 1 % mass)
    info = _common(mesh, resolution, volume_m3, length_m, design.a_ref_annulus_m2, body=f"ring{design.kind}",
                   shape="", tail_pct=0, ring=design.kind, ring_params=params,
                   ray_check={"n_rays": int(len(y0)), "reflections_min": int(hits[bore].min()),
                              "reflections_max": int(hits[bore].max()),
                              "max_exit_direction_error": float(np.abs(final - [1.0, 0.0]).max())})
    if design.kind == 2:
        info["paper_a_ref_m2"] = paper.RING2_A_REF_M2
    return mesh, info, design
