"""The DSMC's one re-emission entry: `reemit` branches on the law's kernel id (vleo.walls.law.WallLaw.kernel_id)
to the law's njit kernel. inline="always", as the laws' kernels are: the tracing loop (vleo.dsmc.trace) gets the
branch and the kernels inlined, not a call per hit. The branch is a comparison with a compile-time constant per hit,
as the tracing loop's own `if wall.model == ...` was before this entry."""

from numba import njit

from vleo.walls.cll import KERNEL_ID as CLL
from vleo.walls.cll_kernel import reflect_cll
from vleo.walls.maxwell_kernel import expected_reflection, reflect


@njit(cache=True, inline="always")
def reemit(model, p, vx, vy, vz, nx, ny, nz, c_wall, state):
    """Velocity after one wall hit of law `model` with kernel parameters p (records.Wall.params; n: outward unit
    normal, v.n < 0 on arrival; c_wall = sqrt(2 k T_w / m)) and the advanced counter."""
    if model == CLL:
        return reflect_cll(vx, vy, vz, nx, ny, nz, p[0], p[1], c_wall, state)
    return reflect(vx, vy, vz, nx, ny, nz, p[0], p[1], c_wall, state)


@njit(cache=True, inline="always")
def expected_reemission(model, p, vx, vy, vz, v2, nx, ny, nz, c_wall):
    """E[v_out | v_in, n] and E[|v_out|^2 | v_in, n] of `reemit`: the Maxwell wall's (the laws with
    WallLaw.conditional_mean; run_dsmc refuses variance reduction "wall" for the others)."""
    return expected_reflection(vx, vy, vz, v2, nx, ny, nz, p[0], p[1], c_wall)
