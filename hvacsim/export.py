"""The optimisation problem of one step as plain JSON, for checking it in other tools."""

from __future__ import annotations

from typing import Any

import numpy as np

from hvacsim.controllers import prediction_model
from hvacsim.profiles import DISTURBANCE_COLUMNS
from hvacsim.scenario import Scenario
from hvacsim.simulate import ClosedLoop


def _rows(a: np.ndarray) -> list:
    return [[None if np.isnan(v) else float(v) for v in row] for row in np.atleast_2d(a)]


def export_problem(scenario: Scenario, step: int = 0) -> dict[str, Any]:
    """Export the problem solved at ``step`` (the closed loop is simulated up to it first).

    Row k of d_forecast, price_per_kwh, load_kw and pv_kw is step t+k; row k of
    temp_min_c/temp_max_c is the band (as the controller applies it, after the
    comfort margin) on the predicted room temperature at step t+k+1; null = no limit.

    Parameters
    ----------
    scenario : Scenario
        The scenario to run.
    step : int
        The step t whose problem is exported, 0 ≤ step < the scenario's steps.

    Returns
    -------
    dict[str, Any]
        The problem's matrices, data, parameters and the controller's outcome, as JSON
        values.

    Raises
    ------
    ValueError
        ``step`` lies outside the scenario's steps.
    """
    n = scenario.time.n_steps
    if not 0 <= step < n:
        raise ValueError(f"--step must lie in 0 … {n - 1}, found {step}")
    loop = ClosedLoop(scenario)
    while loop.k < step:
        loop.advance()
    data = loop.forecast()
    decision = loop.controller.step(data)
    st, reduced = prediction_model(scenario, loop.structure)  # A, B, E as the MPC predicts
    th = st.thermal
    bat = st.battery
    x0 = data.measurement.node_temps_c
    if reduced is not None and x0 is not None:  # the reduced model's initial state
        x0 = reduced.initial_state(x0)
    return {
        "scenario": scenario.name,
        "step": step,
        "time": loop.profiles.index[step].isoformat(),
        "dt_s": th.dt_s,
        "prune_below": scenario.controller.prune_below,
        "horizon_steps": data.horizon_steps,
        # controller.stages: the plant steps of each stage of this step's window (the
        # multi-rate window, hvacsim/mpc/stages.py); null: every stage one step
        "stage_lengths": None
        if st.stages is None
        else list(st.stages.at(data.step_of_day).grid(data.horizon_steps).lengths),
        "node_names": list(th.node_names),
        "zone_names": list(th.zone_names),
        "A": th.a.tolist(),
        "B": th.b.tolist(),
        "C": th.c.tolist(),
        "E": th.e.tolist(),
        "x0": None if x0 is None else x0.tolist(),
        "disturbance_names": list(DISTURBANCE_COLUMNS),
        "d_forecast": data.disturbances.tolist(),
        "price_per_kwh": data.price_per_kwh.tolist(),
        "load_kw": data.load_kw.tolist(),
        "pv_kw": data.pv_kw.tolist(),
        "temp_min_c": _rows(data.temp_min_c),
        "temp_max_c": _rows(data.temp_max_c),
        **{k: v for k, v in st.air_handler.parameters().items() if k != "power_max_kw"},
        "hvac_power_max_kw": st.air_handler.power_max_kw,
        "battery": None
        if bat is None
        else {**bat.model_dump(exclude={"soc_initial"}), "soc0": data.measurement.soc},
        "pv_curtailment_allowed": True,
        "comfort_penalty_per_kh": st.comfort_penalty_per_kh,
        # the demand charge: c_D · (peak − peak_so_far_kw), peak ≥ P_T,k of every billed
        # step k (demand_billed 1) and ≥ peak_so_far_kw (docs/model.md)
        "demand_charge_per_kw": st.demand_charge_per_kw,
        "demand_interval": scenario.tariff.demand_interval,
        "billing_period": scenario.tariff.billing_period,
        "peak_so_far_kw": data.peak_so_far_kw,
        "demand_billed": None if data.demand_billed is None else data.demand_billed.tolist(),
        "solver_status": decision.status,
        "objective_value": decision.objective if not decision.failed else None,
    }
