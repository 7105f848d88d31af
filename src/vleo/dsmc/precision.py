"""Particle budgets from a target error bar: a pilot run estimates the relative standard error of C_d,
which falls as 1/sqrt(N), so N = N_pilot (rel_pilot / target)^2 reaches the target. Deterministic for a
seed (the pilot and the final run are both seeded), hence the same at any thread count."""

from __future__ import annotations

import math

from vleo.dsmc.api import DsmcResult, run_dsmc
from vleo.dsmc.bvh import build_bvh
from vleo.errors import VleoInputError
from vleo.geometry.intake import accept_body, two_sided_flags
from vleo.geometry.mesh_io import as_dsmc_mesh

MAX_REFINEMENTS = 2  # re-budgets after the final run, when it misses the target (see below)
REFINE_ABOVE = 1.15  # ... by more than this factor (above the ~13 % scatter of a 32-batch error estimate)


def particles_for_target(rel_pilot: float, n_pilot: int, target_rel: float, n_min: int, n_max: int) -> int:
    """Smallest N whose expected relative error is `target_rel`, clipped to [n_min, n_max]."""
    if not 0 < target_rel < 1:
        raise VleoInputError(f"target relative error must be in (0, 1), got {target_rel!r}")
    if n_min > n_max:
        raise VleoInputError(f"min_particles {n_min} exceeds max_particles {n_max}")
    need = n_pilot * (rel_pilot / target_rel) ** 2 if rel_pilot > 0 else n_min
    return int(min(max(math.ceil(need), n_min), n_max))


def run_dsmc_to_precision(mesh, atm, surface, target_rel: float, n_pilot: int, n_min: int, n_max: int,
                          **kwargs) -> tuple[DsmcResult, dict]:
    """Pilot run, then the run with the particle count that reaches `target_rel` on C_d (relative
    standard error). Returns the final result and a record of the budget decision."""
    if kwargs.get("bvh") is None:  # one mesh check and one tree for the pilot and every run after it
        mesh = accept_body(as_dsmc_mesh(mesh))
        flags = two_sided_flags(mesh)
        kwargs["bvh"] = build_bvh(mesh.vertices, mesh.faces, two_sided=flags if flags.any() else None)
    pilot = run_dsmc(mesh, atm, surface, n_pilot, **kwargs)
    rel = pilot.cd_stderr / abs(pilot.cd) if pilot.cd else float("inf")
    n = particles_for_target(rel, pilot.n_particles, target_rel, n_min, n_max)
    final = pilot if n <= pilot.n_particles else run_dsmc(mesh, atm, surface, n, **kwargs)
    # A heavy-tailed case (the fully specular rings: rare, large contributions) can look calmer in the
    # pilot than it is. If the final error bar misses the target by more than the batch estimate's own
    # scatter (~13 % for 32 batches), re-budget from the final run (a fresh seeded run, so deterministic).
    refinements = 0
    while refinements < MAX_REFINEMENTS and n < n_max and final.cd:
        rel_final = final.cd_stderr / abs(final.cd)
        if rel_final <= REFINE_ABOVE * target_rel:
            break
        n = particles_for_target(rel_final, final.n_particles, target_rel, n_min, n_max)
        if n <= final.n_particles:
            break
        final = run_dsmc(mesh, atm, surface, n, **kwargs)
        refinements += 1
    budget = {"target_cd_rel_stderr": target_rel, "pilot_particles": pilot.n_particles,
              "pilot_cd_rel_stderr": rel, "chosen_particles": n, "min_particles": n_min, "max_particles": n_max,
              "cap_reached": n >= n_max, "pilot_wall_s": pilot.wall_s, "refinements": refinements}
    return final, budget
