"""Scenario loading: schema validation, error messages (key path, YAML line), overrides.

Mutated copies of scenarios/paper-occupancy-2.yaml are written to tmp_path under the
same file name; expected line numbers are found by searching the text, not hard-coded.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import pandas as pd
import pytest
import yaml
from pydantic import ValidationError

from hvacsim.errors import ScenarioError
from hvacsim.scenario import (
    Scenario,
    load_scenario,
    parse_duration,
    validate_data,
    yaml_load,
)

PAPER = Path(__file__).resolve().parents[2] / "scenarios" / "paper-occupancy-2.yaml"
TEXT = PAPER.read_text(encoding="utf-8")
FNAME = PAPER.name


def line_of(text: str, pattern: str) -> int:
    """1-based number of the first line matching the regex ``pattern``."""
    for n, line in enumerate(text.splitlines(), start=1):
        if re.search(pattern, line):
            return n
    raise AssertionError(f"{pattern!r} not in the text")


def has_line(text: str, line: int) -> bool:
    """True if ``text`` holds '<file name>:<line>' (not followed by another digit)."""
    return re.search(re.escape(f"{FNAME}:{line}") + r"(?!\d)", text) is not None


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / FNAME
    p.write_text(text, encoding="utf-8")
    return p


def replaced(old: str, new: str) -> str:
    assert TEXT.count(old) == 1, old
    return TEXT.replace(old, new)


def error_of(path: Path, overrides: list[str] | tuple[str, ...] = ()) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, overrides)
    return info.value


def check(err: ScenarioError, key: str | None, *fragments: str, line: int | None = None) -> str:
    text = str(err)
    if key is not None:
        assert err.key == key
        assert f"key '{key}'" in text
    for frag in fragments:
        assert frag in text, f"{frag!r} not in {text!r}"
    if line is not None:
        assert err.line == line
        assert has_line(text, line)
    return text


def dump_and_load_error(tmp_path: Path, data: dict) -> tuple[ScenarioError, str]:
    text = yaml.safe_dump(data, sort_keys=False)
    return error_of(write(tmp_path, text)), text


def paper_data() -> dict:
    return yaml_load(TEXT)


# ------------------------------------------------------------------ valid file
def test_paper_yaml_loads():
    s = load_scenario(PAPER)
    assert isinstance(s, Scenario)
    assert s.name == "paper-occupancy-2"
    assert s.time.timezone == "America/Los_Angeles"
    assert s.time.dt_s == pytest.approx(900.0, abs=0)
    assert s.time.n_steps == 96  # 24 h / 15 min
    assert s.horizon_steps == 96
    assert list(s.building.nodes) == [
        "wall_n",
        "wall_e",
        "wall_s",
        "wall_w",
        "floor",
        "ceiling",
        "room",
    ]
    assert len(s.building.resistances_k_per_w) == 13
    assert list(s.building.zones) == ["room"]
    assert s.battery is not None and s.battery.capacity_kwh == pytest.approx(6.0, abs=0)
    assert s.pv is not None and s.pv.rated_kw == pytest.approx(4.0, abs=0)
    assert s.occupancy.comfort_unoccupied_c is None
    # node default initial temperature comes from the building
    assert s.building.initial_temps_c() == pytest.approx([23.5] * 7, abs=0)


def test_time_index_is_local_and_aware():
    s = load_scenario(PAPER)
    idx = s.time.index(3)
    assert str(idx.tz) == "America/Los_Angeles"
    assert idx[0] == pd.Timestamp("2026-07-15 07:00", tz="UTC")
    assert (idx[1] - idx[0]) == pd.Timedelta("15min")


def test_yaml_12_floats_are_numbers():
    s = load_scenario(PAPER)
    cap = s.building.nodes["wall_n"].capacitance_j_per_k
    assert isinstance(cap, float)
    assert cap == pytest.approx(5.0e6, rel=1e-15)
    assert s.battery.decay_per_step == pytest.approx(1.0e-4, rel=1e-15)
    data = yaml_load("a: 5.0e6\nb: 1e-3\nc: .5\nd: -2.5E+2\ne: text\nf: 3")
    assert data["a"] == pytest.approx(5.0e6, rel=1e-15)
    assert data["b"] == pytest.approx(1.0e-3, rel=1e-15)
    assert data["c"] == pytest.approx(0.5, rel=1e-15)
    assert data["d"] == pytest.approx(-250.0, rel=1e-15)
    assert data["e"] == "text"
    assert data["f"] == 3 and isinstance(data["f"], int)
    # plain PyYAML (YAML 1.1) would have read them as strings
    assert yaml.safe_load("a: 5.0e6")["a"] == "5.0e6"


# ------------------------------------------------------------------ bad keys
def test_misspelled_key_suggests_the_right_one(tmp_path):
    text = replaced("capacity_kwh: 6.0", "capcity_kwh: 6.0")
    err = error_of(write(tmp_path, text))
    s = check(err, None, "battery.capcity_kwh", "did you mean 'capacity_kwh'")
    assert has_line(s, line_of(text, "capcity_kwh"))
    assert "unknown key" in s


def test_misspelled_top_level_key(tmp_path):
    text = replaced("weather: {builtin", "wether: {builtin")
    s = str(error_of(write(tmp_path, text)))
    assert "did you mean 'weather'" in s
    assert has_line(s, line_of(text, "^wether:"))


def test_string_capacitance(tmp_path):
    text = replaced("floor:   {capacitance_j_per_k: 1.2e7}", "floor:   {capacitance_j_per_k: big}")
    err = error_of(write(tmp_path, text))
    check(
        err,
        "building.nodes.floor.capacitance_j_per_k",
        "valid number",
        "'big'",
        line=line_of(text, r"^\s+floor:"),
    )


def test_negative_capacitance(tmp_path):
    text = replaced(
        "floor:   {capacitance_j_per_k: 1.2e7}", "floor:   {capacitance_j_per_k: -1.2e7}"
    )
    err = error_of(write(tmp_path, text))
    check(
        err,
        "building.nodes.floor.capacitance_j_per_k",
        "greater than 0",
        line=line_of(text, r"^\s+floor:"),
    )


def test_negative_resistance(tmp_path):
    text = replaced("- [floor, room, 0.01]", "- [floor, room, -0.01]")
    err = error_of(write(tmp_path, text))
    check(
        err,
        "building.resistances_k_per_w",
        "entry 9",
        "positive",
        line=line_of(text, r"^\s+resistances_k_per_w:"),
    )


def test_resistance_with_unknown_node(tmp_path):
    text = replaced("- [floor, room, 0.01]", "- [flor, room, 0.01]")
    err = error_of(write(tmp_path, text))
    line = line_of(text, r"- \[flor, room")
    check(err, "building.resistances_k_per_w.9", "unknown node 'flor'", line=line)


def test_repeated_resistance_pair(tmp_path):
    text = replaced("- [floor, room, 0.01]", "- [room, floor, 0.01]\n    - [floor, room, 0.01]")
    err = error_of(write(tmp_path, text))
    check(err, "building.resistances_k_per_w.10", "repeats the pair")


def test_disconnected_node(tmp_path):
    data = paper_data()
    data["building"]["nodes"]["attic"] = {"capacitance_j_per_k": 1.0e6}
    err, text = dump_and_load_error(tmp_path, data)
    check(
        err,
        "building.nodes.attic",
        "['attic']",
        "not connected to the outdoor air",
        line=line_of(text, r"^    attic:"),
    )


def test_island_of_two_nodes_is_disconnected(tmp_path):
    data = paper_data()
    data["building"]["nodes"]["attic"] = {"capacitance_j_per_k": 1.0e6}
    data["building"]["nodes"]["loft"] = {"capacitance_j_per_k": 1.0e6}
    data["building"]["resistances_k_per_w"].append(["attic", "loft", 0.05])
    err, _ = dump_and_load_error(tmp_path, data)
    check(err, "building.nodes.attic", "['attic', 'loft']", "not connected")


def test_zone_that_is_not_a_node(tmp_path):
    text = replaced("    room: {supply_air_temp_c", "    lobby: {supply_air_temp_c")
    err = error_of(write(tmp_path, text))
    line = line_of(text, r"^    lobby:")
    check(err, "building.zones.lobby", "zone 'lobby' is not a node", line=line)


# ------------------------------------------------------------------ battery
def test_soc_min_above_soc_max(tmp_path):
    text = replaced("soc_min: 0.25, soc_max: 0.95", "soc_min: 0.9, soc_max: 0.5")
    err = error_of(write(tmp_path, text))
    check(err, "battery.soc_min", "soc_min (0.9) must not exceed soc_max (0.5)")
    check(err, "battery.soc_min", line=line_of(text, r"^battery:"))


def test_soc_initial_outside_limits():
    err = error_of(PAPER, ["battery.soc_initial=0.1"])
    line = line_of(TEXT, r"^battery:")
    check(err, "battery.soc_initial", "soc_initial (0.1)", "[0.25, 0.95]", line=line)
    err = error_of(PAPER, ["battery.soc_initial=0.99"])
    check(err, "battery.soc_initial", "soc_initial (0.99)")


def test_efficiency_of_the_other_model_is_refused():
    err = error_of(PAPER, ["battery.model=split"])
    check(err, "battery.efficiency", "'efficiency'", "do not apply")


# ------------------------------------------------------------ occupancy, tariff
def test_inverted_comfort_band():
    err = error_of(PAPER, ["occupancy.comfort_occupied_c=[25.0, 21.0]"])
    check(
        err,
        "occupancy.comfort_occupied_c",
        "T_min < T_max",
        line=line_of(TEXT, r"^\s+comfort_occupied_c:"),
    )


def test_tariff_gap():
    tou = '[["00:00","07:00",0.10], ["08:00","24:00",0.14]]'
    err = error_of(PAPER, [f"tariff.tou={tou}"])
    check(err, "tariff.tou", "gap from 07:00 to 08:00", line=line_of(TEXT, r"^\s+tou:"))


def test_tariff_overlap():
    tou = '[["00:00","07:00",0.10], ["06:00","24:00",0.14]]'
    err = error_of(PAPER, [f"tariff.tou={tou}"])
    check(err, "tariff.tou", "overlaps", line=line_of(TEXT, r"^\s+tou:"))


def test_tariff_not_reaching_midnight():
    tou = '[["00:00","07:00",0.10], ["07:00","23:00",0.14]]'
    check(error_of(PAPER, [f"tariff.tou={tou}"]), "tariff.tou", "ends at 23:00")


def test_tariff_negative_price(tmp_path):
    text = replaced('["17:00","21:00",0.22]', '["17:00","21:00",-0.22]')
    err = error_of(write(tmp_path, text))
    check(err, "tariff.tou", "entry 2", "must not be negative", line=line_of(text, r"^\s+tou:"))


# ---------------------------------------------------------------------- time
def test_unknown_time_zone(tmp_path):
    text = replaced("timezone: America/Los_Angeles", "timezone: Mars/Olympus_Mons")
    err = error_of(write(tmp_path, text))
    check(err, "time.timezone", "IANA time zone", "Mars/Olympus_Mons", line=line_of(text, "^time:"))


@pytest.mark.parametrize("start", ["2026-11-01 01:30", "2026-03-08 02:30"])
def test_ambiguous_or_missing_dst_start(start):
    err = error_of(PAPER, [f"time.start={start}"])
    check(err, "time.start", "ambiguous or does not exist", start, line=line_of(TEXT, "^time:"))


def test_horizon_shorter_than_one_step():
    err = error_of(PAPER, ["controller.horizon=10min"])
    # the message names the key path (the error is raised by a model-level check)
    check(err, "controller.horizon", "shorter than one step")


def test_horizon_not_whole_steps():
    check(error_of(PAPER, ["controller.horizon=20min"]), None, "not a whole number of steps")


def test_duration_not_whole_steps():
    check(error_of(PAPER, ["time.duration=20min"]), "time.duration", "not a whole number of steps")


def test_parse_duration():
    assert parse_duration("15min") == pd.Timedelta(minutes=15)
    assert parse_duration("24h") == pd.Timedelta(hours=24)
    assert parse_duration("1D") == pd.Timedelta(days=1)
    for bad in ("0min", "-5min", "abc", "NaT"):
        with pytest.raises(ValueError, match="duration"):
            parse_duration(bad)


def test_parse_duration_lowercase_day_without_deprecation_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert parse_duration("1d") == pd.Timedelta(days=1)


def test_parse_duration_rejects_a_bare_number():
    with pytest.raises(ValueError):
        parse_duration("15")


# ----------------------------------------------------------------- overrides
def test_override_capacity_then_remove_battery():
    s = load_scenario(PAPER, ["battery.capacity_kwh=12"])
    assert s.battery.capacity_kwh == pytest.approx(12.0, abs=0)
    assert s.battery.soc_initial == pytest.approx(0.25, abs=0)  # the rest is kept
    s = load_scenario(PAPER, ["battery.capacity_kwh=12", "battery=null"])
    assert s.battery is None
    assert s.pv is not None
    # the file itself is unchanged
    assert load_scenario(PAPER).battery.capacity_kwh == pytest.approx(6.0, abs=0)


def test_override_step_and_horizon():
    s = load_scenario(PAPER, ["time.step=30min", "controller.horizon=6h", "pv=null"])
    assert s.time.dt_s == pytest.approx(1800.0, abs=0)
    assert s.time.n_steps == 48
    assert s.horizon_steps == 12
    assert s.pv is None


def test_override_value_is_validated_like_the_file():
    err = error_of(PAPER, ["battery.capacity_kwh=abc"])
    check(
        err,
        "battery.capacity_kwh",
        "valid number",
        "'abc'",
        line=line_of(TEXT, "capacity_kwh"),
    )
    err = error_of(PAPER, ["battery.capacity_kwh=-3"])
    check(err, "battery.capacity_kwh", "greater than 0")
    # a quoted number is a string, and the schema is strict
    check(error_of(PAPER, ["battery.capacity_kwh='12'"]), "battery.capacity_kwh", "valid number")


def test_override_misspelled_key():
    err = error_of(PAPER, ["battery.capcity_kwh=3"])
    check(err, "battery.capcity_kwh", "did you mean 'capacity_kwh'")


def test_override_recreating_a_removed_section_needs_its_required_keys():
    err = error_of(PAPER, ["battery=null", "battery.capacity_kwh=5"])
    s = check(err, None, "required key is missing")
    assert "battery." in s


def test_malformed_overrides():
    check(error_of(PAPER, ["battery"]), None, "KEY=VALUE")
    check(error_of(PAPER, ["building.cop.x=1"]), "building.cop.x", "not a mapping")
    check(error_of(PAPER, ["battery..soc_min=0.3"]), None, "malformed key path")


# ------------------------------------------------------------------ immutability
def test_scenario_is_immutable():
    s = load_scenario(PAPER)
    with pytest.raises((ValidationError, TypeError)):
        s.name = "other"
    with pytest.raises((ValidationError, TypeError)):
        s.battery.capacity_kwh = 1.0
    with pytest.raises((ValidationError, TypeError)):
        s.time.step = "30min"
    assert s.battery.capacity_kwh == pytest.approx(6.0, abs=0)


# --------------------------------------------------------------- other inputs
def test_validate_data_rejects_non_mapping():
    with pytest.raises(ScenarioError, match="mapping"):
        validate_data([1, 2, 3], file="x.yaml")


def test_validate_data_accepts_the_raw_paper_data():
    data = paper_data()
    data["name"] = "raw"
    s = validate_data(data)
    assert s.name == "raw"
    assert s.building.cop == pytest.approx(3.5, abs=0)


def test_missing_file(tmp_path):
    check(error_of(tmp_path / "nope.yaml"), None, "file not found", "nope.yaml")


def test_empty_file(tmp_path):
    check(error_of(write(tmp_path, "")), None, "empty")


def test_yaml_syntax_error_has_line(tmp_path):
    text = replaced("  cop: 3.5 ", "  cop: [3.5 ")
    err = error_of(write(tmp_path, text))
    s = check(err, None, "YAML syntax error")
    assert err.line is not None and err.line >= line_of(text, r"^\s+cop:")
    assert has_line(s, err.line)


def test_required_key_missing(tmp_path):
    data = paper_data()
    del data["building"]["hvac_power_max_kw"]
    err, _ = dump_and_load_error(tmp_path, data)
    check(err, "building.hvac_power_max_kw", "required key is missing")


def test_ipopt_yes_no_options_may_be_yaml_booleans(scenarios_dir):
    """`timing_statistics: yes` reads as a YAML boolean; Ipopt wants the string."""
    sc = load_scenario(
        scenarios_dir / "smoke.yaml",
        ["controller.solver.options.timing_statistics=yes", "controller.solver.options.tol=1e-7"],
    )
    assert sc.controller.solver.options["timing_statistics"] == "yes"
    assert sc.controller.solver.options["tol"] == 1e-7
