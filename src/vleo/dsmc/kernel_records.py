"""The tracing kernel's inputs, grouped in a few records (namedtuples: numba passes them to a parallel,
cached kernel as plain structs, and `cache=True` keys the compiled code on their field types).

Field types are part of the compiled signature: build the records with the helpers' types (int64
arrays, float64 arrays, Python int/float/bool scalars, `np.uint64` seed) so that every run reuses one
compiled kernel. All arrays are flat numpy arrays; the kernel writes only into `Tallies`, `FieldTally.grid`
and `ProfileTally.drag`."""

from collections import namedtuple

import numpy as np

_NO_CELLS = np.zeros((0, 3))  # defaults of Injection's per-group cells and bands for callers without strata
_NO_BANDS = np.zeros(0)  # (bench.py)

# what to trace: seed, particles per batch, batches, work slots; the convex shortcut (no exit ray after a
# reflection), the restart nudge off the wall (m) and the cap on wall hits per particle; rb_wall: tally each hit
# with the wall's expected re-emission velocity (Rao-Blackwellised, docs/dsmc.md *Variance reduction*);
# first_hits: also tally every particle's first hit alone (the tallies of the same run stopped there)
Work = namedtuple("Work", ["seed", "n_per_batch", "n_batches", "n_slots", "convex", "nudge", "max_reflections",
                           "rb_wall", "first_hits"], defaults=(False, False))

# the free-stream source: (species, face) groups with their particle ranges [offset[i], offset[i+1]) in a
# batch and weights (molecules/s per test particle); the injection box and the drift velocity (m/s); per group
# the box whose face the group's particles start on (G, 3): the whole box, or a cell of a stratified face;
# per group the band (q0, q1) of the Box-Muller radius uniform of the tangential thermal velocity ((0, 1): all)
Injection = namedtuple("Injection", ["grp_species", "grp_face", "grp_offset", "grp_weight",
                                     "box_lo", "box_hi", "drift", "grp_lo", "grp_hi", "grp_q0", "grp_q1"],
                       defaults=(_NO_CELLS, _NO_CELLS, _NO_BANDS, _NO_BANDS))

# per species: molecular mass (kg) and most probable thermal speed sqrt(2kT/m) of the free stream (m/s)
Gas = namedtuple("Gas", ["masses", "thermal_speeds"])

# the wall: the law's kernel id (vleo.walls.law.WallLaw.kernel_id, what vleo.walls.kernel.reemit branches on), its
# kernel parameters (a float64 array of vleo.walls.law.N_KERNEL_PARAMS: WallLaw.kernel_params), per-species wall
# thermal speed (m/s)
Wall = namedtuple("Wall", ["model", "params", "thermal_speeds"])

# BVH in flat arrays (see bvh.Bvh): the traversal's 4-wide rows (four children's boxes as float32 planes, then
# their codes: `bvh.pack_wide_rows`) and the same memory as int64, packed triangles, outward normals, the mesh
# face number of each triangle (closest-hit ties), the traversal stack size the tree needs, and per triangle (BVH
# order) an int8 flag: 1 for a two-sided sheet's triangle (hit from behind it reflects on that side), 0 for a closed
# shell's (hit from behind is a leak)
BvhArrays = namedtuple("BvhArrays", ["nodes", "links", "tris", "normal", "order", "stack_size", "two_sided"])

# the first flights of one kernel call (trace.first_flights): per particle q = (b - b0) * (p1 - p0) + (i - p0) of
# the call its position and velocity (q, 6), its random stream after the injection, its first hit (t, triangle)
FirstFlights = namedtuple("FirstFlights", ["pv", "state", "t", "tri"])
NO_FIRST_FLIGHTS = FirstFlights(np.zeros((0, 6)), np.zeros(0, np.uint64), np.zeros(0), np.zeros(0, np.int64))

# the fixed chunk p0..p1-1 (particle indices in a batch) that a kernel call traces a part of, and per batch
# (B, N_CHUNK_SUMS) the chunk's floating-point sums so far: a chunk's sums are taken in index order across
# the calls it is cut into, so that where the calls are cut changes no bit (trace.trace_slot, api._trace)
ChunkSums = namedtuple("ChunkSums", ["p0", "p1", "sums"])

# per batch (rows): force per species (B, S, 3), moment (B, 3), heat (B), integer statistics (B, N_STATS),
# largest relative speed change (B); per work slot: triangle tallies (slots, T, N_TRI); the moment point; per
# work slot and group the sum and the sum of squares of the particles' drag contributions and their wall hits
# (slots, G, 3): the spread and cost per group that a pilot run hands to the stratified allocation
Tallies = namedtuple("Tallies", ["force", "moment", "heat", "stats", "speed_dev", "tri", "ref_point", "grp"])

# flow-field grid in the slab zlo < z < zhi: lower corner (x, y), cell size (x, y), per-slot cells
# (slots, nx, ny, N_FIELD); `on` = False skips the track-length estimator
FieldTally = namedtuple("FieldTally", ["on", "lo", "cell", "zlo", "zhi", "grid"])

# drag profile along the flow: free-stream direction, s of the nose, slice width (m), per-batch drag (B, bins)
ProfileTally = namedtuple("ProfileTally", ["flow_dir", "s0", "ds", "drag"])

# the first-hit tallies of a run without Work.first_hits: one-row placeholders of the same field types (one
# compiled kernel), never written
NO_FIRST_HITS = (Tallies(np.zeros((1, 1, 3)), np.zeros((1, 3)), np.zeros(1), np.zeros((1, 8), np.int64),
                         np.zeros(1), np.zeros((1, 1, 5)), np.zeros(3), np.zeros((1, 1, 3))),
                 ProfileTally(np.zeros(3), 0.0, 1.0, np.zeros((1, 1))))
