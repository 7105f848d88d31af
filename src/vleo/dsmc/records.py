"""The tracing kernel's inputs, grouped in a few records (namedtuples: numba passes them to a parallel,
cached kernel as plain structs, and `cache=True` keys the compiled code on their field types).

Field types are part of the compiled signature: build the records with the helpers' types (int64
arrays, float64 arrays, Python int/float/bool scalars, `np.uint64` seed) so that every run reuses one
compiled kernel. All arrays are flat numpy arrays; the kernel writes only into `Tallies`, `FieldTally.grid`
and `ProfileTally.drag`."""

from collections import namedtuple

# what to trace: seed, particles per batch, batches, work slots; the convex shortcut (no exit ray after a
# reflection), the restart nudge off the wall (m) and the cap on wall hits per particle
Work = namedtuple("Work", ["seed", "n_per_batch", "n_batches", "n_slots", "convex", "nudge", "max_reflections"])

# the free-stream source: (species, face) groups with their particle ranges [offset[i], offset[i+1]) in a
# batch and weights (molecules/s per test particle); the injection box and the drift velocity (m/s)
Injection = namedtuple("Injection", ["grp_species", "grp_face", "grp_offset", "grp_weight",
                                     "box_lo", "box_hi", "drift"])

# per species: molecular mass (kg) and most probable thermal speed sqrt(2kT/m) of the free stream (m/s)
Gas = namedtuple("Gas", ["masses", "thermal_speeds"])

# the wall: model (WALL_MAXWELL: PICLas Maxwell wall with energy accommodation alpha_t and diffuse fraction
# g; WALL_CLL: Cercignani-Lampis-Lord with alpha_n, sigma_t; the other model's pair is unused), per-species
# wall thermal speed (m/s)
Wall = namedtuple("Wall", ["model", "alpha_t", "g", "alpha_n", "sigma_t", "thermal_speeds"])
WALL_MAXWELL, WALL_CLL = 0, 1

# BVH in flat arrays (see bvh.Bvh): node boxes, first/count, packed triangles, outward normals, the mesh
# face number of each triangle (closest-hit ties), and the traversal stack size the tree needs
BvhArrays = namedtuple("BvhArrays", ["nodes", "first", "count", "tris", "normal", "order", "stack_size"])

# per batch (rows): force per species (B, S, 3), moment (B, 3), heat (B), integer statistics (B, N_STATS),
# largest relative speed change (B); per work slot: triangle tallies (slots, T, N_TRI); the moment point
Tallies = namedtuple("Tallies", ["force", "moment", "heat", "stats", "speed_dev", "tri", "ref_point"])

# flow-field grid in the slab zlo < z < zhi: lower corner (x, y), cell size (x, y), per-slot cells
# (slots, nx, ny, N_FIELD); `on` = False skips the track-length estimator
FieldTally = namedtuple("FieldTally", ["on", "lo", "cell", "zlo", "zhi", "grid"])

# drag profile along the flow: free-stream direction, s of the nose, slice width (m), per-batch drag (B, bins)
ProfileTally = namedtuple("ProfileTally", ["flow_dir", "s0", "ds", "drag"])
