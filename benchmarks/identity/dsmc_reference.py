"""Bit-identity guard for DSMC refactors (not a test: ~1-3 min on 2 cores).

    python benchmarks/identity/dsmc_reference.py record /tmp/dsmc_ref.npz     # before a change
    python benchmarks/identity/dsmc_reference.py check  /tmp/dsmc_ref.npz     # after it: every value np.array_equal

Runs `run_dsmc` on a reference body, a ring and a sphere, with field tallies and profile bins, at
aoa 0 and 4 deg, (alpha_T, g) = (0.95, 0.95), (0.2, 0.2), (0, 0), on 1 and 2 threads, and stores every
number of the `DsmcResult`: `to_dict()` (as exact JSON: Python floats round-trip through repr),
`batch_drag_N`, the surface tally, the flow field and the drag profile. `check` compares the keys the
reference holds (new keys may be added) bit for bit, and also thread count against thread count.
Timings (`wall_s`, `trace_s`) and `threads` are not compared."""

from __future__ import annotations

import json
import math
import sys
import time

import numpy as np

N_PARTICLES = 200_000
TIMING_KEYS = ("wall_s", "trace_s", "threads")
SURFACES = ((0.95, 0.95), (0.2, 0.2), (0.0, 0.0))
AOAS = (0.0, 4.0)
THREADS = (1, 2)


def bodies():
    import trimesh

    from vleo.geometry.build import reference_body, ring_body

    return {"reference": reference_body()[0], "ring2": ring_body(2)[0],
            "sphere": trimesh.creation.icosphere(subdivisions=4, radius=0.1)}


def result_arrays(res) -> dict[str, np.ndarray]:
    """Every number of a DsmcResult as named arrays (to_dict as exact JSON text)."""
    d = {k: v for k, v in res.to_dict().items() if k not in TIMING_KEYS}
    out = {"json": np.array(json.dumps(d, sort_keys=True)), "batch_drag_N": res.batch_drag_N}
    s = res.surface
    for k in ("centroids", "normals", "areas", "force", "heat_W", "hit_rate"):
        out[f"surface.{k}"] = getattr(s, k)
    p = res.profile
    for k in ("edges_m", "drag_N", "area_m2", "drag_stderr_N"):
        out[f"profile.{k}"] = getattr(p, k)
    f = res.field
    for k in ("x", "y", "number_density", "velocity"):
        out[f"field.{k}"] = getattr(f, k)
    out["field.z_range"] = np.array(f.z_range)
    return out


def run_cases(threads_list=THREADS) -> dict[str, np.ndarray]:
    from vleo.dsmc import FieldSpec, run_dsmc
    from vleo.physics.atmosphere import Atmosphere
    from vleo.walls import Surface

    atm = Atmosphere.paper_350km()
    field = FieldSpec(nx=40, ny=20, margin_m=0.05)
    out = {}
    for name, mesh in bodies().items():
        for aoa in AOAS:
            for at, g in SURFACES:
                for th in threads_list:
                    t0 = time.perf_counter()
                    res = run_dsmc(mesh, atm, Surface(at, g), N_PARTICLES, seed=7, aoa_deg=aoa, threads=th,
                                   batches=16, field=field, profile_bins=20)
                    case = f"{name}/aoa{aoa:g}/at{at:g}_g{g:g}/t{th}"
                    print(f"{case}: drag {res.drag_N:.9e} N ({time.perf_counter() - t0:.2f} s)", flush=True)
                    for k, v in result_arrays(res).items():
                        out[f"{case}|{k}"] = v
    return out


def _same_json(a: str, b: str) -> list[str]:
    """Keys of reference JSON `a` whose values differ in `b` (exact; NaN equals NaN)."""
    ra, rb = json.loads(a), json.loads(b)

    def same(x, y):
        if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
            return True
        if isinstance(x, dict) and isinstance(y, dict):
            return all(k in y and same(v, y[k]) for k, v in x.items())
        if isinstance(x, list) and isinstance(y, list):
            return len(x) == len(y) and all(same(p, q) for p, q in zip(x, y))
        return type(x) is type(y) and x == y

    return [k for k, v in ra.items() if k not in rb or not same(v, rb[k])]


def compare(ref: dict, new: dict) -> list[str]:
    bad = []
    for key, a in ref.items():
        if key not in new:
            bad.append(f"{key}: missing")
            continue
        b = new[key]
        if key.endswith("|json"):
            diff = _same_json(str(a), str(b))
            if diff:
                bad.append(f"{key}: {diff}")
        elif not np.array_equal(a, b, equal_nan=a.dtype.kind == "f"):
            bad.append(f"{key}: arrays differ")
    return bad


def thread_mismatches(res: dict) -> list[str]:
    """Case keys whose 2-thread values differ from the 1-thread ones."""
    one = {k.replace("/t1|", "|"): v for k, v in res.items() if "/t1|" in k}
    two = {k.replace("/t2|", "|"): v for k, v in res.items() if "/t2|" in k}
    return compare(one, two)


def main(argv):
    if len(argv) != 2 or argv[0] not in ("record", "check"):
        print(__doc__)
        return 2
    mode, path = argv
    new = run_cases()
    bad = thread_mismatches(new)
    if mode == "record":
        np.savez(path, **new)
        print(f"recorded {len(new)} arrays to {path}; 1 vs 2 threads: {'identical' if not bad else bad}")
        return 1 if bad else 0
    ref = dict(np.load(path))
    bad += compare(ref, new)
    print(f"compared {len(ref)} arrays of {path}: " + ("all bit-identical" if not bad else f"{len(bad)} differ"))
    for b in bad[:50]:
        print("  ", b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
