"""Per-part force breakdown of a DSMC run, and the multiple-reflection share of the drag.

The DSMC tallies the momentum delivered to every triangle (`DsmcResult.surface.force`, mesh face order) as a
mean over its batches. Error bars per part come from one run: `run_dsmc(face_groups=labels)` also returns
the parts' forces in each of its independent samples (work slots, an equal share of the batches each:
16 samples at 32 batches), and `batch_part_drag` / `mean_stderr` give the mean and its standard error
(ddof = 1; with 16 samples the error bar itself is uncertain by about +-18 %). Sums over parts (a kind of
part) are taken per sample before the error bar, so the parts' correlation is kept. The older
`part_breakdown` takes them from `n_seeds` independent runs instead (same expectation, more runs).
The parts' forces are sums of disjoint triangle sets, so they add up to the sum over all triangles, which
is the run's total force to rounding, in every sample as in the mean.

Moments per part are taken about the run's moment point with the force of each triangle applied at its
centroid (the tally has no per-triangle moment); for the total, the DSMC's exact hit-point moment is given
beside the centroid sum.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from vleo.errors import VleoInputError
from vleo.physics.frames import flow_direction, lift_direction


def part_forces(result, face_part, n_parts: int | None = None) -> dict:
    """Force (N, 3), drag, lift (N) and centroid moment (N m, 3) per part of one DsmcResult."""
    if result.surface is None:
        raise VleoInputError("the DSMC result carries no surface tally")
    lab = np.asarray(face_part, np.int64)
    f = np.asarray(result.surface.force, float)
    if lab.shape != (len(f),):
        raise VleoInputError(f"face_part has {lab.shape} labels for {len(f)} triangles")
    n_parts = int(lab.max()) + 1 if n_parts is None else int(n_parts)
    force = np.zeros((n_parts, 3))
    np.add.at(force, lab, f)
    arm = np.asarray(result.surface.centroids, float) - np.asarray(result.moment_point_m, float)
    moment = np.zeros((n_parts, 3))
    np.add.at(moment, lab, np.cross(arm, f))
    u, l_dir = flow_direction(result.aoa_deg), lift_direction(result.aoa_deg)
    return {"force_N": force, "drag_N": force @ u, "lift_N": force @ l_dir, "moment_Nm": moment}


def batch_part_drag(result, aoa_deg: float | None = None) -> np.ndarray:
    """(samples, parts) drag of each face group in each independent sample of a run made with
    `run_dsmc(face_groups=...)`; the mean over axis 0 equals `part_forces(result, labels)["drag_N"]`."""
    gb = getattr(result, "group_batch_force_N", None)
    if gb is None:
        raise VleoInputError("the DSMC result has no per-sample group forces: run it with face_groups=labels")
    return np.asarray(gb) @ flow_direction(result.aoa_deg if aoa_deg is None else aoa_deg)


def mean_stderr(samples) -> tuple[np.ndarray, np.ndarray]:
    """Mean over axis 0 of independent samples and its standard error (ddof = 1)."""
    a = np.asarray(samples, float)
    return a.mean(axis=0), a.std(axis=0, ddof=1) / np.sqrt(len(a))


@dataclass
class PartBreakdown:
    """Per part (index = label, names in `names`): mean over `n_seeds` independent DSMC runs and the
    standard error of that mean."""

    names: list
    drag_N: np.ndarray
    drag_stderr_N: np.ndarray
    lift_N: np.ndarray
    lift_stderr_N: np.ndarray
    force_N: np.ndarray
    force_stderr_N: np.ndarray
    moment_Nm: np.ndarray
    moment_stderr_Nm: np.ndarray
    total_drag_N: float
    total_drag_stderr_N: float
    total_force_N: np.ndarray
    dsmc_moment_Nm: np.ndarray
    multiple_reflection_fraction: float
    leaked_particles: int
    lost_particles: int
    n_seeds: int
    n_particles: int
    wall_s: float
    runs: list = field(default_factory=list, repr=False)

    def table(self) -> list[dict]:
        return [{"part": n, "drag_N": float(d), "drag_stderr_N": float(de), "lift_N": float(lf),
                 "lift_stderr_N": float(le), "drag_share": float(d / self.total_drag_N)}
                for n, d, de, lf, le in zip(self.names, self.drag_N, self.drag_stderr_N, self.lift_N,
                                           self.lift_stderr_N)]

    def to_dict(self) -> dict:
        out = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.__dict__.items() if k != "runs"}
        out["table"] = self.table()
        return out


def part_breakdown(mesh, face_part, names: Sequence[str], atm, surface, n_particles: int, n_seeds: int = 8,
                   seed: int = 0, run=None, **run_kw) -> PartBreakdown:
    """Drag, lift and moment per part with error bars from `n_seeds` independent DSMC runs of
    n_particles // n_seeds particles (seeds seed, seed + 1, ...). `run_kw` go to `run_dsmc` (aoa_deg, ...)."""
    if run is None:
        from vleo.dsmc.api import run_dsmc as run
    if int(n_seeds) != n_seeds or n_seeds < 2:
        raise VleoInputError(f"n_seeds must be an integer >= 2 (error bars need two runs), got {n_seeds!r}")
    names = list(names)
    lab = np.asarray(face_part, np.int64)
    if lab.min() < 0 or lab.max() >= len(names):
        raise VleoInputError(f"face labels must lie in 0..{len(names) - 1}")
    per = int(n_particles) // int(n_seeds)
    runs, rows = [], []
    for k in range(int(n_seeds)):
        res = run(mesh, atm, surface, per, seed=int(seed) + k, **run_kw)
        runs.append(res)
        rows.append(part_forces(res, lab, len(names)))

    def mean_err(key):
        a = np.stack([r[key] for r in rows])
        return a.mean(axis=0), a.std(axis=0, ddof=1) / np.sqrt(len(rows))

    drag, drag_e = mean_err("drag_N")
    lift, lift_e = mean_err("lift_N")
    force, force_e = mean_err("force_N")
    mom, mom_e = mean_err("moment_Nm")
    tot = np.array([r.drag_N for r in runs])
    hit = np.array([r.hits["hitting_fraction"] for r in runs])
    multi = np.array([r.hits["multiple_reflection_fraction"] for r in runs])
    return PartBreakdown(
        names=names, drag_N=drag, drag_stderr_N=drag_e, lift_N=lift, lift_stderr_N=lift_e, force_N=force,
        force_stderr_N=force_e, moment_Nm=mom, moment_stderr_Nm=mom_e, total_drag_N=float(tot.mean()),
        total_drag_stderr_N=float(tot.std(ddof=1) / np.sqrt(len(tot))),
        total_force_N=np.mean([r.force_N for r in runs], axis=0),
        dsmc_moment_Nm=np.mean([r.moment_Nm for r in runs], axis=0),
        multiple_reflection_fraction=float((multi * hit).sum() / max(hit.sum(), 1e-300)),
        leaked_particles=int(sum(r.leaked_particles for r in runs)),
        lost_particles=int(sum(r.lost_particles for r in runs)), n_seeds=int(n_seeds),
        n_particles=int(sum(r.n_particles for r in runs)), wall_s=float(sum(r.wall_s for r in runs)), runs=runs)


