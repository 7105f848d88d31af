"""Panel-model benchmark and validation (not a test): `python benchmarks/timing/bench_aero.py [--validate]`.

Speed: one attitude of an 81 920-panel icosphere; a 21 x 21 attitude database of a ~10 000-panel concave
ring(2) with shading; the whole `vleo aero` CLI process on that mesh. --validate: panel model vs DSMC
(>= 4e6 particles) on convex bodies and the measured difference on concave ones, as Markdown tables."""

from __future__ import annotations

import argparse
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "aero"))  # the test bodies (cone, box, cup)

from vleo.aero import AeroMesh, database, panel_loads, wall_table  # noqa: E402
from vleo.physics.atmosphere import Atmosphere  # noqa: E402
from vleo.walls import Surface  # noqa: E402

ATM = Atmosphere.paper_350km()
SURFACES = [(0.95, 0.95), (0.8, 0.8), (0.65, 0.65), (0.5, 1.0), (1.0, 0.3)]


def best_of(fn, repeat):
    """Best and median wall time, and the best CPU time of this process (on a shared VM the CPU time is
    the closer estimate of an idle machine's wall time: it excludes waiting for a core)."""
    times, cpu = [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        fn()
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return min(times), float(np.median(times)), min(cpu)


def fmt_times(best, med, cpu, unit="s"):
    k = 1e3 if unit == "ms" else 1.0
    return f"{k * best:.{1 if unit == 'ms' else 2}f} {unit} (median {k * med:.{1 if unit == 'ms' else 2}f}, CPU {k * cpu:.{1 if unit == 'ms' else 2}f})"


def ring_10k():
    from vleo.geometry.bodies import MeshResolution
    from vleo.geometry.build import ring_body

    return ring_body(2, resolution=MeshResolution(n_around=768))[0]


def speed(args):
    surface = Surface(0.95, 0.95)
    rows = []
    sphere = trimesh.creation.icosphere(6, radius=0.1)
    t = time.perf_counter()
    am = AeroMesh.from_mesh(sphere)
    t_prep = time.perf_counter() - t
    t = time.perf_counter()
    table = wall_table(ATM, surface)
    t_table = time.perf_counter() - t
    timing = best_of(lambda: panel_loads(am, ATM, surface, 7.0, 3.0, table=table), 20)
    rows.append((f"one attitude, {len(sphere.faces)}-panel icosphere (convex), prepared mesh + table",
                 fmt_times(*timing, unit="ms"), "< 20 ms"))
    rows.append(("  preparing that mesh (checks, convexity, frontal area) / tabulating the kernel (7 species)",
                 f"{t_prep:.2f} s / {t_table:.2f} s", "once"))
    ring = ring_10k()
    am_r = AeroMesh.from_mesh(ring)
    angles = np.arange(-10.0, 10.0 + 1e-9, 1.0)
    timing = best_of(lambda: database(am_r, ATM, surface, angles, angles, table=wall_table(ATM, surface)), 3)
    db = database(am_r, ATM, surface, angles, angles)
    rows.append((f"21 x 21 database, {len(ring.faces)}-panel ring(2) (concave, shaded, 1 ray per panel), "
                 f"incl. tabulation", fmt_times(*timing), "< 2 s"))
    with tempfile.TemporaryDirectory() as d:
        stl = Path(d) / "ring2.stl"
        ring.export(stl)
        cmd = [sys.executable, "-m", "vleo.cli", "aero", str(stl), "--alpha-t", "0.95", "--g", "0.95", "--aoa",
               "-10:10:1", "--sideslip", "-10:10:1", "--out", str(Path(d) / "db.csv")]
        env = dict(os.environ)
        times, cpu = [], []
        for _ in range(3):
            t = time.perf_counter()
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            subprocess.run(cmd, check=True, capture_output=True, env=env)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            times.append(time.perf_counter() - t)
            cpu.append(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime)
    rows.append(("whole CLI process, `vleo aero ring2.stl --aoa -10:10:1 --sideslip -10:10:1` (441 attitudes)",
                 fmt_times(min(times), float(np.median(times)), min(cpu)), "< 4 s"))
    print(f"Benchmark {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {platform.node()}, "
          f"{os.cpu_count()} CPUs, Python {platform.python_version()}, load average "
          f"{' '.join(f'{v:.1f}' for v in os.getloadavg())}; max shaded fraction of the ring database "
          f"{db['shaded_fraction'].max():.3f}\n")
    print("| what | time | goal |\n|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]} |")


def _fmt(v, e):
    return f"{v:.5e} ± {e:.1e}"


def validate(args):
    from bodies import box, cone, cup

    from vleo.dsmc import run_dsmc
    from vleo.geometry.build import reference_body, ring_body
    from vleo.physics.frames import side_direction

    n = args.particles
    print(f"\nPanel model (maxwell) vs DSMC, {n:.0e} particles per case, 32 batches, {args.threads} thread(s), "
          f"paper atmosphere, wall 300 K. Δ in DSMC standard errors (σ).\n")
    print("| body | χ / ° | α_T | g | DSMC drag / N | panel drag / N | Δ drag / σ | DSMC lift / N | panel lift / N "
          "| Δ lift / σ | max \\|Δ M_i\\| / σ |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    bodies = [("reference cylinder", reference_body()[0], 10.0), ("box 0.5×0.2×0.1", box(), 25.0),
              ("cone r 0.1, L 0.4", cone(), 15.0)]
    seed = 100
    for name, mesh, aoa in bodies:
        for alpha, g in SURFACES:
            s = Surface(alpha, g)
            p = panel_loads(mesh, ATM, s, aoa)
            d = run_dsmc(mesh, ATM, s, n, seed=seed, aoa_deg=aoa, threads=args.threads)
            seed += 1
            dm = np.max(np.abs(d.moment_Nm - p.moment_Nm) / d.moment_stderr_Nm)
            print(f"| {name} | {aoa:g} | {alpha} | {g} | {_fmt(d.drag_N, d.drag_stderr_N)} | {p.drag_N:.5e} | "
                  f"{(d.drag_N - p.drag_N) / d.drag_stderr_N:+.2f} | {_fmt(d.lift_N, d.lift_stderr_N)} | "
                  f"{p.lift_N:.5e} | {(d.lift_N - p.lift_N) / d.lift_stderr_N:+.2f} | {dm:.2f} |")
    # sideslip by rotating the mesh about +y by +beta (R u(0, beta) = +x, R s(0, beta) = +z)
    beta = 10.0
    rot = trimesh.transformations.rotation_matrix(np.radians(beta), [0, 1, 0])
    c = cone()
    turned = c.copy()
    turned.apply_transform(rot)
    s = Surface(0.8, 0.8)
    p = panel_loads(c, ATM, s, 0.0, beta)
    d = run_dsmc(turned, ATM, s, n, seed=seed, threads=args.threads)
    assert np.allclose(rot[:3, :3] @ side_direction(0, beta), [0, 0, 1])
    print(f"\nCone at sideslip β = {beta:g}° (DSMC: mesh rotated about +y by +β, zero attitude), α_T = g = 0.8: "
          f"drag {_fmt(d.drag_N, d.drag_stderr_N)} vs {p.drag_N:.5e} N "
          f"({(d.drag_N - p.drag_N) / d.drag_stderr_N:+.2f} σ); side force "
          f"{_fmt(d.force_N[2], d.force_stderr_N[2])} vs {p.side_N:.5e} N "
          f"({(d.force_N[2] - p.side_N) / d.force_stderr_N[2]:+.2f} σ).\n")
    print("Concave bodies (panel model: first-hit shading, 4×4 samples per panel, no multiple reflections):\n")
    print("| body | χ / ° | α_T = g | shaded fraction | DSMC drag / N | panel drag / N | panel − DSMC | "
          "DSMC lift / N | panel lift / N | multiple-hit fraction (DSMC) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, mesh in (("cup (opening upstream)", cup()), ("ring(2)", ring_body(2)[0])):
        for aoa in (0.0, 20.0):
            for ag in (0.95, 0.5):
                s = Surface(ag, ag)
                p = panel_loads(mesh, ATM, s, aoa, shading_samples=4)
                d = run_dsmc(mesh, ATM, s, n, seed=seed, aoa_deg=aoa, threads=args.threads)
                seed += 1
                print(f"| {name} | {aoa:g} | {ag} | {p.shaded_fraction:.3f} | {_fmt(d.drag_N, d.drag_stderr_N)} | "
                      f"{p.drag_N:.5e} | {100 * (p.drag_N / d.drag_N - 1):+.2f} % | "
                      f"{_fmt(d.lift_N, d.lift_stderr_N)} | {p.lift_N:.4e} | "
                      f"{d.hits['multiple_reflection_fraction']:.3f} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--validate", action="store_true", help="also run the panel-vs-DSMC tables")
    ap.add_argument("--only-validate", action="store_true", help="skip the speed figures")
    ap.add_argument("--particles", type=int, default=4_000_000)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args(argv)
    if not args.only_validate:
        speed(args)
    if args.validate or args.only_validate:
        validate(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
