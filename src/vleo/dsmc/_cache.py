"""Keep numba's on-disk cache honest: numba re-validates a cached kernel only against its own source
file, not against the kernels it inlines from other files (trace.py calls bvh.py, wall.py, ...). A stamp
of all kernel sources sits beside the cache; when any source changes, the package's cache is dropped."""

import hashlib
from pathlib import Path

_HERE = Path(__file__).parent
_KERNELS = ("rng.py", "bvh.py", "injection.py", "wall.py", "trace.py")


def refresh_numba_cache() -> None:
    digest = hashlib.sha256(b"".join((_HERE / k).read_bytes() for k in _KERNELS)).hexdigest()
    cache = _HERE / "__pycache__"
    stamp = cache / "kernels.sha256"
    try:
        if stamp.is_file() and stamp.read_text() == digest:
            return
        for f in list(cache.glob("*.nbi")) + list(cache.glob("*.nbc")):
            f.unlink(missing_ok=True)
        cache.mkdir(exist_ok=True)
        stamp.write_text(digest)
    except OSError:  # read-only install: numba falls back to its own cache location rules
        pass
