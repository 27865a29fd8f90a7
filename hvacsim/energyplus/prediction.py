"""The controller's one-step prediction of the room temperatures against the plant's rooms.

An MPC on the EnergyPlus plant predicts with its own RC model: how far its prediction of
the next step's room temperatures lies from what EnergyPlus then reports is the model's
error as the controller meets it. :func:`one_step_predictions` replays, from a finished
run's trace.csv, the controller's estimator (``controller.estimator``: the Kalman filter's
correction with each measured room and its prediction with the applied flows, heat and
the step's forecast disturbances) on the controller's model
(:func:`hvacsim.controllers.prediction_structure`) and steps the model once from each
estimate with the applied flows and heat and the step's forecast: the first step of the
plan the controller solved at step k (within the solver's tolerance on the flows).
:func:`one_step_errors` compares it with the next measured rooms.

``python -m hvacsim.energyplus prediction RUN_DIR`` prints the errors of a run.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from hvacsim.io import results
from hvacsim.physics import rc_network
from hvacsim.scenario import PREDICTIVE_KINDS, Scenario
from hvacsim.system import Control, Measurement, StepData

__all__ = ["one_step_errors", "one_step_predictions"]


def _rows(trace: pd.DataFrame, prefix: str, names: list[str], suffix: str) -> np.ndarray:
    return trace[[f"{prefix}{n}{suffix}" for n in names]].to_numpy(dtype=float)


def one_step_predictions(scenario: Scenario, trace: pd.DataFrame) -> pd.DataFrame:
    """Return the controller model's prediction of each step's room temperatures [°C].

    Parameters
    ----------
    scenario
        The run's scenario (its scenario.resolved.yaml): the controller's model and
        estimator.
    trace
        The run's trace.csv: measured rooms, applied flows and heat, forecast
        disturbances of each step.

    Returns
    -------
    pandas.DataFrame
        One row per step from the second on (its ``step``), one column per zone: the
        prediction made at the step before.

    Raises
    ------
    ValueError
        If the controller has no model (the thermostat, the excitation experiment).
    """
    from hvacsim.controllers import predictive_parts
    from hvacsim.simulate import structure_of

    kind = scenario.controller.kind
    if kind not in PREDICTIVE_KINDS:
        raise ValueError(f"the {kind} controller predicts nothing: no one-step prediction")
    structure = structure_of(scenario)
    model, estimator = predictive_parts(scenario, structure)
    zones = list(structure.thermal.zone_names)
    nodes = list(model.thermal.node_names)
    rooms = _rows(trace, "temp_", zones, "_c")
    full = all(results.node_temp_column(n) in trace for n in nodes)
    node_temps = _rows(trace, "temp_", nodes, "_c") if full else None
    flows = _rows(trace, "flow_", zones, "_kg_s")
    heat = _rows(trace, "heat_", zones, "_kw")
    dist = trace[
        ["outdoor_temp_c_forecast", "solar_w_m2_forecast", "internal_gain_w_forecast"]
    ].to_numpy(dtype=float)
    c = model.thermal.c
    out = []
    n_z = len(zones)
    for k in range(len(trace) - 1):
        m = Measurement(
            room_temps_c=rooms[k],
            soc=None,
            node_temps_c=None if node_temps is None else node_temps[k],
        )
        data = StepData(
            measurement=m,
            disturbances=dist[k : k + 1],
            price_per_kwh=np.zeros(1),
            load_kw=np.zeros(1),
            pv_kw=np.zeros(1),
            temp_min_c=np.full((1, n_z), np.nan),
            temp_max_c=np.full((1, n_z), np.nan),
            occupied=np.zeros(1),
        )
        x0 = estimator.estimate(data)
        control = Control(flows[k], 0.0, heat_kw=heat[k] if model.heat_pumps else None)
        estimator.applied(control, data)
        # as the plan's first step: the bilinear u (T_s − y) with the model's own rooms
        v = model.air_handler.room_input(flows[k], c @ x0, dist[k, 0])
        h = None if model.thermal.h is None else control.heat_kw
        x1 = rc_network.step_state(model.thermal, x0, v, dist[k], h)
        out.append(c @ x1)
    return pd.DataFrame(out, columns=zones, index=pd.Index(trace["step"].iloc[1:], name="step"))


def one_step_errors(run_dir: Path | str) -> pd.DataFrame:
    """Return each zone's one-step prediction error of a run: mean, RMS, largest [K].

    The error is prediction − measured room temperature (> 0: the model predicted the
    room warmer than the plant's), over every step from the second on.

    Parameters
    ----------
    run_dir
        A finished (or interrupted) run's folder.
    """
    from hvacsim.scenario import load_scenario

    run = Path(run_dir)
    scenario = load_scenario(run / results.RESOLVED)
    trace = results.read_trace(run / results.TRACE)
    predicted = one_step_predictions(scenario, trace)
    zones = list(predicted.columns)
    measured = _rows(trace, "temp_", zones, "_c")[1:]
    err = predicted.to_numpy() - measured
    return pd.DataFrame(
        {
            "mean_k": err.mean(axis=0),
            "rms_k": np.sqrt((err**2).mean(axis=0)),
            "max_abs_k": np.abs(err).max(axis=0),
            "steps": len(err),
        },
        index=pd.Index(zones, name="zone"),
    )
