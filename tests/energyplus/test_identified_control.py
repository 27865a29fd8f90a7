"""The EnergyPlus office controlled with its identified RC model.

scenarios/energyplus/small-office-chicago-<season>-identified.yaml run NL-EMPC predicting
with identify/identified-<season>.yaml on the validation week of the identification data;
scenarios/energyplus/README.md, "Controlled with the identified model", has the weeks'
figures. These tests check the scenarios against the files they are made of, read
independently, and two closed-loop steps on the EnergyPlus plant.
"""

from __future__ import annotations

import re
from datetime import timedelta
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from hvacsim.cli import app
from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop

FOLDER = Path(__file__).resolve().parents[2] / "scenarios" / "energyplus"
SEASONS = ("july", "january")
# what the control scenario takes from the season's scenario as it is
SAME = ("building", "weather", "tariff", "loads", "pv", "battery", "forecast_error", "plant")


def _yaml(path: Path) -> dict:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def _scenario_path(season: str) -> Path:
    return FOLDER / f"small-office-chicago-{season}-identified.yaml"


@pytest.mark.parametrize("season", SEASONS)
def test_the_week_is_the_identification_datas_validation_week(season):
    raw = _yaml(_scenario_path(season))
    base = _yaml(FOLDER / f"small-office-chicago-{season}.yaml")
    fit = (FOLDER / "identify" / f"identified-{season}.yaml").read_text(encoding="utf-8")
    # the run whose trace.csv the model was fitted to, as the identified file names it
    named = re.search(r"^# data: trace\.csv of `hvacsim run scenarios/energyplus/(\S+)`", fit, re.M)
    assert named is not None
    data = _yaml(FOLDER / named.group(1))
    for key in SAME:
        assert raw[key] == base[key], key
    # the office's own comfort bands and schedule; the gains of the three-week data
    occupancy = {k: v for k, v in raw["occupancy"].items() if k != "internal_gain_csv"}
    assert occupancy == {k: v for k, v in base["occupancy"].items() if k != "internal_gain_csv"}
    gains = FOLDER / raw["occupancy"]["internal_gain_csv"]
    assert gains == FOLDER / "identify" / data["occupancy"]["internal_gain_csv"]
    # days 15-21 of the three weeks: the 14 days before it were the training
    start = pd.Timestamp(raw["time"]["start"])
    assert start == pd.Timestamp(data["time"]["start"]) + timedelta(days=14)
    assert (raw["time"]["duration"], data["time"]["duration"]) == ("7d", "21d")
    tz = "-05:00" if season == "july" else "-06:00"
    assert f"# training: {pd.Timestamp(data['time']['start']).isoformat()}{tz}" in fit
    assert f"# validation: {start.isoformat()}{tz}" in fit
    # the gains cover the week and the MPC's last window (12 h)
    times = pd.to_datetime(pd.read_csv(gains)["time"], utc=True)
    first = start.tz_localize("America/Chicago")
    assert times.min() <= first
    assert times.max() >= first + timedelta(days=7, hours=12) - timedelta(minutes=15)
    # the controller is the season's, predicting with the identified building
    controller = dict(raw["controller"])
    assert controller.pop("model") == {"building": f"identify/identified-{season}.yaml"}
    assert controller == base["controller"]


@pytest.mark.parametrize("season", SEASONS)
def test_the_scenarios_validate(season):
    result = CliRunner().invoke(app, ["validate", str(_scenario_path(season))])
    assert result.exit_code == 0, result.output
    assert "ok (672 steps of 15min" in result.output


def test_two_steps_predict_with_the_identified_network():
    season = "july"
    scenario = load_scenario(_scenario_path(season), ["time.duration=30min"])
    identified = _yaml(FOLDER / "identify" / f"identified-{season}.yaml")["building"]
    loop = ClosedLoop(scenario)
    records = []
    try:
        loop.run(records.append)
    finally:
        loop.plant.close()
    assert len(records) == 2
    flow_max = np.array([z.flow_max_kg_s for z in scenario.building.zones.values()])
    for rec in records:
        plan = rec.decision.plan
        assert rec.decision.status == "optimal" and plan is not None
        # the plan's states are the identified network's nodes (10), not the plant's (14)
        assert plan.temps_c.shape[1] == len(identified["nodes"]) != len(scenario.building.nodes)
        assert np.all(plan.flow_kg_s >= -1e-9) and np.all(plan.flow_kg_s <= flow_max + 1e-9)