def multiple_reflection_share(mesh, atm, surface, n_particles: int, seed: int = 0, aoa_deg: float = 0.0,
                              single_hit: Callable | None = None, face_part=None, run=None, **run_kw) -> dict:
    """Drag with all reflections traced vs drag counting only each molecule's first hit (shading kept).

    single_hit: None -> the same DSMC (same seed, same particles) stopped after the first reflection: one
    run, `run(..., first_hits=True)`, whose `first_hit` result is the run with `max_reflections=1` (and, with
    `variance_reduction` in run_kw, the full run's strata pilot) in every number; the two share every first
    hit, so their per-batch difference gives a tight error bar on the multiple-reflection drag. The `wall`
    technique tallies the first hit's conditional mean given the incoming velocity, so the first-hit drag
    stays unbiased (docs/appendages.md, Variance reduction). Or a callable `single_hit(mesh) -> drag_N` (e.g. the exact
    shaded panel model, `lambda m: vleo.aero.panel_loads(m, atm, surface, aoa_deg, shading="on").drag_N`,
    as `vleo.study.appendage_study.run_case` does), whose error is taken as zero. The panel model shades
    along the free-stream direction only (no thermal spread of the shadow), so the two single-hit
    references differ where shadows matter: see docs/appendages.md, Validation.

    face_part (labels per triangle, optional, DSMC single-hit only): also `part_mr_drag_N`, the change of
    each part's drag from the re-hits, and, when the run was made with `face_groups` (pass it in run_kw),
    `part_mr_drag_samples_N` (samples, parts), the paired per-sample differences behind its error bar.

    Returns drag_N (+- stderr), single_hit_drag_N (+- stderr, 0 for a callable),
    mr_drag_N = drag - single-hit drag (+- stderr),
    mr_share = mr_drag / drag, multiple_reflection_fraction (of hitting particles)."""
    if run is None:
        from vleo.dsmc.api import run_dsmc as run
    paired = single_hit is None  # one run tallies both: all reflections, and the first hits alone
    full = run(mesh, atm, surface, n_particles, seed=seed, aoa_deg=aoa_deg, **run_kw,
               **({"first_hits": True} if paired else {}))
    out = {"drag_N": full.drag_N, "drag_stderr_N": full.drag_stderr_N, "cd": full.cd, "cd_stderr": full.cd_stderr,
           "a_ref_m2": full.a_ref_m2, "multiple_reflection_fraction": full.hits["multiple_reflection_fraction"],
           "hits_per_hitting_particle": full.hits["hits_per_hitting_particle"],
           "leaked_particles": full.leaked_particles, "lost_particles": full.lost_particles, "wall_s": full.wall_s}
    if paired:
        one = full.first_hit
        diff = np.asarray(full.batch_drag_N) - np.asarray(one.batch_drag_N)
        out.update(single_hit_drag_N=one.drag_N, single_hit_drag_stderr_N=one.drag_stderr_N,
                   single_hit_source="dsmc max_reflections=1",
                   mr_drag_N=float(diff.mean()), mr_drag_stderr_N=float(diff.std(ddof=1) / np.sqrt(len(diff))))
        if face_part is not None:
            n_parts = int(np.max(face_part)) + 1
            out["part_mr_drag_N"] = (part_forces(full, face_part, n_parts)["drag_N"]
                                     - part_forces(one, face_part, n_parts)["drag_N"])
            if getattr(full, "group_batch_force_N", None) is not None \
                    and getattr(one, "group_batch_force_N", None) is not None:
                out["part_mr_drag_samples_N"] = batch_part_drag(full) - batch_part_drag(one)
    else:
        d1 = float(single_hit(mesh))
        out.update(single_hit_drag_N=d1, single_hit_drag_stderr_N=0.0,
                   single_hit_source=getattr(single_hit, "__name__", "callable"),
                   mr_drag_N=full.drag_N - d1, mr_drag_stderr_N=full.drag_stderr_N)
    out["mr_share"] = out["mr_drag_N"] / full.drag_N
    out["mr_share_stderr"] = out["mr_drag_stderr_N"] / abs(full.drag_N)
    return out


