"""Python API of the free-molecular DSMC: `run_dsmc(mesh, atm, surface, n_particles, ...) -> DsmcResult`.

run_dsmc = _validate (inputs -> VleoInputError) -> _plan_injection (box, fluxes, particle groups) ->
_allocate_tallies (per-batch and per-slot arrays) -> _trace (the kernel, in fixed chunks) -> _reduce
(batch means and error bars -> DsmcResult)."""

from __future__ import annotations

import dataclasses
import functools
import sys
import time
from dataclasses import dataclass
from dataclasses import field as dc_field

import numba
import numpy as np
from threadpoolctl import threadpool_limits

from vleo.dsmc import variance as vr_mod
from vleo.dsmc.bvh import Bvh, build_bvh
from vleo.dsmc.field import FlowField
from vleo.dsmc.injection import InjectionBox, allocate, face_fluxes
from vleo.dsmc.kernel_records import (
    NO_FIRST_FLIGHTS,
    NO_FIRST_HITS,
    ChunkSums,
    FieldTally,
    FirstFlights,
    Gas,
    Injection,
    ProfileTally,
    Tallies,
    Wall,
    Work,
)
from vleo.dsmc.options import Attitude, Outputs, Sampling, options_from_keywords
from vleo.dsmc.tally import DragProfile, SurfaceTally, slice_areas
from vleo.dsmc.trace import (
    N_CHUNK_SUMS,
    N_FIELD,
    N_STATS,
    N_TRI,
    ST_CAP,
    ST_EXITED,
    ST_HIT_PARTICLES,
    ST_HITS,
    ST_LEAK,
    ST_MAX_HITS,
    ST_MULTI,
    ST_RAYS,
    first_flights,
    trace_chunk,
)
from vleo.errors import VleoInputError
from vleo.geometry.convexity import is_convex
from vleo.geometry.flow_facts import body_length, projected_area
from vleo.geometry.intake import accept_body, body_center_mass, two_sided_flags
from vleo.geometry.mesh_io import as_dsmc_mesh
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.constants import K_B
from vleo.physics.frames import flow_direction, lift_direction, side_direction
from vleo.walls import WALL_LAWS, CllSurface, Surface, law_of, make_surface, wall_law

MAX_SLOTS = 16  # work slots (fixed, so results do not depend on the thread count)
SLOT_TALLY_BYTES = 64 * 2**20
N_CHUNKS = 16  # chunks of a batch's particles whose sums are added to the tallies; fixed for the same reason
# Each chunk is traced in kernel calls sized to take about CALL_S, so that Ctrl-C, which Python sees only
# between two calls, is seen within about CALL_S. A call traces whole rows of batches (the j-th batch of
# every slot) or a part of the chunk's particles of one row, so that every slot still runs its batches one after
# another; a chunk's sums run on from call to call (trace.trace_slot): where the calls are cut changes no number.
CALL_S = 0.25
CALL_PARTICLES_FIRST = 2**14  # the first call's particles; later calls follow the measured speed
CALL_PARTICLES_MAX = 2**22  # a call's particles at most: the sorted first flights hold about 80 bytes each
CALL_GROWTH = 4.0  # from one call to the next, at most this factor more or fewer particles
# meshes from this many triangles cast the first rays in the order of their entry points (trace.first_flights):
# their trees outgrow the core's cache, and rays cast one after another then share its nodes. Smaller trees
# stay in cache, and the ordering would cost more than it saves. Same numbers either way.
SORTED_FIRST_MIN_TRIANGLES = 65536


@dataclass
class RunSettings:
    """What the run was asked to do (echoed into the JSON)."""

    n_particles: int
    batches: int
    seed: int
    threads: int
    alpha_t: float | None  # None for the CLL wall
    g: float | None
    wall_temperature_K: float
    aoa_deg: float
    sideslip_deg: float
    species: list
    reflection_cap: int
    convex_shortcut: bool
    n_triangles: int
    injection: dict
    wall_model: str = "maxwell"
    alpha_n: float | None = None  # None for the Maxwell wall
    sigma_t: float | None = None
    variance_reduction: dict = dc_field(default_factory=lambda: {"techniques": []})
    # provenance: the free stream the run flew (Atmosphere.as_table) and the units of the mesh and the outputs
    atmosphere: dict | None = None
    units: dict = dc_field(default_factory=lambda: dict(UNITS))


UNITS = {"mesh": "m", "length": "m", "area": "m^2", "force": "N", "moment": "N m", "temperature": "K",
         "velocity": "m/s", "number_density": "1/m^3", "angle": "deg"}


@dataclass
class RunChecks:
    """How the run went: rarefaction, hit statistics, bookkeeping that must be zero, timings."""

    knudsen: float
    mean_free_path_m: float
    length_m: float
    hits: dict
    reflection_cap_hits: int
    leaked_particles: int
    lost_particles: int
    max_rel_speed_change: float
    wall_s: float
    trace_s: float


