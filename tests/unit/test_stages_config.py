"""controller.stages, the multi-rate window of the NL-EMPC: its schema and its checks.

The expected step counts are worked out by hand from the durations (60 min / 15 min = 4);
the scenarios are the shipped ones, changed in memory or by ``--set`` overrides.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hvacsim.errors import ScenarioError
from hvacsim.scenario import (
    Scenario,
    StagesConfig,
    dump_scenario,
    load_scenario,
    validate_data,
    yaml_load,
)

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
PAPER = SCENARIOS / "paper-occupancy-2.yaml"  # 15-minute steps, 24-hour window, 24 hours
SMOKE = SCENARIOS / "smoke.yaml"  # 15-minute steps, 3-hour window, 3 hours


def with_stages(path: Path, fine: str, coarse: str, *more: str) -> Scenario:
    """The scenario at ``path`` with controller.stages {fine, coarse} and ``more`` overrides."""
    return load_scenario(path, [f"controller.stages={{fine: {fine}, coarse: {coarse}}}", *more])


def refusal(path: Path, fine: str, coarse: str, *more: str) -> ScenarioError:
    """The error of :func:`with_stages`, which must refuse the scenario."""
    with pytest.raises(ScenarioError) as info:
        with_stages(path, fine, coarse, *more)
    return info.value


# ------------------------------------------------------------------ stage_steps
@pytest.mark.parametrize(
    ("fine", "coarse", "steps"),
    [
        ("2h", "1h", (8, 4)),  # 120/15, 60/15
        ("1h30min", "2h", (6, 8)),
        ("23h45min", "30min", (95, 2)),  # the longest fine part, the shortest coarse stage
        ("2h", "24h", (8, 96)),  # a stage longer than the rest of the window: one, shorter
    ],
)
def test_stage_steps_of_15_minute_steps(fine, coarse, steps):
    s = with_stages(PAPER, fine, coarse)
    assert s.time.step == "15min"
    assert s.controller.stages == StagesConfig(fine=fine, coarse=coarse)
    assert s.stage_steps == steps


def test_stage_steps_follow_the_step():
    # 30-minute steps, a 6-hour window: fine 1h = 2 steps, coarse 2h = 4 steps
    s = with_stages(PAPER, "1h", "2h", "time.step=30min", "controller.horizon=6h", "pv=null")
    assert s.stage_steps == (2, 4)
    assert s.horizon_steps == 12


def test_without_stages_stage_steps_is_none():
    for path in (PAPER, SMOKE):
        s = load_scenario(path)
        assert s.controller.stages is None
        assert s.stage_steps is None


def test_stages_given_in_the_file_and_written_back():
    data = yaml_load(SMOKE.read_text(encoding="utf-8"))
    data["controller"]["stages"] = {"fine": "1h", "coarse": "30min"}
    s = validate_data(data, file=SMOKE.name)
    assert s.stage_steps == (4, 2)
    # scenario.resolved.yaml keeps the key: validating it again gives the same window
    again = validate_data(yaml_load(dump_scenario(s)))
    assert again.controller.stages == StagesConfig(fine="1h", coarse="30min")
    assert again.stage_steps == (4, 2)
    # and null is the default, written as such
    assert yaml_load(dump_scenario(load_scenario(SMOKE)))["controller"]["stages"] is None


def test_stages_with_a_zero_demand_charge_validate():
    s = with_stages(SMOKE, "1h", "1h", "tariff.demand_charge_per_kw=0")
    assert s.stage_steps == (4, 4)


# ------------------------------------------------------------------ refusals
@pytest.mark.parametrize("kind", ["linear-mpc", "thermostat", "excitation"])
def test_other_controller_kinds_refuse_stages(kind):
    err = refusal(SMOKE, "1h", "1h", f"controller.kind={kind}")
    assert err.key == "controller.stages"
    assert "applies to controller.kind nl-empc only" in err.message
    assert f"the {kind} " in err.message


@pytest.mark.parametrize(
    ("fine", "coarse", "key", "fragment"),
    [
        ("50min", "1h", "controller.stages.fine", "(50min) is not a whole number of steps"),
        ("1h", "45min30s", "controller.stages.coarse", "(45min30s) is not a whole number"),
        ("1h", "15min", "controller.stages.coarse", "(15min) is not longer than time.step"),
        ("1h", "10min", "controller.stages.coarse", "(10min) is not longer than time.step"),
        ("1h", "0h", "controller.stages.coarse", "expected a positive duration"),
        ("-1h", "1h", "controller.stages.fine", "expected a duration with a unit"),
        ("0h", "1h", "controller.stages.fine", "(0h) is shorter than one step"),
        ("0min", "90min", "controller.stages.fine", "expected at least one step"),
        ('"2"', "1h", "controller.stages.fine", "expected a duration with a unit"),
        ("2", "1h", "controller.stages.fine", "Input should be a valid string"),
        ("3h", "1h", "controller.stages.fine", "is not shorter than the window"),
        ("4h", "1h", "controller.stages.fine", "(controller.horizon 3h)"),
    ],
)
def test_bad_durations_are_refused_with_their_key(fine, coarse, key, fragment):
    err = refusal(SMOKE, fine, coarse)
    assert err.key == key
    assert fragment in err.message


def test_both_durations_are_required():
    with pytest.raises(ScenarioError) as info:
        load_scenario(SMOKE, ["controller.stages={fine: 1h}"])
    assert info.value.key == "controller.stages.coarse"
    assert "required key is missing" in info.value.message


def test_a_shrinking_window_compares_fine_with_the_run():
    # receding: the window is controller.horizon (6h), so a fine part of 4h leaves 2h
    assert with_stages(SMOKE, "4h", "1h", "controller.horizon=6h").stage_steps == (16, 4)
    # shrinking: the first window is the run (3h), which the same fine part covers
    err = refusal(SMOKE, "4h", "1h", "controller.horizon=6h", "controller.horizon_mode=shrinking")
    assert err.key == "controller.stages.fine"
    assert "the whole run (time.duration 3h" in err.message


def test_a_demand_charge_refuses_stages():
    err = refusal(SMOKE, "1h", "1h", "tariff.demand_charge_per_kw=12.5")
    assert err.key == "controller.stages"
    assert "cannot be used with a demand charge" in err.message
    assert "tariff.demand_charge_per_kw 12.5" in err.message
    assert "hides the peak" in err.message
