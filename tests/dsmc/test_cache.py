"""The numba cache guard (vleo.dsmc._cache) on a scratch copy: a stale cache is dropped only when no
other process holds it; a fresh one is left alone; a process that finds the cache stale and in use
keeps its hands off and compiles in memory."""

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

import vleo.dsmc._cache as real

pytest.importorskip("fcntl")


def guard(tmp_path):
    """A separate instance of the module, pointed at fake kernel sources and cache in tmp_path."""
    spec = importlib.util.spec_from_file_location("cache_under_test", real.__file__)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    for k in mod._KERNELS:
        (tmp_path / k).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / k).write_text(f"# {k}\n")
    mod._ROOT, mod._HERE, mod._CACHE = tmp_path, tmp_path / "dsmc", tmp_path / "dsmc" / "__pycache__"
    mod._STAMP = mod._CACHE / "kernels.sha256"
    mod._CACHE.mkdir()
    (mod._CACHE / "trace.trace_chunk-1.py311.nbi").write_text("index")
    (mod._CACHE / "trace.trace_chunk-1.py311.1.nbc").write_text("data")
    return mod


def cached_files(mod):
    return sorted(p.name for p in mod._CACHE.glob("*.nb?"))


def holder(lock: Path):
    """Another process that uses the cache: holds the shared lock until its stdin closes."""
    code = ("import fcntl, sys; f = open(sys.argv[1], 'a'); fcntl.flock(f, fcntl.LOCK_SH); "
            "print('ready', flush=True); sys.stdin.read()")
    p = subprocess.Popen([sys.executable, "-c", code, str(lock)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         text=True)
    assert p.stdout.readline().strip() == "ready"
    return p


def test_stale_cache_is_dropped_when_nobody_uses_it(tmp_path):
    mod = guard(tmp_path)
    mod._STAMP.write_text("old sources")
    assert mod.refresh_numba_cache() is True
    assert cached_files(mod) == [] and mod._STAMP.read_text() == mod._digest()


def test_fresh_cache_is_kept(tmp_path):
    mod = guard(tmp_path)
    mod._STAMP.write_text(mod._digest())
    assert mod.refresh_numba_cache() is True
    assert len(cached_files(mod)) == 2


def test_stale_cache_in_use_by_another_process_is_not_touched(tmp_path):
    mod = guard(tmp_path)
    mod._STAMP.write_text("old sources")
    other = holder(mod._CACHE / "kernels.lock")
    try:
        assert mod.refresh_numba_cache() is False  # this process compiles in memory
        assert len(cached_files(mod)) == 2 and mod._STAMP.read_text() == "old sources"
    finally:
        other.communicate("")
    # once the other process is gone, the next process drops the stale files
    mod2 = importlib.util.module_from_spec(importlib.util.spec_from_file_location("cache_2", real.__file__))
    mod2.__spec__.loader.exec_module(mod2)
    mod2._ROOT, mod2._HERE, mod2._CACHE, mod2._STAMP = mod._ROOT, mod._HERE, mod._CACHE, mod._STAMP
    mod._lock_file.close()  # the first instance stands for a process that has exited
    assert mod2.refresh_numba_cache() is True
    assert cached_files(mod2) == []


def test_policy_turns_the_disk_cache_off_only_when_told(tmp_path):
    from numba import njit
    from numba.core.caching import NullCache

    mod = guard(tmp_path)
    kernels = type(sys)("kernels")
    kernels.f = njit(cache=True)(lambda x: x + 1)
    mod._use_disk_cache = True
    mod.apply_cache_policy(kernels)
    assert not isinstance(kernels.f._cache, NullCache)
    mod._use_disk_cache = False
    mod.apply_cache_policy(kernels)
    assert isinstance(kernels.f._cache, NullCache) and kernels.f(1) == 2


def test_every_module_that_defines_kernels_is_in_the_hash():
    # a kernel inlines njit functions and intrinsics from other files, which numba's own cache check does not
    # see: a module left out of the hash keeps serving kernels compiled from its old code
    root = Path(real.__file__).parent.parent
    sources = [root / "rng.py", *(root / "dsmc").glob("*.py"), *(root / "walls").glob("*.py")]
    defines = {p.relative_to(root).as_posix() for p in sources
               if re.search(r"^@(njit|intrinsic)\b", p.read_text(), re.M)}
    # the panel model's assembly is no DSMC kernel (nothing of the DSMC inlines it): numba's own check suffices
    defines.discard("walls/maxwell_assemble.py")
    assert {"dsmc/trace.py", "dsmc/claim.py", "walls/kernel.py", "rng.py"} <= defines
    assert defines <= set(real._KERNELS), sorted(defines - set(real._KERNELS))
