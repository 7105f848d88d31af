"""Time the study's stability table (panel model) for the full config's bodies and surfaces.

    python benchmarks/timing/bench_stability.py                 # synthetic stand-ins at the full mesh resolution
    python benchmarks/timing/bench_stability.py --results results   # the meshes of a finished study

Without --results every optimised body of config/config.yaml is a stand-in with the same mesh size
(n_sections = 40 profile nodes, mesh n_around = 192, n_along = 2): a tapered nose and the tail flattened
over tail_pct % of L, as shape a, b or c. The reference and the rings are the real ones. The DSMC checks are
not timed here (they are cases of the `dsmc` rule)."""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[2]


def _standin_profile(tail_pct: int, surface: float, n: int = 41):
    x = np.linspace(0.0, 0.5, n)
    r = 0.05 + 0.01 * (1.0 - surface)
    nose = np.clip(x / 0.15, 0.0, 1.0) ** 0.5
    f = r * (0.35 + 0.65 * nose)
    if tail_pct:
        start = 0.5 * (1 - tail_pct / 100.0)
        f = np.where(x > start, f - np.tan(np.radians(8.0)) * (x - start), f)
    return x, np.maximum(f, 0.005)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default=None, help="a study's results/ folder (its meshes/*.stl, *.json)")
    ap.add_argument("--repeats", type=int, default=1)
    args = ap.parse_args(argv)
    from vleo.geometry.bodies import MeshResolution
    from vleo.geometry.build import profile_body, reference_body, ring_body
    from vleo.physics.atmosphere import Atmosphere
    from vleo.study.stability_table import roll_table, stability_cases, stability_table

    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cases = stability_cases(cfg)
    bodies = list(dict.fromkeys(c.body for c in cases))
    atm = Atmosphere.paper_350km()
    t0 = time.perf_counter()
    meshes, metas = {}, {}
    res = MeshResolution(cfg["mesh"]["n_around"], cfg["mesh"]["n_along"])
    for b in bodies:
        if args.results:
            meshes[b] = str(Path(args.results) / "meshes" / f"{b}.stl")
            import json

            metas[b] = json.loads((Path(args.results) / "meshes" / f"{b}.json").read_text())
            continue
        if b == "reference":
            m, info = reference_body(resolution=res)
        elif b.startswith("ring"):
            m, info, _ = ring_body(int(b[4]), resolution=res, atm=atm)
        else:
            _, shape, tail, surf, *_ = b.split("-")
            x, f = _standin_profile(int(tail[1:]), float(surf[1:]))
            m, info = profile_body(x, f, shape, res, int(tail[1:]))
        meshes[b], metas[b] = m, info
    t_mesh = time.perf_counter() - t0
    load = os.getloadavg()
    times = []
    for _ in range(args.repeats):
        c0, t1 = time.process_time(), time.perf_counter()
        table, curves, _ = stability_table(cases, meshes, metas, atm, cfg["stability"], 4.0, 350.0)
        roll = roll_table(cases, meshes, metas, atm, cfg["stability"], 4.0, 350.0)
        times.append((time.perf_counter() - t1, time.process_time() - c0))
    n_faces = [len(m.faces) if hasattr(m, "faces") else 0 for m in meshes.values()]
    print(f"{len(bodies)} bodies ({sum(1 for b in bodies if b.startswith('opt'))} designs), {len(table)} rows, "
          f"{len(curves)} curve points, {len(roll)} roll-sweep rows; panels per mesh {min(n_faces)}..{max(n_faces)}")
    print(f"meshes {'read' if args.results else 'built'}: {t_mesh:.1f} s (not part of the table's time)")
    for wall, cpu in times:
        print(f"stability table + roll sweep: {wall:.1f} s wall, {cpu:.1f} s CPU (load average {load[0]:.1f} / "
              f"{load[1]:.1f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
