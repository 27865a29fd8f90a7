"""Steps shorter than the 15-minute demand interval.

Without a demand charge they simply run: the bill is the energy bill, recomputed here by
hand from the trace's prices and grid powers. With a demand charge the scenario is
refused before anything runs (the MPC models the demand of a step that holds whole
demand intervals only), naming tariff.demand_interval.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from hvacsim.cli import app
from hvacsim.runner import run_scenario
from hvacsim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"


def energy_bill_by_hand(trace: pd.DataFrame, step_min: int) -> float:
    """Σ price · grid power · τ over the trace [currency]."""
    return float(np.sum(trace["price_per_kwh"] * trace["grid_power_kw"]) * step_min / 60)


def check_bill(out: Path, step_min: int, steps: int) -> None:
    k = json.loads((out / "kpis.json").read_text())
    trace = pd.read_csv(out / "trace.csv")
    assert len(trace) == steps == k["steps"]
    # 10-minute steps from 15:00: the times step by 10 minutes
    t = pd.to_datetime(trace["time"], format="ISO8601", utc=True)
    assert (t.diff().dropna() == pd.Timedelta(minutes=step_min)).all()
    bill = energy_bill_by_hand(trace, step_min)
    assert bill > 0
    assert k["energy_cost"] == pytest.approx(bill, rel=1e-12)
    assert k["total_cost"] == pytest.approx(bill, rel=1e-12)
    assert k["demand_cost"] == 0.0 and k["total_bill"] == pytest.approx(bill, rel=1e-12)
    assert "billing_periods" not in k


@pytest.mark.parametrize("step_min", [10, 5])
def test_short_steps_without_a_demand_charge_run_and_bill_the_energy(step_min, tmp_path):
    out = tmp_path / "run"
    args = ["run", str(SMOKE), "--out", str(out), "--no-plots", "-q"]
    args += ["--set", f"time.step={step_min}min", "--set", "time.duration=1h"]
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0, r.output
    check_bill(out, step_min, 60 // step_min)


def test_an_interrupted_run_of_short_steps_resumes_to_its_bill(tmp_path):
    sc = load_scenario(SMOKE, ["time.step=10min", "time.duration=1h"])
    out = tmp_path / "run"

    def interrupt(row: dict) -> None:
        if row["step"] == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_scenario(sc, out, plots=False, on_step=interrupt)
    assert not (out / "kpis.json").exists()
    r = CliRunner().invoke(app, ["run", "--resume", str(out), "--no-plots", "-q"])
    assert r.exit_code == 0, r.output
    check_bill(out, 10, 6)


@pytest.mark.parametrize(
    "overrides",
    [
        ["time.step=5min"],
        ["time.step=10min"],
        ["time.step=1h", "tariff.demand_interval=45min", "controller.horizon=3h"],
    ],
)
def test_a_demand_charge_refuses_steps_that_hold_no_whole_interval(overrides, tmp_path):
    args = ["validate", str(SMOKE), "--set", "tariff.demand_charge_per_kw=1"]
    for o in overrides:
        args += ["--set", o]
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 2, r.output
    assert "Traceback" not in r.output
    assert "key 'tariff.demand_interval'" in r.output and "must divide time.step" in r.output
