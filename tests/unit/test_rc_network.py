"""RC thermal network: continuous matrices, zero-order-hold discretisation, stepping.

References are hand calculations of a 1-node network, a 2-node network with known
eigenvalues, scipy's ODE integrator for the paper's 7-node network, and invariants of
a network of resistances to the outdoor air.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from hvacsim.physics.rc_network import (
    continuous_model,
    discretise,
    step_state,
    time_constants_s,
)
from hvacsim.scenario import load_scenario

PAPER_YAML = Path(__file__).resolve().parents[2] / "scenarios" / "paper-occupancy-2.yaml"

# 1-node case: a room of capacity C joined to the outdoor air by R.
C1 = 2.0e6  # J/K
R1 = 0.0128  # K/W
CP = 1005.0  # J/(kg K)
TAU = 900.0  # s


def one_node(aperture: float = 0.0, gain_fraction: float = 0.0):
    return continuous_model(
        {"room": C1},
        [("room", "outdoor", R1)],
        {"room": aperture} if aperture else {},
        {"room": gain_fraction} if gain_fraction else {},
        ["room"],
        CP,
    )


def paper_network():
    """continuous_model built from the building section of the paper's yaml."""
    b = load_scenario(PAPER_YAML).building
    return continuous_model(
        {k: n.capacitance_j_per_k for k, n in b.nodes.items()},
        [(a, c, r) for a, c, r in b.resistances_k_per_w],
        {k: n.solar_aperture_m2 for k, n in b.nodes.items()},
        {k: n.internal_gain_fraction for k, n in b.nodes.items()},
        list(b.zones),
        b.cp_air_j_per_kg_k,
    )


# ---------------------------------------------------------------- (a) 1-node by hand
def test_one_node_continuous_matrices_by_hand():
    m = one_node()
    assert m.node_names == ("room",)
    assert m.zone_names == ("room",)
    assert m.a.shape == (1, 1)
    assert m.a[0, 0] == pytest.approx(-1.0 / (R1 * C1), rel=1e-12)
    assert m.b[0, 0] == pytest.approx(CP / C1, rel=1e-12)
    assert_allclose(m.e[0], [1.0 / (R1 * C1), 0.0, 0.0], rtol=1e-12, atol=0.0)
    assert_allclose(m.c, [[1.0]], rtol=0, atol=0)


def test_one_node_discretisation_by_hand():
    d = discretise(one_node(), TAU)
    rc = R1 * C1
    decay = math.exp(-TAU / rc)
    assert d.dt_s == pytest.approx(TAU, abs=0)
    assert d.a[0, 0] == pytest.approx(decay, rel=1e-12)
    assert d.e[0, 0] == pytest.approx(1.0 - decay, rel=1e-10)
    assert d.b[0, 0] == pytest.approx(CP / C1 * rc * (1.0 - decay), rel=1e-10)
    # no sun, no gains
    assert d.e[0, 1] == pytest.approx(0.0, abs=1e-15)
    assert d.e[0, 2] == pytest.approx(0.0, abs=1e-15)
    assert_allclose(d.zone_index, [0], rtol=0, atol=0)


def test_one_node_sun_and_gain_columns_by_hand():
    # a W per W/m2 and share f of the gains enter like a heat input q/C:
    # E = (q/C) · RC (1 − e^{−τ/RC}) = q R (1 − e^{−τ/RC}).
    a_sol, f = 4.0, 0.5
    d = discretise(one_node(a_sol, f), TAU)
    one_minus = 1.0 - math.exp(-TAU / (R1 * C1))
    assert d.e[0, 1] == pytest.approx(a_sol * R1 * one_minus, rel=1e-10)
    assert d.e[0, 2] == pytest.approx(f * R1 * one_minus, rel=1e-10)


# ------------------------------------------------------ (b) 7-node vs ODE integrator
def test_paper_network_continuous_entries_by_hand():
    m = paper_network()
    i = {n: k for k, n in enumerate(m.node_names)}
    room, wall_n, floor = i["room"], i["wall_n"], i["floor"]
    # room couples to four walls (0.0333), floor (0.01), ceiling (0.012), outdoor (0.0128)
    g_room = 4 / 0.0333 + 1 / 0.01 + 1 / 0.012 + 1 / 0.0128
    assert m.a[room, room] == pytest.approx(-g_room / 2.0e6, rel=1e-12)
    assert m.a[room, wall_n] == pytest.approx(1 / 0.0333 / 2.0e6, rel=1e-12)
    assert m.a[wall_n, room] == pytest.approx(1 / 0.0333 / 5.0e6, rel=1e-12)
    assert m.a[wall_n, floor] == pytest.approx(0.0, abs=0)
    assert m.e[floor, 0] == pytest.approx(1 / 0.08 / 1.2e7, rel=1e-12)
    assert m.e[i["ceiling"], 1] == pytest.approx(2.5 / 8.0e6, rel=1e-12)
    assert m.e[room, 2] == pytest.approx(1.0 / 2.0e6, rel=1e-12)
    assert m.e[wall_n, 2] == pytest.approx(0.0, abs=0)
    assert m.b[room, 0] == pytest.approx(1005.0 / 2.0e6, rel=1e-12)
    assert m.b[wall_n, 0] == pytest.approx(0.0, abs=0)


