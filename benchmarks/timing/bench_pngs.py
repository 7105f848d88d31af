"""CPU seconds per PNG of the mesh and profile figures (vleo.plots.bodies, vleo.plots.profile), in process.

    PYTHONPATH=src python benchmarks/timing/bench_pngs.py RESULTS_DIR [--repeat 10] [--out DIR]

RESULTS_DIR: a finished study's results/ (config/config.yaml: meshes/opt-{a,b,c}-t25-s0.80.stl, ring2.stl,
profiles/a-t25-s0.80.csv, atmosphere.json). One warm-up call per figure (kept in --out to look at), then
--repeat timed calls; min and median of time.process_time. Compare two versions by pointing PYTHONPATH at each,
alternating runs. Written to docs/benchmarks.md by hand with date, machine and load; never asserted in tests."""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import trimesh  # noqa: E402

from vleo.design.profile_io import read_profile_csv  # noqa: E402
from vleo.geometry.build import ring_body  # noqa: E402
from vleo.io import read_json  # noqa: E402
from vleo.physics.atmosphere import Atmosphere  # noqa: E402
from vleo.plots.bodies import render_body, render_ring, render_shapes  # noqa: E402
from vleo.plots.profile import plot_profile  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("results", type=Path)
    p.add_argument("--repeat", type=int, default=10)
    p.add_argument("--out", type=Path, default=Path(tempfile.mkdtemp(prefix="bench_pngs_")))
    a = p.parse_args()
    r, out = a.results, a.out
    out.mkdir(parents=True, exist_ok=True)
    body = trimesh.load(r / "meshes/opt-a-t25-s0.80.stl")
    x, f, meta = read_profile_csv(r / "profiles/a-t25-s0.80.csv")
    _, _, design = ring_body(2, atm=Atmosphere.from_table(read_json(r / "atmosphere.json")))
    ring = trimesh.load(r / "meshes/ring2.stl")
    shapes = {f"({s}) {n}": trimesh.load(r / f"meshes/opt-{s}-t25-s0.80.stl")
              for s, n in (("a", "rotated"), ("b", "extruded"), ("c", "overlap"))}
    figures = {
        "render_body": lambda png: render_body(body, png, "shape (a), tail 25 %, alpha_T = g = 0.80, objective paper"),
        "plot_profile": lambda png: plot_profile(SimpleNamespace(x=x, f=f, metadata=meta), png),
        "render_ring": lambda png: render_ring(design, ring, png),
        "render_shapes (3 bodies)": lambda png: render_shapes(shapes, png, "tail 25 %, alpha_T = g = 0.80"),
    }
    for i, (name, draw) in enumerate(figures.items()):
        draw(out / f"{i}.png")
        cpu = []
        for _ in range(a.repeat):
            t = time.process_time()
            draw(out / "timed.png")
            cpu.append(time.process_time() - t)
        print(f"{name:26s} CPU min {min(cpu):.3f} s, median {np.median(cpu):.3f} s ({a.repeat} calls)")
    print(f"PNGs in {out}")


if __name__ == "__main__":
    main()
