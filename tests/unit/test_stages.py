"""The multi-rate window's stages: their grid, their exact n-step model and forcing.

References: the stage lengths are counted by hand; the n-step model and the forcing are
checked against n single steps of :func:`hvacsim.physics.rc_network.step_state` (the
plant's own step), the SOC within a stage against the battery's own update.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from hvacsim.mpc.stages import StageGrid, Stages, stage_model
from hvacsim.physics import rc_network
from hvacsim.physics.rc_network import DiscreteModel


def test_a_window_of_96_steps_with_2_h_fine_and_1_h_stages_has_30_stages():
    grid = Stages(8, 4).grid(96)
    assert grid.lengths == (1,) * 8 + (4,) * 22  # 8 + 22·4 = 96
    assert grid.count == 30
    assert grid.fine_count == 8
    assert list(grid.starts[:10]) == [0, 1, 2, 3, 4, 5, 6, 7, 8, 12]
    assert grid.boundaries[-1] == 96


def test_the_last_stage_is_shorter_where_the_window_does_not_divide():
    assert Stages(4, 4).grid(11).lengths == (1, 1, 1, 1, 4, 3)
    assert Stages(3, 3).grid(10).lengths == (1, 1, 1, 3, 3, 1)
    assert Stages(5, 4).grid(3).lengths == (1, 1, 1)  # a window shorter than the fine part


@pytest.mark.parametrize(
    ("step_of_day", "fine"),
    [(0, 8), (1, 11), (2, 10), (3, 9), (4, 8), (37, 11), (None, 8)],
)
def test_the_coarse_stages_start_on_the_hour_as_the_window_moves(step_of_day, fine):
    # 15-minute steps, 2 h fine, hourly stages: the fine part runs to the first full hour
    # after 2 h, so every coarse stage starts where the day's step count divides by 4
    stages = Stages(8, 4).at(step_of_day)
    grid = stages.grid(96)
    assert grid.fine_count == fine
    start = 0 if step_of_day is None else step_of_day
    assert all((start + b) % 4 == 0 for b in grid.boundaries[fine:-1])
    assert grid.horizon_steps == 96


def test_consecutive_windows_share_their_coarse_stages():
    # the stage that starts at the day's step 20 is in both windows, whole
    a, b = Stages(8, 4).at(5).grid(96), Stages(8, 4).at(6).grid(96)
    assert 20 - 5 in set(a.boundaries) and 24 - 5 in set(a.boundaries)
    assert 20 - 6 in set(b.boundaries) and 24 - 6 in set(b.boundaries)


@pytest.mark.parametrize(("fine", "coarse"), [(-1, 4), (2, 1), (2, 0)])
def test_stages_that_are_no_multi_rate_window_are_refused(fine, coarse):
    with pytest.raises(ValueError, match="fine_steps"):
        Stages(fine, coarse)


def test_stage_means_totals_states_and_held_values():
    grid = StageGrid((1, 2, 3))
    steps = np.array([[1.0, 10.0], [2.0, 20.0], [4.0, 40.0], [3.0, 30.0], [6.0, 60.0], [9.0, 90.0]])
    np.testing.assert_allclose(grid.total(steps), [[1, 10], [6, 60], [18, 180]])
    np.testing.assert_allclose(grid.mean(steps), [[1, 10], [3, 30], [6, 60]])
    np.testing.assert_array_equal(grid.states(np.arange(7)), [0, 1, 3, 6])
    np.testing.assert_array_equal(grid.held(np.array([7, 8, 9])), [7, 8, 8, 9, 9, 9])
    with pytest.raises(ValueError, match="5 steps"):
        grid.mean(steps[:5])


def _network(seed: int = 3, n: int = 5, zones: int = 2) -> DiscreteModel:
    """A stable random network with a heat input (A's spectral radius below 1)."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(0.0, 1.0, (n, n))
    a = 0.95 * a / np.abs(np.linalg.eigvals(a)).max()
    return DiscreteModel(
        node_names=tuple(f"n{i}" for i in range(n)),
        zone_names=("n0", "n1")[:zones],
        dt_s=900.0,
        a=a,
        b=rng.normal(size=(n, zones)),
        e=rng.normal(size=(n, 3)),
        c=np.eye(n)[:zones],
        h=rng.normal(size=(n, zones)),
    )


@pytest.mark.parametrize("steps", [1, 2, 4, 7])
def test_a_stage_model_is_n_plant_steps_with_the_inputs_held(steps):
    net = _network()
    rng = np.random.default_rng(11)
    x0, v, d, q = rng.normal(size=5), rng.normal(size=2), rng.normal(size=3), rng.normal(size=2)
    x = x0.copy()
    for _ in range(steps):
        x = rc_network.step_state(net, x, v, d, q)
    sm = stage_model(net, steps)
    assert sm.dt_s == 900.0 * steps
    np.testing.assert_allclose(
        sm.a @ x0 + sm.b @ v + sm.e @ d + sm.h @ q, x, rtol=1e-12, atol=1e-12
    )


def test_the_forcing_of_a_stage_sums_its_own_steps_disturbances():
    net = _network()
    rng = np.random.default_rng(5)
    d = rng.normal(size=(7, 3))  # steps with different disturbances
    grid = StageGrid((1, 2, 4))
    forcing = grid.forcing(net.a, d @ net.e.T)
    for s, (start, n) in enumerate(zip(grid.starts, grid.lengths, strict=True)):
        x = np.zeros(5)  # from zero, without inputs: what the disturbances alone do
        for j in range(n):
            x = rc_network.step_state(net, x, np.zeros(2), d[start + j])
        np.testing.assert_allclose(forcing[s], x, rtol=1e-12, atol=1e-12)


def test_a_pruned_stage_model_drops_what_the_one_step_pruning_would():
    # a chain of nodes: four steps couple a node to its neighbours' neighbours, weakly
    chain = 0.6 * np.eye(5) + 0.2 * (np.eye(5, k=1) + np.eye(5, k=-1))
    net = replace(_network(), a=chain)
    exact = stage_model(net, 4)
    kept = stage_model(net, 4, prune_below=0.01)
    small = np.abs(exact.a) < 0.01 * np.abs(exact.a).max()
    assert small.any() and (~small).any()
    np.testing.assert_array_equal(kept.a[small], 0.0)
    np.testing.assert_array_equal(kept.a[~small], exact.a[~small])


@pytest.mark.parametrize("decay", [0.0, 0.01])
def test_the_battery_over_a_stage_is_its_steps_one_after_the_other(decay):
    from hvacsim.components.battery import PaperBattery

    bat = PaperBattery(
        capacity_kwh=6.0,
        soc_initial=0.5,
        charge_max_kw=3.0,
        discharge_max_kw=3.0,
        efficiency=0.9,
        decay_per_step=decay,
    )
    soc, stored, dt_h = 0.4, 1.7, 0.25
    by_step = [soc]
    for _ in range(5):
        by_step.append(bat.soc_after(by_step[-1], stored, dt_h))
    for n in range(1, 6):
        assert bat.soc_after(soc, stored, dt_h, n) == pytest.approx(by_step[n], abs=1e-14)
    np.testing.assert_allclose(
        bat.soc_after(soc, stored, dt_h, np.arange(1, 6)), by_step[1:], rtol=0, atol=1e-14
    )
