"""Start-up of the command line against numpy + numba's own import, in paired runs (issue 42, item 1).

    PYTHONPATH=src python benchmarks/timing/bench_startup.py [--repeats 7] [--particles 10000] [--src DIR]

Three commands, each a fresh process, run one after the other in every round (so the host's drift touches
all three alike): `python -c "import numpy, numba"` (the floor of any numba program), `vleo --help`, and a
`vleo dsmc` of the reference body (`vleo mesh --reference`, built once beforehand) with --particles
particles. One untimed `vleo dsmc` first warms numba's cache (a cold cache compiles for about a minute; the
script says so when that happened). `--base DIR` times another checkout's `vleo --help` and `vleo dsmc` in the
same rounds (before/after). Prints each command's median wall and CPU time over the rounds and the two
ratios help / (numpy + numba) and dsmc / (numpy + numba) (of the medians, and the median of each round's ratio);
the goals are 0.5 and 2. Written to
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
    """The children's environment: `src` first on the path, bytecode written as a user's Python does (an
    environment that sets PYTHONDONTWRITEBYTECODE recompiles every vleo module in every process, ~0.1 s)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    return dict(env, PYTHONPATH=src + (os.pathsep + os.environ["PYTHONPATH"] if os.environ.get("PYTHONPATH")
                                              else ""))


def _commands(py: str, mesh: Path, out: Path, particles: int) -> dict:
    return {
        "vleo --help": [py, "-c", VLEO, "--help"],
        "vleo dsmc": [py, "-c", VLEO, "dsmc", str(mesh), "--alpha-t", "1", "--g", "1", "--particles", str(particles),
                      "--seed", "1", "--out", str(out)],
    }


def _timed(argv, env) -> tuple[float, float]:
    """(wall, CPU) seconds of one run of argv: CPU is the child's own user + system time (os.wait4), the
    figure to read on a loaded host; wall is what a user waits."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode:
        raise RuntimeError(f"{argv[3:]} failed ({proc.returncode})")
    return wall, usage.ru_utime + usage.ru_stime


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7, help="rounds of the three commands (default 7)")
    ap.add_argument("--particles", type=int, default=10_000, help="particles of the vleo dsmc run (default 1e4)")
    ap.add_argument("--src", default=str(ROOT / "src"),
                    help="the vleo source tree to time (default: this tree's src)")
    ap.add_argument("--base", default=None,
                    help="another checkout's src (e.g. `git archive REV src | tar -x -C DIR`): its help and dsmc "
                         "runs join every round, for a before/after in the same rounds")
    args = ap.parse_args(argv)
    env = _env(args.src)
    py = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        mesh = Path(tmp) / "reference.stl"
        subprocess.run([py, "-c", VLEO, "mesh", "--reference", "--out", str(mesh)], env=env, check=True,
                       stdout=subprocess.DEVNULL)
        runs = {"numpy+numba": ([py, "-c", "import numpy, numba"], env)}
        runs.update({name: (cmd, env) for name, cmd in _commands(py, mesh, Path(tmp) / "d.json", args.particles).items()})
        if args.base:
            base_env = _env(args.base)
            runs.update({f"{name} (base)": (cmd, base_env)
                         for name, cmd in _commands(py, mesh, Path(tmp) / "b.json", args.particles).items()})
        for name in [n for n in runs if "dsmc" in n]:  # warm numba's cache (a cold one compiles ~1 min)
            cmd, e = runs[name]
            t0 = time.perf_counter()
            warm = subprocess.run(cmd, env=e, capture_output=True, text=True)
            if warm.returncode:
                raise RuntimeError(warm.stderr[-2000:])
            if time.perf_counter() - t0 > 20:
                print(f"(the warm-up of {name} compiled its kernels: numba's cache was cold)")
        times = {name: [] for name in runs}
        cpu = {name: [] for name in runs}
        for _ in range(args.repeats):
            for name, (cmd, e) in runs.items():
                wall, used = _timed(cmd, e)
                times[name].append(wall)
                cpu[name].append(used)
    med = {name: statistics.median(t) for name, t in times.items()}
    med_cpu = {name: statistics.median(t) for name, t in cpu.items()}
    print(f"{args.repeats} paired rounds, {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f}, Python "
          f"{sys.version.split()[0]}; medians (min-max), s:")
    for name, t in times.items():
        print(f"  {name:18s} wall {med[name]:.3f} ({min(t):.3f}-{max(t):.3f})  CPU {med_cpu[name]:.3f}")
    goals = {"vleo --help": 0.5, "vleo dsmc": 2.0}
    for tag in ("", " (base)") if args.base else ("",):
        for name, goal in goals.items():
            rounds = [a / b for a, b in zip(times[name + tag], times["numpy+numba"])]
            print(f"{name + tag} / numpy+numba: wall medians {med[name + tag] / med['numpy+numba']:.2f}, median of "
                  f"the rounds' ratios {statistics.median(rounds):.2f}, CPU medians "
                  f"{med_cpu[name + tag] / med_cpu['numpy+numba']:.2f} (goal <= {goal:g})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
