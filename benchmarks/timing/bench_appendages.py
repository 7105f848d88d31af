"""Appendage benchmark (not a test): two wings on the reference body, cant sweep 0..90 deg at
alpha_T = g = 0.95 and 0.0, and the time to 0.15 % C_d error bar.

    python benchmarks/timing/bench_appendages.py [--particles N] [--seeds K] [--cants 0,15,...] [--out FILE.json]

Per configuration: drag and C_d with error bars and per-part drag with error bars (K independent seeds,
N particles in all, vleo.study.parts.part_breakdown), multiple-reflection fraction and the multiple-
reflection drag (the same N particles traced in full and stopped after the first hit,
vleo.study.parts.multiple_reflection_share). Prints markdown tables for docs/appendages.md.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from datetime import UTC, datetime

import numba

from vleo.dsmc.precision import run_dsmc_to_precision
from vleo.geometry.appendages import two_wing_reference
from vleo.io import write_json
from vleo.physics.atmosphere import Atmosphere
from vleo.study.parts import multiple_reflection_share, part_breakdown
from vleo.walls import Surface


def sweep(cants, gs, n_particles, n_seeds, seed=11):
    atm = Atmosphere.paper_350km()
    rows = []
    for g in gs:
        surface = Surface(g, g)
        for cant in cants:
            mesh, info = two_wing_reference(cant_deg=cant)
            bd = part_breakdown(mesh, info["face_part"], info["part_names"], atm, surface, n_particles,
                                n_seeds=n_seeds, seed=seed, a_ref_m2=info["a_ref_m2"])
            mr = multiple_reflection_share(mesh, atm, surface, n_particles, seed=seed + 100,
                                           face_part=info["face_part"], a_ref_m2=info["a_ref_m2"])
            wings = slice(1, 3)
            rows.append({
                "alpha_t": g, "g": g, "cant_deg": cant, "a_ref_m2": info["a_ref_m2"], "n_faces": info["n_faces"],
                "watertight": info["watertight"],
                "drag_N": bd.total_drag_N, "drag_stderr_N": bd.total_drag_stderr_N,
                "cd": mr["cd"], "cd_stderr": mr["cd_stderr"],
                "body_drag_N": float(bd.drag_N[0]), "body_drag_stderr_N": float(bd.drag_stderr_N[0]),
                "wings_drag_N": float(bd.drag_N[wings].sum()),
                "wings_drag_stderr_N": float((bd.drag_stderr_N[wings] ** 2).sum() ** 0.5),
                "multiple_reflection_fraction": mr["multiple_reflection_fraction"],
                "mr_drag_N": mr["mr_drag_N"], "mr_drag_stderr_N": mr["mr_drag_stderr_N"],
                "mr_share": mr["mr_share"], "mr_share_stderr": mr["mr_share_stderr"],
                "mr_drag_body_N": float(mr["part_mr_drag_N"][0]),
                "mr_drag_wings_N": float(mr["part_mr_drag_N"][wings].sum()),
                "leaked": bd.leaked_particles + mr["leaked_particles"], "lost": bd.lost_particles + mr["lost_particles"],
                "parts": bd.table(),
            })
            r = rows[-1]
            print(f"g={g:4.2f} cant={cant:5.1f}  D={r['drag_N']*1e6:8.4f}+-{r['drag_stderr_N']*1e6:.4f} uN  "
                  f"body {r['body_drag_N']*1e6:.4f} wings {r['wings_drag_N']*1e6:.4f}  "
                  f"MRfrac {r['multiple_reflection_fraction']:.4f}  MR share {100*r['mr_share']:+.3f}"
                  f"+-{100*r['mr_share_stderr']:.3f} % (body {r['mr_drag_body_N']*1e6:+.4f}, wings "
                  f"{r['mr_drag_wings_N']*1e6:+.4f} uN)", flush=True)
    return rows


def time_to_precision(target=0.0015, cant=30.0, g=0.95, seed=5):
    atm = Atmosphere.paper_350km()
    mesh, info = two_wing_reference(cant_deg=cant)
    kw = dict(seed=seed, a_ref_m2=info["a_ref_m2"])
    run_dsmc_to_precision(mesh, atm, Surface(g, g), target, 64_000, 64_000, 64_000, **kw)  # warm-up (compile)
    t0 = time.perf_counter()
    res, budget = run_dsmc_to_precision(mesh, atm, Surface(g, g), target, 200_000, 200_000, 50_000_000, **kw)
    wall = time.perf_counter() - t0
    return {"target_cd_rel_stderr": target, "cant_deg": cant, "alpha_t": g, "g": g, "wall_s": wall,
            "cd": res.cd, "cd_stderr": res.cd_stderr, "cd_rel_stderr": res.cd_stderr / res.cd,
            "n_particles": res.n_particles, "threads": res.threads, "budget": budget}


def markdown(rows, timing):
    out = ["| α_T = g | cant / deg | A_ref / m² | drag / µN | C_d | body / µN | wings / µN | MR fraction | "
           "MR drag share | MR drag body / wings, µN |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['g']:.2f} | {r['cant_deg']:.0f} | {r['a_ref_m2']:.5f} | {r['drag_N']*1e6:.4f} ± "
                   f"{r['drag_stderr_N']*1e6:.4f} | {r['cd']:.4f} ± {r['cd_stderr']:.4f} | "
                   f"{r['body_drag_N']*1e6:.4f} ± {r['body_drag_stderr_N']*1e6:.4f} | {r['wings_drag_N']*1e6:.4f} ± "
                   f"{r['wings_drag_stderr_N']*1e6:.4f} | {r['multiple_reflection_fraction']:.4f} | "
                   f"{100*r['mr_share']:+.3f} ± {100*r['mr_share_stderr']:.3f} % | "
                   f"{r['mr_drag_body_N']*1e6:+.4f} / {r['mr_drag_wings_N']*1e6:+.4f} |")
    if timing:
        out.append("")
        out.append(f"Time to C_d ± {100*timing['target_cd_rel_stderr']:.2f} % (cant {timing['cant_deg']:.0f} deg, "
                   f"α_T = g = {timing['g']}): {timing['wall_s']:.2f} s wall, {timing['n_particles']} particles, "
                   f"C_d = {timing['cd']:.4f} ± {timing['cd_stderr']:.4f} ({100*timing['cd_rel_stderr']:.3f} %), "
                   f"{timing['threads']} threads")
    return "\n".join(out)


def validation(n=1_000_000):
    """The validation cases of tests/geometry/test_appendages.py with their figures (DSMC vs independent)."""
    import numpy as np
    import trimesh

    from vleo.dsmc.api import run_dsmc
    from vleo.geometry.appendages import attach_solids
    from vleo.physics.analytic import plate_pressure_shear
    from vleo.physics.frames import flow_direction
    from vleo.physics.sentman import panel_forces
    from vleo.study.parts import (
        part_forces,
        shielding_fraction,
        square_plate_blocked_fraction,
    )

    atm = Atmosphere.paper_350km()

    def box(ext, centre=(0, 0, 0), rot=0.0):
        tf = trimesh.transformations.rotation_matrix(np.radians(rot), [0, 0, 1])
        tf[:3, 3] = centre
        return trimesh.creation.box(extents=ext, transform=tf)

    def sentman(mesh, gas, surface, aoa=0.0, faces=None):
        f = panel_forces(mesh.face_normals, mesh.area_faces, gas, surface, aoa, model="sentman")
        return float((f if faces is None else f[faces]).sum(axis=0) @ flow_direction(aoa))

    rows = []

    def add(case, res, ref, note=""):
        rows.append({"case": case, "dsmc_N": res.drag_N, "dsmc_stderr_N": res.drag_stderr_N, "reference_N": ref,
                     "rel_diff": res.drag_N / ref - 1, "sigma": (res.drag_N - ref) / res.drag_stderr_N,
                     "mr_fraction": res.hits["multiple_reflection_fraction"], "leaked": res.leaked_particles,
                     "lost": res.lost_particles, "note": note})
        print(rows[-1], flush=True)

    plate = box((0.2, 0.1, 0.002))
    for g in (0.95, 0.0):
        s = Surface(1.0, g)
        add(f"edge-on plate 0.2x0.1x0.002, g={g}", run_dsmc(plate, atm, s, n, seed=1, convex_shortcut=False),
            sentman(plate, atm, s), "Sentman mix, convex box")
    for th_deg in (15.0, 45.0):
        s = Surface(1.0, 0.95)
        th = np.radians(th_deg)
        pl = box((0.002, 0.1, 0.2), rot=-(90 - th_deg))
        nb = np.array([np.sin(th), -np.cos(th), 0.0])
        front, back = pl.face_normals @ nb < -0.999, pl.face_normals @ nb > 0.999
        tw = s.wall_temperature_K / atm.temperature_K
        d_sc = 0.0
        for sgn in (1.0, -1.0):
            for s_k, q_k in zip(atm.speed_ratios, 0.5 * atm.partial_densities * atm.velocity_m_s**2):
                cpd, ctd = plate_pressure_shear(sgn * th, s_k, 1.0, 1.0, tw)
                cps, cts = plate_pressure_shear(sgn * th, s_k, 0.0, 0.0, tw)
                cp, ct = s.g * cpd + (1 - s.g) * cps, s.g * ctd + (1 - s.g) * cts
                d_sc += q_k * 0.02 * (cp * sgn * np.sin(th) + ct * np.cos(th))
        ref = d_sc + sentman(pl, atm, s, faces=~(front | back))
        res = run_dsmc(pl, atm, s, n, seed=2, convex_shortcut=False)
        pf = part_forces(res, np.where(front, 0, np.where(back, 1, 2)), 3)
        add(f"plate 0.1x0.2x0.002 at {th_deg:.0f} deg, g=0.95", res, ref,
            f"Schaaf & Chambre faces + Sentman edges; faces alone: DSMC {pf['drag_N'][:2].sum():.6e} vs S&C "
            f"{d_sc:.6e} ({pf['drag_N'][:2].sum() / d_sc - 1:+.2e})")
    h, t, gap = 0.05, 0.002, 0.05
    s = Surface(1.0, 0.95)
    front, rear = box((t, 2 * h, 2 * h)), box((t, 2 * h, 2 * h), centre=(gap + t, 0, 0))
    mesh, info = attach_solids(front, {"rear": rear})
    res = run_dsmc(mesh, atm, s, n, seed=3)
    alone = run_dsmc(rear, atm, s, n, seed=4)
    pf = part_forces(res, info["face_part"], 2)
    face = rear.face_normals @ flow_direction() < -0.999
    d_face = np.array([sentman(rear, atm.subset([sp]), s, faces=face) for sp in atm.species])
    expected = float((d_face * square_plate_blocked_fraction(h, gap + t, atm.speed_ratios)).sum()
                     / sentman(rear, atm, s))
    shield, shield_err = shielding_fraction(pf["drag_N"][1], alone.drag_N, 0.0, alone.drag_stderr_N)
    rows.append({"case": "tandem plates 0.1 m, gap 0.05 m, g=0.95", "rear_shielding": shield,
                 "rear_shielding_err": shield_err, "straight_line_estimate": expected,
                 "front_drag_tandem_N": float(pf["drag_N"][0]), "front_drag_alone_N": alone.drag_N,
                 "front_change": float(pf["drag_N"][0] / alone.drag_N - 1), "mr_fraction":
                 res.hits["multiple_reflection_fraction"], "leaked": res.leaked_particles, "lost": res.lost_particles})
    print(rows[-1], flush=True)
    gas = atm.subset(["O", "N2"])
    a, length, fin = 0.05, 0.1, 0.1
    body = box((length, 2 * a, 2 * a), centre=(0.5 * length, 0, 0))
    cross = box((t, 2 * (a + fin), 2 * a), centre=(0.5 * t - 1e-3, 0, 0))
    mesh, info = attach_solids(body, {"fins": cross})
    exposed = box((length - 1e-3, 2 * a, 2 * a), centre=(0.5 * (length + 1e-3), 0, 0))
    nn = exposed.face_normals
    keep = ~(np.isclose(nn[:, 0], -1) | np.isclose(np.abs(nn[:, 1]), 1))
    for g, aoa in ((0.0, 0.0), (0.0, 2.0), (1.0, 0.0)):
        s = Surface(1.0, g)
        mr = multiple_reflection_share(mesh, gas, s, n, seed=5, aoa_deg=aoa)
        res = run_dsmc(mesh, gas, s, n, seed=6, aoa_deg=aoa)
        add(f"box + nose-plane fins, O+N2, g={g}, aoa={aoa}", res,
            sentman(cross, gas, s, aoa) + sentman(exposed, gas, s, aoa, faces=keep),
            f"Sentman on convex parts, shadowed faces left out; weighted MR drag share {mr['mr_share']:.1e}")
    for g in (0.95, 0.2, 0.0):
        from vleo.geometry.appendages import (
            BoomSpec,
            FinSpec,
            WingSpec,
            attach_appendages,
        )
        from vleo.geometry.build import reference_body

        m, _ = attach_appendages(reference_body()[0], [
            WingSpec(0.15, 0.08, thickness_m=1e-3, count=2, hinge_x_m=0.35, cant_deg=40, azimuth_deg=90),
            FinSpec(4, 0.08, 0.04, 30, thickness_m=1e-3), BoomSpec(0.2, 1e-3, (0, 1, 0), origin_m=(0.2, 0, 0))])
        r = run_dsmc(m, atm, Surface(g, g), n, seed=7)
        rows.append({"case": f"1 mm wings, fins, boom on the reference body, alpha_T = g = {g}",
                     "leaked": r.leaked_particles, "lost": r.lost_particles, "cap": r.reflection_cap_hits,
                     "max_hits": r.hits["max_hits"], "mr_fraction": r.hits["multiple_reflection_fraction"]})
        print(rows[-1], flush=True)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--cants", default="0,15,30,45,60,75,90")
    ap.add_argument("--gs", default="0.95,0.0")
    ap.add_argument("--no-timing", action="store_true")
    ap.add_argument("--out", default=None)
    ap.add_argument("--validation", action="store_true", help="only the validation cases (figures for the docs)")
    a = ap.parse_args(argv)
    if a.validation:
        rows = validation(a.particles)
        if a.out:
            write_json(a.out, {"date_utc": datetime.now(UTC).isoformat(timespec="seconds"),
                               "machine": f"{platform.node()} {os.cpu_count()} cpus", "particles": a.particles,
                               "validation": rows})
        return
    cants = [float(c) for c in a.cants.split(",")]
    gs = [float(g) for g in a.gs.split(",")]
    timing = None if a.no_timing else time_to_precision()
    if timing:
        print(f"time to 0.15 %: {timing['wall_s']:.2f} s, {timing['n_particles']} particles", flush=True)
    rows = sweep(cants, gs, a.particles, a.seeds)
    text = markdown(rows, timing)
    print(text)
    if a.out:
        write_json(a.out, {"date_utc": datetime.now(UTC).isoformat(timespec="seconds"),
                           "machine": f"{platform.node()} {platform.machine()} {os.cpu_count()} cpus",
                           "numba_threads": numba.get_num_threads(), "particles": a.particles, "seeds": a.seeds,
                           "rows": rows, "timing": timing, "markdown": text})


if __name__ == "__main__":
    main()
