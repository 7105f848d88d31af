"""The workflow's side of the free-form optimisation (config `freeform`, library `vleo.design.freeform`):
the spec of one design from the config, and the rows of the resolution / multi-start study.

The library owns the parametrisation, the constraints and the optimiser; this module only translates the
study's config into its `FreeformSpec.from_config` dict and reads its results back."""

from __future__ import annotations

import math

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


def result_row(result: dict, surface: float, tail_pct: int, resolution: tuple[int, int]) -> dict:
    """One row of the resolution / multi-start table from an optimum's JSON (FreeformResult.to_json plus
    the optimise step's `workflow` block: CPU and wall time)."""
    m, wf = result["metrics"], result.get("workflow", {})
    best = float(m["drag_N"])
    starts = [float(r["drag_N"]) for r in result.get("starts", [])]
    ok = [v for v in starts if math.isfinite(v)]
    return {"alpha_t=g": f"{float(surface):.2f}", "tail_pct": int(tail_pct), "n_polar": int(resolution[0]),
            "n_azimuth": int(resolution[1]), "n_planes": len(result["h"]), "n_faces": int(m["n_faces"]),
            "drag_N": best, "drag_vs_cylinder_pct": float(m["drag_vs_cylinder_pct"]),
            "frontal_area_m2": float(m["frontal_area_m2"]), "volume_m3": float(m["volume_m3"]),
            "length_m": float(m["length_m"]), "converged": bool(m["converged"]), "n_starts": len(starts),
            "starts_failed": len(starts) - len(ok),
            "starts_within_0.1pct": sum(1 for v in ok if v <= best * 1.001),
            "worst_start_pct": 100.0 * (max(ok) / best - 1.0) if ok else float("nan"),
            "cpu_s": float(wf.get("cpu_s", float("nan"))), "wall_s": float(m["wall_s"])}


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
    from vleo.design.freeform import FreeformResult

    return FreeformResult.from_json({k: v for k, v in design.items() if k != "workflow"})


def freeform_body_mesh(design: dict, length_m: float, volume_m3: float):
    """The optimum's closed convex mesh in the study frame (nose at x = 0, flow along +x: the library's
    polytope translated along x only) and its facts: mesh_info plus the constraint errors against the
    study's L and V and the convex-hull excess volume (0 for a convex body up to rounding)."""

    from vleo.geometry.meshinfo import mesh_info

    res = load_result(design)
    mesh = res.mesh()  # the closed convex triangle mesh of P(h)
    mesh.apply_translation([-float(mesh.bounds[0, 0]), 0.0, 0.0])
    spec = design.get("spec", {})
    info = mesh_info(mesh)
    info.update(body="freeform", shape="", tail_pct=int(round(100 * float(spec.get("tail_fraction", 0.0)))),
                alpha_t=float(design["alpha_t"]), g=float(design["g"]),
                converged=bool(design["metrics"]["converged"]),
                panel_drag_N=float(design["metrics"]["drag_N"]),
                symmetry=spec.get("symmetry", ""), n_polar=spec.get("n_polar"), n_azimuth=spec.get("n_azimuth"),
                payload=spec.get("payload"), n_planes=int(len(res.h)),
                target_volume_m3=float(volume_m3), target_length_m=float(length_m),
                volume_rel_error=info["volume_m3"] / volume_m3 - 1.0,
                length_rel_error=info["length_m"] / length_m - 1.0,
                hull_volume_excess=float(mesh.convex_hull.volume / mesh.volume - 1.0))
    return mesh, info


def optimise_to_json(spec_cfg: dict, atmosphere_json, surface: float, wall_temperature_K: float, out_json, log=None):
    """The optimise steps of the workflow: one design (FreeformSpec.from_config input) at alpha_T = g =
    `surface` in the study's free stream -> the library's JSON plus a `workflow` block (CPU and wall time,
    the config it came from)."""
    import resource
    import time

    from vleo.design.freeform import FreeformSpec, optimise_freeform
    from vleo.io import read_json, write_json
    from vleo.physics.atmosphere import Atmosphere
    from vleo.physics.surface import Surface

    spec = FreeformSpec.from_config(spec_cfg)
    atm = Atmosphere.from_table(read_json(atmosphere_json))
    cpu0, wall0 = resource.getrusage(resource.RUSAGE_SELF).ru_utime, time.perf_counter()
    result = optimise_freeform(spec, atm, Surface(float(surface), float(surface), float(wall_temperature_K)))
    cpu_s = resource.getrusage(resource.RUSAGE_SELF).ru_utime - cpu0
    data = result.to_json()
    data["workflow"] = {"cpu_s": cpu_s, "wall_s": time.perf_counter() - wall0, "config": dict(spec_cfg)}
    write_json(out_json, data)
    if log is not None:
        m = data["metrics"]
        log.info("%s: drag %.6g N (%+.2f %% vs the constraint cylinder), %d faces, converged %s; starts %s; "
                 "%.1f s CPU", out_json, m["drag_N"], m["drag_vs_cylinder_pct"], m["n_faces"], m["converged"],
                 [(r["start"], r["drag_N"]) for r in result.starts], cpu_s)
    return data
