"""The simulated period: dates YAML cannot construct, the years a run may span, UTC
offsets of seconds (local mean time) and the longest prediction window."""

from __future__ import annotations

import datetime as dt
from pathlib import Path

import pandas as pd
import pytest

from hvacsim.errors import ScenarioError
from hvacsim.scenario import MAX_WINDOW_STEPS, load_scenario, yaml_load

SMOKE = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.yaml"


def _load(*overrides: str):
    return load_scenario(SMOKE, list(overrides))


def _refused(*overrides: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as exc:
        _load(*overrides)
    return exc.value


# ------------------------------------------------------------------ YAML timestamps
def test_an_unquoted_date_that_is_none_is_read_as_text():
    assert yaml_load("start: 2026-13-01") == {"start": "2026-13-01"}
    assert yaml_load("start: 2026-02-30") == {"start": "2026-02-30"}
    assert yaml_load("start: 2026-07-15") == {"start": dt.date(2026, 7, 15)}


@pytest.mark.parametrize(
    ("value", "reason"),
    [("2026-13-01", "month must be in 1..12"), ("2026-02-30", "day is out of range for month")],
)
def test_an_unquoted_invalid_start_names_the_key_and_why(tmp_path, value, reason):
    text = SMOKE.read_text().replace('start: "2026-07-15 15:00"', f"start: {value}", 1)
    path = tmp_path / "s.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert exc.value.key == "time.start"
    assert exc.value.line == 6
    assert f"found '{value}' ({reason})" in exc.value.message


# ------------------------------------------------------------------------- years
def test_a_start_before_1900_is_refused_for_its_year():
    err = _refused('time.start="1800-01-01 00:00"', "time.timezone=UTC")
    assert err.key == "time.start"
    assert "lies before the years 1900 to 2999" in err.message


@pytest.mark.parametrize("start", ["9999-12-31 00:00", "9999-12-31 23:45"])
def test_a_start_in_9999_is_refused_for_its_year_not_as_a_dst_change(start):
    err = _refused(f'time.start="{start}"')
    assert err.key == "time.start"
    assert "lies after the years 1900 to 2999" in err.message
    assert "daylight" not in err.message


def test_the_run_and_its_window_must_end_a_day_before_the_last_year_ends():
    # 3 h run and 3 h window: from 18:00 they end at midnight, the bound itself
    sc = _load('time.start="2999-12-30 18:00"')
    assert sc.time.start == "2999-12-30 18:00"
    err = _refused('time.start="2999-12-30 18:15"')
    assert err.key == "controller.horizon"
    assert "ends on 2999-12-31 00:15; expected it to end by 2999-12-31 00:00" in err.message
    err = _refused('time.start="2999-12-29 18:00"', "time.duration=2d")
    assert err.key == "time.duration"


@pytest.mark.parametrize(
    ("start", "zone", "offset"),
    [
        # tzdb: Los Angeles kept local mean time until 1883-11-18 12:07:02 local time
        ("1899-06-01 00:00", "UTC", None),
        # Amsterdam Mean Time, UTC+00:19:32, until 1937-07-01 (summer time +01:19:32)
        ("1930-01-15 12:00", "Europe/Amsterdam", "UTC+00:19:32"),
        ("1930-07-15 12:00", "Europe/Amsterdam", "UTC+01:19:32"),
        # Liberia's UTC-00:44:30, until 1972-01-07
        ("1960-01-01 00:00", "Africa/Monrovia", "UTC-00:44:30"),
    ],
)
def test_utc_offsets_of_seconds_are_refused_naming_them(start, zone, offset):
    err = _refused(f'time.start="{start}"', f"time.timezone={zone}")
    assert err.key == "time.start"
    if offset is None:  # 1899: the year already
        assert "lies before the years" in err.message
    else:
        assert f"{zone} is {offset} at {start}" in err.message


def test_a_window_that_reaches_into_offsets_of_seconds_is_refused():
    """Amsterdam's clock went from +01:19:32 to +01:20 at 1937-07-01 00:00 local time:
    a run that starts after the change is accepted, one whose window ends before it is
    refused at its start."""
    _load('time.start="1937-07-01 12:00"', "time.timezone=Europe/Amsterdam")
    err = _refused('time.start="1937-06-30 18:00"', "time.timezone=Europe/Amsterdam")
    assert "UTC+01:19:32 at 1937-06-30 18:00" in err.message


@pytest.mark.parametrize(
    ("start", "zone", "first"),
    [
        ("1900-01-01 00:00", "America/Los_Angeles", "1900-01-01T00:00:00-08:00"),
        ("2999-12-30 18:00", "America/Los_Angeles", "2999-12-30T18:00:00-08:00"),
        ("1972-05-01 00:00", "Africa/Monrovia", "1972-05-01T00:00:00+00:00"),
    ],
)
def test_runs_at_the_bounds_write_a_trace_that_reads_back(tmp_path, start, zone, first):
    from hvacsim.io.results import read_trace
    from hvacsim.runner import run_scenario

    sc = _load(f'time.start="{start}"', f"time.timezone={zone}", "controller.kind=thermostat")
    res = run_scenario(sc, tmp_path / "run", plots=True)
    raw = pd.read_csv(res.out_dir / "trace.csv", dtype=str)
    assert raw["time"].iloc[0] == first
    trace = read_trace(res.out_dir / "trace.csv")
    step = pd.Timedelta("15min")
    assert (trace["time"].diff().dropna() == step).all()
    assert len(trace) == 12 and res.kpis["steps"] == 12


# ------------------------------------------------------------------------ window
def test_the_longest_window_is_2880_steps():
    assert MAX_WINDOW_STEPS == 30 * 96  # 30 days of 15-minute steps
    sc = _load("controller.horizon=30d", "controller.kind=thermostat")
    assert sc.horizon_steps == 2880
    err = _refused("controller.horizon=43215min")  # one step more
    assert err.key == "controller.horizon"
    assert "(43215min) is 2881 steps of 15min; expected at most 2880 steps" in err.message


def test_a_ten_year_window_is_refused_at_once():
    err = _refused("controller.horizon=3650d")
    assert err.key == "controller.horizon"
    assert f"is {3650 * 96} steps of 15min" in err.message


def test_a_shrinking_window_bounds_the_run_instead():
    sc = _load("controller.horizon_mode=shrinking", "time.duration=30d")
    assert sc.time.n_steps == 2880
    err = _refused("controller.horizon_mode=shrinking", "time.duration=43215min")
    assert err.key == "time.duration"
    assert "the whole run, 2881 steps of 15min" in err.message
