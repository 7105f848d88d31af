"""The tracing kernel: inject, fly straight, reflect on the mesh until the particle leaves the box, tally.

Work is split into a fixed number of slots (independent of the thread count); slot s owns batches
s, s + S, s + 2S, ... and its own surface and field tallies, and within a batch particles run in index
order. Every sum therefore happens in the same order for any number of threads. The kernels run one part per
thread, and each part claims slots (or batches, or blocks of rays) one at a time (claim.py), so which thread runs
a slot changes only the time.

`trace_chunk(b0, b1, p0, p1, chunk, work, inj, gas, wall, bvh, tallies, field, profile, first, parts)` traces
particles p0..p1-1 of batches b0..b1-1 and takes its inputs as the records of `records.py`: the fixed chunk that
p0..p1-1 is a part of and its running sums (ChunkSums), what to trace (Work), the free-stream source (Injection), the species (Gas),
the wall law (Wall: its kernel id and parameters, vleo.walls), the mesh (BvhArrays), and the three tallies it adds into (Tallies: forces,
moments, heat, statistics, per-triangle; FieldTally: flow-field grid; ProfileTally: drag along the body), and
the particles' first flights (FirstFlights: `first_flights` injects the call's particles and casts their first rays
in the order of their entry points, on large meshes; NO_FIRST_FLIGHTS: the loop does both itself); `parts` is
the number of threads. `trace_slot` does one slot's share of a call."""

import numpy as np
from numba import get_num_threads, njit, prange

from vleo.dsmc.bvh import cast_rays, closest_hit
from vleo.dsmc.claim import claim_next, new_counter
from vleo.dsmc.injection import flux_normal_drift, flux_normal_weights, inject_in_cell_w
from vleo.rng import stream_key
from vleo.walls.kernel import expected_reemission, reemit

# columns of the per-batch integer statistics
ST_HIT_PARTICLES, ST_MULTI, ST_HITS, ST_CAP, ST_LEAK, ST_EXITED, ST_MAX_HITS, ST_RAYS = range(8)
N_STATS = 8
# columns of the per-triangle tallies: impulse rate on the body (3), energy rate into the wall, hit rate
N_TRI = 5
# field channels: number density (time-weighted), and time-weighted velocity components
N_FIELD = 4
# first flights (`first_flights`): rays cast per work item, and the most bins per face edge of the ray order
CAST_BLOCK = 1024
MAX_BIN_BITS = 8
# `entry_order`: particles per part at least (below, one thread sorts them: the parts' offsets cost more)
ENTRY_PART_MIN = 4096
# hits a slot keeps before adding them to its triangle tallies (`add_hits`): 512 x 48 bytes, within L1
HIT_BUFFER = 512
# columns of ChunkSums.sums, a batch's sums carried from one call to the next within a chunk: the batch's
# moment (0-2) and heat (3), its first hits' moment and heat (4-7: acc1[3:7]); the group in progress at the
# call's end (one at most: a group is a contiguous range of particles): force (8-10), drag contributions'
# sum and sum of squares (11, 12), wall hits (13), first hits' force (14-16: acc1[0:3])
N_CHUNK_SUMS = 17


@njit(cache=True, inline="always")
def _box_exit(px, py, pz, dx, dy, dz, lo, hi):
    t = np.inf
    if dx > 0.0:
        t = min(t, (hi[0] - px) / dx)
    elif dx < 0.0:
        t = min(t, (lo[0] - px) / dx)
    if dy > 0.0:
        t = min(t, (hi[1] - py) / dy)
    elif dy < 0.0:
        t = min(t, (lo[1] - py) / dy)
    if dz > 0.0:
        t = min(t, (hi[2] - pz) / dz)
    elif dz < 0.0:
        t = min(t, (lo[2] - pz) / dz)
    return max(t, 0.0)


@njit(cache=True, inline="always")
def _clip_to_slab(p, d, lo, hi, ta, tb):
    """Narrow the parameter interval [ta, tb] of p + t d to the slab lo < p < hi (empty: ta >= tb)."""
    if abs(d) < 1e-300:
        if p <= lo or p >= hi:
            return 1.0, 0.0
        return ta, tb
    t0, t1 = (lo - p) / d, (hi - p) / d
    return max(ta, min(t0, t1)), min(tb, max(t0, t1))


