"""Free-molecular DSMC (collisionless test-particle tracing) on closed triangle meshes, in numba.

`run_dsmc` is the entry point; see docs/dsmc.md for the model and the figures. Its meshes are read and checked
by vleo.geometry (`mesh_io.read_dsmc_mesh`, `mesh_io.load_mesh`, `mesh_checks.check_closed`); its flow-field maps
are drawn by vleo.plots.field."""

from vleo.dsmc._cache import apply_cache_policy, refresh_numba_cache

refresh_numba_cache()  # before any kernel loads from the cache (see _cache.py: drops it only when stale and unused)

from vleo import rng as _rng  # noqa: E402
from vleo.dsmc import bvh as _bvh  # noqa: E402
from vleo.dsmc import injection as _injection  # noqa: E402
from vleo.dsmc import trace as _trace  # noqa: E402
from vleo.dsmc.api import DsmcResult, run_dsmc  # noqa: E402
from vleo.dsmc.bvh import Bvh, build_bvh  # noqa: E402
from vleo.dsmc.field import FieldSpec, FlowField  # noqa: E402
from vleo.walls import cll_kernel as _cll_kernel  # noqa: E402
from vleo.walls import kernel as _wall_kernel  # noqa: E402
from vleo.walls import maxwell_kernel as _maxwell_kernel  # noqa: E402

apply_cache_policy(_rng, _bvh, _injection, _maxwell_kernel, _cll_kernel, _wall_kernel, _trace)

__all__ = ["DsmcResult", "run_dsmc", "Bvh", "build_bvh", "FieldSpec", "FlowField"]
