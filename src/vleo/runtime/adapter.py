"""Helpers for the workflow adapters in workflow/scripts (kept here so they are importable and tested).

Every adapter starts with `log = setup(snakemake)`; steps that run numba kernels say so with
`setup(snakemake, numba=True)`, which gives numba the rule's `threads:` (Snakemake does not set
NUMBA_NUM_THREADS). Matplotlib's backend is not set here: the workflow exports MPLBACKEND=Agg.

`setup` also checks the job's input files (vleo.runtime.intermediates.check_inputs): a truncated DSMC result
or mesh stops the job with a message naming it, and is deleted when the workflow made it, so that the next
run rebuilds it."""

from __future__ import annotations

import logging
import os


def setup(snakemake, numba: bool = False) -> logging.Logger:
    """Log to the rule's log file (one format for every step); with `numba`, set its thread count."""
    logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,
                        format="%(asctime)s %(levelname)s %(message)s", force=True)
    log = logging.getLogger(snakemake.rule)
    if os.environ.get("VLEO_WARM_CHILD"):  # vleo.runtime.warm_process.CHILD_ENV (not imported: it is not needed here)
        log.info("running in a fork of the workflow's warm process (vleo.runtime.warm_process)")
    if numba:
        log.info("numba threads: %d", rule_threads(snakemake))
    from vleo.runtime.intermediates import check_inputs

    check_inputs(snakemake, log)
    return log


def rule_threads(snakemake) -> int:
    """The rule's `threads:` clamped to what numba may use here (NUMBA_NUM_THREADS caps it, e.g. a test
    run with NUMBA_NUM_THREADS=1 on a rule declaring 2), and set for numba. Pass this, not
    snakemake.threads, to run_dsmc: results do not depend on the thread count."""
    return set_threads(snakemake.threads)


def set_threads(threads: int) -> int:
    import numba

    n = max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS))
    numba.set_num_threads(n)
    return n