@njit(cache=True, inline="always")
def _first_crossing(p, d, lo, cell, i):
    """Parameter t of the first cell boundary that p + t d crosses from cell i, and the step between
    boundaries (grid traversal, Amanatides & Woo); infinite for a ray parallel to the boundaries."""
    if abs(d) > 1e-300:
        boundary = lo + (i + (1 if d > 0 else 0)) * cell
        return (boundary - p) / d, cell / abs(d)
    return np.inf, np.inf


@njit(cache=True)
def field_segment(px, py, pz, dx, dy, dz, t_end, dwell_per_m, vx, vy, vz, fld, field):
    """Track-length estimator: add weight * time in cell (and * velocity) to `fld` (one slot's grid of
    the records.FieldTally `field`) for every x-y cell that the segment o + t d, 0 <= t <= t_end,
    crosses inside the slab zlo < z < zhi."""
    glo, gcell, zlo, zhi = field.lo, field.cell, field.zlo, field.zhi
    nx, ny = fld.shape[0], fld.shape[1]
    ta, tb = _clip_to_slab(pz, dz, zlo, zhi, 0.0, t_end)
    ta, tb = _clip_to_slab(px, dx, glo[0], glo[0] + nx * gcell[0], ta, tb)
    ta, tb = _clip_to_slab(py, dy, glo[1], glo[1] + ny * gcell[1], ta, tb)
    if ta >= tb:
        return
    x0 = px + ta * dx
    y0 = py + ta * dy
    ix = min(max(int((x0 - glo[0]) / gcell[0]), 0), nx - 1)
    iy = min(max(int((y0 - glo[1]) / gcell[1]), 0), ny - 1)
    sx = 1 if dx > 0 else -1
    sy = 1 if dy > 0 else -1
    tx, dtx = _first_crossing(px, dx, glo[0], gcell[0], ix)
    ty, dty = _first_crossing(py, dy, glo[1], gcell[1], iy)
    t = ta
    while t < tb:
        tn = min(tx, ty, tb)
        dwell = (tn - t) * dwell_per_m
        if dwell > 0.0:
            fld[ix, iy, 0] += dwell
            fld[ix, iy, 1] += dwell * vx
            fld[ix, iy, 2] += dwell * vy
            fld[ix, iy, 3] += dwell * vz
        t = tn
        if tn >= tb:
            break
        if tx <= ty:
            ix += sx
            tx += dtx
        else:
            iy += sy
            ty += dty
        if ix < 0 or ix >= nx or iy < 0 or iy >= ny:
            break


@njit(cache=True, inline="always")
def wall_impulse(wgt, m, vx, vy, vz, v2s, rx, ry, rz, r2s):
    """Impulse rate on the body (N) and energy rate into the wall (W) of one hit of a test particle of
    weight `wgt` (molecules/s) and mass m arriving with v (|v|^2 = v2s) and leaving with r."""
    return (wgt * m * (vx - rx), wgt * m * (vy - ry), wgt * m * (vz - rz), wgt * 0.5 * m * (v2s - r2s))


@njit(cache=True, inline="always")
def moment_about(ref, hx, hy, hz, jx, jy, jz):
    """(h - ref) x j: moment about `ref` of the impulse j delivered at the hit point h."""
    ax, ay, az = hx - ref[0], hy - ref[1], hz - ref[2]
    return ay * jz - az * jy, az * jx - ax * jz, ax * jy - ay * jx


@njit(cache=True, inline="always")
def buffer_hit(hb_tri, hb_val, nb, tri, jx, jy, jz, e, wgt):
    """Keep one hit for the slot's triangle tallies (`add_hits`): entry nb of the buffer."""
    hb_tri[nb] = tri
    hb_val[nb, 0] = jx
    hb_val[nb, 1] = jy
    hb_val[nb, 2] = jz
    hb_val[nb, 3] = e
    hb_val[nb, 4] = wgt


@njit(cache=True, inline="always")
def add_hits(tri_t, hb_tri, hb_val, nb):
    """Add the buffered hits 0..nb-1 to the slot's rows of their triangles (impulse, energy, hit rate), in the
    order they were made: each sum takes its terms in the order the unbuffered tally took them, so the same bits.
    Why buffer: a large mesh's tallies (slots x triangles x 5 float64: 52 MB on 82k triangles) miss the caches
    on nearly every hit; between the hits' wall-model arithmetic the core keeps only a few such misses in
    flight, while this tight loop of independent updates overlaps many."""
    for k in range(nb):
        tri = hb_tri[k]
        tri_t[tri, 0] += hb_val[k, 0]
        tri_t[tri, 1] += hb_val[k, 1]
        tri_t[tri, 2] += hb_val[k, 2]
        tri_t[tri, 3] += hb_val[k, 3]
        tri_t[tri, 4] += hb_val[k, 4]


