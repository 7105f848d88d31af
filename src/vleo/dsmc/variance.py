"""Variance reduction of the DSMC drag (docs/dsmc.md, *Variance reduction*): which techniques a run uses,
and the stratified (Neyman) allocation of the injected particles over species x face x face-cell strata.

Both techniques are unbiased by construction; neither is a default of `run_dsmc` (without them every
number is bit-identical to the engine before they existed):

- "wall": Rao-Blackwellised wall tally. A hit adds m (v_in - E[v_out | v_in, n]) (the wall kernel's
  conditional mean, `wall.expected_reflection`) instead of m (v_in - v_out); the particle flies on with its
  sampled v_out. Each hit's difference v_out - E[v_out | history] has zero mean given everything before
  it (tower property), so the sum over any number of hits keeps its expectation. Maxwell wall only.
- "strata": each (species, face) group is cut into cells x cells cells of its face and, across them, into
  bands of the tangential thermal speed (SPEED_BANDS of the Box-Muller radius -ln u1 ~ Exp(1)); a pilot
  run (its own seed, proportional allocation) measures per stratum h the standard deviation sigma_h of a
  particle's drag contribution and its cost c_h (1 + wall hits per particle), and the run gives stratum h
  the count n_h ~ (1 - eps) F_h sigma_h / sqrt(c_h) / sum + eps F_h / sum(F) (Neyman's allocation with
  costs, mixed with the proportional one; F_h the stratum's molecule flux), at least one particle per
  stratum, weight F_h / n_h. For any fixed counts the stratified sum is unbiased; the pilot only chooses
  the counts (and is independent of the run's particles).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vleo.dsmc.injection import FACES, allocate
from vleo.errors import VleoInputError

TECHNIQUES = ("wall", "strata")
MAX_CELLS = 8  # cells per face edge at most (8 x 8 per species and face)
PILOT_FRACTION = 0.1  # pilot particles per particle of the run ...
PILOT_MAX = 200_000  # ... at most
PILOT_BATCHES = 16
PILOT_PER_STRATUM = 32  # pilot particles per stratum on average, at least (for cells > 1) ...
PILOT_MIN_PER_STRATUM = PILOT_BATCHES  # ... and for whole faces (cells = 1): one per stratum in each pilot batch
# bands of t = -ln u1 (the squared tangential thermal speed over c^2; Exp(1)): the specular rings' drag
# variance sits in the fast tail (particles crossing the flow steeply onto the mirrors), docs/dsmc.md
SPEED_BANDS = (0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, math.inf)
SHRINK_COUNT = 1.0  # pilot particles' worth of pooled (species, face) variance in each stratum's estimate
MIX_PROPORTIONAL = 0.1  # eps: share of the proportional allocation kept (bounds the loss if the pilot errs)
PILOT_SEED_XOR = 0x5DEECE66DA5A5A5A  # pilot streams differ from the run's


def parse_techniques(value) -> tuple[str, ...]:
    """None, "", "none", a comma-separated string or a list -> the sorted tuple of techniques; VleoInputError
    naming an unknown one."""
    if value is None:
        return ()
    items = value.split(",") if isinstance(value, str) else list(value)
    out = set()
    for it in items:
        name = str(it).strip().lower()
        if name in ("", "none"):
            continue
        if name not in TECHNIQUES:
            raise VleoInputError(f"variance_reduction: unknown technique {it!r} (choose from "
                                 f"{', '.join(TECHNIQUES)} or none)")
        out.add(name)
    return tuple(t for t in TECHNIQUES if t in out)


@dataclass(frozen=True)
class Strata:
    """Injection strata: per stratum the species, the box face, the molecule flux (1/s) and the box of its
    face cell (lo, hi: (G, 3); along the face's normal axis the injection box's own extent)."""

    species: np.ndarray
    face: np.ndarray
    flux: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    cells: int
    q0: np.ndarray = None  # band of the Box-Muller radius uniform u1 (None: (0, 1) for every stratum)
    q1: np.ndarray = None

    def __post_init__(self):
        if self.q0 is None:
            object.__setattr__(self, "q0", np.zeros(len(self.flux)))
            object.__setattr__(self, "q1", np.ones(len(self.flux)))

    def __len__(self) -> int:
        return len(self.flux)


def whole_faces(flux, box) -> Strata:
    """One stratum per (species, face) with flux, in the engine's group order (species-major)."""
    ks, fs = np.nonzero(np.asarray(flux) > 0)
    g = len(ks)
    return Strata(ks.astype(np.int64), fs.astype(np.int64), np.asarray(flux)[ks, fs],
                  np.tile(box.lo, (g, 1)), np.tile(box.hi, (g, 1)), 1)


def bands_for(convex: bool):
    """Speed bands of a mesh: SPEED_BANDS for non-convex ones (multiple reflections: the rings' variance is in
    the fast tangential tail), one band on convex ones (a particle hits at most once and the variance is the
    hit/miss at the shadow's edge: the strata's budget goes to finer face cells instead)."""
    return (0.0, math.inf) if convex else SPEED_BANDS


def speed_bands(edges=SPEED_BANDS):
    """(q0, q1, probability) of the bands t in [t_a, t_b) of t = -ln u1: u1 in (e^-t_b, e^-t_a)."""
    t = np.asarray(edges, float)
    q = np.exp(-t)  # descending, q[0] = 1, q[-1] = 0
    return q[1:], q[:-1], q[:-1] - q[1:]


