"""Where the panel model's error grows on appendages: the panel model (vleo.aero, PICLas wall, straight-line
shading) against the DSMC stopped after each molecule's first hit (the same no-re-hit quantity), on two
face-on wings on the reference cylinder (48 facets around, alpha_T = g = 0.95, atomic oxygen alone).

    PYTHONPATH=src python benchmarks/accuracy/bench_appendages_panel.py [--particles 400000]

(1) the error against the speed ratio (free-stream speed scaled by 1, 3, 10 at the same temperature);
(2) where it sits: wing drag by distance from the axis, body drag by x (wings in-plane split to 2 cm)."""
import argparse

import numpy as np

from vleo.dsmc.api import run_dsmc
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.study.appendage_study import build_mesh, panel, speed_ratio
from vleo.study.parts import part_forces
from vleo.walls import Surface

ap = argparse.ArgumentParser()
ap.add_argument("--particles", type=int, default=400_000)
n = ap.parse_args().particles
body, binfo = reference_body(resolution=MeshResolution(n_around=48, n_along=1))
o = Atmosphere.paper_350km().subset(["O"])
wall = Surface(0.95, 0.95, 300.0)
cfg = {"wings": {"span_m": 0.2, "chord_m": 0.1, "thickness_m": 0.002, "count": 2, "hinge_x_m": 0.4}}
mesh, info = build_mesh(body, binfo, cfg, 0)
lab = np.array(info["face_part"])
print("speed ratio | first hits / panel - 1 (total) | body | wing0 | wing1")
for f in (1, 3, 10):
    a = Atmosphere(o.temperature_K, o.velocity_m_s * f, o.number_density_m3, o.altitude_km)
    r = run_dsmc(mesh, a, wall, n, seed=1, max_reflections=1, batches=8)
    pl = panel(mesh, a, wall)
    parts = part_forces(r, lab)["drag_N"] / np.bincount(lab, weights=pl.panel_force_N[:, 0]) - 1
    print(f"{speed_ratio(a, 'O'):.2f} | {r.drag_N / pl.drag_N - 1:+.4f} +- {r.drag_stderr_N / pl.drag_N:.4f} | "
          + " | ".join(f"{v:+.4f}" for v in parts))

mesh, info = build_mesh(body, binfo, cfg, 0, max_edge_m=0.02)
lab = np.array(info["face_part"])
a = Atmosphere.paper_350km()
r = run_dsmc(mesh, a, wall, n, seed=2, max_reflections=1, batches=8)
pl = panel(mesh, a, wall)
c = mesh.triangles_center
rad = np.hypot(c[:, 1], c[:, 2])
fd, fpan = r.surface.force[:, 0], pl.panel_force_N[:, 0]
w = lab > 0
print("paper atmosphere, first hits / panel - 1 by wing radius (panel's share of the wing drag):")
for lo, hi in [(0.0, 0.07), (0.07, 0.1), (0.1, 0.15), (0.15, 0.2), (0.2, 0.3)]:
    m = w & (rad >= lo) & (rad < hi)
    print(f"  r {lo:.2f}-{hi:.2f} m: {fd[m].sum() / fpan[m].sum() - 1:+.4f} ({fpan[m].sum() / fpan[w].sum():.3f})")
print("body drag by x (DSMC first hits / panel), N:")
for lo, hi in [(0, 0.35), (0.35, 0.4), (0.4, 0.49), (0.49, 0.6)]:
    m = ~w & (c[:, 0] >= lo) & (c[:, 0] < hi)
    print(f"  x {lo:.2f}-{hi:.2f} m: {fd[m].sum():.4g} / {fpan[m].sum():.4g}")