@njit(cache=True, inline="always")
def tally_profile(prof_drag, profile, b, hx, hy, hz, jx, jy, jz):
    """Add one hit's drag to the slice of batch b's profile `prof_drag` (= profile.drag, passed as an array: see
    trace_chunk) that holds the hit point (distance from the nose along the flow)."""
    u = profile.flow_dir
    ib = int((hx * u[0] + hy * u[1] + hz * u[2] - profile.s0) / profile.ds)
    ib = min(max(ib, 0), prof_drag.shape[1] - 1)
    prof_drag[b, ib] += jx * u[0] + jy * u[1] + jz * u[2]


@njit(cache=True, inline="always")
def store_batch_stats(stats, b, n_hitp, n_multi, n_hits, n_cap, n_leak, n_exit, max_hits, n_rays):
    """Add a batch's counters (kept in registers while tracing) to its row of the statistics."""
    stats[b, ST_HIT_PARTICLES] += n_hitp
    stats[b, ST_MULTI] += n_multi
    stats[b, ST_HITS] += n_hits
    stats[b, ST_CAP] += n_cap
    stats[b, ST_LEAK] += n_leak
    stats[b, ST_EXITED] += n_exit
    stats[b, ST_RAYS] += n_rays
    stats[b, ST_MAX_HITS] = max(stats[b, ST_MAX_HITS], max_hits)


@njit(cache=True, inline="always")
def flight_direction(vx, vy, vz):
    """|v|^2, |v| and the unit direction of a flight with velocity v: one home for first_flights and the
    tracing loop, whose rays must agree in every bit."""
    v2s = vx * vx + vy * vy + vz * vz
    speed = np.sqrt(v2s)
    return v2s, speed, vx / speed, vy / speed, vz / speed


@njit(cache=True, inline="always")
def _face_bin(x, lo, hi, bins):
    """Bin (0 .. bins - 1) of coordinate x on [lo, hi]."""
    return min(max(int((x - lo) / (hi - lo) * bins), 0), bins - 1)


@njit(cache=True, inline="always")
def _spread_bits(x):
    """The bits of x (0 <= x < 2**16) moved to the even positions: bit b to bit 2b."""
    x = (x | (x << 8)) & 0x00FF00FF
    x = (x | (x << 4)) & 0x0F0F0F0F
    x = (x | (x << 2)) & 0x33333333
    return (x | (x << 1)) & 0x55555555


@njit(cache=True, inline="always")
def _morton(i, j):
    """Z-order key of bin (i, j) (i, j < 2**MAX_BIN_BITS): bit b of i goes to bit 2b, of j to bit 2b + 1, so keys
    next to each other are bins next to each other on the face. Four masked shifts per coordinate, not a loop
    over the bits: 7-10 ms less per 1e6 particles on one thread."""
    return _spread_bits(i) | (_spread_bits(j) << 1)


@njit(cache=True)
def bin_bits(n):
    """Bits per face edge of the ray order for n rays: about 8 rays per bin of a face, 1 to MAX_BIN_BITS."""
    bits = 1
    while bits < MAX_BIN_BITS and 4 ** (bits + 1) * 8 <= n:
        bits += 1
    return bits


def first_flights(b0, b1, p0, p1, work, inj, gas, bvh):
    """Inject particles p0..p1-1 of batches b0..b1-1 and cast each one's first ray. Returns, per particle q =
    (b - b0) * (p1 - p0) + (i - p0): position and velocity (q, 6), its stream after the injection's draws, and its
    first hit (t, triangle in BVH order or -1), for trace_chunk to go on from (records.FirstFlights).

    The rays are cast in the order of their entry points: box face, then the Morton order of a grid of
    2**bits x 2**bits bins over that face, so that rays cast one after another walk the same BVH nodes and
    triangles (they stay in cache; the traversal's branches repeat). A ray's hit does not depend on when it
    is cast, so every number is the one of casting in index order.

    Four kernels, called in turn: the same loops in one parallel function are no faster (icosphere 6, within the
    host's noise), nor is one parallel loop of items that each inject, sort and cast a share of the particles
    (less reuse of the tree between neighbouring rays: 10-18 % slower on one thread; docs/speed.md, *Routes
    measured and not taken*)."""
    parts = get_num_threads()
    pv, st, key, per_face = inject_first_flights(b0, b1, p0, p1, work, inj, gas, parts)
    perm, pos = entry_order(key, per_face, parts)
    t_cast, tri_cast = cast_in_order(pv, perm, bvh, parts)
    t_first, tri_first = to_particle_order(t_cast, tri_cast, pos)
    return pv, st, t_first, tri_first