# the keys of DsmcResult.to_dict() before sideslip, in their order: a contract other tools read
_JSON_KEYS = ("drag_N", "drag_stderr_N", "lift_N", "lift_stderr_N", "force_N", "force_stderr_N", "moment_Nm",
              "moment_stderr_Nm", "moment_point_m", "cd", "cd_stderr", "cl", "cda_m2", "cda_stderr_m2", "a_ref_m2",
              "heat_W", "n_particles", "batches", "seed", "threads", "alpha_t", "g", "wall_temperature_K",
              "aoa_deg", "species", "species_drag_N", "knudsen", "mean_free_path_m", "length_m", "hits",
              "reflection_cap", "reflection_cap_hits", "leaked_particles", "lost_particles",
              "max_rel_speed_change", "injection", "wall_s", "trace_s", "n_triangles", "convex_shortcut")
_JSON_KEYS_SIDESLIP = ("sideslip_deg", "side_N", "side_stderr_N", "cs")
_JSON_KEYS_WALL = ("wall_model", "alpha_n", "sigma_t")  # alpha_t, g: null for CLL; alpha_n, sigma_t: null for Maxwell
_JSON_KEYS_VR = ("variance_reduction",)  # {"techniques": [...], pilot and strata facts}: docs/dsmc.md
_JSON_KEYS_PROVENANCE = ("atmosphere", "units")  # the free stream flown and the units (vleo.orbit.provenance)


