"""CPU time and numbers of one appendage case before / after issue 19's de-duplication (docs/appendages.md).

    NUMBA_NUM_THREADS=1 python benchmarks/app_case_cost.py [--particles 1000000] [--cases two-wing:30:0.65,...]

before: `run_case(n_seeds=4, base_mesh=..., base_particles=0.5 N, base_variance_reduction=[wall, strata])`
(the study until then: full run, first-hit run, 4 per-part seed runs, own bare-body run);
after: `run_case(n_seeds=0, base_result=...)` (full and first-hit run with face_groups; the bare body's drag
from the study's `dsmc` case, here run once per (surface, attitude) as that rule does:
`run_dsmc_to_precision` with config/config.yaml's dsmc block, and its CPU time printed beside, since the
workflow runs it once for all configurations and cants on that base).
Prints CPU s (time.process_time, one thread) and the per-kind drag, its error bar and the bare-body drag of
both, with the differences in combined standard errors."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import yaml

CONFIG = yaml.safe_load((Path(__file__).parents[1] / "config" / "config.yaml").read_text())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=CONFIG["appendages"]["particles"])
    ap.add_argument("--cases", default="two-wing:30:0.65,shuttlecock:60:0.00,two-wing:90:0.20")
    ap.add_argument("--aoa", type=float, default=0.0)
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)

    import numpy as np

    from vleo.dsmc.precision import run_dsmc_to_precision
    from vleo.geometry.build import reference_body
    from vleo.physics.atmosphere import Atmosphere
    from vleo.study.appendage_study import KINDS, build_mesh, run_case
    from vleo.walls import Surface

    d = CONFIG["dsmc"]
    atm = Atmosphere.paper_350km()
    base, base_info = reference_body()
    seed, batches, n = int(d["seed"]), int(d["batches"]), int(a.particles)
    rows = []
    warm = True
    for item in a.cases.split(","):
        cfg, cant, s = item.split(":")
        mesh, info = build_mesh(base, base_info, CONFIG["appendages"]["configs"][cfg], float(cant))
        surf = Surface(float(s), float(s), 300.0)
        args = (mesh, info["face_part"], info["part_names"], atm, surf, a.aoa, n)
        rest = (seed, batches, 1, info["a_ref_m2"])
        if warm:  # load the numba kernels once, outside the timings
            run_case(mesh, info["face_part"], info["part_names"], atm, surf, a.aoa, 40000, 0, seed, batches, 1,
                     info["a_ref_m2"])
            warm = False
        t0 = time.process_time()
        before = run_case(*args, 4, *rest, base_mesh=base, base_a_ref_m2=base_info["a_ref_m2"],
                          base_particles=n // 2, base_variance_reduction=("wall", "strata"))
        t1 = time.process_time()
        res, budget = run_dsmc_to_precision(base, atm, surf, d["target_cd_rel_stderr"], d["pilot_particles"],
                                            d["min_particles"], d["max_particles"], seed=seed, aoa_deg=a.aoa,
                                            batches=batches, threads=1, a_ref_m2=base_info["a_ref_m2"],
                                            variance_reduction=d["variance_reduction"])
        t2 = time.process_time()
        after = run_case(*args, 0, *rest, base_mesh=base, base_result=res.to_dict())
        t3 = time.process_time()
        row = {"case": item, "cpu_before_s": t1 - t0, "cpu_base_dsmc_s": t2 - t1, "cpu_after_s": t3 - t2,
               "base_dsmc_particles": res.n_particles}
        for k in (*KINDS, "base_dsmc", "dsmc"):
            key, ek = f"drag_{k}_N", f"drag_{k}_stderr_N"
            if before[key] == 0.0:
                continue
            comb = float(np.hypot(before[ek], after[ek]))
            row[k] = {"before": before[key], "before_err": before[ek], "after": after[key], "after_err": after[ek],
                      "diff_sigma": (after[key] - before[key]) / comb if comb else 0.0}
        cost = after["drag_dsmc_N"] - after["drag_base_dsmc_N"]
        row["drag_cost_after"] = {"N": cost, "err": float(np.hypot(after["drag_dsmc_stderr_N"],
                                                                   after["drag_base_dsmc_stderr_N"]))}
        cost_b = before["drag_dsmc_N"] - before["drag_base_dsmc_N"]
        row["drag_cost_before"] = {"N": cost_b, "err": float(np.hypot(before["drag_dsmc_stderr_N"],
                                                                      before["drag_base_dsmc_stderr_N"]))}
        rows.append(row)
        print(json.dumps(row), flush=True)
    if a.out:
        Path(a.out).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
