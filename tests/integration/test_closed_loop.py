"""Closed loop on the smoke scenario: invariants of the trace, plan and KPIs.

References are computed here from the recorded columns with the formulas of the
model written out again, not by calling the code that produced the trace.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import yaml

from hvacsim.io.results import read_trace
from hvacsim.simulate import thermal_model

TOL = 1e-9


@pytest.fixture(scope="module")
def run(smoke_run):
    sc, result = smoke_run
    out = result.out_dir
    trace = read_trace(out / "trace.csv")
    plan = pd.read_csv(out / "plan.csv")
    kpis = json.loads((out / "kpis.json").read_text())
    return sc, out, trace, plan, kpis


def test_every_output_is_written(run):
    _, out, trace, plan, kpis = run
    for name in [
        "trace.csv",
        "plan.csv",
        "kpis.json",
        "scenario.resolved.yaml",
        "run.log",
        "fig_temperature.png",
        "fig_hvac.png",
        "fig_power.png",
    ]:
        assert (out / name).stat().st_size > 0, name
    assert len(trace) == 12
    assert not trace.drop(columns=["soc"]).isna().any().any()
    for key in [
        "total_cost",
        "energy_purchased_kwh",
        "hvac_energy_kwh",
        "pv_energy_used_kwh",
        "pv_curtailed_kwh",
        "peak_grid_power_kw",
        "thermal_discomfort_kh",
        "solver_failures",
    ]:
        assert key in kpis
    assert set(kpis["solve_time_s"]) == {"total", "median", "p95", "max"}
    assert set(kpis["iterations"]) == {"median", "max"}


def test_energy_balance_and_no_export(run):
    _, _, t, _, _ = run
    balance = t.hvac_power_kw + t.load_kw + t.battery_power_kw - t.pv_kw + t.pv_curtailed_kw
    np.testing.assert_allclose(t.grid_power_kw, balance, atol=TOL)
    assert (t.grid_power_kw >= 0).all()
    assert (t.pv_curtailed_kw >= 0).all()
    # curtailment only where the grid purchase is zero
    assert (t.pv_curtailed_kw[t.grid_power_kw > 1e-9] == 0).all()
    np.testing.assert_allclose(t.hvac_power_kw, t.fan_power_kw + t.chiller_power_kw, atol=TOL)


def test_cost_identity(run):
    sc, _, t, _, kpis = run
    dt_h = sc.time.dt_s / 3600
    np.testing.assert_allclose(t.cost, t.price_per_kwh * t.grid_power_kw * dt_h, atol=TOL)
    assert kpis["total_cost"] == pytest.approx(t.cost.sum(), abs=1e-12)
    assert kpis["energy_purchased_kwh"] == pytest.approx(t.grid_power_kw.sum() * dt_h, abs=1e-12)


def test_bounds(run):
    sc, _, t, _, _ = run
    bat, zone = sc.battery, sc.building.zones["room"]
    assert t.soc.between(bat.soc_min - 1e-6, bat.soc_max + 1e-6).all()
    assert t.battery_power_kw.between(-bat.discharge_max_kw - 1e-7, bat.charge_max_kw + 1e-7).all()
    assert t.flow_room_kg_s.between(zone.flow_min_kg_s - 1e-9, zone.flow_max_kg_s + 1e-9).all()


def test_powers_follow_from_flows_and_true_weather(run):
    sc, _, t, _, _ = run
    b, z = sc.building, sc.building.zones["room"]
    u = t.flow_room_kg_s
    fan = z.fan_rated_power_w * (u / z.fan_rated_flow_kg_s) ** 3 / 1000
    mixed = b.return_ratio * t.temp_room_c + (1 - b.return_ratio) * t.outdoor_temp_c
    chiller = b.cp_air_j_per_kg_k * u * (mixed - z.supply_air_temp_c) / b.cop / 1000
    np.testing.assert_allclose(t.fan_power_kw, fan, atol=1e-12)
    np.testing.assert_allclose(t.chiller_power_kw, chiller, atol=1e-12)
    pv = sc.pv.rated_kw * t.solar_w_m2 / 1000
    np.testing.assert_allclose(t.pv_kw, pv, atol=1e-12)


def test_plant_states_follow_from_controls_and_truth(run):
    sc, _, t, _, kpis = run
    model = thermal_model(sc)
    nodes = list(sc.building.nodes)
    x = t[[f"temp_{n}_c" for n in nodes]].to_numpy()
    final = np.array([kpis["final_state"][f"temp_{n}_c"] for n in nodes])
    x_next = np.vstack([x[1:], final])
    room = nodes.index("room")
    ts = sc.building.zones["room"].supply_air_temp_c
    v = t.flow_room_kg_s.to_numpy() * (ts - x[:, room])
    d = t[["outdoor_temp_c", "solar_w_m2", "internal_gain_w"]].to_numpy()
    predicted = x @ model.a.T + np.outer(v, model.b[:, 0]) + d @ model.e.T
    np.testing.assert_allclose(x_next, predicted, atol=1e-9)
    bat = sc.battery
    soc = t.soc.to_numpy()
    soc_next = np.append(soc[1:], kpis["final_state"]["soc"])
    dt_h = sc.time.dt_s / 3600
    expected = (1 - bat.decay_per_step) * soc + bat.efficiency * t.battery_power_kw * dt_h / (
        bat.capacity_kwh
    )
    np.testing.assert_allclose(soc_next, expected, atol=1e-12)


def test_truth_is_forecast_plus_seeded_error(run):
    sc, _, t, _, _ = run
    err = t.outdoor_temp_c - t.outdoor_temp_c_forecast
    sigma = sc.forecast_error.std["outdoor_temp_c"]
    assert err.abs().max() > 0  # there is an error ...
    assert err.abs().max() < 5 * sigma  # ... of the configured size
    np.testing.assert_allclose(t.load_kw, t.load_kw_forecast, atol=0)  # no load error set


def test_first_objective_equals_plan_cost(run):
    sc, _, _, plan, kpis = run
    dt_h = sc.time.dt_s / 3600
    energy = (plan.price_per_kwh * plan.grid_power_kw).sum() * dt_h
    slack = plan["comfort_violation_room_k"].sum()
    expected = energy + sc.controller.comfort_penalty_per_kh * dt_h * slack
    assert kpis["first_solve_objective"] == pytest.approx(expected, abs=1e-7)
    np.testing.assert_allclose(plan.cost[:-1].sum(), energy, atol=1e-12)


def test_plan_obeys_the_model(run):
    sc, _, _, plan, _ = run
    model = thermal_model(sc)
    nodes = list(sc.building.nodes)
    x = plan[[f"temp_{n}_c" for n in nodes]].to_numpy()
    room = nodes.index("room")
    ts = sc.building.zones["room"].supply_air_temp_c
    u = plan.flow_room_kg_s.to_numpy()[:-1]
    d = plan[
        ["outdoor_temp_c_forecast", "solar_w_m2_forecast", "internal_gain_w_forecast"]
    ].to_numpy()[:-1]
    v = u * (ts - x[:-1, room])
    predicted = x[:-1] @ model.a.T + np.outer(v, model.b[:, 0]) + d @ model.e.T
    np.testing.assert_allclose(x[1:], predicted, atol=1e-5)
    p = plan.iloc[:-1]
    assert (p.hvac_power_kw >= -1e-6).all()
    assert (p.hvac_power_kw <= sc.building.hvac_power_max_kw + 1e-6).all()
    assert (p.grid_power_kw >= -1e-7).all()
    # the plan keeps its (margin-narrowed) band where the band is reachable
    hi = p.temp_max_c.to_numpy()[1:]
    assert np.all(x[1:-1, room][~np.isnan(hi)] <= hi[~np.isnan(hi)] + 1e-5)


def test_solver_status_and_kpis(run):
    _, _, t, _, kpis = run
    assert (t.solver_status == "optimal").all()
    assert kpis["solver_failures"] == 0
    assert t.iterations.min() > 0
    assert (t.solve_time_s >= t.solver_time_s).all()
    assert kpis["thermal_discomfort_kh"] == pytest.approx(0.0, abs=1e-9)


def test_resolved_scenario_reproduces_the_run(run, tmp_path):
    from hvacsim.runner import run_scenario
    from hvacsim.scenario import load_scenario

    sc, out, trace, _, _ = run
    resolved = load_scenario(out / "scenario.resolved.yaml")
    assert resolved == sc
    # same seed, same data: the closed loop is deterministic (timing columns aside)
    again = run_scenario(resolved, tmp_path / "again", plots=False)
    t2 = read_trace(again.out_dir / "trace.csv")
    timing = ("solve_time_s", "solver_time_s", "ipopt_time_s")
    cols = [c for c in trace.columns if c not in timing]
    pd.testing.assert_frame_equal(trace[cols], t2[cols], check_exact=True)
    assert yaml.safe_load((out / "scenario.resolved.yaml").read_text())["name"] == "smoke"
