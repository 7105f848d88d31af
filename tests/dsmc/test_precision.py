import pytest
import trimesh

from vleo.dsmc.precision import particles_for_target, run_dsmc_to_precision
from vleo.errors import VleoInputError
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface


def test_budget_scales_as_inverse_square_of_target():
    assert particles_for_target(0.004, 10_000, 0.002, 1, 10**9) == 40_000
    assert particles_for_target(0.004, 10_000, 0.001, 1, 10**9) == 160_000
    assert particles_for_target(0.004, 10_000, 0.002, 100_000, 10**9) == 100_000  # floor
    assert particles_for_target(0.004, 10_000, 0.0001, 1, 50_000) == 50_000  # cap
    with pytest.raises(VleoInputError, match="1.5"):
        particles_for_target(0.004, 10_000, 1.5, 1, 10)


def test_run_reaches_target_within_estimate_scatter():
    # The batch estimate of the standard error has a relative scatter of about 1/sqrt(2 (B - 1)) = 13 % for
    # B = 32: the final error bar must land within 1.5 times the target (> 3 sigma of that scatter).
    mesh = trimesh.creation.icosphere(subdivisions=2, radius=0.1)
    res, budget = run_dsmc_to_precision(mesh, Atmosphere.paper_350km(), Surface(1.0, 1.0), target_rel=0.004,
                                        n_pilot=8_000, n_min=1_000, n_max=2_000_000, seed=3, threads=1)
    assert budget["chosen_particles"] > budget["pilot_particles"]
    assert res.n_particles <= budget["chosen_particles"]
    assert res.cd_stderr / res.cd < 1.5 * 0.004


def test_runs_sharing_one_tree_give_each_run_its_own_numbers():
    # the pilot and the final run share one mesh check and one BVH: the final run is, bit for bit, the run of
    # that particle count on its own (which builds its own tree)
    import numpy as np

    from vleo.dsmc import run_dsmc

    mesh, atm, surface = trimesh.creation.icosphere(subdivisions=2, radius=0.1), Atmosphere.paper_350km(), Surface(0.5, 0.5)
    res, budget = run_dsmc_to_precision(mesh, atm, surface, target_rel=0.004, n_pilot=8_000, n_min=1_000,
                                        n_max=2_000_000, seed=5, threads=1)
    assert budget["chosen_particles"] > budget["pilot_particles"]  # two runs, so the tree was shared
    alone = run_dsmc(mesh, atm, surface, res.n_particles, seed=5, threads=1)
    assert alone.drag_N == res.drag_N and alone.cd_stderr == res.cd_stderr
    assert np.array_equal(alone.batch_drag_N, res.batch_drag_N)


def test_final_run_that_misses_the_target_is_rebudgeted(monkeypatch):
    # Budget logic alone (the DSMC replaced by its error law): a heavy-tailed case whose pilot shows half its
    # true spread. The first final run then misses the target by 2x; one re-budget from that run reaches it.
    import types

    import vleo.dsmc.precision as precision

    calls = []

    def fake_run(mesh, atm, surface, n, **kw):
        spread = 0.5 if not calls else 1.0  # relative error x sqrt(N): the pilot underestimates it
        calls.append(n)
        return types.SimpleNamespace(cd=2.0, cd_stderr=2.0 * spread / n ** 0.5, n_particles=n, wall_s=0.0)

    monkeypatch.setattr(precision, "run_dsmc", fake_run)
    # no mesh: a tree given (run_dsmc_to_precision otherwise builds one tree for all its runs), which fake_run ignores
    res, budget = precision.run_dsmc_to_precision(None, None, None, target_rel=1e-3, n_pilot=10_000,
                                                  n_min=1_000, n_max=10**8, bvh="unused")
    assert calls == [10_000, 250_000, 1_000_000]
    assert budget["refinements"] == 1
    assert res.cd_stderr / res.cd == 1e-3
