"""The excitation experiment's identification data of the EnergyPlus office.

scenarios/energyplus/identify/small-office-chicago-<season>-3w-excitation.yaml are the
smooth thermostat data scenarios with ``controller.kind: excitation`` instead, and
identified-<season>-excitation.yaml the buildings fitted to their runs (docs/identify.md,
"Identified on an excitation experiment"). Rerunning EnergyPlus and the fits is left to
the commands there; these tests check the files against the scenarios they copy, read
independently, and that the identified buildings are accepted as the controller's model.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from hvacsim.cli import app

FOLDER = Path(__file__).resolve().parents[2] / "scenarios" / "energyplus"
DATA = FOLDER / "identify"
SEASONS = {"july": "2026-07-01 00:00", "january": "2026-01-07 00:00"}


def _yaml(path: Path) -> dict:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def _validate(*args: str) -> str:
    result = CliRunner().invoke(app, ["validate", *args])
    assert result.exit_code == 0, result.output
    return result.output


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


@pytest.mark.parametrize("season", SEASONS)
def test_the_identified_buildings_are_accepted_as_the_controllers_model(season):
    path = DATA / f"identified-{season}-excitation.yaml"
    building = _yaml(path)["building"]
    base = _yaml(FOLDER / f"small-office-chicago-{season}.yaml")["building"]
    assert list(building["zones"]) == list(base["zones"])
    out = _validate(
        str(FOLDER / f"small-office-chicago-{season}-identified.yaml"),
        "--set",
        f"controller.model={{building: identify/identified-{season}-excitation.yaml}}",
    )
    assert "ok (672 steps of 15min" in out
    text = path.read_text(encoding="utf-8")
    start = pd.Timestamp(SEASONS[season], tz="America/Chicago")
    assert f"# training: {start.isoformat()} … " in text
    assert f"# validation: {(start + pd.Timedelta(days=14)).isoformat()} … " in text
    assert f"small-office-chicago-{season}-3w-excitation.yaml" in text.split("\n")[1]
    assert "# template: 3r2c\n" in text
