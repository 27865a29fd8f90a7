"""controller.stages: the NL-EMPC with a multi-rate window against the same controller
with every stage one step.

The closed-loop costs are compared with the single-rate controller's on the same
scenario (the tolerances are this option's stated ones, docs/model.md); the plan's
temperatures are checked against the plant's own step (rc_network.step_state) with the
plan's flows, and its SOC against the battery's own update with the plan's power.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hvacsim.mpc.stages import Stages
from hvacsim.physics import rc_network
from hvacsim.runner import run_scenario
from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
BATTERY = SCENARIOS / "paper-occupancy-1-battery.yaml"  # one zone, battery, PV, W = 96
HEATING = SCENARIOS / "two-zone-heating.yaml"  # two zones, heat pumps, January
STAGES = "controller.stages={fine: 2h, coarse: 1h}"


def closed_loop(path: Path, *overrides: str) -> tuple[float, float, int]:
    """Run a scenario's closed loop: its cost, discomfort [K·h] and failed steps."""
    loop = ClosedLoop(load_scenario(path, list(overrides)))
    cost = discomfort = 0.0
    failed = 0
    while loop.k < loop.n_steps:
        rec = loop.advance()
        cost += rec.cost
        discomfort += float(np.nansum(rec.comfort_violation_k)) * loop.structure.dt_h
        failed += rec.decision.failed
    return cost, discomfort, failed


def test_the_structure_gets_the_configured_stages():
    loop = ClosedLoop(load_scenario(BATTERY, [STAGES]))
    st = loop.controller.base
    assert st.stages == Stages(8, 4, prune_below=loop.scenario.controller.prune_below)
    assert st.stage_grid.count == 8 + 22  # 2 h of 15 min, then 22 h in hours


@pytest.mark.parametrize(
    ("path", "overrides", "tolerance"),
    [
        (BATTERY, (), 0.001),
        (HEATING, ("time.duration=1d",), 0.005),
    ],
    ids=["paper-battery-day", "two-zone-heating-day"],
)
def test_a_day_costs_what_the_single_rate_controller_pays_within_the_tolerance(
    path, overrides, tolerance
):
    cost, discomfort, failed = closed_loop(path, *overrides)
    staged_cost, staged_discomfort, staged_failed = closed_loop(path, STAGES, *overrides)
    assert failed == staged_failed == 0
    assert abs(staged_cost - cost) <= tolerance * abs(cost)
    assert staged_discomfort <= discomfort + 1e-6


def test_the_plan_is_the_network_stepped_with_its_held_flows_and_battery_power():
    loop = ClosedLoop(load_scenario(BATTERY, [STAGES, "time.start=2025-07-15 06:00"]))
    data = loop.forecast()
    decision = loop.controller.step(data)
    plan, st = decision.plan, loop.controller.base
    grid = st.stage_grid
    assert plan is not None and decision.status == "optimal"
    W = grid.horizon_steps
    assert plan.temps_c.shape == (W + 1, len(st.thermal.node_names))
    assert plan.flow_kg_s.shape == (W, st.n_zones)
    # the controls are held over each stage
    for start, n in zip(grid.starts, grid.lengths, strict=True):
        block = plan.flow_kg_s[start : start + n]
        np.testing.assert_array_equal(block, np.broadcast_to(block[0], block.shape))
    # temperatures: the plant's step with the room input of the stage's flows, its start
    # temperature and mean outdoor temperature, held
    ahu = st.air_handler.smoothed()
    t_out = grid.mean(data.disturbances[:, 0])
    x = plan.temps_c[0].copy()
    for k, (start, n) in enumerate(zip(grid.starts, grid.lengths, strict=True)):
        rooms = x[st.thermal.zone_index]
        v = np.asarray(ahu.room_input(plan.flow_kg_s[start], rooms, t_out[k]), dtype=float)
        for j in range(start, start + n):
            x = rc_network.step_state(st.thermal, x, v, data.disturbances[j])
            np.testing.assert_allclose(x, plan.temps_c[j + 1], atol=1e-5)
    # SOC: the battery's own update with the plan's net power of each step
    soc = plan.soc[0]
    for j in range(W):
        soc = st.battery.soc_next(soc, float(plan.battery_power_kw[j]), st.dt_h)
        assert soc == pytest.approx(plan.soc[j + 1], abs=1e-7)


def test_a_run_with_stages_writes_its_first_plan_at_the_plant_step(tmp_path):
    sc = load_scenario(SCENARIOS / "smoke.yaml", ["controller.stages={fine: 30min, coarse: 1h}"])
    out = tmp_path / "run"
    run_scenario(sc, out, plots=False)
    plan = pd.read_csv(out / "plan.csv")
    assert len(plan) == sc.horizon_steps + 1  # one row per plant step and the last state
    assert np.isfinite(plan["grid_power_kw"].iloc[:-1]).all()
    assert (plan["grid_power_kw"].iloc[:-1] >= 0).all()


def test_a_resumed_run_with_stages_gives_the_uninterrupted_trace(tmp_path):
    # the checkpoint carries the multipliers and which alignment's model they are of, so
    # the resumed step starts from what the uninterrupted one started from, bit for bit
    from hvacsim.io import results
    from hvacsim.runner import resume_run

    sc = load_scenario(
        SCENARIOS / "paper-occupancy-2.yaml",
        ["time.duration=6h", "time.start=2026-07-15 04:00", "controller.horizon=6h", STAGES],
    )
    ref = pd.read_csv(run_scenario(sc, tmp_path / "ref", plots=False).out_dir / "trace.csv")
    out = tmp_path / "run"
    run_scenario(sc, out, plots=False)
    (out / results.KPIS).unlink()
    loop = ClosedLoop(sc)
    for _ in range(7):  # stopped after step 6; step 7's window is aligned otherwise
        loop.advance()
    assert len(loop.controller._models) > 1  # more than one alignment has been built
    results.write_checkpoint(out, loop.checkpoint())
    resume_run(out, plots=False)
    trace = pd.read_csv(out / "trace.csv")
    timing = ["solve_time_s", "solver_time_s", "ipopt_time_s"]
    cols = [c for c in ref.columns if c not in timing]
    pd.testing.assert_frame_equal(trace[cols], ref[cols], check_exact=True)
