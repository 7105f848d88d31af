"""Start-up of the command line against numpy + numba's own import, in paired runs (issue 42, item 1).

    PYTHONPATH=src python benchmarks/timing/bench_startup.py [--repeats 7] [--particles 10000] [--src DIR]

Three commands, each a fresh process, run one after the other in every round (so the host's drift touches
all three alike): `python -c "import numpy, numba"` (the floor of any numba program), `vleo --help`, and a
`vleo dsmc` of the reference body (`vleo mesh --reference`, built once beforehand) with --particles
particles. One untimed `vleo dsmc` first warms numba's cache (a cold cache compiles for about a minute; the
script says so when that happened). Prints each command's median wall time over the rounds and the two
ratios help / (numpy + numba) and dsmc / (numpy + numba); the goals are 0.5 and 2. Written to
docs/benchmarks.md by hand, with date and machine; never asserted in tests."""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
VLEO = "import sys\nfrom vleo.cli import main\nsys.exit(main(sys.argv[1:]))"  # what the `vleo` script runs


def _env(src: str) -> dict:
    return dict(os.environ, PYTHONPATH=src + (os.pathsep + os.environ["PYTHONPATH"] if os.environ.get("PYTHONPATH")
                                              else ""))


def _wall(argv, env) -> float:
    t0 = time.perf_counter()
    res = subprocess.run(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    dt = time.perf_counter() - t0
    if res.returncode:
        raise RuntimeError(f"{argv[3:]} failed ({res.returncode}): {res.stderr[-2000:]}")
    return dt


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7, help="rounds of the three commands (default 7)")
    ap.add_argument("--particles", type=int, default=10_000, help="particles of the vleo dsmc run (default 1e4)")
    ap.add_argument("--src", default=str(ROOT / "src"),
                    help="the vleo source tree to time (default: this tree's src; another checkout's for a before/after)")
    args = ap.parse_args(argv)
    env = _env(args.src)
    py = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        mesh = Path(tmp) / "reference.stl"
        subprocess.run([py, "-c", VLEO, "mesh", "--reference", "--out", str(mesh)], env=env, check=True,
                       stdout=subprocess.DEVNULL)
        commands = {
            "numpy+numba": [py, "-c", "import numpy, numba"],
            "vleo --help": [py, "-c", VLEO, "--help"],
            "vleo dsmc": [py, "-c", VLEO, "dsmc", str(mesh), "--alpha-t", "1", "--g", "1", "--particles",
                          str(args.particles), "--seed", "1", "--out", str(Path(tmp) / "dsmc.json")],
        }
        warm = subprocess.run(commands["vleo dsmc"], env=env, capture_output=True, text=True)
        if warm.returncode:
            raise RuntimeError(warm.stderr[-2000:])
        if "compiling" in warm.stderr:
            print("(the warm-up run compiled the DSMC kernels: numba's cache was cold)")
        times = {name: [] for name in commands}
        for _ in range(args.repeats):
            for name, cmd in commands.items():
                times[name].append(_wall(cmd, env))
    med = {name: statistics.median(t) for name, t in times.items()}
    print(f"{args.repeats} paired rounds, {os.cpu_count()} CPUs, {sys.version.split()[0]}; medians (min-max), s:")
    for name, t in times.items():
        print(f"  {name:12s} {med[name]:.3f} ({min(t):.3f}-{max(t):.3f})")
    base = med["numpy+numba"]
    print(f"help / numpy+numba = {med['vleo --help'] / base:.2f} (goal <= 0.5)")
    print(f"dsmc / numpy+numba = {med['vleo dsmc'] / base:.2f} (goal <= 2)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