def shielding_fraction(drag_shadowed_N: float, drag_alone_N: float, err_shadowed: float = 0.0,
                       err_alone: float = 0.0) -> tuple[float, float]:
    """1 - D_shadowed / D_alone and its error bar (independent errors)."""
    r = drag_shadowed_N / drag_alone_N
    e = abs(r) * np.hypot(err_shadowed / drag_shadowed_N if drag_shadowed_N else 0.0, err_alone / drag_alone_N)
    return float(1.0 - r), float(e)


def square_plate_blocked_fraction(half_side_m: float, gap_m: float, s) -> np.ndarray:
    """Fraction of the free-stream flux onto a face-on square plate (half side h) that a same-size square
    plate `gap_m` upstream intercepts (hyperthermal limit: molecules travel in straight lines with the
    lateral slope v_perp / V, v_perp ~ N(0, c^2/2), c = V / s; the spread of v_x is neglected, O(1/s^2)).
    A molecule reaching (y, z) on the rear plate is blocked iff its position on the front plate's plane,
    (y, z) - gap * slope, lies in the square; averaged over the rear face this is <P1>^2 with
    P1(y) = Phi((h - y)/sigma) - Phi((-h - y)/sigma), sigma = gap / (sqrt(2) s)."""
    from scipy.special import ndtr

    s = np.atleast_1d(np.asarray(s, float))
    y = np.linspace(-half_side_m, half_side_m, 4001)
    out = []
    for sk in s:
        sig = gap_m / (np.sqrt(2.0) * sk)
        p1 = ndtr((half_side_m - y) / sig) - ndtr((-half_side_m - y) / sig)
        out.append(np.trapezoid(p1, y) / (2 * half_side_m))
    return np.asarray(out) ** 2