def test_paper_network_discretisation_matches_ode_integration():
    m = paper_network()
    d = discretise(m, TAU)
    n = len(m.node_names)
    x0 = np.linspace(22.0, 29.0, n)  # distinct node temperatures
    u = np.array([0.6])  # kg/s
    ts = np.array([13.0])  # °C
    v = u * (ts - m.c @ x0)  # held over the step (ZOH)
    dist = np.array([31.0, 650.0, 500.0])  # T_out, irradiance, gains

    def rhs(_t, x):
        return m.a @ x + m.b @ v + m.e @ dist

    sol = solve_ivp(rhs, (0.0, TAU), x0, method="DOP853", rtol=1e-10, atol=1e-10)
    assert sol.success
    x_ode = sol.y[:, -1]
    x_zoh = d.a @ x0 + d.b @ v + d.e @ dist
    assert_allclose(x_zoh, x_ode, rtol=0, atol=1e-6)
    # the step must actually move the state, or the comparison is vacuous
    assert np.max(np.abs(x_ode - x0)) > 0.1


def test_paper_network_each_input_column_matches_ode():
    # unit inputs one at a time: columns of B and E are the ODE responses from x = 0
    m = paper_network()
    d = discretise(m, TAU)
    n = len(m.node_names)
    inputs = np.hstack([m.b, m.e])
    discrete = np.hstack([d.b, d.e])
    for k in range(inputs.shape[1]):
        col = inputs[:, k]
        sol = solve_ivp(
            lambda _t, x, col=col: m.a @ x + col,
            (0.0, TAU),
            np.zeros(n),
            method="DOP853",
            rtol=1e-10,
            atol=1e-14,
        )
        scale = np.max(np.abs(sol.y[:, -1]))
        assert_allclose(discrete[:, k], sol.y[:, -1], rtol=0, atol=1e-7 * scale)


# --------------------------------------------------------------- (c) invariants
@pytest.mark.parametrize("t_out", [-5.0, 27.0, 40.0])
def test_steady_state_without_flow_is_outdoor_temperature(t_out):
    d = discretise(paper_network(), TAU)
    n = d.a.shape[0]
    dist = np.array([t_out, 0.0, 0.0])
    x_ss = np.linalg.solve(np.eye(n) - d.a, d.e @ dist)
    assert_allclose(x_ss, np.full(n, t_out), rtol=0, atol=1e-8)
    # and stepping from the steady state stays there
    x1 = step_state(d, np.full(n, t_out), np.zeros(1), dist)  # no flow: v = 0
    assert_allclose(x1, np.full(n, t_out), rtol=0, atol=1e-10)


def test_rows_of_a_and_outdoor_column_sum_to_one():
    d = discretise(paper_network(), TAU)
    sums = d.a.sum(axis=1) + d.e[:, 0]
    assert_allclose(sums, np.ones(len(sums)), rtol=0, atol=1e-12)
    # A is a contraction with non-negative entries for a passive network
    assert np.all(d.a >= -1e-15)
    assert np.max(np.abs(np.linalg.eigvals(d.a))) < 1.0


def test_continuous_rows_sum_to_zero():
    m = paper_network()
    assert_allclose(m.a.sum(axis=1) + m.e[:, 0], 0.0, rtol=0, atol=1e-15)


# ------------------------------------------------------------ (d) step_state by hand
def test_step_state_equals_hand_formula():
    d = discretise(paper_network(), TAU)
    rng = np.random.default_rng(42)
    n = d.a.shape[0]
    x = rng.uniform(18.0, 32.0, n)
    u = np.array([0.37])
    ts = np.array([12.5])
    dist = np.array([33.0, 420.0, 300.0])
    room = d.node_names.index("room")
    v = u * (ts - x[room])  # C x picks the room temperature
    expected = d.a @ x + d.b @ v + d.e @ dist
    assert_allclose(step_state(d, x, v, dist), expected, rtol=1e-13, atol=1e-12)