@dataclass
class DsmcResult:
    """Forces in N on the body in the wind frame of vleo.physics.frames (drag along the free stream u, lift along
    l in the x-y plane, side force along s = u x l), error bars = standard error over independent
    batches. `settings` and `checks` group the echo of the inputs and the run's bookkeeping; their
    fields also read as attributes of the result (res.seed, res.knudsen, ...)."""

    drag_N: float
    drag_stderr_N: float
    lift_N: float
    lift_stderr_N: float
    side_N: float
    side_stderr_N: float
    force_N: np.ndarray
    force_stderr_N: np.ndarray
    moment_Nm: np.ndarray
    moment_stderr_Nm: np.ndarray
    moment_point_m: np.ndarray
    cd: float
    cd_stderr: float
    cl: float
    cs: float
    cda_m2: float
    cda_stderr_m2: float
    a_ref_m2: float
    heat_W: float
    species_drag_N: dict
    settings: RunSettings
    checks: RunChecks
    batch_drag_N: np.ndarray = dc_field(repr=False)
    surface: SurfaceTally | None = dc_field(default=None, repr=False)
    field: FlowField | None = dc_field(default=None, repr=False)
    profile: DragProfile | None = dc_field(default=None, repr=False)
    # run_dsmc(face_groups=...) only: (samples, groups, 3) mean force per batch of each face group in each
    # independent sample (one work slot = an equal share of the batches); None otherwise (not in the JSON)
    group_batch_force_N: np.ndarray | None = dc_field(default=None, repr=False)
    # run_dsmc(first_hits=True) only: the result of the same particles stopped at their first hit, which is
    # run_dsmc(max_reflections=1, pilot_max_reflections=<this run's cap>)'s in every number but the timings
    # (not in the JSON)
    first_hit: DsmcResult | None = dc_field(default=None, repr=False)

    def __getattr__(self, name):
        # only called when normal lookup fails: the flat names of settings and checks
        if name not in ("settings", "checks"):
            for group in (self.settings, self.checks):
                if hasattr(group, name):
                    return getattr(group, name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def to_dict(self) -> dict:
        """JSON-ready: the contract keys (unchanged since before sideslip), `speed_conservation`, the
        sideslip keys, the wall-model keys (wall_model, alpha_n, sigma_t), `variance_reduction`, then the
        provenance keys (atmosphere, units). Keys are only appended, never renamed or removed (docs/dsmc.md)."""
        def plain(v):
            return v.tolist() if isinstance(v, np.ndarray) else v

        out = {k: plain(getattr(self, k)) for k in _JSON_KEYS}
        law = wall_law(self.wall_model)
        surface = law.surface_type(*(getattr(self, p.name) for p in law.parameters), self.wall_temperature_K)
        out["speed_conservation"] = {
            "max_rel_speed_change": self.max_rel_speed_change,
            "expected_exact": law.energy_conserved(surface),
        }
        out |= {k: plain(getattr(self, k)) for k in _JSON_KEYS_SIDESLIP}
        out |= {k: getattr(self, k) for k in _JSON_KEYS_WALL}
        out |= {k: getattr(self, k) for k in _JSON_KEYS_VR}
        out |= {k: getattr(self, k) for k in _JSON_KEYS_PROVENANCE}
        return out


def _next_call(budget: int, traced: int, seconds: float) -> int:
    """Particles of the next kernel call: the last call's (`traced` in `seconds`) scaled to CALL_S, within
    CALL_GROWTH of the last `budget`, at most CALL_PARTICLES_MAX, at least one."""
    if seconds > 0.0:
        want = traced * CALL_S / seconds
        budget = min(max(want, budget / CALL_GROWTH), budget * CALL_GROWTH)
    return int(min(max(budget, 1), CALL_PARTICLES_MAX))


def _calls(c0: int, c1: int, n_batches: int, n_slots: int, budget):
    """The kernel calls (b0, b1, p0, p1) of the chunk c0..c1-1, in order: rows of n_slots batches (the j-th
    batch of every slot) with the chunk's whole range while `budget()` particles hold at least one row, else
    one row at a time in parts of budget() // n_slots particles per batch (one at least). `budget` is asked
    before each call, so the calls follow the speed measured so far."""
    rows = -(-n_batches // n_slots)
    r = 0
    while r < rows:
        fit = budget() // ((c1 - c0) * n_slots)
        if fit >= 1:
            r1 = min(rows, r + fit)
            yield r * n_slots, min(n_batches, r1 * n_slots), c0, c1
            r = r1
            continue
        p0 = c0
        while p0 < c1:
            p1 = min(c1, p0 + max(1, budget() // n_slots))
            yield r * n_slots, min(n_batches, (r + 1) * n_slots), p0, p1
            p0 = p1
        r += 1


def _progress(done: int, total: int, t0: float) -> None:
    frac = done / total
    bar = "#" * int(30 * frac)
    sys.stderr.write(f"\rvleo dsmc [{bar:<30}] {100 * frac:5.1f}%  {time.perf_counter() - t0:6.1f} s")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def _validate(mesh, atm, surface, n_particles, seed, aoa_deg, sideslip_deg, threads, batches, max_reflections,
              profile_bins, inject_faces):
    """The checked mesh (trimesh.Trimesh or ClosedMesh; other than one closed shell: cleaned by
    vleo.geometry.intake); VleoInputError naming the first bad input."""
    tm = accept_body(as_dsmc_mesh(mesh))
    if not isinstance(atm, Atmosphere) or not any(type(surface) is law.surface_type for law in WALL_LAWS.values()):
        raise VleoInputError(f"atm must be a vleo Atmosphere and surface the parameters of a wall law of vleo.walls "
                             f"({', '.join(law.surface_type.__name__ for law in WALL_LAWS.values())})")
    if int(batches) != batches or batches < 2:
        raise VleoInputError(f"batches must be an integer >= 2, got {batches!r}")
    if int(n_particles) != n_particles or n_particles < batches:
        raise VleoInputError(f"n_particles must be an integer >= batches ({batches}), got {n_particles!r}")
    if int(seed) != seed or seed < 0:
        raise VleoInputError(f"seed must be a non-negative integer, got {seed!r}")
    if threads is not None and (int(threads) != threads or not 1 <= threads <= numba.config.NUMBA_NUM_THREADS):
        raise VleoInputError(f"threads must be in 1..{numba.config.NUMBA_NUM_THREADS}, got {threads!r}")
    if not np.isfinite(aoa_deg):
        raise VleoInputError(f"angle of attack must be finite, got {aoa_deg!r}")
    if not np.isfinite(sideslip_deg):
        raise VleoInputError(f"sideslip must be finite, got {sideslip_deg!r}")
    if max_reflections < 1:
        raise VleoInputError(f"max_reflections must be >= 1, got {max_reflections!r}")
    if int(profile_bins) != profile_bins or profile_bins < 1:
        raise VleoInputError(f"profile_bins must be an integer >= 1, got {profile_bins!r}")
    if inject_faces not in ("all", "upstream"):
        raise VleoInputError(f"inject_faces must be 'all' or 'upstream', got {inject_faces!r}")
    return tm


def _plan_injection(tm, atm, surface, drift, field, inject_faces, n_per_batch, batches, n_particles):
    """Injection box, face fluxes (species, 6) and the kernel's Injection, Gas and Wall records: particles
    of a batch split over (species, face) groups in proportion to the flux (injection.allocate)."""
    box = InjectionBox.around(tm.vertices, field.margin_m if field is not None else 0.0)
    masses = atm.masses_kg
    c_gas = atm.thermal_speeds
    c_wall = np.sqrt(2.0 * K_B * surface.wall_temperature_K / masses)
    if inject_faces == "all":
        faces = range(6)
    else:
        faces = [int(np.argmax([drift @ box.inward_normal(f) for f in range(6)]))]
    flux = face_fluxes(box, drift, atm.number_densities, c_gas, faces)
    n_live = int((flux > 0).sum())
    if n_per_batch < n_live:
        raise VleoInputError(f"n_particles must be >= {n_live * batches} ({n_live} species-face groups x "
                             f"{batches} batches), got {n_particles!r}")
    alloc = allocate(flux, n_per_batch)
    ks, fs = np.nonzero(alloc)
    grp_count = alloc[ks, fs]
    grp_offset = np.concatenate([[0], np.cumsum(grp_count)]).astype(np.int64)
    grp_weight = flux[ks, fs] / grp_count
    g = len(ks)  # every group starts on its whole face
    inj = Injection(ks.astype(np.int64), fs.astype(np.int64), grp_offset, grp_weight, box.lo, box.hi, drift,
                    np.tile(box.lo, (g, 1)), np.tile(box.hi, (g, 1)), np.zeros(g), np.ones(g))
    law = law_of(surface)
    wall = Wall(law.kernel_id, np.array(law.kernel_params(surface)), c_wall)  # an array: parfors take no tuples
    return box, flux, inj, Gas(masses, c_gas), wall


def _n_slots(batches, n_tri):
    """Work slots: fixed by the inputs only (never by the thread count); fewer on huge meshes so that the
    per-slot triangle tallies stay within SLOT_TALLY_BYTES."""
    return int(min(batches, MAX_SLOTS, max(2, SLOT_TALLY_BYTES // (n_tri * N_TRI * 8))))


def _field_grid(tm, box, field, n_slots):
    """The flow-field record: an nx x ny grid over the box in x-y, in the slab |z - z_mid| < dz."""
    if field is None:
        return FieldTally(False, np.zeros(2), np.ones(2), 0.0, 0.0, np.zeros((n_slots, 1, 1, N_FIELD)))
    nx, ny = field.nx, field.ny
    glo = np.array([box.lo[0], box.lo[1]])
    gcell = np.array([(box.hi[0] - box.lo[0]) / nx, (box.hi[1] - box.lo[1]) / ny])
    zc = 0.5 * (tm.bounds[0, 2] + tm.bounds[1, 2])
    dz = field.half_thickness_m if field.half_thickness_m is not None else float(gcell.max())
    return FieldTally(True, glo, gcell, zc - dz, zc + dz, np.zeros((n_slots, nx, ny, N_FIELD)))


def _allocate_tallies(tm, box, u, moment_point, field, profile_bins, batches, n_species, n_slots, n_groups):
    """Zeroed Tallies, FieldTally and ProfileTally records, and the profile's slice edges (m from the nose)."""
    n_tri = len(tm.faces)
    tallies = Tallies(np.zeros((batches, n_species, 3)), np.zeros((batches, 3)), np.zeros(batches),
                      np.zeros((batches, N_STATS), np.int64), np.zeros(batches), np.zeros((n_slots, n_tri, N_TRI)),
                      moment_point, np.zeros((n_slots, n_groups, 3)))
    proj = tm.vertices @ u
    prof_s0 = float(proj.min())
    prof_edges = np.linspace(0.0, float(proj.max()) - prof_s0, int(profile_bins) + 1)
    # per batch: error bars of F_d/A along the body
    profile = ProfileTally(u, prof_s0, float(prof_edges[1]), np.zeros((batches, int(profile_bins))))
    return tallies, _field_grid(tm, box, field, n_slots), profile, prof_edges


def _trace(work, inj, gas, wall, bvh, tallies, field, profile, threads, progress, first_hits=NO_FIRST_HITS):
    """Run the kernel over all particles: N_CHUNKS fixed chunks of each batch's particle indices, each traced in
    calls of about CALL_S (the numbers do not depend on the calls); returns (trace seconds, threads used).
    first_hits: (Tallies, ProfileTally) of the first hits alone when work.first_hits."""
    old_threads = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(int(threads))
    # the kernels claim their work items one at a time (vleo.dsmc.claim): a thread the host slows down takes
    # fewer, and no chunk size is needed (numba's OpenMP layer splits a prange statically whatever it is)
    used_threads = numba.get_num_threads()
    edges = np.linspace(0, work.n_per_batch, min(N_CHUNKS, work.n_per_batch) + 1).astype(np.int64)
    bvh_rec = bvh.arrays()
    sort_first = bvh.tris.shape[0] >= SORTED_FIRST_MIN_TRIANGLES
    sums = np.zeros((work.n_batches, N_CHUNK_SUMS))
    budget = [CALL_PARTICLES_FIRST]
    total = work.n_per_batch * work.n_batches
    traced = 0
    t_trace = time.perf_counter()
    try:
        for j in range(len(edges) - 1):
            chunk = ChunkSums(int(edges[j]), int(edges[j + 1]), sums)
            for b0, b1, p0, p1 in _calls(chunk.p0, chunk.p1, work.n_batches, work.n_slots, lambda: budget[0]):
                t_call = time.perf_counter()
                if sort_first:
                    first = FirstFlights(*first_flights(b0, b1, p0, p1, work, inj, gas, bvh_rec))
                else:
                    first = NO_FIRST_FLIGHTS
                trace_chunk(b0, b1, p0, p1, chunk, work, inj, gas, wall, bvh_rec, tallies, field, profile, first,
                            *first_hits, used_threads)
                del first  # before the next call's are made: one call's first flights in memory at a time
                n = (b1 - b0) * (p1 - p0)
                budget[0] = _next_call(budget[0], n, time.perf_counter() - t_call)
                traced += n
                if progress:
                    _progress(traced, total, t_trace)
    finally:
        numba.set_num_threads(old_threads)
    return time.perf_counter() - t_trace, used_threads


def _stratify(tm, box, flux, inj, gas, wall, bvh, work, u, moment_point, n_particles, threads, mesh_convex,
              pilot_max_reflections=None):
    """The Injection of the stratified allocation (vleo.dsmc.variance): a pilot run with its own seed and
    proportional counts over the species x face x cell strata measures each stratum's spread of the drag
    contribution; the run's counts follow (Neyman, mixed with proportional). Speed bands only on non-convex
    meshes (vr_mod.bands_for). pilot_max_reflections: the pilot's reflection cap (None: the run's).
    Returns (Injection, facts)."""
    bands = vr_mod.bands_for(mesh_convex)
    n_groups = len(inj.grp_species) * (len(bands) - 1)
    n_pilot = vr_mod.pilot_particles(n_particles)
    pb = vr_mod.PILOT_BATCHES
    cells = vr_mod.plan_cells(work.n_per_batch, n_groups, n_pilot)
    if cells < 1:
        return inj, {"strata": f"not used: {n_particles} particles are too few for {n_groups} species x face x "
                               f"speed-band strata and their pilot"}
    t0 = time.perf_counter()
    strata = vr_mod.face_cells(flux, box, cells, bands)
    ks, fs, off, wgt, lo, hi, q0, q1 = vr_mod.groups(strata, strata.flux, n_pilot // pb)
    p_inj = Injection(ks, fs, off, wgt, box.lo, box.hi, inj.drift, lo, hi, q0, q1)
    n_slots = _n_slots(pb, len(tm.faces))
    p_work = work._replace(seed=np.uint64(int(work.seed) ^ vr_mod.PILOT_SEED_XOR), n_per_batch=n_pilot // pb,
                           n_batches=pb, n_slots=n_slots, first_hits=False)
    if pilot_max_reflections is not None:
        p_work = p_work._replace(max_reflections=int(pilot_max_reflections))
    p_tallies, p_field, p_profile, _ = _allocate_tallies(tm, box, u, moment_point, None, 1, pb, len(gas.masses),
                                                         n_slots, len(strata))
    _trace(p_work, p_inj, gas, wall, bvh, p_tallies, p_field, p_profile, threads, False)
    d = p_tallies.grp.sum(axis=0)
    score = vr_mod.neyman_scores(strata, d[:, 0], d[:, 1], np.diff(p_inj.grp_offset) * pb, p_inj.grp_weight,
                                 d[:, 2])
    ks, fs, off, wgt, lo, hi, q0, q1 = vr_mod.groups(strata, score, work.n_per_batch)
    facts = {"strata": len(strata), "cells_per_face_edge": strata.cells, "pilot_particles": n_pilot,
             "pilot_seed_xor": vr_mod.PILOT_SEED_XOR, "pilot_s": time.perf_counter() - t0,
             "proportional_share": vr_mod.MIX_PROPORTIONAL}
    facts["speed_bands"] = len(bands) - 1
    return Injection(ks, fs, off, wgt, box.lo, box.hi, inj.drift, lo, hi, q0, q1), facts


def _group_slots(batches, n_slots):
    """Work slots of a run with face groups: the largest divisor of `batches` not above the usual count, so
    that every slot (an independent sample of the group tally) holds the same number of batches; the usual
    count itself whenever it divides `batches` (then nothing changes: 32 batches -> 16 slots)."""
    for d in range(n_slots, 1, -1):
        if batches % d == 0:
            return d
    return batches  # a prime batch count above MAX_SLOTS: one slot per batch


def _group_batches(tallies, bvh, face_groups, batches):
    """(slots, groups, 3): each slot's per-triangle impulse summed over the triangles of each group and
    divided by the slot's batch count. The slots trace disjoint particle streams, so these are independent,
    equally distributed samples whose mean is the group's force (the surface tally summed over the group)."""
    lab = face_groups[bvh.tri_index]  # tallies.tri rows are in BVH triangle order
    n_groups = int(face_groups.max()) + 1
    tri = tallies.tri
    out = np.empty((tri.shape[0], n_groups, 3))
    for s in range(tri.shape[0]):
        for c in range(3):
            out[s, :, c] = np.bincount(lab, weights=tri[s, :, c], minlength=n_groups)
    return out / (batches // tri.shape[0])


def _mean_err(a, batches):
    """Batch mean and its standard error."""
    return a.mean(axis=0), a.std(axis=0, ddof=1) / np.sqrt(batches)


def _reduce(tm, atm, bvh, frame, a_ref_m2, tallies, field_rec, profile_rec, prof_edges, settings, t_start,
            trace_s, face_groups=None, slice_area=None) -> DsmcResult:
    """Batch tallies -> DsmcResult: wind-frame forces and coefficients with error bars, surface, profile
    and field maps, hit statistics and bookkeeping. slice_area: the profile slices' areas if already known
    (a mesh's, flow direction's and edges' only)."""
    u, l_dir, s_dir = frame
    batches, n_total = settings.batches, settings.n_particles
    f_b = tallies.force.sum(axis=1)
    force, force_err = _mean_err(f_b, batches)
    drag_b, lift_b, side_b = f_b @ u, f_b @ l_dir, f_b @ s_dir
    drag, drag_err = _mean_err(drag_b, batches)
    lift, lift_err = _mean_err(lift_b, batches)
    side, side_err = _mean_err(side_b, batches)
    moment, moment_err = _mean_err(tallies.moment, batches)
    q = atm.dynamic_pressure_Pa
    stats = tallies.stats.sum(axis=0)
    species_drag = {s: float((tallies.force[:, i] @ u).mean()) for i, s in enumerate(atm.species)}

    tri = tallies.tri.sum(axis=0) / batches
    per_face = np.empty_like(tri)
    per_face[bvh.tri_index] = tri
    surf = SurfaceTally(tm.triangles_center, tm.face_normals, tm.area_faces, per_face[:, :3], per_face[:, 3],
                        per_face[:, 4])
    prof_mean, prof_err = _mean_err(profile_rec.drag, batches)
    if slice_area is None:
        slice_area = slice_areas(tm, u, prof_edges + profile_rec.s0)
    profile = DragProfile(prof_edges, prof_mean, slice_area, prof_err)
    flow = None
    if field_rec.on:
        flow = FlowField.from_tally(field_rec.grid.sum(axis=0), field_rec.lo, field_rec.cell, field_rec.zlo,
                                    field_rec.zhi, batches, float(atm.number_densities.sum()))
    length = body_length(tm, u)
    mfp = atm.mean_free_path_m()
    hit_particles = int(stats[ST_HIT_PARTICLES])
    checks = RunChecks(
        knudsen=mfp / length, mean_free_path_m=mfp, length_m=length,
        hits={"hits_per_particle": float(stats[ST_HITS] / n_total),
              "hits_per_hitting_particle": float(stats[ST_HITS] / max(hit_particles, 1)),
              "hitting_fraction": hit_particles / n_total,
              "multiple_reflection_fraction": float(stats[ST_MULTI] / max(hit_particles, 1)),
              "max_hits": int(tallies.stats[:, ST_MAX_HITS].max()), "total_hits": int(stats[ST_HITS]),
              "rays_cast": int(stats[ST_RAYS])},
        reflection_cap_hits=int(stats[ST_CAP]), leaked_particles=int(stats[ST_LEAK]),
        lost_particles=int(n_total - stats[ST_EXITED] - stats[ST_CAP] - stats[ST_LEAK]),
        max_rel_speed_change=float(tallies.speed_dev.max()), wall_s=0.0, trace_s=trace_s)
    res = DsmcResult(
        drag_N=float(drag), drag_stderr_N=float(drag_err), lift_N=float(lift), lift_stderr_N=float(lift_err),
        side_N=float(side), side_stderr_N=float(side_err),
        force_N=force, force_stderr_N=force_err, moment_Nm=moment, moment_stderr_Nm=moment_err,
        moment_point_m=tallies.ref_point, cd=float(drag / (q * a_ref_m2)),
        cd_stderr=float(drag_err / (q * a_ref_m2)), cl=float(lift / (q * a_ref_m2)),
        cs=float(side / (q * a_ref_m2)), cda_m2=float(drag / q), cda_stderr_m2=float(drag_err / q),
        a_ref_m2=float(a_ref_m2), heat_W=float(tallies.heat.mean()), species_drag_N=species_drag,
        settings=settings, checks=checks, batch_drag_N=drag_b, surface=surf, field=flow, profile=profile,
        group_batch_force_N=None if face_groups is None else _group_batches(tallies, bvh, face_groups, batches))
    checks.wall_s = time.perf_counter() - t_start
    return res


def _resolve_surface(surface, wall_model=None, alpha_n=None, sigma_t=None):
    """The wall of run_dsmc's arguments: `surface` as given (Surface: Maxwell, CllSurface: CLL), or with
    wall_model="cll" a CllSurface(alpha_n, sigma_t) at the default wall temperature (surface None) or at
    the wall temperature of a CllSurface `surface`."""
    if wall_model is None and alpha_n is None and sigma_t is None:
        return surface
    if wall_model not in ("maxwell", "cll"):
        raise VleoInputError(f"wall_model must be 'maxwell' or 'cll', got {wall_model!r}")
    if wall_model == "maxwell":
        if alpha_n is not None or sigma_t is not None:
            raise VleoInputError("alpha_n and sigma_t belong to wall_model='cll'")
        if not isinstance(surface, Surface):
            raise VleoInputError("wall_model='maxwell' needs a Maxwell Surface(alpha_t, g)")
        return surface
    if isinstance(surface, Surface):
        raise VleoInputError("wall_model='cll' with a Maxwell Surface(alpha_t, g): pass a CllSurface, or "
                             "surface=None with alpha_n and sigma_t")
    if alpha_n is None and sigma_t is None and isinstance(surface, CllSurface):
        return surface
    tw = surface.wall_temperature_K if isinstance(surface, CllSurface) else Surface(1.0, 1.0).wall_temperature_K
    return make_surface("cll", alpha_n=alpha_n, sigma_t=sigma_t, wall_temperature_K=tw)


def blas_on_one_thread(run):
    """Run with BLAS on one thread (threadpoolctl). The run's setup makes a few large numpy products (mesh
    vertices and normals against the flow direction); OpenBLAS then keeps its worker threads spinning for
    ~0.1 s, and on a two-core machine they took a core from the numba kernel's two threads: on the 82k-triangle
    sphere (1e6 particles) the first two kernel calls ran at one-thread speed and the trace took 0.49-0.53 s
    instead of 0.43-0.45 s (docs/speed.md, *Threads*). One BLAS thread also makes those products' sums
    independent of the machine's core count."""

    @functools.wraps(run)
    def wrapped(*args, **kwargs):
        with threadpool_limits(limits=1, user_api="blas"):
            return run(*args, **kwargs)

    return wrapped


@blas_on_one_thread
def run_dsmc(mesh, atm: Atmosphere, surface, n_particles: int, seed: int = 0, attitude: Attitude | None = None,
             sampling: Sampling | None = None, outputs: Outputs | None = None, bvh: Bvh | None = None,
             **keywords) -> DsmcResult:
    """Collisionless DSMC of `mesh` (trimesh.Trimesh, ClosedMesh, (vertices, faces) or a path) in the free
    stream `atm` with the wall `surface`: the parameters of a wall law of vleo.walls, e.g. `Surface(alpha_t, g)`
    (PICLas Maxwell wall) or `CllSurface(alpha_n, sigma_t)` (Cercignani-Lampis-Lord, docs/cll.md). Equivalently
    wall_model="cll" with alpha_n, sigma_t (surface None: default wall temperature; or a CllSurface whose wall
    temperature is kept).

    The options come in three records of vleo.dsmc.options: attitude (aoa_deg, sideslip_deg), sampling (threads,
    batches, max_reflections, inject_faces, convex_shortcut, variance_reduction, pilot_max_reflections) and outputs
    (a_ref_m2, moment_point, field, profile_bins, face_groups, first_hits, progress); each of their fields may also
    be given as a keyword (run_dsmc(..., aoa_deg=10, batches=16)), which replaces the record's value.
    bvh: a tree of this mesh built before (vleo.dsmc.bvh.build_bvh), to reuse across runs.

    n_particles: test particles in total (rounded down to a multiple of `batches`).
    aoa_deg, sideslip_deg: free stream u = (cos chi cos beta, sin chi cos beta, sin beta) (vleo.physics.frames).
    moment_point: moment reference point (default: centroid of the mesh volume).
    inject_faces: "all" (correct) or "upstream" (only the face facing the flow; biased, for comparison).
    convex_shortcut: on a convex mesh a reflected particle cannot hit the body again, so its exit ray is
        not cast (same results, fewer rays); False casts it anyway (for tests and benchmarks).
    variance_reduction: None / () (default: the plain estimator) or techniques of vleo.dsmc.variance,
        "wall" (Rao-Blackwellised wall tally, Maxwell wall) and "strata" (pilot + Neyman allocation over
        species x face x face cells); a list or a comma-separated string. Unbiased; different numbers.
    pilot_max_reflections: reflection cap of the strata's pilot (None: `max_reflections`). A first-hit-only
        run (max_reflections=1) given the cap of a full run with the same seed gets the same strata counts,
        hence the same particles and first hits as that run (paired runs, vleo.study.parts). The counts
        stay fixed before the run, so the estimate stays unbiased.
    face_groups: optional non-negative integer label per triangle (mesh face order), e.g. the parts of an
        appendage mesh: the result then also carries `group_batch_force_N`, the force of each group in
        each independent sample of the run (work slot), for per-group error bars from one run
        (vleo.study.parts.batch_part_drag). Costs slots x groups x 3 floats; every other number of the run
        is unchanged whenever the usual slot count divides `batches` (32 batches: always).
    first_hits: also tally each particle's first hit alone: the result then carries `first_hit`, the
        DsmcResult that this run stopped at the first hit (max_reflections=1, with this run's strata pilot)
        would give, in every number but the timings, from the same particles: the paired first-hit run of
        vleo.study.parts.multiple_reflection_share without tracing its particles a second time. Not with
        `field` (the first-hit run's flow field would end at the first hits).
    """
    t_start = time.perf_counter()
    attitude, sampling, outputs, wall_keywords = options_from_keywords(attitude or Attitude(), sampling or Sampling(),
                                                                       outputs or Outputs(), keywords)
    aoa_deg, sideslip_deg = attitude.aoa_deg, attitude.sideslip_deg
    threads, batches, max_reflections = sampling.threads, sampling.batches, sampling.max_reflections
    inject_faces, convex_shortcut = sampling.inject_faces, sampling.convex_shortcut
    variance_reduction, pilot_max_reflections = sampling.variance_reduction, sampling.pilot_max_reflections
    a_ref_m2, moment_point, field, profile_bins = outputs.a_ref_m2, outputs.moment_point, outputs.field, \
        outputs.profile_bins
    face_groups, first_hits, progress = outputs.face_groups, outputs.first_hits, outputs.progress
    surface = _resolve_surface(surface, **wall_keywords)
    tm = _validate(mesh, atm, surface, n_particles, seed, aoa_deg, sideslip_deg, threads, batches,
                   max_reflections, profile_bins, inject_faces)
    techniques = vr_mod.parse_techniques(variance_reduction)
    if "wall" in techniques and not law_of(surface).conditional_mean:
        raise VleoInputError(f"variance_reduction 'wall' needs the Maxwell wall (its conditional mean is not "
                             f"implemented for {surface.model})")
    if first_hits and field is not None:
        raise VleoInputError("first_hits tallies no flow field: run with max_reflections=1 for the first hits' field")
    batches = int(batches)
    n_per_batch = int(n_particles) // batches
    frame = (flow_direction(aoa_deg, sideslip_deg), lift_direction(aoa_deg, sideslip_deg),
             side_direction(aoa_deg, sideslip_deg))
    u = frame[0]
    if a_ref_m2 is None:
        a_ref_m2 = projected_area(tm, u)
    if not np.isfinite(a_ref_m2) or a_ref_m2 <= 0:
        raise VleoInputError(f"reference area must be > 0 m^2, got {a_ref_m2!r}")

    box, flux, inj, gas, wall = _plan_injection(tm, atm, surface, atm.velocity_m_s * u, field, inject_faces,
                                                n_per_batch, batches, n_particles)
    if bvh is None:
        flags = two_sided_flags(tm)
        bvh = build_bvh(tm.vertices, tm.faces, two_sided=flags if flags.any() else None)
    if moment_point is None:
        moment_point = body_center_mass(tm)
    moment_point = np.asarray(moment_point, float)
    mesh_convex = is_convex(tm)
    convex = bool(convex_shortcut) and mesh_convex
    n_slots = _n_slots(batches, len(tm.faces))
    if face_groups is not None:
        face_groups = np.asarray(face_groups)
        if face_groups.shape != (len(tm.faces),) or not np.issubdtype(face_groups.dtype, np.integer) \
                or face_groups.min() < 0:
            raise VleoInputError(f"face_groups must be one non-negative integer label per triangle "
                                 f"({len(tm.faces)}), got shape {face_groups.shape} of {face_groups.dtype}")
        face_groups = face_groups.astype(np.int64)
        n_slots = _group_slots(batches, n_slots)
    nudge = 1e-9 * float(np.max(box.hi - box.lo))  # restart off the wall, relative to the box size
    work = Work(np.uint64(seed), n_per_batch, batches, n_slots, convex, nudge, int(max_reflections),
                "wall" in techniques, bool(first_hits))
    vr_facts = {"techniques": list(techniques)}
    if "strata" in techniques:
        if pilot_max_reflections is not None and int(pilot_max_reflections) < 1:
            raise VleoInputError(f"pilot_max_reflections must be >= 1, got {pilot_max_reflections!r}")
        inj, facts = _stratify(tm, box, flux, inj, gas, wall, bvh, work, u, moment_point, n_per_batch * batches,
                               threads, mesh_convex, pilot_max_reflections)
        vr_facts |= facts
    tallies, field_rec, profile_rec, prof_edges = _allocate_tallies(tm, box, u, moment_point, field, profile_bins,
                                                                    batches, len(atm.species), n_slots,
                                                                    len(inj.grp_species))

    hit1 = NO_FIRST_HITS
    if first_hits:  # the same shapes: the first-hit run's tallies
        t1, _, p1, _ = _allocate_tallies(tm, box, u, moment_point, None, profile_bins, batches, len(atm.species),
                                         n_slots, len(inj.grp_species))
        hit1 = (t1, p1)
    trace_s, used_threads = _trace(work, inj, gas, wall, bvh, tallies, field_rec, profile_rec, threads, progress,
                                   hit1)

    # every law's coefficients are keys of the JSON (null where the run's law has no such coefficient)
    coefficients = dict.fromkeys(("alpha_t", "g", "alpha_n", "sigma_t"))
    coefficients |= {p.name: float(getattr(surface, p.name)) for p in law_of(surface).parameters}
    settings = RunSettings(
        n_particles=n_per_batch * batches, batches=batches, seed=int(seed), threads=int(used_threads),
        alpha_t=coefficients["alpha_t"], g=coefficients["g"],
        wall_temperature_K=float(surface.wall_temperature_K),
        aoa_deg=float(aoa_deg), sideslip_deg=float(sideslip_deg), species=list(atm.species),
        reflection_cap=int(max_reflections), convex_shortcut=convex, n_triangles=len(tm.faces),
        injection={"faces": inject_faces, "box_lo_m": box.lo.tolist(), "box_hi_m": box.hi.tolist(),
                   "molecules_per_s": float(flux.sum()), "groups": len(inj.grp_species)},
        wall_model=surface.model, alpha_n=coefficients["alpha_n"], sigma_t=coefficients["sigma_t"],
        variance_reduction=vr_facts, atmosphere=atm.as_table())
    res = _reduce(tm, atm, bvh, frame, a_ref_m2, tallies, field_rec, profile_rec, prof_edges, settings, t_start,
                  trace_s, face_groups)
    if first_hits:
        one = _reduce(tm, atm, bvh, frame, a_ref_m2, hit1[0], field_rec, hit1[1], prof_edges,
                      dataclasses.replace(settings, reflection_cap=1), t_start, trace_s, face_groups,
                      res.profile.area_m2)
        one.checks.wall_s = res.checks.wall_s  # one run made both
        res.first_hit = one
    return res
