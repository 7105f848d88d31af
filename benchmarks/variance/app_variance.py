"""Variance per particle and CPU time of the appendage cases with and without variance reduction (not a test).

    NUMBA_NUM_THREADS=1 python benchmarks/variance/app_variance.py [--particles 400000] [--seeds 8] [--out v.json]
    # CPU per case, the study before / after (plain appendage runs, the base body variance-reduced at half N):
    NUMBA_NUM_THREADS=1 python benchmarks/variance/app_variance.py --particles 1000000 --seeds 4 --cases two-wing:30 \
        --surfaces 0.65 --settings none,base --base-vr wall+strata --base-share 0.5

For each appendage case type of the full study (config/config.yaml `appendages.configs`: `two-wing`, the
solar-array wings, and `shuttlecock`, the rear fins; plus a boom configuration that the study does not fly)
at a few cants and surfaces, `vleo.study.appendage_study.run_case` runs once with the plain estimator and
once with `variance_reduction = (wall, strata)`, on one thread. Per run type of the case it reports the
relative variance per particle v = N (stderr / value)^2 (N = the particles behind that error bar):

- `total`: the all-reflections drag (N = particles; batches)
- `first`: the first-hit-only drag (N = particles; batches)
- `mr`: the multiple-reflection drag, paired per-batch difference, relative to the total drag (N = particles)
- `part_<kind>`: the drag of each kind of part from the `seeds` independent runs (N = particles, split)
- `base`: the bare base body's drag (N = its particles, `--base-share` x particles; batches)

and the CPU seconds (process time) of each run type and of the case. v from B batches is uncertain by about
sqrt(2 / (B - 1)) (32 batches: +-25 %), from S seeds by sqrt(2 / (S - 1)) (8 seeds: +-53 %).
Meshes: vleo.geometry's reference body at its default resolution with the study's appendage specs."""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

CONFIGS = {  # as config/config.yaml appendages.configs (the boom one is extra: no boom case in the study)
    "two-wing": {"wings": {"span_m": 0.2, "chord_m": 0.1, "thickness_m": 0.002, "count": 2, "hinge_x_m": 0.4,
                           "azimuth_deg": 0.0}},
    "shuttlecock": {"fins": {"count": 4, "length_m": 0.1, "width_m": 0.05, "thickness_m": 0.002,
                             "azimuth_deg": 45.0}},
    "boom": {"booms": [{"length_m": 0.3, "diameter_m": 0.01, "direction": [0, 0, 1], "origin_m": [0.25, 0, 0]}]},
}
CASES = [("two-wing", 0), ("two-wing", 60), ("shuttlecock", 45), ("shuttlecock", 75), ("boom", 0)]
SURFACES = (0.95, 0.20, 0.0)
SETTINGS = {"none": (), "wall": ("wall",), "wall,strata": ("wall", "strata"),
            "base": ()}  # "base": the plain estimator on the appendage mesh, --base-vr / --base-share on the base


