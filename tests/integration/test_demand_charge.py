"""The demand charge: the MPC's objective term checked by hand, the peak already reached,
billing windows, the closed loop's peak so far, resume, and the bill in kpis.json."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hvacsim.errors import ScenarioError
from hvacsim.kpis import bill_kpis
from hvacsim.runner import run_scenario
from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
CHARGE = 5.0  # USD/kW: large against the smoke run's ~0.04 USD of energy
# the tiny problem: the smoke building from 16:00 (the 17:00 price step is in the window)
# with an empty battery, so that the cheapest plan buys a peak before 17:00
TINY = ["time.start='2026-07-15 16:00'", "battery.soc_initial=0.25"]


def first_solve(overrides=(), data_change=None):
    loop = ClosedLoop(load_scenario(SMOKE, [*TINY, *overrides]))
    data = loop.forecast()
    if data_change is not None:
        data = replace(data, **data_change)
    decision = loop.controller.step(data)
    assert decision.status == "optimal", decision.status
    return loop, data, decision.plan


def by_hand(loop, data, plan, charge):
    """The objective recomputed from the plan: energy + comfort + charge·(peak − peak0)."""
    st = loop.structure
    energy = float(np.sum(data.price_per_kwh * plan.grid_power_kw) * st.dt_h)
    comfort = st.comfort_penalty_per_kh * st.dt_h * float(plan.slack_k[1:].sum())
    billed = np.ones(len(plan.grid_power_kw)) if data.demand_billed is None else data.demand_billed
    peak = max(data.peak_so_far_kw, float(np.max(billed * plan.grid_power_kw)))
    return energy + comfort + charge * (peak - data.peak_so_far_kw), peak


@pytest.fixture(scope="module")
def plans():
    free = first_solve()
    charged = first_solve([f"tariff.demand_charge_per_kw={CHARGE}"])
    return free, charged


def test_no_charge_keeps_the_old_objective(plans):
    (loop, data, plan), _ = plans
    total, _ = by_hand(loop, data, plan, 0.0)
    assert plan.objective == pytest.approx(total, rel=1e-7, abs=1e-9)


def test_a_large_charge_lowers_the_planned_peak_and_is_in_the_objective(plans):
    (_, _, free), (loop, data, plan) = plans
    assert data.peak_so_far_kw == 0.0 and (data.demand_billed == 1).all()
    assert plan.grid_power_kw.max() < free.grid_power_kw.max() - 0.3
    total, peak = by_hand(loop, data, plan, CHARGE)
    assert plan.objective == pytest.approx(total, rel=1e-6)
    assert peak > 0  # the term is really there: without it the objective would be lower
    assert plan.objective > total - CHARGE * peak + 1e-3
    # a flat-topped plan: several steps sit at the peak (what a minimax term produces)
    assert np.sum(plan.grid_power_kw > peak - 1e-4) >= 2


def test_a_peak_already_metered_is_not_paid_again(plans):
    (_, _, free), _ = plans
    loop, data, plan = first_solve(
        [f"tariff.demand_charge_per_kw={CHARGE}"], {"peak_so_far_kw": 50.0}
    )
    # peak already far above anything the window can reach: the demand term is zero and
    # the plan is the no-charge one
    total, peak = by_hand(loop, data, plan, CHARGE)
    assert peak == 50.0
    assert plan.objective == pytest.approx(free.objective, rel=1e-6, abs=1e-8)
    np.testing.assert_allclose(plan.grid_power_kw, free.grid_power_kw, atol=2e-4)


def test_between_the_two_the_plan_pays_only_for_the_excess(plans):
    (_, _, free), (_, _, charged) = plans
    mid = 0.5 * (free.grid_power_kw.max() + charged.grid_power_kw.max())
    loop, data, plan = first_solve(
        [f"tariff.demand_charge_per_kw={CHARGE}"], {"peak_so_far_kw": mid}
    )
    total, peak = by_hand(loop, data, plan, CHARGE)
    assert plan.objective == pytest.approx(total, rel=1e-6)
    # up to the metered peak the controller is free: it uses it
    assert plan.grid_power_kw.max() == pytest.approx(mid, abs=1e-3)
    assert charged.objective > plan.objective > free.objective


def test_unbilled_steps_are_not_charged(plans):
    (_, _, free), _ = plans
    w = len(free.grid_power_kw)
    billed = np.zeros(w)
    billed[: w // 2] = 1.0
    loop, data, plan = first_solve(
        [f"tariff.demand_charge_per_kw={CHARGE}"], {"demand_billed": billed}
    )
    total, _ = by_hand(loop, data, plan, CHARGE)
    assert plan.objective == pytest.approx(total, rel=1e-6)
    # the billed half is held low, the other half is not
    assert plan.grid_power_kw[w // 2 :].max() > plan.grid_power_kw[: w // 2].max() + 0.1


# --------------------------------------------------------------------------- closed loop
@pytest.fixture(scope="module")
def charged_run(tmp_path_factory):
    sc = load_scenario(SMOKE, [f"tariff.demand_charge_per_kw={CHARGE}"])
    out = tmp_path_factory.mktemp("dc") / "run"
    return sc, run_scenario(sc, out, plots=False)


def test_kpis_bill_the_peak(charged_run, smoke_run):
    _, res = charged_run
    k = json.loads((res.out_dir / "kpis.json").read_text())
    trace = pd.read_csv(res.out_dir / "trace.csv")
    peak = trace["grid_power_kw"].max()
    assert k["demand_cost"] == pytest.approx(CHARGE * peak, rel=1e-12)
    assert k["energy_cost"] == pytest.approx(trace["cost"].sum(), rel=1e-12)
    assert k["total_cost"] == k["energy_cost"]  # total_cost stays the energy cost
    assert k["total_bill"] == pytest.approx(k["energy_cost"] + k["demand_cost"], rel=1e-12)
    assert k["billing_periods"] == [
        {"period": "run", "peak_demand_kw": peak, "demand_cost": CHARGE * peak}
    ]
    free = smoke_run[1].kpis
    assert free["demand_cost"] == 0.0 and free["total_bill"] == free["total_cost"]
    assert "billing_periods" not in free
    assert peak < free["peak_grid_power_kw"] - 0.3  # the closed loop's peak drops too
    assert k["total_bill"] < free["total_cost"] + CHARGE * free["peak_grid_power_kw"]


def test_peak_so_far_follows_the_metered_power_and_survives_resume():
    sc = load_scenario(SMOKE, [f"tariff.demand_charge_per_kw={CHARGE}"])
    loop = ClosedLoop(sc)
    grid = []
    for _ in range(5):
        data = loop.forecast()
        assert data.peak_so_far_kw == max(grid, default=0.0)
        grid.append(loop.advance().meter.grid_power_kw)
    saved = loop.checkpoint()
    other = ClosedLoop(sc)
    other.restore(saved)
    a, b = loop.forecast(), other.forecast()
    assert b.peak_so_far_kw == a.peak_so_far_kw == max(grid)
    np.testing.assert_array_equal(a.demand_billed, b.demand_billed)
    # the receding window reaches past the run's end: those steps are not billed in it
    assert a.demand_billed.tolist() == [1.0] * 7 + [0.0] * 5


def test_monthly_billing_resets_the_peak():
    sc = load_scenario(
        SMOKE,
        [
            f"tariff.demand_charge_per_kw={CHARGE}",
            "tariff.billing_period=month",
            "time.start='2026-07-31 23:00'",
            "time.duration=2h",
            "controller.horizon=2h",
        ],
    )
    loop = ClosedLoop(sc)
    data = loop.forecast()
    assert data.demand_billed.tolist() == [1.0] * 4 + [0.0] * 4  # August is another bill
    for _ in range(4):
        loop.advance()
    data = loop.forecast()  # 2026-08-01 00:00
    assert data.peak_so_far_kw == 0.0
    assert data.demand_billed.tolist() == [1.0] * 4 + [0.0] * 4  # then the run ends


def test_bill_kpis_by_hand_over_two_months():
    trace = pd.DataFrame(
        {
            "time": [
                "2026-01-31T22:00:00-08:00",
                "2026-01-31T23:00:00-08:00",
                "2026-02-01T00:00:00-08:00",
                "2026-02-01T01:00:00-08:00",
            ],
            "grid_power_kw": [3.0, 5.0, 2.0, 4.0],
            "cost": [0.3, 0.5, 0.2, 0.4],
        }
    )
    k = bill_kpis(trace, 2.0, "month", "America/Los_Angeles", 0.25, 1.0)
    assert k["billing_periods"] == [
        {"period": "2026-01", "peak_demand_kw": 5.0, "demand_cost": 10.0},
        {"period": "2026-02", "peak_demand_kw": 4.0, "demand_cost": 8.0},
    ]
    assert k["demand_cost"] == 18.0 and k["energy_cost"] == pytest.approx(1.4)
    assert k["total_bill"] == pytest.approx(19.4)
    # one bill for the run: the highest of the four
    assert bill_kpis(trace, 2.0, "run", "UTC", 0.25, 1.0)["demand_cost"] == 10.0
    # in UTC the first two hours are already February: other bills
    utc = bill_kpis(trace, 2.0, "month", "UTC", 0.25, 1.0)["billing_periods"]
    assert [p["period"] for p in utc] == ["2026-02"]


@pytest.mark.parametrize(
    "override, key, fragment",
    [
        ("tariff.demand_interval=1h", "tariff.demand_interval", "must divide time.step"),
        ("tariff.demand_charge_per_kw=-1", "tariff.demand_charge_per_kw", "greater than or equal"),
        ("tariff.billing_period=year", "tariff.billing_period", "'run' or 'month'"),
    ],
)
def test_demand_keys_are_validated(override, key, fragment):
    with pytest.raises(ScenarioError) as info:
        load_scenario(SMOKE, ["tariff.demand_charge_per_kw=1", override])
    assert info.value.key == key and fragment in str(info.value)


def test_hourly_steps_with_a_15_minute_demand_interval_are_accepted():
    sc = load_scenario(
        SMOKE, ["tariff.demand_charge_per_kw=1", "time.step=1h", "controller.horizon=3h"]
    )
    assert sc.tariff.demand_interval == "15min"


def five_minute_trace() -> pd.DataFrame:
    times = pd.date_range("2026-07-15 16:50", periods=6, freq="5min", tz="America/Los_Angeles")
    grid = np.array([1.0, 2.0, 6.0, 0.0, 3.0, 4.0])  # [kW]
    price = np.array([0.1, 0.1, 0.2, 0.2, 0.2, 0.2])  # [USD/kWh], 17:00 is peak price
    return pd.DataFrame(
        {"time": [t.isoformat() for t in times], "grid_power_kw": grid, "cost": price * grid / 12}
    )


def test_bill_kpis_of_five_minute_steps_without_a_charge_is_the_energy_bill():
    # (0.1·1 + 0.1·2 + 0.2·6 + 0 + 0.2·3 + 0.2·4) kW·USD/kWh · 1/12 h = 2.9/12 USD
    k = bill_kpis(five_minute_trace(), 0.0, "run", "America/Los_Angeles", 0.25, 5 / 60)
    assert k["energy_cost"] == pytest.approx(2.9 / 12, rel=1e-12)
    assert k["demand_cost"] == 0.0 and k["total_bill"] == pytest.approx(2.9 / 12, rel=1e-12)
    assert k["billing_periods"] == []


@pytest.mark.parametrize(
    "dt_h, interval_h",
    [(5 / 60, 0.25), (10 / 60, 0.25), (1.0, 0.75)],  # shorter, shorter, no whole number
)
def test_bill_kpis_refuses_a_charge_on_steps_that_hold_no_whole_demand_interval(dt_h, interval_h):
    with pytest.raises(ValueError, match="whole number of demand intervals"):
        bill_kpis(five_minute_trace(), 2.0, "run", "UTC", interval_h, dt_h)
