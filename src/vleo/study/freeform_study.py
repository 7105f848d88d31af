"""The workflow's side of the free-form optimisation (config `freeform`, library `vleo.design.freeform`):
the spec of one design from the config, and the rows of the resolution / multi-start study.

The library owns the parametrisation, the constraints and the optimiser; this module only translates the
study's config into its `FreeformSpec.from_config` dict and reads its results back."""

from __future__ import annotations

from vleo.physics.surface import Surface

# FreeformSpec.from_config keys taken from the config block as they are (the others are derived below)
SPEC_KEYS = ("symmetry", "n_polar", "n_azimuth", "tail_angle_deg", "payload", "chi_max_deg", "sideslip_max_deg",
             "n_attitudes", "starts", "seed")


def spec_config(ff: dict, body: dict, tail_pct: int, resolution: tuple[int, int] | None = None) -> dict:
    """`FreeformSpec.from_config` input of one design: the study's L and V (config `body`), the tail as a
    length fraction (config `freeform.tails` is in % of L, like the grid's), optionally another
    (n_polar, n_azimuth) for the resolution study."""
    cfg = {k: ff[k] for k in SPEC_KEYS if k in ff}
    cfg.update(length_m=float(body["length_m"]), volume_m3=float(body["volume_m3"]),
               tail_fraction=int(tail_pct) / 100.0)
    if resolution is not None:
        cfg.update(n_polar=int(resolution[0]), n_azimuth=int(resolution[1]))
    return cfg


def design_surface(alpha_t: float, g: float, wall_temperature_K: float) -> Surface:
    return Surface(float(alpha_t), float(g), float(wall_temperature_K))


def _get(obj, *names, default=float("nan")):
    """First attribute or key of `obj` among `names` (results are read from the library's JSON dict)."""
    for n in names:
        if isinstance(obj, dict) and n in obj:
            return obj[n]
        if hasattr(obj, n):
            return getattr(obj, n)
    return default


def result_row(result: dict, surface: float, tail_pct: int, resolution: tuple[int, int]) -> dict:
    """One row of the resolution / multi-start table from a result's JSON dict (FreeformResult.to_json)."""
    starts = _get(result, "start_objectives", "starts_objective", "start_drags_N", default=[]) or []
    starts = [float(v) for v in starts]
    best = float(_get(result, "drag_N", "objective_N", "objective"))
    row = {"alpha_t=g": f"{float(surface):.2f}", "tail_pct": int(tail_pct), "n_polar": int(resolution[0]),
           "n_azimuth": int(resolution[1]), "n_faces": int(_get(result, "n_faces", default=-1)),
           "n_params": int(_get(result, "n_params", "n_free", default=-1)),
           "drag_N": best, "cd": float(_get(result, "cd")), "a_ref_m2": float(_get(result, "a_ref_m2")),
           "volume_m3": float(_get(result, "volume_m3")), "length_m": float(_get(result, "length_m")),
           "n_starts": len(starts) or int(_get(result, "n_starts", "starts", default=1)),
           "starts_within_0.1pct": (sum(1 for v in starts if v <= best * 1.001) if starts else -1),
           "worst_start_pct": (100.0 * (max(starts) / best - 1.0) if starts else float("nan")),
           "wall_s": float(_get(result, "wall_s", "seconds")),
           "cpu_s": float(_get(result, "cpu_s", default=float("nan")))}
    return row


def resolution_table(rows: list[dict]):
    """The resolution study: per surface, each level's optimum and its change against the finest level."""
    import pandas as pd

    df = pd.DataFrame(rows)
    if df.empty:
        return df
    df = df.sort_values(["alpha_t=g", "tail_pct", "n_polar", "n_azimuth"], ascending=[False, True, True, True],
                        ignore_index=True)
    finest = df.groupby(["alpha_t=g", "tail_pct"])["drag_N"].transform("last")
    df["drag_vs_finest_pct"] = 100.0 * (df["drag_N"] / finest - 1.0)
    return df


def load_result(design: dict):
    """FreeformResult of an optimum's JSON dict (the optimise step's file: the library's JSON plus the
    workflow's `workflow` block)."""
    import json

    from vleo.design.freeform import FreeformResult

    data = {k: v for k, v in design.items() if k != "workflow"}
    return FreeformResult.from_json(json.dumps(data))


def freeform_body_mesh(design: dict, length_m: float, volume_m3: float):
    """The optimum's closed convex mesh in the study frame (nose at x = 0, flow along +x: the library's
    polytope translated along x only) and its facts: mesh_info plus the constraint errors against the
    study's L and V and the convex-hull excess volume (0 for a convex body up to rounding)."""
    import numpy as np

    from vleo.design.freeform import freeform_mesh
    from vleo.geometry.meshinfo import mesh_info

    res = load_result(design)
    mesh = freeform_mesh(np.asarray(res.normals, float), np.asarray(res.h, float))
    mesh.apply_translation([-float(mesh.bounds[0, 0]), 0.0, 0.0])
    wf = design.get("workflow", {})
    spec = wf.get("spec", {})
    info = mesh_info(mesh)
    info.update(body="freeform", shape="", tail_pct=int(round(100 * float(spec.get("tail_fraction", 0.0)))),
                alpha_t=float(wf.get("alpha_t", np.nan)), g=float(wf.get("g", np.nan)),
                symmetry=spec.get("symmetry", ""), n_polar=spec.get("n_polar"), n_azimuth=spec.get("n_azimuth"),
                payload=spec.get("payload"), n_planes=int(len(res.h)),
                target_volume_m3=float(volume_m3), target_length_m=float(length_m),
                volume_rel_error=info["volume_m3"] / volume_m3 - 1.0,
                length_rel_error=info["length_m"] / length_m - 1.0,
                hull_volume_excess=float(mesh.convex_hull.volume / mesh.volume - 1.0))
    return mesh, info
