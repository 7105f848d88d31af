"""Benchmark of the profile optimiser: wall time per case on one core and sensitivity to n.

    python benchmarks/timing/bench_optimise.py [--n 40] [--repeats 3] [--out benchmarks/out]

For every case of the grid (alpha_T = g in {0.95, 0.80, 0.65} x shapes a, b, c x tails 0..75 %) it records
the median wall time of `repeats` runs at n, iterations, D, A_ref, and the same at 2n (sensitivity), plus
D and A_ref with the single-gas model (M = 0.0174 kg/mol). Writes optimise_bench.csv / .md under --out,
and an n sweep (10 .. 160) for the paper's headline cases as optimise_n_sweep.csv.

    python benchmarks/timing/bench_optimise.py --only-objective [--n 40]

times one evaluation of each objective with its gradient (paper D, body and piclas drag of shapes a, b, c;
the piclas wall table built beforehand, once per model) and prints a Markdown table (goal for piclas:
< 1 ms at n = 40).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")      # one core: SLSQP's small dense algebra
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from vleo.design.optimise import optimise_profile  # noqa: E402
from vleo.physics.atmosphere import Atmosphere  # noqa: E402
from vleo.study.tables import to_markdown  # noqa: E402

SURFACES = (0.95, 0.80, 0.65)


def run_case(a, shape, tail, atm, n, repeats=1, **kw):
    """Median wall and CPU (process) time of `repeats` runs; CPU time is robust to a shared machine."""
    times, cpu, m = [], [], None
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        m = optimise_profile(shape, tail, a, atm, n_sections=n, **kw).metadata
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    m["cpu_s"] = float(np.median(cpu))
    return float(np.median(times)), m


def objective_timing(n: int, atm, surface=0.95, tail=25.0, repeats=2000):
    """Median and CPU time per call of each objective with its gradient at n sections (tables built first)."""
    from vleo.design.layout import ProfileLayout
    from vleo.design.optimise import body_drag_function
    from vleo.design.profile_drag import DragModel, GasFlow
    from vleo.walls import Surface

    surf = Surface(surface, surface)
    lay = ProfileLayout(n, 0.5, tail)
    gas = GasFlow.from_atmosphere(atm, 300.0)
    f = 0.05 + 0.03 * np.sqrt(np.linspace(0.0, 1.0, n + 1))
    rows = []
    for section in ("appendix_b", "piclas"):
        t0 = time.perf_counter()
        model = DragModel(gas, surf, lay, section, atm)
        _ = model.B_nose  # builds the section model (the piclas wall table)
        setup = time.perf_counter() - t0
        fns = [("paper", "2D D", model.paper_D)] if section == "appendix_b" else []
        fns += [("body" if section == "appendix_b" else "piclas", shape, body_drag_function(model, shape))
                for shape in "abc"]
        for objective, shape, fn in fns:
            fn(f, gradient=True)
            times = []
            c0 = time.process_time()
            for _ in range(repeats):
                t1 = time.perf_counter()
                fn(f, gradient=True)
                times.append(time.perf_counter() - t1)
            cpu = (time.process_time() - c0) / repeats
            rows.append({"objective": objective, "shape": shape, "n": n, "median_us": 1e6 * float(np.median(times)),
                         "min_us": 1e6 * float(np.min(times)), "cpu_us": 1e6 * cpu, "setup_s": setup})
    return pd.DataFrame(rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--only-objective", action="store_true", help="time the objectives with gradient only")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="benchmarks/out")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    atm = Atmosphere.paper_350km()
    if args.only_objective:
        df = objective_timing(args.n, atm)
        print(f"load average {os.getloadavg()[0]:.1f}, Python {platform.python_version()}\n")
        print(to_markdown(df, floatfmt=".4g"))
        return
    optimise_profile("a", 0, 0.95, atm, n_sections=args.n)      # warm imports and caches
    rows = []
    for a in SURFACES:
        for shape in "abc":
            for tail in (0, 25, 50, 75):
                t1, m1 = run_case(a, shape, tail, atm, args.n, args.repeats)
                t2, m2 = run_case(a, shape, tail, atm, 2 * args.n)
                _, ms = run_case(a, shape, tail, atm, args.n, gas_model="single")
                rows.append({
                    "alpha_t=g": a, "shape": shape, "tail_pct": tail, "converged": m1["converged"],
                    "iterations": m1["iterations"], "wall_s": t1, "cpu_s": m1["cpu_s"], "wall_s_2n": t2,
                    "cpu_s_2n": m2["cpu_s"],
                    "D": m1["D"], "D_reference": m1["D_reference"], "D_reduction_pct": m1["D_reduction_pct"],
                    "a_ref_m2": m1["a_ref_m2"],
                    "dD_2n_rel": m2["D"] / m1["D"] - 1.0, "dAref_2n_rel": m2["a_ref_m2"] / m1["a_ref_m2"] - 1.0,
                    "dD_single_gas_rel": ms["D"] / m1["D"] - 1.0,
                    "dAref_single_gas_rel": ms["a_ref_m2"] / m1["a_ref_m2"] - 1.0,
                    "D_body_reduction_pct": m1.get("D_body_reduction_pct", np.nan),
                    "point_A_x_m": (m1["point_A"] or [np.nan])[0], "point_B_x_m": m1["point_B"][0],
                })
                print(f"{a} {shape} {tail:2d}: {t1 * 1e3:6.1f} ms ({m1['cpu_s'] * 1e3:6.1f} ms CPU), "
                      f"{m1['iterations']:3d} it, "
                      f"D {m1['D']:.5f} ({m1['D_reduction_pct']:+.2f} %), A_ref {m1['a_ref_m2']:.4e}", flush=True)
    df = pd.DataFrame(rows)
    df.to_csv(out / "optimise_bench.csv", index=False)
    head = (f"n = {args.n} (2n = {2 * args.n}), median of {args.repeats} runs, one thread, "
            f"{platform.processor() or platform.machine()}, Python {platform.python_version()}\n\n"
            f"load average at the end: {os.getloadavg()[0]:.1f}\n\n"
            f"wall time: median {df.wall_s.median() * 1e3:.0f} ms, max {df.wall_s.max() * 1e3:.0f} ms; "
            f"at 2n median {df.wall_s_2n.median() * 1e3:.0f} ms, max {df.wall_s_2n.max() * 1e3:.0f} ms\n\n"
            f"CPU time: median {df.cpu_s.median() * 1e3:.0f} ms, max {df.cpu_s.max() * 1e3:.0f} ms; "
            f"at 2n median {df.cpu_s_2n.median() * 1e3:.0f} ms, max {df.cpu_s_2n.max() * 1e3:.0f} ms\n\n")
    (out / "optimise_bench.md").write_text(head + to_markdown(df) + "\n")
    sweep = []
    for a, shape, tail in ((0.95, "a", 0), (0.95, "a", 25), (0.80, "a", 25), (0.65, "c", 25), (0.95, "a", 75)):
        for n in (10, 20, 40, 80, 160):
            t, m = run_case(a, shape, tail, atm, n)
            sweep.append({"alpha_t=g": a, "shape": shape, "tail_pct": tail, "n": n, "wall_s": t,
                          "cpu_s": m["cpu_s"],
                          "iterations": m["iterations"], "D": m["D"], "a_ref_m2": m["a_ref_m2"]})
    sw = pd.DataFrame(sweep)
    sw.to_csv(out / "optimise_n_sweep.csv", index=False)
    (out / "optimise_n_sweep.md").write_text(to_markdown(sw, floatfmt=".6g") + "\n")
    print(head)
    print(to_markdown(sw, floatfmt=".6g"))


if __name__ == "__main__":
    main()
