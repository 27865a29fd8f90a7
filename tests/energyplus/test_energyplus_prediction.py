"""The controller model's one-step prediction, replayed from trace.csv, is its plan's first step."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from office import write_scenario

from hvacsim.controllers import prediction_structure
from hvacsim.energyplus.__main__ import main
from hvacsim.energyplus.prediction import one_step_errors, one_step_predictions
from hvacsim.runner import run_scenario, trace_row
from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop, structure_of

# NL-EMPC with a Kalman filter on the office, 07:00-09:00: it cools from the first steps
NL_EMPC = {
    "time.start": "2026-07-01 07:00",
    "time.duration": "2h",
    "controller": {
        "kind": "nl-empc",
        "forecast": "noisy",
        "horizon": "1h",
        "estimator": {"kind": "kalman"},
        "solver": {"name": "cyipopt", "options": {"tol": 1.0e-8}},
    },
    "forecast_error": {"model": "ar1", "seed": 3, "uncertainty": "medium"},
}


def test_the_replayed_prediction_is_the_first_step_of_each_plan(tmp_path):
    scenario = load_scenario(write_scenario(tmp_path, **NL_EMPC))
    loop = ClosedLoop(scenario)
    records = []
    loop.run(records.append)
    loop.plant.close()
    trace = pd.DataFrame([trace_row(r, loop) for r in records])
    predicted = one_step_predictions(scenario, trace)
    zones = list(scenario.building.zones)
    assert list(predicted.columns) == zones and list(predicted.index) == list(range(1, 8))
    # the reference: each step's own plan (the MPC's optimisation model), its rooms at
    # step 1 of the window
    names = list(prediction_structure(scenario, structure_of(scenario)).thermal.node_names)
    for k, rec in enumerate(records[:-1]):
        plan = rec.decision.plan
        assert plan is not None and rec.decision.status == "optimal"
        rooms = plan.temps_c[1, [names.index(z) for z in zones]]
        np.testing.assert_allclose(predicted.loc[k + 1].to_numpy(), rooms, atol=1e-6)
    assert trace[[f"flow_{z}_kg_s" for z in zones]].to_numpy().max() > 0.05  # it cooled


def test_the_errors_of_a_run_and_the_command(tmp_path, capsys):
    scenario = load_scenario(write_scenario(tmp_path, **NL_EMPC))
    out = run_scenario(scenario, tmp_path / "run", plots=False).out_dir
    errors = one_step_errors(out)
    trace = pd.read_csv(out / "trace.csv")
    predicted = one_step_predictions(scenario, trace)
    for z in scenario.building.zones:
        e = predicted[z].to_numpy() - trace[f"temp_{z}_c"].to_numpy()[1:]
        assert errors.loc[z, "mean_k"] == pytest.approx(e.mean(), abs=1e-12)
        assert errors.loc[z, "rms_k"] == pytest.approx(np.sqrt(np.mean(e**2)), abs=1e-12)
        assert errors.loc[z, "steps"] == 7
    assert main(["prediction", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "rms_k" in printed and "perimeter_zn_4" in printed
    (tmp_path / "t").mkdir()
    thermostat = run_scenario(
        load_scenario(write_scenario(tmp_path / "t", **{"time.duration": "1h"})),
        tmp_path / "thermostat",
        plots=False,
    ).out_dir
    assert main(["prediction", str(thermostat)]) == 2
    assert "predicts nothing" in capsys.readouterr().err


@pytest.mark.parametrize("kind", ["thermostat", "excitation"])
def test_a_controller_that_predicts_nothing_has_no_one_step_prediction(scenarios_dir, kind):
    sc = load_scenario(scenarios_dir / "smoke.yaml", [f"controller.kind={kind}"])
    with pytest.raises(ValueError, match=f"the {kind} controller predicts nothing"):
        one_step_predictions(sc, pd.DataFrame())
