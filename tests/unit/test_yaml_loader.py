"""The YAML loader does not lie: duplicate keys, YAML 1.1 integers, alias bombs, and
error messages that grow with the input.

References: the YAML 1.2 core schema's integer rules (written out here), PyYAML's own
YAML 1.1 reading of the same text (to show what changed), line numbers found by
searching the text, and the size of the expanded document counted by hand.
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest
import yaml

from hvacsim.errors import ScenarioError
from hvacsim.scenario import dump_scenario, load_scenario, read_yaml, yaml_load
from hvacsim.sweep import load_sweep

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
TEXT = SMOKE.read_text(encoding="utf-8")


def line_of(text: str, pattern: str, nth: int = 0) -> int:
    """1-based number of the ``nth`` line (0: the first) matching the regex ``pattern``."""
    found = [n for n, line in enumerate(text.splitlines(), start=1) if re.search(pattern, line)]
    return found[nth]


def write(tmp_path: Path, text: str, name: str = "s.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def error_of(path: Path, overrides: tuple[str, ...] = ()) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, list(overrides))
    return info.value


# -------------------------------------------------------------------- duplicate keys
def test_a_duplicate_key_is_refused_with_both_lines(tmp_path):
    text = TEXT.replace("  cop: 3.5 ", "  cop: 3.5\n  cop: 9.0 ")
    p = write(tmp_path, text)
    err = error_of(p)
    first, again = line_of(text, r"^  cop: 3\.5"), line_of(text, r"^  cop: 9\.0")
    assert err.key == "building.cop"
    assert err.file == str(p) and err.line == again
    assert f"duplicate key 'cop': first at line {first}, again at line {again}" in str(err)


def test_a_duplicate_key_in_a_flow_mapping_is_refused(tmp_path):
    text = TEXT.replace(
        "inflexible_kw: {occupied: 1.0,", "inflexible_kw: {occupied: 1.0, occupied: 2.0,"
    )
    err = error_of(write(tmp_path, text))
    assert err.key == "loads.inflexible_kw.occupied"
    assert "duplicate key 'occupied'" in str(err)


def test_a_duplicate_top_level_key_is_refused(tmp_path):
    p = write(tmp_path, "a: 1\nb: 2\na: 3\n", "t.yaml")
    with pytest.raises(ScenarioError) as info:
        read_yaml(p)
    assert info.value.key == "a"
    assert "first at line 1, again at line 3" in str(info.value)
    assert "t.yaml:3" in str(info.value)


def test_two_spellings_of_one_key_are_a_duplicate():
    # YAML reads both as the text "a" (and both 1 and 01 as the integer 1)
    for text, key in (('"a": 1\na: 2\n', "a"), ("x: {1: a, 01: b}\n", "x.1")):
        with pytest.raises(ScenarioError) as info:
            yaml_load(text)
        assert info.value.key == key


def test_a_duplicate_key_inside_a_list_names_the_position():
    with pytest.raises(ScenarioError) as info:
        yaml_load("cases:\n  - {id: a}\n  - {id: b, id: c}\n")
    assert info.value.key == "cases.1.id"
    assert info.value.line == 3


def test_merge_keys_may_be_overridden():
    data = yaml_load("base: &b {x: 1, y: 2}\nderived: {<<: *b, y: 3}\n")
    assert data["derived"] == {"x": 1, "y": 3}


def test_a_duplicate_key_in_a_sweep_file_is_refused(tmp_path):
    write(tmp_path, TEXT, "smoke.yaml")
    p = write(
        tmp_path, "base: smoke.yaml\ngrid:\n  pv.rated_kw: [1, 2]\n  pv.rated_kw: [3]\n", "w.yaml"
    )
    with pytest.raises(ScenarioError) as info:
        load_sweep(p)
    assert info.value.key == "grid.pv.rated_kw"
    assert "w.yaml" in str(info.value) and "first at line 3, again at line 4" in str(info.value)


def test_a_duplicate_key_in_a_set_value_names_the_set_argument():
    with pytest.raises(ScenarioError) as info:
        load_scenario(SMOKE, ["loads.inflexible_kw={occupied: 1, occupied: 2}"])
    assert "--set loads.inflexible_kw" in str(info.value)
    assert "duplicate key 'occupied'" in str(info.value)


# ------------------------------------------------------------------------ integers
@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("023", 23),  # YAML 1.1: octal 19
        ("-023", -23),
        ("+7", 7),
        ("09", 9),  # YAML 1.1: the text "09"
        ("0", 0),
        ("1_000", 1000),
        ("0o17", 15),  # YAML 1.2's octal; YAML 1.1: the text "0o17"
        ("0x1F", 31),
        ("1:30", "1:30"),  # YAML 1.1: base 60, 90
        ("0b101", "0b101"),  # YAML 1.1: binary, 5
        ("007.5", 7.5),
        ("1e3", 1000.0),
    ],
)
def test_numbers_are_read_as_yaml_1_2_reads_them(text, value):
    got = yaml_load(f"a: {text}\n")["a"]
    assert got == value and type(got) is type(value)


def test_yaml_1_1_would_have_read_them_otherwise():
    # the reference the rows above differ from: PyYAML's YAML 1.1 resolver
    old = yaml.safe_load("a: 023\nb: 1:30\nc: 0b101\nd: 09\n")
    assert old == {"a": 19, "b": 90, "c": 5, "d": "09"}


def test_a_leading_zero_in_a_scenario_is_decimal(tmp_path):
    text = TEXT.replace("capacity_kwh: 6.0,", "capacity_kwh: 010,")
    assert load_scenario(write(tmp_path, text)).battery.capacity_kwh == 10.0


def test_unquoted_clock_times_are_times(tmp_path):
    # YAML 1.1 reads 06:00 as the integer 360 (base 60)
    text = TEXT.replace('occupied: [["06:00", "18:00"]]', "occupied: [[06:00, 18:00]]")
    assert load_scenario(write(tmp_path, text)).occupancy.occupied == [["06:00", "18:00"]]


@pytest.mark.parametrize("name", ["09", "0o17", "1:30", "023", "0b1"])
def test_a_resolved_scenario_reads_back_as_written(tmp_path, name):
    sc = load_scenario(SMOKE, [f"name='{name}'", f"description='{name}'"])
    back = yaml_load(dump_scenario(sc))
    assert back["name"] == name and back["description"] == name


# ------------------------------------------------------------------------ aliases
def bomb(levels: int, width: int) -> str:
    lines = [f"l0: &l0 [{', '.join(['x'] * width)}]"]
    for i in range(1, levels + 1):
        lines.append(f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * width)}]")
    return "\n".join(lines) + "\n"


def test_an_alias_bomb_is_refused_quickly_with_a_short_message(tmp_path):
    # 10 levels of 10: 1e10 strings once expanded, from 300 bytes
    p = write(tmp_path, TEXT.replace("name: smoke\n", "name: smoke\n" + bomb(10, 10)))
    t0 = time.perf_counter()
    err = error_of(p)
    assert time.perf_counter() - t0 < 5.0
    text = str(err)
    assert str(p) in text and "aliases expand" in text
    assert len(text) < 600


def test_moderate_aliases_are_read():
    # 3 levels of 4: 4 + 16 + 64 = 84 strings, fewer than 10 000 nodes
    data = yaml_load(bomb(3, 4))
    assert len(data["l3"]) == 4 and data["l3"][0][0][0] == ["x"] * 4


def expanded_nodes(levels: int, width: int) -> int:
    """Nodes of bomb(levels, width) with every alias replaced by what it names."""
    size = [1 + width]  # l0: the list and its scalars
    for _ in range(levels):
        size.append(1 + width * size[-1])
    return 1 + sum(1 + s for s in size)  # the mapping, and each key and its list


def written_nodes(levels: int, width: int) -> int:
    """Nodes of bomb(levels, width) as written, each alias one node."""
    return 1 + 2 * (levels + 1) + width + levels * width


def test_the_bound_is_ten_times_the_written_document_or_ten_thousand_nodes():
    assert expanded_nodes(3, 10) == 12_349 and written_nodes(3, 10) == 49
    with pytest.raises(ScenarioError):
        yaml_load(bomb(3, 10))  # 12 349 > max(490, 10 000)
    assert expanded_nodes(2, 10) == 1_237
    yaml_load(bomb(2, 10))
    # 1 500 more numbers: 1 551 written, so up to 15 510 expanded; 12 349 + 1 502 is fine
    padded = bomb(3, 10) + f"pad: [{', '.join(['0'] * 1500)}]\n"
    assert len(yaml_load(padded)["pad"]) == 1500


def test_a_recursive_alias_is_refused():
    with pytest.raises(ScenarioError) as info:
        yaml_load("a: &a [1, *a]\n")
    assert "refers to itself" in str(info.value)


# ------------------------------------------------------------------ message sizes
def test_the_found_value_of_an_error_is_cut_short(tmp_path):
    long = "x" * 100_000
    text = TEXT.replace(
        "room:    {capacitance_j_per_k: 2.0e6,", f"room:    {{capacitance_j_per_k: {long},"
    )
    err = error_of(write(tmp_path, text))
    assert err.key == "building.nodes.room.capacitance_j_per_k"
    assert len(str(err)) < 600
    assert "100002 characters" in str(err)  # the repr's length: the text and two quotes


def test_a_long_list_in_an_error_is_cut_short(tmp_path):
    text = TEXT.replace("  cop: 3.5 ", f"  cop: [{', '.join(['1'] * 50_000)}] ")
    err = error_of(write(tmp_path, text))
    assert err.key == "building.cop"
    assert len(str(err)) < 600


def test_every_scenario_error_message_is_bounded():
    err = ScenarioError("y" * 100_000, file="f.yaml", key="k")
    assert len(str(err)) < 5_000
    assert "characters left out" in str(err)
