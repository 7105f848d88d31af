"""The compiled kernels' first run: is numba's disk cache cold for a command's kernels? Then the command says,
in one line, that it compiles them now; `vleo compile` (vleo.commands.compile) compiles them all ahead.

Coldness is read from numba's own cache index, without compiling or loading anything: each cached kernel
(`@njit(cache=True)`) has an index file `<module>.<function>-<line>.pyXY.nbi` in its cache directory (the
module's `__pycache__`, or under NUMBA_CACHE_DIR when that is set); the index holds the source stamp it was
written for and one entry per compiled signature and machine. A kernel is cold when its index is missing,
stale (another source stamp, another numba) or holds no entry for this machine's code generator, or when the
kernel does not use the disk cache at all (vleo.dsmc._cache turns it off for a process when the cache is
stale and in use by others: that process compiles in memory). Reading an index costs well under a
millisecond; loading a kernel from a warm cache 0.01-0.05 s (after numba's one-time set-up of its CPU target,
~0.4 s, which any numba call pays), compiling one 3 s (the panel model's) to about a minute (`trace_chunk`).

The entry points named below are the kernels that Python calls in a run of the command (the kernels they
call are compiled with them); a cold one means the run compiles. Meshes of SORTED_FIRST_MIN_TRIANGLES
(vleo.dsmc.api) or more take a road of their own (first flights in entry order, four more kernels), checked
for those meshes only; `vleo compile` takes both roads."""

from __future__ import annotations

import importlib
import sys

# module -> the cached kernels it defines that Python calls in every run (vleo.dsmc.api, vleo.dsmc.bvh)
DSMC_ENTRY_POINTS = {
    "vleo.dsmc.bvh": ("_build", "_collapse"),
    "vleo.dsmc.trace": ("trace_chunk",),
    "vleo.physics.erf": ("_erf_array",),
}
# on meshes of SORTED_FIRST_MIN_TRIANGLES or more: those and the first flights' (vleo.dsmc.trace.first_flights)
DSMC_LARGE_MESH_ENTRY_POINTS = {**DSMC_ENTRY_POINTS, "vleo.dsmc.trace": DSMC_ENTRY_POINTS["vleo.dsmc.trace"] + (
    "inject_first_flights", "entry_order", "cast_in_order", "to_particle_order")}
# the panel model's kernel (vleo.aero, vleo.stability: the exact Maxwell wall's assembly; the rest is numpy)
AERO_ENTRY_POINTS = {
    "vleo.walls.maxwell_assemble": ("assemble_tabulated",),
}


def entry_points(spec: dict) -> list:
    """The dispatchers named in `spec` (module -> function names), their modules imported (nothing compiles)."""
    out = []
    for module_name, names in spec.items():
        module = importlib.import_module(module_name)
        out.extend(getattr(module, name) for name in names)
    return out


def is_cold(dispatcher) -> bool:
    """True when the next call of `dispatcher` compiles: its disk cache holds no machine code for this
    machine and these sources (or it has no disk cache)."""
    cache_file = getattr(dispatcher._cache, "_cache_file", None)
    if cache_file is None:  # numba's NullCache: compiled in memory in every process
        return True
    try:
        index = cache_file._load_index()  # {} when missing or stale (numba's own rule)
        magic = dispatcher.targetctx.codegen().magic_tuple()
    except Exception:  # noqa: BLE001 - an unreadable index: numba will compile (and rewrite it)
        return True
    return not any(key[1] == magic for key in index)


def cache_dir(dispatcher) -> str | None:
    """Where numba keeps `dispatcher`'s compiled code (None: in memory only)."""
    cache_file = getattr(dispatcher._cache, "_cache_file", None)
    return None if cache_file is None else str(cache_file._cache_path)


def cold_kernels(dispatchers) -> list:
    """The dispatchers among `dispatchers` whose next call compiles."""
    return [d for d in dispatchers if is_cold(d)]


def notice_if_cold(command: str, what: str, spec: dict, how_long: str = "about a minute", stream=None) -> bool:
    """Print one line to stderr when the command's kernels (`spec`) compile in this run; True when it did."""
    cold = cold_kernels(entry_points(spec))
    if not cold:
        return False
    where = cache_dir(cold[0])
    cached = f"cached in {where}" if where else "not cached: the kernel cache is in use by another version"
    print(f"vleo {command}: compiling {what} once for this machine ({how_long}; {cached}; "
          "`vleo compile` does it ahead)", file=stream or sys.stderr, flush=True)
    return True
