"""Warnings about data files whose values are legal but almost surely wrong.

An outdoor temperature series whose values all lie in [200, 340] is a kelvin series read
as °C (no place on Earth is 200 °C): hvacsim runs it, and says so in ``hvacsim validate``
and in run.log, naming the file and the column.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
from typer.testing import CliRunner

from hvacsim.checks import scenario_warnings
from hvacsim.cli import app
from hvacsim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
TZ = "America/Los_Angeles"


def weather_csv(path: Path, offset_k: float) -> Path:
    """15-minute weather for the smoke run, 14:00–22:00: 24 … 30 °C plus ``offset_k``."""
    times = pd.date_range("2026-07-15 14:00", periods=33, freq="15min", tz=TZ)
    rows = ["time,outdoor_temp_c,solar_w_m2"]
    rows += [f"{t.isoformat()},{24 + 6 * k / 32 + offset_k:.2f},100" for k, t in enumerate(times)]
    path.write_text("\n".join(rows) + "\n")
    return path


def scenario_with(tmp_path: Path, offset_k: float) -> Path:
    csv = weather_csv(tmp_path / "station.csv", offset_k)
    text = SMOKE.read_text().replace(
        "weather: {builtin: paper-summer-day}", f"weather: {{csv: {csv.name}}}"
    )
    path = tmp_path / "s.yaml"
    path.write_text(text)
    return path


def kelvin_warnings(warnings: list[str]) -> list[str]:
    return [w for w in warnings if "kelvin" in w]


def test_a_kelvin_weather_csv_is_warned_of(tmp_path):
    sc = load_scenario(scenario_with(tmp_path, 273.15))
    found = kelvin_warnings(scenario_warnings(sc))
    assert len(found) == 1, scenario_warnings(sc)
    text = found[0]
    assert "weather.csv" in text and str(tmp_path / "station.csv") in text
    assert "outdoor_temp_c" in text
    # the range of the file's values, and what they are in °C: 297.15 … 303.15 K
    assert "297.15" in text and "303.15" in text and "24" in text and "30" in text


def test_a_celsius_weather_csv_is_not_warned_of(tmp_path):
    sc = load_scenario(scenario_with(tmp_path, 0.0))
    assert kelvin_warnings(scenario_warnings(sc)) == []


def test_one_value_below_200_is_not_kelvin(tmp_path):
    path = scenario_with(tmp_path, 273.15)
    csv = tmp_path / "station.csv"
    lines = csv.read_text().splitlines()
    time, _, solar = lines[5].split(",")
    lines[5] = f"{time},-5.0,{solar}"  # a cold value among kelvin-looking ones: not a pattern
    csv.write_text("\n".join(lines) + "\n")
    assert kelvin_warnings(scenario_warnings(load_scenario(path))) == []


def test_validate_prints_the_kelvin_warning_and_still_accepts(tmp_path):
    path = scenario_with(tmp_path, 273.15)
    r = CliRunner().invoke(app, ["validate", str(path)])
    assert r.exit_code == 0, r.output
    assert "warning:" in r.output and "kelvin" in r.output and "station.csv" in r.output


def test_run_log_holds_the_kelvin_warning(tmp_path):
    path = scenario_with(tmp_path, 273.15)
    out = tmp_path / "run"
    r = CliRunner().invoke(
        app,
        ["run", str(path), "--out", str(out), "--no-plots", "-q"]
        + ["--set", "controller.kind=thermostat", "--set", "time.duration=30min"],
    )
    assert r.exit_code == 0, r.output
    log = (out / "run.log").read_text()
    assert "kelvin" in log and "station.csv" in log and "outdoor_temp_c" in log
