"""The thermostat is a baseline under a demand charge too: it runs, says it does not see
the charge, and kpis.json bills the charge on the peak it metered."""

from __future__ import annotations

import json

import pandas as pd
from typer.testing import CliRunner

from hvacsim.cli import app

CHARGE_PER_KW = 15.0


def test_the_thermostat_runs_and_is_billed_the_demand_charge(scenarios_dir, tmp_path):
    out = tmp_path / "run"
    r = CliRunner().invoke(
        app,
        ["run", str(scenarios_dir / "smoke.yaml"), "--out", str(out), "--no-plots", "-q"]
        + ["--set", "controller.kind=thermostat"]
        + ["--set", f"tariff.demand_charge_per_kw={CHARGE_PER_KW}"],
    )
    assert r.exit_code == 0, r.output
    log = (out / "run.log").read_text()
    assert "the thermostat controller does not see the demand charge" in log
    trace = pd.read_csv(out / "trace.csv")
    kpis = json.loads((out / "kpis.json").read_text())
    # by hand from the trace: 15-minute steps are the demand intervals, one billing period
    peak_kw = float(trace["grid_power_kw"].max())
    assert peak_kw > 0
    assert kpis["demand_cost"] == CHARGE_PER_KW * peak_kw
    energy = float((trace["grid_power_kw"] * trace["price_per_kwh"] * 0.25).sum())
    assert abs(kpis["energy_cost"] - energy) < 1e-9
    assert abs(kpis["total_bill"] - (energy + CHARGE_PER_KW * peak_kw)) < 1e-9
