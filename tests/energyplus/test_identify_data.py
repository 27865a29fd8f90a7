"""The identification data of the EnergyPlus office and the buildings identified on them.

scenarios/energyplus/identify/ holds the three-week thermostat scenarios of the
identification (two weeks of training, one of validation, July and January), their internal
gains, the excitation experiment's scenarios (the smooth thermostat data scenarios with
``controller.kind: excitation`` instead), and the buildings fitted to the runs of both:
identified-<season>.yaml and identified-<season>-excitation.yaml (docs/identify.md, "On
EnergyPlus data" and "Identified on an excitation experiment"). Rerunning EnergyPlus for
three weeks and the fits is left to the commands of docs/identify.md; these tests check the
files against the scenarios they copy, read independently, and that the identified
buildings are accepted as the controller's model.
"""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from hvacsim.cli import app

FOLDER = Path(__file__).resolve().parents[2] / "scenarios" / "energyplus"
DATA = FOLDER / "identify"
SEASONS = {"july": "2026-07-01 00:00", "january": "2026-01-07 00:00"}
# the targets: validation RMSE below 1.0 K free-run and 0.7 K 24 h ahead in every zone
TARGET_K = {"free_run": 1.0, "ahead_24h": 0.7}
# the identified buildings, by the data they were fitted to: the file's suffix, the data
# scenario's suffix, the scenario it is validated in (by season), its template (by
# season) and whether the fit recorded in it meets the targets in every zone (January's
# fit to the experiment misses the 24-h target in four zones, docs/identify.md)
FITS = {
    "thermostat": {
        "suffix": "",
        "data": "3w-smooth",
        "scenario": "small-office-chicago-{season}.yaml",
        "template": {"july": "3r2c", "january": "2r2c"},
        "meets_targets": True,
    },
    "excitation": {
        "suffix": "-excitation",
        "data": "3w-excitation",
        "scenario": "small-office-chicago-{season}-identified.yaml",
        "template": {"july": "3r2c", "january": "3r2c"},
        "meets_targets": False,
    },
}


def _yaml(path: Path) -> dict:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def _validate(*args: str) -> str:
    result = CliRunner().invoke(app, ["validate", *args])
    assert result.exit_code == 0, result.output
    return result.output


@pytest.mark.parametrize("season", SEASONS)
def test_the_data_scenarios_are_the_seasons_scenario_for_three_weeks(season):
    base = _yaml(FOLDER / f"small-office-chicago-{season}.yaml")
    data = _yaml(DATA / f"small-office-chicago-{season}-3w.yaml")
    smooth = _yaml(DATA / f"small-office-chicago-{season}-3w-smooth.yaml")
    assert data["time"] == {**base["time"], "duration": "21d"}
    assert base["time"]["start"] == SEASONS[season]
    for key in ("building", "weather", "tariff", "loads", "pv", "battery", "plant"):
        assert data[key] == base[key], key
    assert data["controller"]["kind"] == "thermostat"
    # the smooth data differ from the default-gain data in the thermostat's gains only
    thermostat = smooth["controller"].pop("thermostat")
    assert thermostat["proportional_gain_kg_s_per_k"] == 0.05  # the default 0.2 / 4
    if season == "january":
        assert thermostat["heating_gain_per_k"] == 0.0625  # the default 0.25 / 4
    else:
        assert "heating_gain_per_k" not in thermostat  # no heat pump in July
    for key in set(data) | set(smooth):
        if key not in ("name", "description"):
            assert smooth[key] == data[key], key
    for path in (
        f"small-office-chicago-{season}-3w.yaml",
        f"small-office-chicago-{season}-3w-smooth.yaml",
    ):
        assert "ok (2016 steps of 15min, window 96 steps" in _validate(str(DATA / path))


@pytest.mark.parametrize("season", SEASONS)
def test_the_gains_cover_three_weeks_and_a_day_and_agree_with_the_weeks(season):
    data = _yaml(DATA / f"small-office-chicago-{season}-3w.yaml")
    gains = pd.read_csv(DATA / data["occupancy"]["internal_gain_csv"])
    times = pd.to_datetime(gains["time"], utc=True)
    start = pd.Timestamp(SEASONS[season], tz="America/Chicago").tz_convert("UTC")
    expected = pd.date_range(start, periods=22 * 96, freq="15min")
    assert list(times) == list(expected)
    # the one-week CSV, written by an earlier run of EnergyPlus over the first week and its
    # window: people's sensible heat depends a little on the rooms, so within 1 W
    week = (
        FOLDER
        / _yaml(FOLDER / f"small-office-chicago-{season}.yaml")["occupancy"]["internal_gain_csv"]
    )
    one = pd.read_csv(week).merge(gains, on="time", suffixes=("_week", "_3w"))
    assert len(one) == 7 * 96 + 48
    assert (one["internal_gain_w_week"] - one["internal_gain_w_3w"]).abs().max() < 1.0


def _recorded_validation(text: str) -> dict[tuple[str, str], float]:
    pattern = r"^#   zone (\w+), validate (free_run|ahead_24h): RMSE ([0-9.]+) K"
    return {(z, k): float(v) for z, k, v in re.findall(pattern, text, flags=re.M)}


@pytest.mark.parametrize("season", SEASONS)
def test_the_experiment_is_the_smooth_data_scenario_with_another_controller(season):
    smooth = _yaml(DATA / f"small-office-chicago-{season}-3w-smooth.yaml")
    path = DATA / f"small-office-chicago-{season}-3w-excitation.yaml"
    exc = _yaml(path)
    assert exc["controller"].pop("kind") == "excitation"
    assert exc["controller"].pop("excitation") == {
        "seed": 1,
        "hold_min": "1h",
        "hold_max": "4h",
        "guard_c": [18.0, 28.0],
    }
    assert smooth["controller"].pop("kind") == "thermostat"
    smooth["controller"].pop("thermostat")
    assert exc["controller"] == smooth["controller"]
    for key in set(exc) | set(smooth):
        if key not in ("name", "description", "controller"):
            assert exc[key] == smooth[key], key
    assert "ok (2016 steps of 15min" in _validate(str(path))


@pytest.mark.parametrize("fit", FITS)
@pytest.mark.parametrize("season", SEASONS)
def test_the_identified_buildings_are_accepted_as_the_controllers_model(season, fit):
    spec = FITS[fit]
    name = f"identified-{season}{spec['suffix']}.yaml"
    path = DATA / name
    building = _yaml(path)["building"]
    base = _yaml(FOLDER / f"small-office-chicago-{season}.yaml")["building"]
    assert list(building["zones"]) == list(base["zones"])
    out = _validate(
        str(FOLDER / spec["scenario"].format(season=season)),
        "--set",
        f"controller.model={{building: identify/{name}}}",
    )
    assert "ok (672 steps of 15min" in out
    # fitted on the data scenario's weeks: training the first 14 days, validation the last 7
    text = path.read_text(encoding="utf-8")
    start = pd.Timestamp(SEASONS[season], tz="America/Chicago")
    assert f"# training: {start.isoformat()} … " in text
    assert f"# validation: {(start + pd.Timedelta(days=14)).isoformat()} … " in text
    assert f"small-office-chicago-{season}-{spec['data']}.yaml" in text.split("\n")[1]
    assert f"# template: {spec['template'][season]}\n" in text
    if spec["meets_targets"]:
        # the fit recorded in the file meets the targets in every zone
        recorded = _recorded_validation(text)
        assert {z for z, _ in recorded} == set(base["zones"])
        for (zone, kind), rmse_k in recorded.items():
            assert rmse_k < TARGET_K[kind], (zone, kind, rmse_k)
