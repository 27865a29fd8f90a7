"""The NL-EMPC predicting with a reduced model (controller.reduction) on the full RC plant.

The plan's room temperatures are checked against the full network fed the plan's own room
inputs and the forecast (simulated here with the full model's matrices): they must agree
within the reduction's stated bound. The run's outputs name the reduced model's states.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hvacsim.controllers import prediction_model
from hvacsim.generators import row_of_rooms
from hvacsim.io import results
from hvacsim.runner import run_scenario
from hvacsim.scenario import validate_data
from hvacsim.simulate import ClosedLoop, structure_of


def scenario(**controller):
    data = row_of_rooms(4, horizon="6h", start="2026-07-15 12:00", duration="1h")
    data["controller"].update(controller)
    return validate_data(data)


def test_the_plan_is_the_full_model_s_prediction_within_the_bound():
    sc = scenario(reduction={"tolerance_k": 0.05})
    loop = ClosedLoop(sc)
    full = structure_of(sc).thermal
    _, red = prediction_model(sc, loop.structure)
    assert red is not None and red.order < len(full.node_names)
    data = loop.forecast()
    decision = loop.controller.step(data)
    plan = decision.plan
    assert plan is not None and plan.temps_c.shape[1] == red.order
    # the room inputs the plan implies, u ∘ (T_sa − y), with its own rooms
    ahu = loop.structure.air_handler.smoothed()
    m = len(full.zone_names)
    rooms_plan = plan.temps_c[:, :m]
    v = ahu.room_input(plan.flow_kg_s, rooms_plan[:-1], data.disturbances[:, 0])
    x = np.array(data.measurement.node_temps_c, dtype=float)
    rooms_full = [x[full.zone_index]]
    for k in range(len(v)):
        x = full.a @ x + full.b @ v[k] + full.e @ data.disturbances[k]
        rooms_full.append(x[full.zone_index])
    err = np.abs(np.array(rooms_full) - rooms_plan).max()
    assert err <= red.bound_k
    assert red.bound_k <= 0.05


def test_a_run_writes_the_reduced_model_s_states_in_its_plan(tmp_path):
    sc = scenario(reduction={"order": 9})
    res = run_scenario(sc, tmp_path / "run", plots=False)
    assert res is not None
    plan = pd.read_csv(tmp_path / "run" / results.PLAN)
    rooms = [f"temp_room_{i}_c" for i in range(4)]
    modes = [f"temp_mode_{i}_c" for i in range(1, 6)]
    temps = [
        c for c in plan.columns if c.startswith("temp_") and c not in ("temp_min_c", "temp_max_c")
    ]
    assert temps == [*rooms, *modes]
    trace = pd.read_csv(tmp_path / "run" / results.TRACE)
    assert not trace["solver_status"].str.startswith("fallback").any()
    # the plan starts from the measured rooms
    np.testing.assert_allclose(plan.loc[0, rooms], trace.loc[0, rooms], atol=1e-9)


@pytest.mark.parametrize("kind", ["nl-empc", "linear-mpc"])
def test_the_kalman_filter_and_the_linear_mpc_work_on_the_reduced_states(kind):
    sc = scenario(kind=kind, reduction={"order": 10}, estimator={"kind": "kalman"})
    loop = ClosedLoop(sc)
    for _ in range(3):
        rec = loop.advance()
        assert not rec.decision.failed, rec.decision.status
    # the filter's rooms follow the measured ones (measurement noise 0.1 K by default)
    est = loop.controller.estimator
    measured = loop.measurement.room_temps_c
    assert est.x is not None
    assert np.abs(est.x[:4] - measured).max() < 0.5