def face_cells(flux, box, cells: int, bands=(0.0, math.inf)) -> Strata:
    """Every (species, face) with flux cut into cells x cells equal cells of the face (its two tangential
    axes (axis + 1) % 3, (axis + 2) % 3) times the tangential-speed bands `bands` (edges of -ln u1); a stratum
    carries its cell's share 1/cells^2 (uniform on the face) times its band's probability of the flux."""
    flux = np.asarray(flux, float)
    t = np.linspace(0.0, 1.0, cells + 1)
    bq0, bq1, bp = speed_bands(bands)
    ks, fs, fl, lo, hi, q0, q1 = [], [], [], [], [], [], []
    for k, f in zip(*np.nonzero(flux > 0)):
        axis = FACES[f][0]
        a1, a2 = (axis + 1) % 3, (axis + 2) % 3
        ext = box.hi - box.lo
        for i in range(cells):
            for j in range(cells):
                clo, chi = box.lo.copy(), box.hi.copy()
                clo[a1], chi[a1] = box.lo[a1] + t[i] * ext[a1], box.lo[a1] + t[i + 1] * ext[a1]
                clo[a2], chi[a2] = box.lo[a2] + t[j] * ext[a2], box.lo[a2] + t[j + 1] * ext[a2]
                if i == cells - 1:
                    chi[a1] = box.hi[a1]
                if j == cells - 1:
                    chi[a2] = box.hi[a2]
                for a, b, p in zip(bq0, bq1, bp):
                    ks.append(k)
                    fs.append(f)
                    fl.append(flux[k, f] / cells**2 * p)
                    lo.append(clo)
                    hi.append(chi)
                    q0.append(a)
                    q1.append(b)
    return Strata(np.array(ks, np.int64), np.array(fs, np.int64), np.array(fl), np.array(lo), np.array(hi), cells,
                  np.array(q0), np.array(q1))


def plan_cells(n_per_batch: int, n_groups: int, n_pilot: int) -> int:
    """Cells per face edge for `n_groups` (species, face, speed band) groups: at most MAX_CELLS,
    PILOT_PER_STRATUM pilot particles per stratum on average, and at least two particles per stratum in a
    batch of the run; 1 (whole faces) down to PILOT_MIN_PER_STRATUM pilot particles and one particle per
    stratum and batch (0: too few particles for the strata)."""
    k = min(MAX_CELLS, math.isqrt(max(n_pilot // (PILOT_PER_STRATUM * n_groups), 0)),
            math.isqrt(max(n_per_batch // (2 * n_groups), 0)))
    if k == 0 and n_pilot >= PILOT_MIN_PER_STRATUM * n_groups and n_per_batch >= n_groups:
        k = 1  # whole faces x speed bands: the study's 1e5-particle budget pilots see the strata's variance too
    return k


def pilot_particles(n_particles: int) -> int:
    """Pilot size: PILOT_FRACTION of the run, at most PILOT_MAX, a multiple of PILOT_BATCHES."""
    n = min(int(PILOT_FRACTION * n_particles), PILOT_MAX)
    return n - n % PILOT_BATCHES


def neyman_scores(strata: Strata, d_sum, d_sq, counts, weights, hits=None,
                  eps: float = MIX_PROPORTIONAL) -> np.ndarray:
    """Allocation scores of the strata from a pilot: d_sum, d_sq the sums of a particle's weighted drag
    contribution and its square over the pilot's `counts` particles per stratum (weights: the pilot's
    molecules/s per particle), hits their wall hits (cost c = 1 + hits per particle; None: c = 1).
    sigma_h = std(z) of the per-molecule contribution z = d / weight, its variance shrunk towards the pooled
    within-stratum variance of the stratum's (species, face, speed band) over the face cells with SHRINK_COUNT pseudo-particles (a stratum
    that a small pilot saw few or no hits in must not be starved), score ~ (1 - eps) F sigma / sqrt(c) / sum
    + eps F / sum(F); all scores > 0, so every stratum keeps particles."""
    counts = np.asarray(counts, float)
    z1, z2 = d_sum / weights, d_sq / weights**2  # per molecule
    mean = z1 / counts
    ss = np.maximum(z2 - z1 * mean, 0.0)  # sum of squared deviations within the stratum
    _, parent = np.unique(np.column_stack([strata.species, strata.face, strata.q0]), axis=0, return_inverse=True)
    parent = parent.ravel()
    n_par = np.bincount(parent, counts)[parent]
    var_par = np.bincount(parent, ss)[parent] / np.maximum(n_par - 1.0, 1.0)
    var = (ss + SHRINK_COUNT * var_par) / (np.maximum(counts - 1.0, 0.0) + SHRINK_COUNT)
    sigma = np.sqrt(var)
    cost = 1.0 if hits is None else 1.0 + np.asarray(hits, float) / counts
    neyman = strata.flux * sigma / np.sqrt(cost)
    prop = strata.flux / strata.flux.sum()
    if not np.isfinite(neyman.sum()) or neyman.sum() <= 0:
        return prop
    return (1.0 - eps) * neyman / neyman.sum() + eps * prop


def groups(strata: Strata, score, n_per_batch: int):
    """Kernel group arrays (species, face, offset, weight, lo, hi) for `n_per_batch` particles split over the
    strata in proportion to `score` (injection.allocate: largest remainder, >= 1 each)."""
    count = allocate(score, n_per_batch)
    offset = np.concatenate([[0], np.cumsum(count)]).astype(np.int64)
    return strata.species, strata.face, offset, strata.flux / count, strata.lo, strata.hi, strata.q0, strata.q1
