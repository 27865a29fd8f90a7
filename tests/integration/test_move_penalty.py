"""controller.move_penalty_per_kg2_s2: the price of changing the flows between steps."""

from __future__ import annotations

import numpy as np
import pytest

from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop

PENALTY = 2.0  # USD per (kg/s)²


def test_the_objective_is_the_plans_cost_plus_the_move_penalty_by_hand(scenarios_dir):
    sc = load_scenario(
        scenarios_dir / "smoke.yaml", [f"controller.move_penalty_per_kg2_s2={PENALTY}"]
    )
    loop = ClosedLoop(sc)
    loop.advance()  # step 1 is solved against the flow the plant applied in step 0
    data = loop.forecast()
    applied = data.measurement.applied.flow_kg_s
    decision = loop.controller.step(data)
    assert decision.status == "optimal"
    plan = decision.plan
    dt_h = loop.structure.dt_h
    energy = float(np.sum(data.price_per_kwh * plan.grid_power_kw) * dt_h)
    comfort = sc.controller.comfort_penalty_per_kh * dt_h * float(plan.slack_k[1:].sum())
    u = plan.flow_kg_s
    moves = float(np.sum((u[0] - applied) ** 2) + np.sum(np.diff(u, axis=0) ** 2))
    assert decision.objective == pytest.approx(energy + comfort + PENALTY * moves, rel=1e-9)


def _flow_changes(penalty):
    sc = load_scenario(
        "scenarios/paper-occupancy-2-loads.yaml",
        [f"controller.move_penalty_per_kg2_s2={penalty}"],
    )
    loop = ClosedLoop(sc)
    recs = [loop.advance() for _ in range(loop.n_steps)]
    u = np.array([r.decision.control.flow_kg_s[0] for r in recs])
    cost = sum(r.cost for r in recs)
    return float(np.sum(np.diff(u) ** 2)), cost, recs


def test_a_move_penalty_smooths_the_applied_flows(scenarios_dir, monkeypatch):
    monkeypatch.chdir(scenarios_dir.parent)
    free, cost_free, _ = _flow_changes(0.0)
    smooth, cost_smooth, recs = _flow_changes(PENALTY)
    assert all(r.decision.status in ("optimal", "acceptable") for r in recs)
    assert smooth < 0.5 * free  # Σ (Δu)² at least halves
    assert cost_smooth >= cost_free - 1e-6  # smoothness is paid for, not free