# error_model="numpy": as trace_chunk (speeds are never zero)
@njit(cache=True, parallel=True, error_model="numpy")
def inject_first_flights(b0, b1, p0, p1, work, inj, gas, parts):
    """`first_flights`' particles injected: (position and velocity (q, 6), stream, entry key, keys per face); the
    key is the box face, then the Morton order of the particle's bin on it."""
    n_b = p1 - p0
    n = (b1 - b0) * n_b
    bits = bin_bits(n)
    bins = 1 << bits
    per_face = bins * bins
    pv = np.empty((n, 6))
    st = np.empty(n, np.uint64)
    key = np.empty(n, np.int64)
    lo, hi = inj.box_lo, inj.box_hi
    nxt = new_counter()  # the next batch to claim (claim.py: no static split of the batches)
    for _part in prange(parts):
        while True:
            b = b0 + claim_next(nxt)
            if b >= b1:
                break
            for grp in range(inj.grp_species.shape[0]):
                lo_i = max(p0, inj.grp_offset[grp])
                hi_i = min(p1, inj.grp_offset[grp + 1])
                face = inj.grp_face[grp]
                c = gas.thermal_speeds[inj.grp_species[grp]]
                glo, ghi = inj.grp_lo[grp], inj.grp_hi[grp]
                axis = face // 2
                a1, a2 = (axis + 1) % 3, (axis + 2) % 3
                a = flux_normal_drift(inj.drift, face, c)
                w_gauss, w_ray = flux_normal_weights(a)  # once per group, not per particle
                for i in range(lo_i, hi_i):
                    q = (b - b0) * n_b + i - p0
                    px, py, pz, vx, vy, vz, state = inject_in_cell_w(glo, ghi, inj.drift, face, c, inj.grp_q0[grp],
                                                                     inj.grp_q1[grp], a, w_gauss, w_ray,
                                                                     stream_key(work.seed, b * work.n_per_batch + i))
                    pv[q, 0], pv[q, 1], pv[q, 2], pv[q, 3], pv[q, 4], pv[q, 5] = px, py, pz, vx, vy, vz
                    st[q] = state
                    u1 = px if a1 == 0 else (py if a1 == 1 else pz)
                    u2 = px if a2 == 0 else (py if a2 == 1 else pz)
                    key[q] = face * per_face + _morton(_face_bin(u1, lo[a1], hi[a1], bins),
                                                       _face_bin(u2, lo[a2], hi[a2], bins))
    return pv, st, key, per_face