def timed_run(log):
    """run_dsmc that records each call's CPU time under its run type (full / first / part / base)."""
    from vleo.dsmc.api import run_dsmc

    def run(mesh, atm, surface, n, seed=0, **kw):
        t0 = time.process_time()
        res = run_dsmc(mesh, atm, surface, n, seed=seed, **kw)
        kind = "first" if kw.get("max_reflections") == 1 else (
            "total" if seed < 1000 else "part" if seed < 2000 else "base")
        log[kind] = log.get(kind, 0.0) + time.process_time() - t0
        return res

    return run


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=400_000)
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--batches", type=int, default=32)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--aoa", type=float, default=0.0)
    ap.add_argument("--only", default=None, help="comma-separated configuration names")
    ap.add_argument("--surfaces", default=None, help="comma-separated alpha_T = g values")
    ap.add_argument("--settings", default="none,wall,wall+strata", help="plus-joined techniques, comma-separated")
    ap.add_argument("--after-particles", type=int, default=None,
                    help="particles of the variance-reduced settings (default: --particles)")
    ap.add_argument("--cases", default=None, help="comma-separated config:cant (default: all of CASES)")
    ap.add_argument("--base-vr", default=None, help="plus-joined techniques of the bare base body's run "
                    "(default: those of the case); 'none' for the plain estimator")
    ap.add_argument("--base-share", type=float, default=1.0, help="base body particles / particles")
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)

    from vleo.geometry.build import reference_body
    from vleo.physics.atmosphere import Atmosphere
    from vleo.study.appendage_study import KINDS, build_mesh, run_case
    from vleo.walls import Surface

    atm = Atmosphere.paper_350km()
    base, base_info = reference_body()
    surfaces = SURFACES if args.surfaces is None else tuple(float(s) for s in args.surfaces.split(","))
    only = None if args.only is None else set(args.only.split(","))
    n = int(args.particles)
    rows = []
    settings = [x.replace("+", ",") for x in args.settings.split(",")]
    base_vr = None if args.base_vr is None else tuple(t for t in args.base_vr.split("+") if t != "none")
    cases = CASES if args.cases is None else [(c.split(":")[0], int(c.split(":")[1])) for c in args.cases.split(",")]
    for cfg, cant in cases:
        if only is not None and cfg not in only:
            continue
        mesh, info = build_mesh(base, base_info, CONFIGS[cfg], cant)
        for s in surfaces:
            for label in settings:
                vr = SETTINGS[label]
                n = int(args.particles if not vr or args.after_particles is None else args.after_particles)
                after = bool(vr) or label == "base"
                n_base = int(round(args.base_share * n)) if after else n
                if label == "wall" and s == 0.0:
                    continue  # g = 0: the wall tally is the sampled one, so "wall" is "none" to the bit
                log = {}
                t0 = time.process_time()
                r = run_case(mesh, info["face_part"], info["part_names"], atm, Surface(s, s, 300.0), args.aoa, n,
                             args.seeds, args.seed, args.batches, 1, info["a_ref_m2"], base_mesh=base,
                             base_a_ref_m2=base_info["a_ref_m2"], run=timed_run(log), variance_reduction=vr,
                             base_particles=n_base, base_variance_reduction=base_vr if after else ())
                cpu = time.process_time() - t0
                v = {"total": n * (r["drag_dsmc_stderr_N"] / r["drag_dsmc_N"]) ** 2,
                     "first": n * (r["drag_first_hit_dsmc_stderr_N"] / r["drag_first_hit_dsmc_N"]) ** 2,
                     "mr": n * (r["multi_reflection_stderr_pct"] / 100.0) ** 2,
                     "base": n_base * (r["drag_base_dsmc_stderr_N"] / r["drag_base_dsmc_N"]) ** 2}
                for k in KINDS:
                    if r[f"drag_{k}_N"] != 0.0:
                        v[f"part_{k}"] = n * (r[f"drag_{k}_stderr_N"] / r[f"drag_{k}_N"]) ** 2
                row = {"config": cfg, "cant_deg": cant, "surface": s, "aoa_deg": args.aoa, "setting": label,
                       "base_setting": "as case" if base_vr is None else ",".join(base_vr) or "none",
                       "base_particles": n_base, "drag_base_N": r["drag_base_dsmc_N"],
                       "drag_base_stderr_N": r["drag_base_dsmc_stderr_N"],
                       "base_vs_panel_sigma": (r["drag_base_dsmc_N"] - r["drag_base_panel_N"]) / r["drag_base_dsmc_stderr_N"],
                       "mr_stderr_pp": r["multi_reflection_stderr_pct"],
                       "particles": n, "seeds": args.seeds, "batches": args.batches, "v": v, "cpu_s": cpu,
                       "cpu_s_by_run": log, "drag_N": r["drag_dsmc_N"], "drag_stderr_N": r["drag_dsmc_stderr_N"],
                       "first_hit_N": r["drag_first_hit_dsmc_N"], "panel_N": r["drag_panel_N"],
                       "first_hit_vs_panel_sigma": (r["drag_first_hit_dsmc_N"] - r["drag_panel_N"])
                       / r["drag_first_hit_dsmc_stderr_N"],
                       "mr_pct": r["multi_reflection_pct"], "mr_stderr_pct": r["multi_reflection_stderr_pct"],
                       "parts_sum_vs_total": (sum(r[f"drag_{k}_N"] for k in KINDS) - r["drag_dsmc_N"])
                       / r["drag_dsmc_N"]}
                rows.append(row)
                print(json.dumps({k: (np.round(x, 4).tolist() if isinstance(x, float) else x)
                                  for k, x in row.items()}), flush=True)
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()
