"""`vleo compile`: compile every numba kernel of the study ahead, once per machine (numba caches the machine
code on disk; vleo.first_run). Each step is a tiny run of a command, in this process, that takes one road
through the kernels; its outputs go to a temporary directory that is removed afterwards."""

from __future__ import annotations

import contextlib
import io
import sys
import tempfile
import time
from pathlib import Path

from vleo import preflight as pf

# tiny runs: few particles (the compiled code is the same for any count), the reference body's wall
_WALL = ["--alpha-t", "1", "--g", "1"]
_DSMC = ["--particles", "2000", "--seed", "1", "--batches", "2"]


def steps(tmp: Path) -> list[tuple[str, list[str] | None]]:
    """(what, argv of `vleo` run in this process); argv None: build the large mesh."""
    ref = str(tmp / "reference.stl")
    large = str(tmp / "sphere.stl")
    return [
        ("the reference body's mesh", ["mesh", "--reference", "--out", ref]),
        ("DSMC kernels: Maxwell wall, surface, profile and field tallies",
         ["dsmc", ref, *_WALL, *_DSMC, "--surface-out", str(tmp / "s.npz"), "--profile-out", str(tmp / "p.csv"),
          "--field-out", str(tmp / "field"), "--field-cells", "8x4", "--out", str(tmp / "d1.json")]),
        ("DSMC kernels: CLL wall", ["dsmc", ref, "--wall-model", "cll", "--alpha-n", "0.5", "--sigma-t", "0.5",
                                    *_DSMC, "--out", str(tmp / "d2.json")]),
        ("DSMC kernels: variance reduction (wall tally, strata)",
         ["dsmc", ref, *_WALL, *_DSMC, "--variance-reduction", "wall,strata", "--out", str(tmp / "d3.json")]),
        ("a large mesh (81920 triangles)", None),
        ("DSMC kernels: large meshes (first flights in entry order)",
         ["dsmc", large, *_WALL, *_DSMC, "--out", str(tmp / "d4.json")]),
        ("panel model kernels (vleo aero, vleo stability)",
         ["aero", ref, *_WALL, "--aoa", "0:10:5", "--out", str(tmp / "db.csv")]),
        ("panel model kernels: CLL wall",
         ["aero", ref, "--wall-model", "cll", "--alpha-n", "0.5", "--sigma-t", "0.5", "--out", str(tmp / "db2.csv")]),
    ]


def add_parser(sub):
    p = sub.add_parser("compile", help="compile every numba kernel ahead (once per machine, about a minute or two)",
                       description="Compile the DSMC and panel-model kernels for this machine now, by tiny runs "
                                   "of vleo dsmc and vleo aero in this process; numba caches the machine code, so "
                                   "later runs start without compiling. Prints each step and its time.")
    pf.add_number(p, "--threads", lo=1, hi=pf.max_threads, integer=True, default=None,
                  help="numba threads of the tiny runs (the compiled code is the same for any count)")
    p.set_defaults(func=run)


def _large_mesh(path: Path) -> None:
    """A sphere above the DSMC's SORTED_FIRST_MIN_TRIANGLES, which takes the large meshes' road."""
    import trimesh

    from vleo.dsmc.api import SORTED_FIRST_MIN_TRIANGLES

    mesh = trimesh.creation.icosphere(subdivisions=6, radius=0.1)
    assert len(mesh.faces) >= SORTED_FIRST_MIN_TRIANGLES
    mesh.export(path)


def _main(argv) -> int:
    """`vleo ARGV` in this process: the command's parser, its declared limits, its run (what vleo.cli.main does,
    without the signal handling that the outer `vleo compile` has set up)."""
    import argparse
    import importlib

    from vleo.errors import VleoInputError

    parser = argparse.ArgumentParser(prog="vleo")
    sub = parser.add_subparsers(dest="command")
    importlib.import_module(f"vleo.commands.{argv[0]}").add_parser(sub)
    args = parser.parse_args(argv)
    try:
        pf.check_parsed(sub.choices[argv[0]], args)
        return int(args.func(args) or 0)
    except VleoInputError as exc:
        print(f"vleo {argv[0]}: error: {exc}", file=sys.stderr)
        return 2


def run(args) -> int:
    t_all = time.perf_counter()
    threads = [] if args.threads is None else ["--threads", str(args.threads)]
    with tempfile.TemporaryDirectory(prefix="vleo-compile-") as tmp:
        todo = steps(Path(tmp))
        for i, (what, argv) in enumerate(todo, 1):
            print(f"vleo compile: [{i}/{len(todo)}] {what} ...", end="", flush=True)
            t0 = time.perf_counter()
            if argv is None:
                _large_mesh(Path(tmp) / "sphere.stl")
            else:
                if argv[0] == "dsmc":
                    argv = argv + threads
                err = io.StringIO()
                with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
                    rc = _main(argv)
                if rc:
                    print(" failed", flush=True)
                    sys.stderr.write(err.getvalue())
                    return rc
            print(f" {time.perf_counter() - t0:.1f} s", flush=True)
    print(f"vleo compile: done in {time.perf_counter() - t_all:.1f} s; later runs load the kernels from numba's cache")
    return 0