@njit(cache=True, parallel=True)
def entry_order(key, per_face, threads):
    """Counting sort of the particles by key (stable): (perm, the particle cast r-th; pos, the place of
    particle q in the cast order).

    One part of the particles per thread: each part counts its keys, the offsets run key by key and, within
    a key, part by part, and each part places its particles in index order. A stable sort has one answer, so
    the number of parts (threads) changes nothing but the time; on one thread this is the serial sort."""
    n = key.shape[0]
    n_keys = 6 * per_face
    parts = max(1, min(threads, n // ENTRY_PART_MIN))
    # np.empty and zeroed in the loop: np.zeros in a parallel function is a parallel loop of its own (under a
    # chunk size of 1, as the kernels once ran, it took 6 ms for these 25 000 counters)
    start = np.empty((parts, n_keys), np.int64)
    for j in prange(parts):
        row = start[j]
        for k in range(n_keys):
            row[k] = 0
        for q in range(j * n // parts, (j + 1) * n // parts):
            row[key[q]] += 1
    run = 0
    for k in range(n_keys):  # exclusive offsets: key by key, part by part within a key (the stable order)
        for j in range(parts):
            c = start[j, k]
            start[j, k] = run
            run += c
    perm = np.empty(n, np.int64)
    pos = np.empty(n, np.int64)
    for j in prange(parts):
        row = start[j]
        for q in range(j * n // parts, (j + 1) * n // parts):
            r = row[key[q]]
            row[key[q]] = r + 1
            pos[q] = r
            perm[r] = q
    return perm, pos


@njit(cache=True, parallel=True, error_model="numpy")
def cast_in_order(pv, perm, bvh, parts):
    """The first rays of particles perm[0], perm[1], ... (positions and velocities `pv`), in that order, in blocks
    of CAST_BLOCK per work item: (t, triangle) in cast order, each block's stored by its own thread (written
    straight to particle order, two threads' scattered writes would share cache lines and pass them back and
    forth)."""
    n = pv.shape[0]
    t_cast = np.empty(n)
    tri_cast = np.empty(n, np.int64)
    n_blocks = (n + CAST_BLOCK - 1) // CAST_BLOCK
    nxt = new_counter()  # the next block to claim (claim.py: no static split of the blocks)
    for _part in prange(parts):
        rays = np.empty((CAST_BLOCK, 6))
        stack = np.empty(bvh.stack_size, np.int64)
        stack_t = np.empty(bvh.stack_size)
        while True:
            blk = claim_next(nxt)
            if blk >= n_blocks:
                break
            r0, r1 = blk * CAST_BLOCK, min(n, (blk + 1) * CAST_BLOCK)
            # the block's rays gathered first: independent loads the core overlaps (read inside the cast loop,
            # each would be a cache miss on the traversal's path)
            for r in range(r0, r1):
                q = perm[r]
                _, _, dx, dy, dz = flight_direction(pv[q, 3], pv[q, 4], pv[q, 5])
                rays[r - r0, 0], rays[r - r0, 1], rays[r - r0, 2] = pv[q, 0], pv[q, 1], pv[q, 2]
                rays[r - r0, 3], rays[r - r0, 4], rays[r - r0, 5] = dx, dy, dz
            cast_rays(rays, 0, r1 - r0, t_cast, tri_cast, r0, bvh.nodes, bvh.links, bvh.tris, bvh.order, stack,
                      stack_t)
    return t_cast, tri_cast


@njit(cache=True, parallel=True)
def to_particle_order(t_cast, tri_cast, pos):
    """The hits of `cast_in_order` back in particle order, a block of particles per work item."""
    n = pos.shape[0]
    t_first = np.empty(n)
    tri_first = np.empty(n, np.int64)
    for blk in prange((n + CAST_BLOCK - 1) // CAST_BLOCK):
        for q in range(blk * CAST_BLOCK, min(n, (blk + 1) * CAST_BLOCK)):
            t_first[q] = t_cast[pos[q]]
            tri_first[q] = tri_cast[pos[q]]
    return t_first, tri_first


# error_model="numpy": no Python zero-division checks in the hot loop (speeds are never zero)
@njit(cache=True, error_model="numpy")
def trace_slot(s, b0, b1, p0, p1, chunk, work, inj, gas, wall, bvh, tallies, field, profile, first, stack, stack_t, hb_tri,
               hb_val, hit1, prof1, hb1_tri, hb1_val, acc1, cnt1):
    """Slot s's share of a `trace_chunk` call: particles p0..p1-1 of its batches s, s + S, ... within b0..b1-1
    (b0 a multiple of S), in index order, into its own rows of the tallies. p0..p1-1 is a part of the fixed chunk chunk.p0..chunk.p1-1: a batch's
    and a group's floating-point sums start at the chunk's first particle, run on through chunk.sums from one
    call to the next, and are added to the tallies after the chunk's last particle, so that each sum takes the
    same terms in the same order however the chunk is cut into calls; counts and extremes are added per call
    (exact either way). stack, stack_t: the traversal's scratch; hb_tri, hb_val: the hit buffer
    (empty on return). With work.first_hits, every particle's first hit also goes into `hit1` (Tallies) and
    `prof1` (ProfileTally) through its own hit buffer hb1_tri, hb1_val: each sum taken in the order the run
    with max_reflections=1 takes it, so those tallies are that run's in every bit; all but `hit1.grp` (the
    per-group spreads that only a strata pilot's tallies hand on). acc1 (9 floats), cnt1 (2 ints): the first
    hits' running sums and counters, in memory rather than in registers, so that a run without first hits keeps
    the registers of its own loop. `trace_chunk` is the loop that claims the slots and calls this."""
    n_groups = inj.grp_species.shape[0]
    n_per_batch, n_slots = work.n_per_batch, work.n_slots
    ref_point = tallies.ref_point
    # the arrays the loop writes into are taken out of their records here: numba (0.68) loses writes made
    # through a record's field inside a prange loop (`tallies.heat[b] += x` would not reach the caller),
    # while reads through records are fine
    b_force, b_moment, b_heat, b_stats, b_speed_dev = (tallies.force, tallies.moment, tallies.heat,
                                                       tallies.stats, tallies.speed_dev)
    s_tri, s_field, b_prof, s_grp = tallies.tri, field.grid, profile.drag, tallies.grp
    c0, c1, c_sums = chunk.p0, chunk.p1, chunk.sums
    u0, u1, u2 = profile.flow_dir[0], profile.flow_dir[1], profile.flow_dir[2]
    given_first = first.t.shape[0] > 0  # else (NO_FIRST_FLIGHTS) inject and cast the first rays here
    tri_t = s_tri[s]
    nb = 0
    fld = s_field[s]
    grp_t = s_grp[s]
    # the first hits' tallies (work.first_hits; else 1-row placeholders, never written), taken out of their
    # records as above
    tally1 = work.first_hits
    s1 = s if tally1 else 0
    f1_force, f1_moment, f1_heat, f1_stats, f1_speed_dev = hit1.force, hit1.moment, hit1.heat, hit1.stats, \
        hit1.speed_dev
    tri1_t, b1_prof = hit1.tri[s1], prof1.drag
    cnt1[0] = 0  # entries in the first hits' hit buffer
    for b in range(b0 + s, b1, n_slots):
        # the first hits' batch sums: force of the group (0-2), moment (3-5), heat (6), extreme speed ratios
        # squared (7, 8); cnt1[1]: leaks on the first ray
        if p0 > c0:  # the chunk began in an earlier call: its sums so far
            mx, my, mz, heat = c_sums[b, 0], c_sums[b, 1], c_sums[b, 2], c_sums[b, 3]
            for j in range(3, 7):
                acc1[j] = c_sums[b, j + 1]
        else:
            mx = my = mz = 0.0
            heat = 0.0
            for j in range(3, 7):
                acc1[j] = 0.0
        acc1[7] = np.inf
        acc1[8] = -np.inf
        cnt1[1] = 0
        # per-batch counters live in registers: rows of the statistics of other slots share cache lines
        n_hitp = n_multi = n_hits = n_cap = n_leak = n_exit = max_hits = n_rays = 0
        # the extreme speed ratios squared: |sqrt(q) - 1| is largest at one of them (sqrt and x - 1 are monotonic
        # in floating point too), so one square root per batch gives the per-hit maximum exactly
        q_lo = np.inf
        q_hi = -np.inf
        for grp in range(n_groups):
            lo_i = max(p0, inj.grp_offset[grp])
            hi_i = min(p1, inj.grp_offset[grp + 1])
            if lo_i >= hi_i:
                continue
            k = inj.grp_species[grp]
            face = inj.grp_face[grp]
            c = gas.thermal_speeds[k]
            cw = wall.thermal_speeds[k]
            m = gas.masses[k]
            wgt = inj.grp_weight[grp]
            glo, ghi = inj.grp_lo[grp], inj.grp_hi[grp]  # the face (or face cell) the group starts on
            a = flux_normal_drift(inj.drift, face, c)
            w_gauss, w_ray = flux_normal_weights(a)
            if lo_i > max(c0, inj.grp_offset[grp]):  # the group's part of the chunk began in the call before
                fx, fy, fz = c_sums[b, 8], c_sums[b, 9], c_sums[b, 10]
                d_sum, d_sq = c_sums[b, 11], c_sums[b, 12]
                g_hits = int(c_sums[b, 13])
                acc1[0], acc1[1], acc1[2] = c_sums[b, 14], c_sums[b, 15], c_sums[b, 16]
            else:
                fx = fy = fz = 0.0
                d_sum = d_sq = 0.0  # the group's per-particle drag contributions: sum and sum of squares
                g_hits = 0
                acc1[0] = acc1[1] = acc1[2] = 0.0
            for i in range(lo_i, hi_i):
                if given_first:  # injected, and its first ray cast, by first_flights
                    q = (b - b0) * (p1 - p0) + i - p0
                    px, py, pz = first.pv[q, 0], first.pv[q, 1], first.pv[q, 2]
                    vx, vy, vz = first.pv[q, 3], first.pv[q, 4], first.pv[q, 5]
                    state = first.state[q]
                else:
                    q = 0
                    px, py, pz, vx, vy, vz, state = inject_in_cell_w(glo, ghi, inj.drift, face, c,
                                                                     inj.grp_q0[grp], inj.grp_q1[grp], a,
                                                                     w_gauss, w_ray,
                                                                     stream_key(work.seed, b * n_per_batch + i))
                skip = -1
                hits = 0
                pd = 0.0
                while True:
                    if work.convex and hits > 0 and not field.on:
                        n_exit += 1  # leaving a convex body, with no flow field to track it through
                        break
                    v2s, speed, dx, dy, dz = flight_direction(vx, vy, vz)
                    if work.convex and hits > 0:
                        tri = -1  # leaving a convex body: no further hit is possible
                        t = np.inf
                    elif given_first and hits == 0:  # cast by first_flights
                        t, tri = first.t[q], first.tri[q]
                        n_rays += 1
                    else:
                        t, tri = closest_hit(px, py, pz, dx, dy, dz, np.inf, skip,
                                             bvh.nodes, bvh.links, bvh.tris, bvh.order, stack, stack_t)
                        n_rays += 1
                    if tri < 0:
                        if field.on:
                            te = _box_exit(px, py, pz, dx, dy, dz, inj.box_lo, inj.box_hi)
                            field_segment(px, py, pz, dx, dy, dz, te, wgt / speed, vx, vy, vz, fld, field)
                        n_exit += 1
                        break
                    if field.on:
                        field_segment(px, py, pz, dx, dy, dz, t, wgt / speed, vx, vy, vz, fld, field)
                    nx, ny, nz = bvh.normal[tri, 0], bvh.normal[tri, 1], bvh.normal[tri, 2]
                    if dx * nx + dy * ny + dz * nz >= 0.0:
                        if bvh.two_sided[tri] == 0:
                            n_leak += 1  # reached a closed shell's triangle from behind: inside the body
                            if hits == 0:
                                cnt1[1] += 1
                            break
                        nx, ny, nz = -nx, -ny, -nz  # a two-sided sheet reflects on the side the molecule comes from
                    hx, hy, hz = px + t * dx, py + t * dy, pz + t * dz
                    rx, ry, rz, state = reemit(wall.model, wall.params, vx, vy, vz, nx, ny, nz, cw, state)
                    r2s = rx * rx + ry * ry + rz * rz
                    ratio = r2s / v2s
                    q_lo = min(q_lo, ratio)
                    q_hi = max(q_hi, ratio)
                    if work.rb_wall:  # tally the expected re-emission; the particle flies on with r
                        ex, ey, ez, e2 = expected_reemission(wall.model, wall.params, vx, vy, vz, v2s, nx, ny, nz, cw)
                        jx, jy, jz, e = wall_impulse(wgt, m, vx, vy, vz, v2s, ex, ey, ez, e2)
                    else:
                        jx, jy, jz, e = wall_impulse(wgt, m, vx, vy, vz, v2s, rx, ry, rz, r2s)
                    pd += jx * u0 + jy * u1 + jz * u2
                    fx += jx
                    fy += jy
                    fz += jz
                    dmx, dmy, dmz = moment_about(ref_point, hx, hy, hz, jx, jy, jz)
                    mx += dmx
                    my += dmy
                    mz += dmz
                    heat += e
                    buffer_hit(hb_tri, hb_val, nb, tri, jx, jy, jz, e, wgt)
                    nb += 1
                    if nb == HIT_BUFFER:
                        add_hits(tri_t, hb_tri, hb_val, nb)
                        nb = 0
                    tally_profile(b_prof, profile, b, hx, hy, hz, jx, jy, jz)
                    if tally1 and hits == 0:  # the first hit, as the run stopped there tallies it
                        acc1[0] += jx
                        acc1[1] += jy
                        acc1[2] += jz
                        acc1[3] += dmx
                        acc1[4] += dmy
                        acc1[5] += dmz
                        acc1[6] += e
                        acc1[7] = min(acc1[7], ratio)
                        acc1[8] = max(acc1[8], ratio)
                        buffer_hit(hb1_tri, hb1_val, cnt1[0], tri, jx, jy, jz, e, wgt)
                        cnt1[0] += 1
                        if cnt1[0] == HIT_BUFFER:
                            add_hits(tri1_t, hb1_tri, hb1_val, HIT_BUFFER)
                            cnt1[0] = 0
                        tally_profile(b1_prof, prof1, b, hx, hy, hz, jx, jy, jz)
                    hits += 1
                    n_hits += 1
                    if hits >= work.max_reflections:
                        n_cap += 1
                        break
                    # leave from the hit point, nudged off the wall, never re-testing this triangle
                    px, py, pz = hx + work.nudge * nx, hy + work.nudge * ny, hz + work.nudge * nz
                    vx, vy, vz = rx, ry, rz
                    skip = tri
                if hits > 0:
                    n_hitp += 1
                    if hits > 1:
                        n_multi += 1
                    max_hits = max(max_hits, hits)
                    d_sum += pd
                    d_sq += pd * pd
                    g_hits += hits
            if hi_i < min(c1, inj.grp_offset[grp + 1]):  # the group goes on in the next call
                c_sums[b, 8], c_sums[b, 9], c_sums[b, 10] = fx, fy, fz
                c_sums[b, 11], c_sums[b, 12], c_sums[b, 13] = d_sum, d_sq, g_hits
                c_sums[b, 14], c_sums[b, 15], c_sums[b, 16] = acc1[0], acc1[1], acc1[2]
                continue
            grp_t[grp, 0] += d_sum
            grp_t[grp, 1] += d_sq
            grp_t[grp, 2] += g_hits
            b_force[b, k, 0] += fx
            b_force[b, k, 1] += fy
            b_force[b, k, 2] += fz
            if tally1:
                f1_force[b, k, 0] += acc1[0]
                f1_force[b, k, 1] += acc1[1]
                f1_force[b, k, 2] += acc1[2]
        if p1 < c1:  # the chunk goes on in the next call
            c_sums[b, 0], c_sums[b, 1], c_sums[b, 2], c_sums[b, 3] = mx, my, mz, heat
            for j in range(3, 7):
                c_sums[b, j + 1] = acc1[j]
        else:
            b_moment[b, 0] += mx
            b_moment[b, 1] += my
            b_moment[b, 2] += mz
            b_heat[b] += heat
            if tally1:
                f1_moment[b, 0] += acc1[3]
                f1_moment[b, 1] += acc1[4]
                f1_moment[b, 2] += acc1[5]
                f1_heat[b] += acc1[6]
        store_batch_stats(b_stats, b, n_hitp, n_multi, n_hits, n_cap, n_leak, n_exit, max_hits, n_rays)
        if q_lo <= q_hi:  # the batch had hits
            b_speed_dev[b] = max(b_speed_dev[b], abs(np.sqrt(q_lo) - 1.0), abs(np.sqrt(q_hi) - 1.0))
        if tally1:
            # stopped at its first hit, every hitting particle meets the cap once and each of the call's
            # p1 - p0 particles of the batch casts one ray
            n_leak1 = cnt1[1]
            store_batch_stats(f1_stats, b, n_hitp, 0, n_hitp, n_hitp, n_leak1, p1 - p0 - n_hitp - n_leak1,
                              min(max_hits, 1), p1 - p0)
            if acc1[7] <= acc1[8]:
                f1_speed_dev[b] = max(f1_speed_dev[b], abs(np.sqrt(acc1[7]) - 1.0), abs(np.sqrt(acc1[8]) - 1.0))
    add_hits(tri_t, hb_tri, hb_val, nb)
    add_hits(tri1_t, hb1_tri, hb1_val, cnt1[0])


# error_model="numpy": no Python zero-division checks in the hot loop (speeds are never zero)
@njit(cache=True, parallel=True, error_model="numpy")
def trace_chunk(b0, b1, p0, p1, chunk, work, inj, gas, wall, bvh, tallies, field, profile, first, hit1, prof1, parts):
    """Trace particles p0..p1-1 of batches b0..b1-1 (particle p of batch b has id b * n_per_batch + p; b0 a
    multiple of the slot count, so that every slot runs its batches in their order), a part of the fixed chunk
    `chunk` (records.ChunkSums: its range and running sums, see trace_slot), on from their first flights
    `first` (records.FirstFlights of `first_flights(b0, b1, p0, p1, ...)`), or, given
    records.NO_FIRST_FLIGHTS, inject them and cast their first rays in index order here (the same numbers);
    hit1, prof1: the first hits' tallies (work.first_hits; records.NO_FIRST_HITS otherwise); the other
    arguments are the records of records.py."""
    nxt = new_counter()  # the next slot to claim (claim.py: no static split of the slots)
    n_buf1 = HIT_BUFFER if work.first_hits else 1
    for _part in prange(parts):
        stack = np.empty(bvh.stack_size, np.int64)
        stack_t = np.empty(bvh.stack_size)
        hb_tri = np.empty(HIT_BUFFER, np.int64)
        hb_val = np.empty((HIT_BUFFER, N_TRI))
        hb1_tri = np.empty(n_buf1, np.int64)
        hb1_val = np.empty((n_buf1, N_TRI))
        acc1 = np.empty(9)
        cnt1 = np.empty(2, np.int64)
        while True:
            s = claim_next(nxt)
            if s >= work.n_slots:
                break
            trace_slot(s, b0, b1, p0, p1, chunk, work, inj, gas, wall, bvh, tallies, field, profile, first, stack, stack_t,
                       hb_tri,
                       hb_val, hit1, prof1, hb1_tri, hb1_val, acc1, cnt1)
