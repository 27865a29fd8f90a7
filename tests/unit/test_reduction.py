"""Balanced truncation of the RC network (hvacsim.physics.reduction).

The stated bound is checked against simulations of both models written out here, step by
step with the matrices (not with the Markov parameters the bound is computed from): random
inputs and initial states within the ranges stay within it, and the input sequence of signs
that the bound's worst case implies reaches it.
"""

from __future__ import annotations

import numpy as np
import pytest

from hvacsim.controllers import input_ranges
from hvacsim.generators import row_of_rooms
from hvacsim.physics.reduction import InputRanges, balanced_truncation, reduce_model
from hvacsim.scenario import validate_data
from hvacsim.simulate import structure_of

W = 96


@pytest.fixture(scope="module")
def four_rooms():
    scenario = validate_data(row_of_rooms(4))
    st = structure_of(scenario)
    return st.thermal, input_ranges(scenario, st)


def simulate_rooms(model, x0, inputs):
    """Rooms over the window: x⁺ = A x + [B E] u, step by step (inputs: W × inputs)."""
    bd = np.hstack([model.b, model.e])
    x, out = np.array(x0, dtype=float), []
    for u in inputs:
        out.append(x[model.zone_index])
        x = model.a @ x + bd @ u
    out.append(x[model.zone_index])
    return np.array(out)


def test_the_rooms_are_the_first_states_and_start_as_they_are(four_rooms):
    full, ranges = four_rooms
    red = balanced_truncation(full, ranges, 10, W)
    m = len(full.zone_names)
    assert red.model.node_names[:m] == full.zone_names
    assert list(red.model.zone_index) == list(range(m))
    x0 = np.random.default_rng(0).uniform(15, 30, len(full.node_names))
    np.testing.assert_allclose(red.initial_state(x0)[:m], x0[full.zone_index], atol=1e-12)


def test_random_inputs_within_the_ranges_stay_within_the_bound(four_rooms):
    full, ranges = four_rooms
    red = balanced_truncation(full, ranges, 9, W)
    scale = ranges.input_scale(full)
    rng = np.random.default_rng(1)
    n = len(full.node_names)
    worst = 0.0
    for _ in range(20):
        u = rng.uniform(-1, 1, (W, len(scale))) * scale
        level = rng.uniform(-ranges.initial_level_c, ranges.initial_level_c)
        x0 = level + rng.uniform(-ranges.initial_spread_k, ranges.initial_spread_k, n)
        err = simulate_rooms(full, x0, u) - simulate_rooms(red.model, red.initial_state(x0), u)
        worst = max(worst, float(np.abs(err).max()))
    assert worst <= red.bound_k
    assert worst > 0.0


def test_the_inputs_bound_is_reached_by_its_worst_sequence(four_rooms):
    full, ranges = four_rooms
    red = balanced_truncation(full, ranges, 9, W)
    scale = ranges.input_scale(full)
    # the error of room z at step W from the input at step W-1-k is Δh_k[z] · u; the worst
    # sequence puts each input at ± its range with the sign of its Δh entry
    bd_full, bd_red = np.hstack([full.b, full.e]), np.hstack([red.model.b, red.model.e])
    best = 0.0
    for z in range(len(full.zone_names)):
        cf, cr = np.eye(len(full.node_names))[full.zone_index[z]], np.eye(red.order)[z]
        u = np.empty((W, len(scale)))
        for k in range(W):
            dh = cf @ np.linalg.matrix_power(full.a, k) @ bd_full
            dh -= cr @ np.linalg.matrix_power(red.model.a, k) @ bd_red
            u[W - 1 - k] = np.sign(dh) * scale
        zero = np.zeros(len(full.node_names))
        err = (
            simulate_rooms(full, zero, u)[W, z]
            - simulate_rooms(red.model, np.zeros(red.order), u)[W, z]
        )
        best = max(best, abs(float(err)))
    assert best == pytest.approx(red.input_bound_k, rel=1e-9)


def test_the_full_order_is_exact(four_rooms):
    full, ranges = four_rooms
    n = len(full.node_names)
    red = balanced_truncation(full, ranges, n, W)
    assert red.bound_k < 1e-8
    u = np.random.default_rng(2).uniform(-1, 1, (W, 7)) * ranges.input_scale(full)
    x0 = np.full(n, 22.0)
    np.testing.assert_allclose(
        simulate_rooms(red.model, red.initial_state(x0), u),
        simulate_rooms(full, x0, u),
        atol=1e-8,
    )


def test_a_tolerance_takes_the_lowest_order_that_meets_it(four_rooms):
    full, ranges = four_rooms
    red = reduce_model(full, ranges, W, tolerance_k=0.05)
    assert red.bound_k <= 0.05
    below = balanced_truncation(full, ranges, red.order - 1, W)
    assert below.bound_k > 0.05
    assert red.order < len(full.node_names)


def test_heat_pumps_are_inputs_of_their_own():
    scenario = validate_data(row_of_rooms(2))
    st = structure_of(scenario)
    th = st.thermal
    h = np.zeros((len(th.node_names), 2))
    h[th.zone_index, [0, 1]] = 0.01  # heat into each room [K per kWh of a step]
    from dataclasses import replace

    heated = replace(th, h=h)
    ranges = InputRanges(
        room_input_kg_s_k=np.full(2, 45.0),
        outdoor_temp_c=45.0,
        solar_w_m2=1200.0,
        internal_gain_w=1000.0,
        heat_kw=np.full(2, 5.0),
    )
    red = balanced_truncation(heated, ranges, 5, W)
    assert red.model.h is not None and red.model.h.shape == (5, 2)
    # the heat enters the bound: without it the same order has a smaller bound
    plain = balanced_truncation(th, ranges, 5, W)
    assert red.bound_k != plain.bound_k


def test_orders_out_of_range_are_refused(four_rooms):
    full, ranges = four_rooms
    with pytest.raises(ValueError, match="between the zones"):
        balanced_truncation(full, ranges, 3, W)
    with pytest.raises(ValueError, match="between the zones"):
        balanced_truncation(full, ranges, len(full.node_names) + 1, W)
    with pytest.raises(ValueError, match="exactly one"):
        reduce_model(full, ranges, W)
