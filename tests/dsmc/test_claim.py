"""Items claimed from a shared counter (vleo.dsmc.claim): each item exactly once, whatever the threads."""

import numba
import numpy as np
import pytest
from numba import get_num_threads, njit, prange

from vleo.dsmc.claim import claim_next, new_counter


@njit(parallel=True)
def _claim_all(n_items):
    """Which part claimed each item (-1: none), how often each item was claimed, and how many claims each part
    made (each part counts its own, race-free: a duplicated claim shows in their sum even where the racing
    increments of `times` lose one)."""
    parts = get_num_threads()
    owner = np.full(n_items, -1, np.int64)
    times = np.zeros(n_items, np.int64)
    per_part = np.zeros(parts, np.int64)
    nxt = new_counter()
    for part in prange(parts):
        while True:
            i = claim_next(nxt)
            if i >= n_items:
                break
            owner[i] = part
            times[i] += 1  # no other part writes item i: a second claim of it would show as 2
            per_part[part] += 1
    return owner, times, per_part


@pytest.mark.parametrize("threads", [1, 2])
def test_every_item_is_claimed_exactly_once(threads):
    # 200 000 claims of empty items: the parts contend for the counter all the time, so a claim that
    # were not one atomic step (load, add, store) would hand some item to both parts
    old = numba.get_num_threads()
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    try:
        owner, times, per_part = _claim_all(200_000)
    finally:
        numba.set_num_threads(old)
    assert np.all(times == 1)
    assert per_part.sum() == 200_000
    assert owner.min() >= 0 and owner.max() < threads


def test_a_claim_past_the_last_item_leaves_no_item_unclaimed_or_written():
    owner, times, per_part = _claim_all(0)
    assert owner.size == 0 and times.size == 0 and per_part.sum() == 0
    owner, times, per_part = _claim_all(1)
    assert times.tolist() == [1] and per_part.sum() == 1


def test_the_claim_refuses_a_counter_that_is_not_int64():
    @njit
    def bad(c):
        return claim_next(c)

    with pytest.raises(numba.core.errors.TypingError):
        bad(np.zeros(1, np.float64))