def test_step_state_one_node_closed_form():
    d = discretise(one_node(), TAU)
    x0, u, ts, t_out = 26.0, 0.5, 13.0, 30.0
    rc = R1 * C1
    decay = math.exp(-TAU / rc)
    expected = decay * x0 + CP * R1 * (1 - decay) * u * (ts - x0) + (1 - decay) * t_out
    v = np.array([u * (ts - x0)])
    got = step_state(d, np.array([x0]), v, np.array([t_out, 0, 0]))
    assert got[0] == pytest.approx(expected, rel=1e-12)


# --------------------------------------------------------- (e) time constants
def test_time_constant_one_node_is_rc():
    tc = time_constants_s(one_node())
    assert tc.shape == (1,)
    assert tc[0] == pytest.approx(R1 * C1, rel=1e-12)


def test_time_constants_two_symmetric_nodes_by_hand():
    # two nodes C, each to outdoor through R, joined by Rb: eigenvalues
    # −1/(RC) (both equal) and −(1/R + 2/Rb)/C (opposite)
    c, r, rb = 1.0e6, 0.02, 0.005
    m = continuous_model(
        {"a": c, "b": c},
        [("a", "outdoor", r), ("outdoor", "b", r), ("a", "b", rb)],
        {},
        {},
        ["a"],
        CP,
    )
    expected = sorted([r * c, c / (1 / r + 2 / rb)])
    assert_allclose(time_constants_s(m), expected, rtol=1e-12, atol=0)


def _row_model(n_zones: int):
    from hvacsim.generators import row_of_rooms
    from hvacsim.scenario import validate_data
    from hvacsim.simulate import thermal_model

    return thermal_model(validate_data(row_of_rooms(n_zones)))


def test_pruning_with_tolerance_zero_keeps_the_model():
    from hvacsim.physics.rc_network import pruned

    model = _row_model(4)
    same, report = pruned(model, 0.0)
    for m in ("a", "b", "e"):
        np.testing.assert_array_equal(getattr(same, m), getattr(model, m))
        assert report.dropped[m] == 0


def test_pruning_drops_only_entries_below_the_tolerance():
    from hvacsim.physics.rc_network import pruned

    model = _row_model(16)
    tol = 1e-12
    small, report = pruned(model, tol)
    a, a_p = model.a, small.a
    gone = (a != 0) & (a_p == 0)
    assert gone.sum() == report.dropped["a"] > 0.5 * a.size  # most of the dense A
    assert np.all(np.abs(a[gone]) < tol * np.abs(a).max())
    np.testing.assert_array_equal(a_p[~gone], a[~gone])  # the rest untouched
    for m in ("b", "e"):
        full, cut = getattr(model, m), getattr(small, m)
        col_max = np.abs(full).max(axis=0)
        lost = (full != 0) & (cut == 0)
        assert np.all(np.abs(full[lost]) < tol * np.broadcast_to(col_max, full.shape)[lost])
    # a room's own diagonal and its neighbours survive
    assert np.all(np.diag(a_p) == np.diag(a))


def test_pruned_prediction_error_is_negligible():
    """One step of the pruned model from random states, flows and disturbances stays
    within 1e-9 K of the exact model (the bound Σ|dropped|·|input| says the same)."""
    from hvacsim.physics.rc_network import pruned, step_state

    model = _row_model(16)
    small, _ = pruned(model, 1e-12)
    rng = np.random.default_rng(5)
    n, m = model.a.shape[0], model.b.shape[1]
    for _ in range(20):
        x = rng.uniform(15.0, 40.0, n)
        u = rng.uniform(0.0, 0.5, m)
        d = np.array([rng.uniform(10, 40), rng.uniform(0, 1000), rng.uniform(0, 2000)])
        ts = np.full(m, 13.0)
        v = u * (ts - model.c @ x)
        exact, approx = step_state(model, x, v, d), step_state(small, x, v, d)
        bound = (
            np.abs(model.a - small.a) @ np.abs(x)
            + np.abs(model.b - small.b) @ np.abs(v)
            + np.abs(model.e - small.e) @ np.abs(d)
        )
        assert np.all(np.abs(exact - approx) <= bound + 1e-12)
        assert np.abs(exact - approx).max() < 1e-9


def test_the_plant_keeps_the_exact_model_and_the_mpc_predicts_with_the_pruned_one():
    from hvacsim.generators import row_of_rooms
    from hvacsim.scenario import validate_data
    from hvacsim.simulate import ClosedLoop

    loop = ClosedLoop(validate_data(row_of_rooms(4, duration="15min")))
    exact = loop.structure.thermal.a
    assert np.count_nonzero(exact) == exact.size  # e^{A_c τ} is dense
    assert loop.plant.st.thermal.a is exact
    assert np.count_nonzero(loop.controller.base.thermal.a) < exact.size
