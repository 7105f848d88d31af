"""Per-job start-up cost of the workflow's steps, in CPU seconds of a fresh process (honest under load).

    PYTHONPATH=src python benchmarks/timing/bench_overhead.py [--repeat 3] [--no-dsmc]

1. A bare interpreter, and Snakemake's script preamble (what every `script:` job imports before our code).
2. Each adapter of workflow/scripts: its top-level imports alone, and which heavy packages they load.
3. A DSMC job's road to its first particle: imports, mesh load, then two tiny `run_dsmc` calls in one
   process; the first one includes loading every kernel from numba's on-disk cache and building the BVH,
   the second only the latter (so first - second ~ cache loading). Run it once before with a warm cache.
   The mesh (the reference body's STL, written beforehand by this process) is read as the DSMC adapters
   read it (`read_dsmc_mesh`, no trimesh) and, for comparison, with trimesh (`load_mesh`).
Figures are the minimum over --repeat runs of the child's own getrusage CPU time. Written to
docs/benchmarks.md by hand, with date, machine and load; never asserted in tests."""

from __future__ import annotations

import argparse
import ast
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("numpy", "scipy", "scipy.special", "scipy.spatial", "pandas", "numba", "trimesh", "matplotlib", "snakemake")

_CPU = "import resource as _r\ndef _cpu():\n    u = _r.getrusage(_r.RUSAGE_SELF)\n    return u.ru_utime + u.ru_stime\n"


def _child(code: str, repeat: int) -> dict:
    """Run `code` (which sets a dict `out`) in fresh interpreters; keep the run with the least CPU."""
    best = None
    env = dict(os.environ, NUMBA_NUM_THREADS=os.environ.get("NUMBA_NUM_THREADS", "1"), MPLBACKEND="Agg")
    for _ in range(repeat):
        src = (f"{_CPU}{code}\nimport json, sys\nout['heavy'] = [m for m in {HEAVY!r} if m in sys.modules]\n"
               "out['cpu_total'] = _cpu()\nprint(json.dumps(out))\n")
        r = subprocess.run([sys.executable, "-c", src], capture_output=True, text=True, cwd=ROOT, env=env)
        if r.returncode:
            raise RuntimeError(r.stderr[-2000:])
        out = json.loads(r.stdout.strip().splitlines()[-1])
        if best is None or out["cpu_total"] < best["cpu_total"]:
            best = out
    return best


def adapter_imports(repeat: int) -> list[dict]:
    rows = []
    for f in sorted((ROOT / "workflow/scripts").glob("*.py")):
        tree = ast.parse(f.read_text())
        imports = "\n".join(ast.unparse(n) for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom)))
        rows.append(dict(adapter=f.stem, **_child("out = {}\n" + imports, repeat)))
    return rows


DSMC = """
t0 = _cpu()
import numpy as np
from vleo.dsmc import run_dsmc
from vleo.geometry.mesh_io import {loader}
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface
t1 = _cpu()
t2 = _cpu()
mesh = {loader}({stl!r})
atm, surf = Atmosphere.paper_350km(), Surface(0.95, 0.95, 300.0)
t3 = _cpu()
from vleo.geometry.convexity import is_convex
is_convex(mesh)  # run_dsmc's convexity test, timed apart: for a ClosedMesh its qhull import is here
t3b = _cpu()
run_dsmc(mesh, atm, surf, 2000, seed=1, threads=1, batches=2)
t4 = _cpu()
run_dsmc(mesh, atm, surf, 2000, seed=1, threads=1, batches=2)
t5 = _cpu()
out = dict(start_to_main=t0, imports=t1 - t0, load_mesh=t3 - t2, convexity=t3b - t3, first_run_2000=t4 - t3b,
           second_run_2000=t5 - t4, to_first_trace=t0 + (t1 - t0) + (t3 - t2) + (t4 - t3))
"""


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-dsmc", action="store_true")
    ap.add_argument("--dsmc-only", action="store_true", help="only the DSMC job's road to its first particle")
    ap.add_argument("--loaders", default="read_dsmc_mesh,load_mesh",
                    help="mesh readers to time (load_mesh alone for a checkout without read_dsmc_mesh)")
    ap.add_argument("--json", help="also write the figures here")
    a = ap.parse_args(argv)
    res = {} if a.dsmc_only else {"python": _child("out = {}", a.repeat)["cpu_total"],
           "snakemake_preamble": _child("import pickle\nfrom snakemake.logging import logger\n"
                                        "from snakemake.iocontainers import Snakemake\nout = {}",
                                        a.repeat)["cpu_total"]}
    if not a.dsmc_only:
        print(f"bare python: {res['python']:.3f} s CPU; + Snakemake's script preamble: "
              f"{res['snakemake_preamble']:.3f} s")
        res["adapters"] = adapter_imports(a.repeat)
        print(f"{'adapter (top-level imports)':32s} {'CPU s':>6s}  heavy packages loaded")
        for r in res["adapters"]:
            print(f"{r['adapter']:32s} {r['cpu_total']:6.2f}  {' '.join(r['heavy'])}")
    if not a.no_dsmc:
        import tempfile

        from vleo.geometry.bodies import reference_cylinder
        from vleo.geometry.meshinfo import write_body

        stl = str(Path(tempfile.mkdtemp()) / "reference.stl")
        write_body(reference_cylinder(), stl)  # as the mesh steps write it: STL + JSON facts beside it
        for loader in a.loaders.split(","):
            d = res[f"dsmc_{loader}"] = _child(DSMC.format(loader=loader, stl=stl), a.repeat)
            print(f"DSMC job ({loader}), CPU s: " + ", ".join(f"{k} {v:.3f}" for k, v in d.items()
                                                             if isinstance(v, float)) + f"; heavy: {d['heavy']}")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
