"""Keep numba's on-disk cache honest: numba re-validates a cached kernel only against its own source
file, not against the kernels it inlines from other files (trace.py inlines bvh.py, the wall laws, ...). A stamp
of all kernel sources sits beside the cache; when it differs from the sources, the package's cache is
stale and is dropped.

Dropping deletes files, and other processes of the same checkout (parallel workflow jobs, a notebook)
may be loading kernels from them. So:
- the check runs once per process, when `vleo.dsmc` is imported (before any kernel loads from the
  cache); when the stamp matches, it only hashes the kernel sources and takes a lock (about a millisecond);
- every process that imported `vleo.dsmc` holds a shared `flock` on `__pycache__/kernels.lock` for its
  lifetime: "this cache is in use";
- the cache is dropped only under the exclusive lock (taken without waiting), i.e. only when no other
  process uses it, and the new stamp is written only after the old files are gone;
- when the stamp is stale but another process holds the cache, nothing is deleted: this process turns
  the disk cache off for its own kernels (`apply_cache_policy`: they compile in memory, ~25-60 s) and
  leaves the old files to their users; the first process that starts once they are done drops them.
Read-only installs and systems without `fcntl` keep numba's own rules (and, without `fcntl`, the old
drop-when-stale behaviour)."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

_HERE = Path(__file__).parent
_ROOT = _HERE.parent  # the vleo package: the kernels inline the counter RNG (vleo/rng.py) and the wall laws
_CACHE = _HERE / "__pycache__"
_STAMP = _CACHE / "kernels.sha256"
# every module whose code a cached kernel compiles in (njit functions, intrinsics, the records' field types),
# relative to the vleo package
_KERNELS = ("rng.py", "walls/maxwell_kernel.py", "walls/cll_kernel.py", "walls/kernel.py", "walls/law.py",
            "walls/maxwell.py", "walls/cll.py", "dsmc/kernel_records.py", "dsmc/simd.py", "dsmc/claim.py", "dsmc/bvh.py",
            "dsmc/injection.py", "dsmc/trace.py", "dsmc/bench.py")
# the caches of the kernels that inline code of other files: the DSMC's, and the wall laws' dispatch (reemit)
_CACHED_DIRS = ("dsmc", "walls")

_lock_file = None  # open for the life of the process: its shared lock marks the cache as in use
_use_disk_cache: bool | None = None  # decided once per process


def _digest() -> str:
    return hashlib.sha256(b"".join((_ROOT / k).read_bytes() for k in _KERNELS)).hexdigest()


def _stamp_matches(digest: str) -> bool:
    return _STAMP.is_file() and _STAMP.read_text() == digest


def _drop_cache(digest: str) -> None:
    """Delete the cached kernels, then write the new stamp (atomically: a reader sees old or new)."""
    for d in _CACHED_DIRS:
        cache = _ROOT / d / "__pycache__"
        for f in list(cache.glob("*.nbi")) + list(cache.glob("*.nbc")):
            f.unlink(missing_ok=True)
    tmp = _STAMP.with_name(f"{_STAMP.name}.{os.getpid()}.tmp")
    tmp.write_text(digest)
    os.replace(tmp, _STAMP)


def refresh_numba_cache() -> bool:
    """Drop a stale cache if no other process uses it; True when this process may use the disk cache."""
    global _lock_file, _use_disk_cache
    if _use_disk_cache is not None:
        return _use_disk_cache
    try:
        digest = _digest()
        _CACHE.mkdir(exist_ok=True)
        try:
            import fcntl
        except ImportError:  # no flock: drop when stale, as before
            if not _stamp_matches(digest):
                _drop_cache(digest)
            _use_disk_cache = True
            return True
        fh = open(_CACHE / "kernels.lock", "a")  # noqa: SIM115 (held open on purpose)
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
            alone = True
        except BlockingIOError:
            alone = False
        if alone and not _stamp_matches(digest):
            _drop_cache(digest)
        # shared from now on (a process that is dropping the cache holds it exclusively: wait for it)
        fcntl.flock(fh, fcntl.LOCK_SH)
        _lock_file = fh
        _use_disk_cache = _stamp_matches(digest)
    except OSError:  # read-only install: numba falls back to its own cache location rules
        _use_disk_cache = True
    return _use_disk_cache


def apply_cache_policy(*modules) -> None:
    """Compile the kernels of `modules` in memory when the disk cache is stale and in use by others."""
    if refresh_numba_cache():
        return
    from numba.core.caching import NullCache
    from numba.core.dispatcher import Dispatcher

    for module in modules:
        for obj in vars(module).values():
            if isinstance(obj, Dispatcher):
                obj._cache = NullCache()  # numba's own no-cache object (what cache=False uses)


def load_cached_kernels(*modules) -> int:
    """Load every kernel of `modules` that numba's disk cache holds for this machine, without running it
    (`Dispatcher.compile` of each cached signature: numba's own cache lookup). For the workflow's warm
    process (vleo.runtime.warm_process): its forked DSMC jobs then start with the machine code in memory
    (~0.2 s CPU per job otherwise). Nothing runs, so no thread pool starts before the fork. Returns the
    number of overloads loaded; a kernel that cannot be loaded is left to the job. Kernels compiled with
    `parallel=True` are left out: loading one starts numba's threading layer (OpenMP here), and a fork of a
    process that has started OpenMP's threads is not safe ("Terminating: fork() called from a process
    already using GNU OpenMP")."""
    from numba.core.dispatcher import Dispatcher

    loaded = 0
    for module in modules:
        for obj in vars(module).values():
            if not isinstance(obj, Dispatcher) or not getattr(obj._cache, "_cache_file", None) \
                    or obj.targetoptions.get("parallel"):
                continue
            try:
                index = obj._cache._cache_file._load_index()
                magic = obj.targetctx.codegen().magic_tuple()
                for key in index:
                    if key[1] == magic and key[0] not in obj.overloads:
                        obj.compile(key[0])
                        loaded += 1
            except Exception:  # noqa: BLE001 - numba internals; the job compiles or loads it itself
                continue
    return loaded
