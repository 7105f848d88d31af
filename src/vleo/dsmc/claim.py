"""Work items claimed one at a time from a shared counter: an atomic add, written as an llvmlite intrinsic.

Without TBB installed, numba runs a `prange` loop on its OpenMP layer as `#pragma omp for` with no schedule
clause. libgomp then splits the iterations statically: each thread gets one contiguous range.
`numba.set_parallel_chunksize` only cuts that range into pieces, and each thread still runs its own pieces.

Items can differ in cost, for example first rays from different box faces. A vCPU can also run slower for a
while, when the host runs something on its SMT sibling. Either way, one thread finishes its range early and
waits at the end of the region. On icosphere 6 that wait was 8-17 % of the first rays' cast on two threads.

The kernels therefore run `prange` over one part per thread. Each part claims the next item from the counter
until none is left, so a faster thread takes more items. Every item writes only its own outputs, so which thread
runs an item changes no number."""

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def claim_next(typingctx, counter):
    """The caller's next item: counter[0], which this call raises by one atomically (counter: int64 array,
    set to the first item before the parallel loop)."""
    if not (isinstance(counter, types.Array) and counter.dtype == types.int64):
        return None
    sig = types.int64(counter)

    def codegen(context, builder, signature, args):
        ary = cgutils.create_struct_proxy(signature.args[0])(context, builder, value=args[0])
        # monotonic: the claim needs no ordering with other memory; the region's end joins the outputs
        return builder.atomic_rmw("add", ary.data, ir.Constant(ir.IntType(64), 1), "monotonic")

    return sig, codegen


@njit(cache=True, inline="always")
def new_counter():
    """A counter for `claim_next`, at item 0. np.empty and a store, not np.zeros: in a parallel function np.zeros
    is a parallel loop of its own (docs/speed.md, *Threads*)."""
    counter = np.empty(1, np.int64)
    counter[0] = 0
    return counter
