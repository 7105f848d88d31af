"""Counter-based random numbers: one splitmix64 stream per particle, keyed by (seed, particle id).

Every particle owns its stream, so the numbers a particle sees do not depend on which thread traces it
or in which order: a seed gives bit-identical results for any thread count.
"""

import numpy as np
from numba import njit

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_S11 = np.uint64(11)
_TWO_M53 = 1.0 / 9007199254740992.0


@njit(cache=True, inline="always")
def mix64(z):
    """splitmix64 finaliser: a bijective 64-bit hash with full avalanche."""
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    return z ^ (z >> _S31)


@njit(cache=True, inline="always")
def stream_key(seed, particle_id):
    """Initial counter of the stream of one particle (independent of threads and batching order)."""
    return mix64(mix64(np.uint64(seed) ^ _M2) + np.uint64(particle_id) * _GOLDEN)


@njit(cache=True, inline="always")
def next_uniform(state):
    """Uniform in the open interval (0, 1) and the advanced counter."""
    state = state + _GOLDEN
    z = mix64(state)
    return (np.float64(z >> _S11) + 0.5) * _TWO_M53, state
