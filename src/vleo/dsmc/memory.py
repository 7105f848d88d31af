"""Would a mesh's DSMC fit in the machine's memory? The run's peak memory estimate and the refusal."""

from __future__ import annotations

import os

from vleo.errors import VleoInputError

# Peak memory of `vleo dsmc` beyond the interpreter and numba (measured, docs/dsmc.md "Memory"): bytes per
# triangle of the mesh (trimesh caches, BVH, per-slot tallies, per-triangle outputs) plus a fixed part.
BYTES_PER_TRIANGLE = 900
BASE_BYTES = 400 * 2**20


def memory_estimate_bytes(n_triangles: int) -> int:
    return int(BASE_BYTES + BYTES_PER_TRIANGLE * int(n_triangles))


def available_memory_bytes() -> int | None:
    """MemAvailable (Linux) or None where unknown."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(n_triangles: int, name: str = "mesh", available: int | None = None) -> int:
    """Refuse (VleoInputError) a mesh whose DSMC would not fit in the available memory."""
    need = memory_estimate_bytes(n_triangles)
    avail = available_memory_bytes() if available is None else available
    if avail is not None and need > avail:
        raise VleoInputError(
            f"{name} has {n_triangles} triangles: the DSMC needs about {need / 2**30:.2f} GiB "
            f"({BYTES_PER_TRIANGLE * 1e6 / 2**30:.2f} GiB per million triangles + {BASE_BYTES / 2**30:.2f} GiB), "
            f"but only {avail / 2**30:.2f} GiB is available; decimate the mesh or use a larger machine")
    return need
