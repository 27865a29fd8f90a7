"""Sweep files: expansion (grid, zip, random, cases, sequences), ids, validation errors,
hashing, chain carry-over, the pivot table. Nothing here runs a simulation."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from hvacsim.scenario import load_scenario
from hvacsim.sweep import (
    Case,
    CaseResult,
    SweepError,
    carry_over,
    expand_cases,
    load_sweep,
    scenario_hash,
)
from hvacsim.sweep.spec import PivotSpec, Reference, short_keys
from hvacsim.sweep.store import flatten, pivot_markdown

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
SMOKE = SCENARIOS / "smoke.yaml"


def sweep_file(tmp_path: Path, body: str, name: str = "sweep.yaml") -> Path:
    p = tmp_path / name
    p.write_text(f"base: {SMOKE}\n" + body, encoding="utf-8")
    return p


def cases_of(tmp_path: Path, body: str) -> list[Case]:
    return expand_cases(load_sweep(sweep_file(tmp_path, body)))


def error_of(tmp_path: Path, body: str) -> SweepError:
    with pytest.raises(SweepError) as info:
        cases_of(tmp_path, body)
    return info.value


def line_of(path: Path, pattern: str) -> int:
    for n, line in enumerate(path.read_text().splitlines(), start=1):
        if re.search(pattern, line):
            return n
    raise AssertionError(pattern)


# ---------------------------------------------------------------------- expansion
def test_grid_is_the_cartesian_product_last_key_fastest(tmp_path):
    cases = cases_of(
        tmp_path, "grid:\n  battery.capacity_kwh: [3.0, 6.0]\n  pv.rated_kw: [0, 4, 8]\n"
    )
    got = [(c.params["battery.capacity_kwh"], c.params["pv.rated_kw"]) for c in cases]
    assert got == [(3.0, 0), (3.0, 4), (3.0, 8), (6.0, 0), (6.0, 4), (6.0, 8)]
    assert [c.index for c in cases] == list(range(6))
    assert cases[1].id == "capacity_kwh=3.0_rated_kw=4"
    assert cases[1].label == "capacity_kwh=3.0, rated_kw=4"
    # the overrides reached the validated scenario
    assert cases[5].scenario.battery.capacity_kwh == 6.0
    assert cases[5].scenario.pv.rated_kw == 8.0
    assert cases[5].scenario.name == cases[5].id


def test_zip_pairs_same_length_lists(tmp_path):
    cases = cases_of(
        tmp_path,
        "zip:\n  battery.capacity_kwh: [3.0, 6.0, 9.0]\n  battery.soc_initial: [0.3, 0.5, 0.7]\n",
    )
    assert [(c.scenario.battery.capacity_kwh, c.scenario.battery.soc_initial) for c in cases] == [
        (3.0, 0.3),
        (6.0, 0.5),
        (9.0, 0.7),
    ]


def test_zip_lists_of_different_length_name_the_file_key_and_line(tmp_path):
    p = sweep_file(tmp_path, "zip:\n  pv.rated_kw: [1, 2]\n  battery.capacity_kwh: [3.0]\n")
    with pytest.raises(SweepError) as info:
        load_sweep(p)
    e = info.value
    assert e.key == "zip" and e.file == str(p) and e.line == line_of(p, "^zip:")
    assert "same length" in str(e) and "pv.rated_kw: 2" in str(e)


def test_random_is_seeded_in_range_and_reproducible(tmp_path):
    body = (
        "random:\n  samples: 20\n  seed: 3\n  params:\n"
        "    battery.capacity_kwh: {uniform: [2.0, 10.0]}\n"
        "    pv.rated_kw: {choice: [0.0, 4.0]}\n"
        "    forecast_error.seed: {integers: [1, 5]}\n"
        "    controller.comfort_penalty_per_kh: {loguniform: [1.0, 100.0]}\n"
    )
    a = cases_of(tmp_path, body)
    b = cases_of(tmp_path, body)
    assert len(a) == 20
    assert [c.params for c in a] == [c.params for c in b]
    assert [c.id for c in a] == [f"r{i:03d}" for i in range(20)]
    caps = [c.params["battery.capacity_kwh"] for c in a]
    assert all(2.0 <= v <= 10.0 for v in caps) and len(set(caps)) == 20
    assert {c.params["pv.rated_kw"] for c in a} == {0.0, 4.0}
    seeds = {c.params["forecast_error.seed"] for c in a}
    assert seeds <= {1, 2, 3, 4, 5} and all(isinstance(s, int) for s in seeds)
    assert all(1.0 <= c.params["controller.comfort_penalty_per_kh"] <= 100.0 for c in a)
    other = cases_of(tmp_path, body.replace("seed: 3", "seed: 4"))
    assert [c.params for c in other] != [c.params for c in a]


def test_cases_times_grid_with_tags_and_labels(tmp_path):
    body = (
        "cases:\n"
        "  - {id: small, label: Small room, tags: {size: S},\n"
        "     set: {building.hvac_power_max_kw: 4.0}}\n"
        "  - {label: Big room, tags: {size: L}}\n"
        "grid:\n  pv.rated_kw: [0.0, 4.0]\n"
    )
    cases = cases_of(tmp_path, body)
    assert [c.id for c in cases] == [
        "small__rated_kw=0.0",
        "small__rated_kw=4.0",
        "Big-room__rated_kw=0.0",
        "Big-room__rated_kw=4.0",
    ]
    assert cases[0].tags == {"size": "S"} and cases[3].tags == {"size": "L"}
    assert cases[0].label == "Small room; rated_kw=0.0"
    assert cases[1].scenario.building.hvac_power_max_kw == 4.0
    assert cases[2].scenario.building.hvac_power_max_kw == 8.0  # the base's


def test_sequences_of_numbers_and_of_times(tmp_path):
    cases = cases_of(
        tmp_path,
        "zip:\n"
        "  time.start: {start: '2026-07-14 15:00', step: 1d, count: 3}\n"
        "  battery.capacity_kwh: {start: 1.5, step: 0.1, count: 3}\n",
    )
    assert [c.scenario.time.start for c in cases] == [
        "2026-07-14 15:00",
        "2026-07-15 15:00",
        "2026-07-16 15:00",
    ]
    assert [c.params["battery.capacity_kwh"] for c in cases] == [1.5, 1.6, 1.7]
    assert cases[0].id == "start=2026-07-14-15-00_capacity_kwh=1.5"


def test_set_applies_to_every_case_and_inline_base(tmp_path):
    text = SMOKE.read_text()
    inline = "base:\n" + "\n".join("  " + ln for ln in text.splitlines()) + "\n"
    p = tmp_path / "inline.yaml"
    p.write_text(
        inline + "set: {time.duration: 30min}\ngrid: {pv.rated_kw: [1.0, 2.0]}\n", encoding="utf-8"
    )
    cases = expand_cases(load_sweep(p))
    assert [c.scenario.time.duration for c in cases] == ["30min", "30min"]
    assert "time.duration" not in cases[0].params  # fixed values are not summary parameters


def test_short_keys_are_unambiguous():
    keys = ["battery.capacity_kwh", "pv.rated_kw", "a.x.seed", "forecast_error.seed"]
    assert short_keys(keys) == {
        "battery.capacity_kwh": "capacity_kwh",
        "pv.rated_kw": "rated_kw",
        "a.x.seed": "x.seed",
        "forecast_error.seed": "forecast_error.seed",
    }


def test_ids_that_collide_after_slugging_get_a_hash(tmp_path):
    cases = cases_of(tmp_path, "grid:\n  description: ['a b', 'a/b', 'c']\n")
    ids = [c.id for c in cases]
    assert len(set(ids)) == 3 and ids[2] == "description=c"
    assert all(re.fullmatch(r"description=a-b-[0-9a-f]{8}", i) for i in ids[:2])


# ------------------------------------------------------------------------- errors
def test_unknown_top_level_key_suggests_the_right_one(tmp_path):
    p = sweep_file(tmp_path, "grdi: {pv.rated_kw: [1.0]}\n")
    with pytest.raises(SweepError) as info:
        load_sweep(p)
    assert "did you mean 'grid'" in str(info.value)
    assert info.value.line == 2 and f"{p}:2" in str(info.value)


def test_bad_value_in_a_case_is_reported_up_front_with_its_case_id_and_line(tmp_path):
    p = sweep_file(
        tmp_path,
        "grid:\n  battery.capacity_kwh:\n    - 3.0\n    - -1.0\n  pv.rated_kw: [4.0]\n",
    )
    with pytest.raises(SweepError) as info:
        expand_cases(load_sweep(p))
    e = info.value
    assert "case 'capacity_kwh=-1.0_rated_kw=4.0'" in str(e)
    assert e.key == "battery.capacity_kwh" and "greater than 0" in str(e)
    assert e.file == str(p) and e.line == line_of(p, r"- -1\.0")


def test_every_invalid_case_is_listed(tmp_path):
    p = sweep_file(tmp_path, "grid:\n  battery.soc_initial: [0.1, 0.5, 0.99, 0.2]\n")
    with pytest.raises(SweepError) as info:
        expand_cases(load_sweep(p))
    e = info.value
    lines = str(e).splitlines()
    assert lines[0] == f"{p}: 3 of 4 cases are invalid; nothing was run:"
    assert len(lines) == 4 and len(e.errors) == 3
    for line, bad in zip(lines[1:], ("0.1", "0.99", "0.2"), strict=True):
        assert line.startswith(f"  {p}:3, key 'battery.soc_initial': case 'soc_initial={bad}'")
    assert [x.key for x in e.errors] == ["battery.soc_initial"] * 3


def test_every_structural_problem_of_a_sweep_file_is_listed(tmp_path):
    p = sweep_file(tmp_path, "chain: 1\ngrid: {pv.rated_kw: []}\nplot: {x: a, colour: red}\n")
    with pytest.raises(SweepError) as info:
        load_sweep(p)
    first, *more = str(info.value).splitlines()
    assert first == f"{p}:3, key 'grid.pv.rated_kw': expected at least one value"
    assert more == [
        f"  also: {p}:2, key 'chain': Input should be a valid boolean (found 1)",
        f"  also: {p}:4, key 'plot.colour': unknown key Expected one of: x, lines, metric",
    ]


def test_a_case_with_two_problems_names_the_first_and_counts_the_other(tmp_path):
    e = error_of(tmp_path, "cases: [{id: x, set: {pv.rated_kw: -1.0, cop: 1}}]\n")
    assert "case 'x'" in str(e) and "(and 1 more problem)" in str(e)
    assert "\n" not in str(e)


def test_misspelt_scenario_key_in_a_grid(tmp_path):
    e = error_of(tmp_path, "grid: {battery.capcity_kwh: [3.0]}\n")
    assert e.key == "battery.capcity_kwh" and "did you mean 'capacity_kwh'" in str(e)


def test_an_error_of_the_base_names_the_base_file(tmp_path):
    base = tmp_path / "base.yaml"
    base.write_text(SMOKE.read_text().replace("cop: 3.5", "cop: -3.5"), encoding="utf-8")
    p = tmp_path / "s.yaml"
    p.write_text("base: base.yaml\ngrid: {pv.rated_kw: [1.0]}\n", encoding="utf-8")
    with pytest.raises(SweepError) as info:
        expand_cases(load_sweep(p))
    e = info.value
    assert e.file == str(base) and e.key == "building.cop"
    assert e.line == line_of(base, "cop: -3.5")


@pytest.mark.parametrize(
    ("body", "fragment", "key"),
    [
        ("", None, None),  # no parameters: one case, the base (not an error)
        ("grid: {pv.rated_kw: 4.0}\n", "expected a list of values", "grid.pv.rated_kw"),
        ("grid: {pv.rated_kw: []}\n", "at least one value", "grid.pv.rated_kw"),
        ("grid: {'pv..rated_kw': [1]}\n", "malformed key path", "grid.pv..rated_kw"),
        (
            "grid: {pv.rated_kw: [1.0]}\nzip: {pv.rated_kw: [2.0]}\n",
            "also swept in 'grid'",
            "zip.pv.rated_kw",
        ),
        ("set: {pv.rated_kw: 1.0}\ngrid: {pv.rated_kw: [2.0]}\n", "also swept", "set.pv.rated_kw"),
        ("cases: [{id: 'a/b'}]\n", "a case id names its folder", "cases.0.id"),
        ("cases: [{id: A}, {id: a}]\n", "repeats case 0", "cases.1.id"),
        ("cases: [{set: {pv.rated_kw: 1}}]\n", "needs an 'id' or a 'label'", "cases.0"),
        ("cases: [{id: a, tags: {status: x}}]\n", "shadow", "cases.0.tags.status"),
        ("cases: [{id: a, colour: red}]\n", "unknown key", "cases.0.colour"),
        ("cases: [{id: a, tags: {pv: x}, set: {pv: null}}]\n", "swept key", "cases.0.tags.pv"),
        ("random: {samples: 3, params: {pv.rated_kw: {uniform: [0, 1]}}}\n", "seed", "random.seed"),
        (
            "random: {samples: 3, seed: 1, params: {pv.rated_kw: {uniform: [1, 0]}}}\n",
            "lo < hi",
            "random.params.pv.rated_kw",
        ),
        (
            "random: {samples: 3, seed: 1, params: {pv.rated_kw: {normal: [0, 1]}}}\n",
            "Expected one of: uniform, loguniform, integers, choice",
            "random.params.pv.rated_kw.normal",
        ),
        (
            "random: {samples: 3, seed: 1, params: {pv.rated_kw: {}}}\n",
            "expected one of {uniform: [lo, hi]}",
            "random.params.pv.rated_kw",
        ),
        ("chain: yes please\n", "valid boolean", "chain"),
        ("pivot: {rows: a, columns: b}\n", "required key is missing", "pivot.metric"),
        ("pivot: {rows: a, columns: b, metric: c, titel: T}\n", "mean 'title'", "pivot.titel"),
        (
            "grid: {pv.rated_kw: {start: 1, step: 1, cout: 3}}\n",
            "did you mean 'count'",  # in the second line; the first: count is missing
            "grid.pv.rated_kw.count",
        ),
        (
            "zip: {time.start: {start: '2026-07-14 15:00+02:00', step: 1d, count: 3}}\n",
            "expected a local time",
            "zip.time.start.start",
        ),
        ("cases: [5]\n", "expected a mapping {id, label, tags, set}, found int", "cases.0"),
        ("cases: []\n", "at least 1 item", "cases"),
        ("plot: true\n", "expected a mapping {x, lines, metric} or false", "plot"),
        (
            "pivot: {rows: a, columns: b, metric: c, format: '%z'}\n",
            "number format",
            "pivot.format",
        ),
        ("plot: {lines: a}\n", "required key is missing", "plot.x"),
    ],
)
def test_malformed_sweep_files(tmp_path, body, fragment, key):
    p = sweep_file(tmp_path, body)
    if fragment is None:
        (case,) = expand_cases(load_sweep(p))
        assert case.id == "base" and case.params == {}
        return
    with pytest.raises(SweepError) as info:
        expand_cases(load_sweep(p))
    e = info.value
    assert fragment in str(e), str(e)
    assert e.key == key and e.file == str(p) and e.line is not None


def test_missing_base_and_unreadable_base(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("grid: {pv.rated_kw: [1.0]}\n", encoding="utf-8")
    with pytest.raises(SweepError, match="required key is missing"):
        load_sweep(p)
    p.write_text("base: 5\n", encoding="utf-8")
    with pytest.raises(SweepError, match="expected a scenario file path or an inline") as info:
        load_sweep(p)
    assert info.value.key == "base" and info.value.line == 1
    p.write_text("base: nope.yaml\n", encoding="utf-8")
    with pytest.raises(SweepError) as info:
        load_sweep(p)
    assert "nope.yaml" in str(info.value) and "file not found" in str(info.value)
    assert info.value.key == "base" and info.value.line == 1


def test_a_sweep_of_the_epw_scenario_started_from_the_repository_root(tmp_path, monkeypatch):
    """weather.epw of a base file is relative to the base, not to the working folder."""
    p = tmp_path / "s.yaml"
    p.write_text(
        f"base: {SCENARIOS / 'epw-pvwatts-demand.yaml'}\ngrid: {{pv.rated_kw: [2.0, 4.0]}}\n",
        encoding="utf-8",
    )
    monkeypatch.chdir(ROOT)
    cases = expand_cases(load_sweep(p))  # reads the EPW file of every case
    assert [c.scenario.weather.epw for c in cases] == [
        str(SCENARIOS / "data" / "paper-summer.epw")
    ] * 2


# ------------------------------------------------------------------------ hashing
def test_scenario_hash_ignores_the_name_and_follows_every_value(tmp_path):
    a = load_scenario(SMOKE)
    b = load_scenario(SMOKE, ["name=other", "description=another text"])
    c = load_scenario(SMOKE, ["battery.capacity_kwh=6.000001"])
    assert scenario_hash(a) == scenario_hash(b)
    assert scenario_hash(a) != scenario_hash(c)
    assert re.fullmatch(r"[0-9a-f]{64}", scenario_hash(a))


def test_scenario_hash_follows_the_contents_of_data_files_not_their_path(tmp_path):
    import pandas as pd

    idx = pd.date_range("2026-07-15 00:00", periods=200, freq="15min", tz="America/Los_Angeles")
    for folder in ("a", "b"):
        (tmp_path / folder).mkdir()
        pd.DataFrame({"time": [t.isoformat() for t in idx], "load_kw": 0.5}).to_csv(
            tmp_path / folder / "load.csv", index=False
        )
    sa = load_scenario(SMOKE, [f"loads={{csv: {tmp_path / 'a' / 'load.csv'}}}"])
    sb = load_scenario(SMOKE, [f"loads={{csv: {tmp_path / 'b' / 'load.csv'}}}"])
    assert scenario_hash(sa) == scenario_hash(sb)
    (tmp_path / "b" / "load.csv").write_text(
        (tmp_path / "b" / "load.csv").read_text().replace(",0.5", ",0.6")
    )
    assert scenario_hash(sa) != scenario_hash(sb)


# --------------------------------------------------------------------- paper table
PAPER_FILES = {
    "paper-occupancy-1-loads": ("pattern 1 (night)", "Loads"),
    "paper-occupancy-1-battery": ("pattern 1 (night)", "Loads + Battery"),
    "paper-occupancy-1": ("pattern 1 (night)", "Loads + Battery + PV"),
    "paper-occupancy-2-loads": ("pattern 2 (day)", "Loads"),
    "paper-occupancy-2-battery": ("pattern 2 (day)", "Loads + Battery"),
    "paper-occupancy-2": ("pattern 2 (day)", "Loads + Battery + PV"),
}


def test_paper_table_cases_are_the_six_paper_scenarios():
    spec = load_sweep(SCENARIOS / "paper-table.yaml")
    cases = expand_cases(spec)
    assert [c.id for c in cases] == list(PAPER_FILES)
    for c in cases:
        assert (c.tags["occupancy"], c.tags["system"]) == PAPER_FILES[c.id]
        own = load_scenario(SCENARIOS / f"{c.id}.yaml")
        assert scenario_hash(c.scenario) == scenario_hash(own), c.id
    assert spec.pivot.rows == "occupancy" and spec.pivot.metric == "total_cost"
    assert spec.pivot.reference.values["pattern 2 (day)"]["Loads + Battery + PV"] == 2.41


def test_shipped_sweeps_expand():
    sizes = {"battery-pv.yaml": 9, "three-days.yaml": 3, "year-2026.yaml": 365}
    for name, n in sizes.items():
        spec = load_sweep(SCENARIOS / "sweeps" / name)
        assert len(expand_cases(spec, check_data=name != "year-2026.yaml")) == n
    year = expand_cases(load_sweep(SCENARIOS / "sweeps" / "year-2026.yaml"), check_data=False)
    assert year[0].scenario.time.start == "2026-01-01 00:00"
    assert year[-1].scenario.time.start == "2026-12-31 00:00"
    assert year[-1].scenario.forecast_error.seed == 365


def test_pivot_markdown_with_reference_and_a_failed_case():
    pv = PivotSpec(
        "occ", "sys", "total_cost", ".2f", "T", Reference("paper", {"p1": {"A": 3.54, "B": 3.38}})
    )
    rows = [
        {"occ": "p1", "sys": "A", "status": "ok", "total_cost": 3.254, "currency": "USD"},
        {"occ": "p1", "sys": "B", "status": "failed", "total_cost": None},
        {"occ": "p2", "sys": "A", "status": "ok", "total_cost": 4.756, "currency": "USD"},
    ]
    md = pivot_markdown(pv, rows, sweep_name="s")
    lines = md.splitlines()
    assert lines[0] == "# T"
    assert "(USD)" in md
    assert "| occ | A | B |" in lines
    assert "| p1 | 3.25 | failed |" in lines
    assert "| p1, paper | 3.54 | 3.38 |" in lines
    assert "| p2 | 4.76 | – |" in lines


def test_flatten():
    assert flatten({"a": 1, "b": {"c": 2, "d": {"e": 3}}, "f": {}}) == {
        "a": 1,
        "b.c": 2,
        "b.d.e": 3,
    }


# -------------------------------------------------------------------------- chain
def _chain_cases(tmp_path):
    return cases_of(
        tmp_path,
        "chain: true\nset: {time.duration: 30min, controller.horizon: 1h}\n"
        "zip:\n  time.start: ['2026-07-15 15:00', '2026-07-15 15:30']\n",
    )


def _final(soc: float | None) -> dict:
    temps = {
        f"temp_{n}_c": 24.0 + 0.1 * i for i, n in enumerate(load_scenario(SMOKE).building.nodes)
    }
    return {"final_state": {**temps, "soc": soc}}


def test_carry_over_sets_every_node_and_the_soc(tmp_path, caplog):
    a, b = _chain_cases(tmp_path)
    prev = CaseResult(a, status="ok", kpis=_final(0.5))
    carry, record = carry_over(prev, a.scenario, b)
    sc = b.build(carry)
    for i, node in enumerate(sc.building.nodes.values()):
        assert node.initial_temp_c == pytest.approx(24.0 + 0.1 * i, abs=0)
    assert sc.battery.soc_initial == 0.5
    assert record["from_case"] == a.id and record["notes"] == []


def test_carried_soc_outside_the_bounds_by_float_noise_is_logged_not_silent(tmp_path, caplog):
    a, b = _chain_cases(tmp_path)
    soc_min = b.scenario.battery.soc_min
    prev = CaseResult(a, status="ok", kpis=_final(soc_min - 3e-10))
    with caplog.at_level("WARNING", logger="hvacsim.sweep"):
        carry, record = carry_over(prev, a.scenario, b)
    assert b.build(carry).battery.soc_initial == soc_min
    assert "float noise" in caplog.text and "below battery.soc_min" in caplog.text
    assert record["notes"] and "float noise" in record["notes"][0]


def test_carried_soc_far_outside_the_bounds_is_an_error(tmp_path):
    a, b = _chain_cases(tmp_path)
    prev = CaseResult(a, status="ok", kpis=_final(b.scenario.battery.soc_max + 0.01))
    with pytest.raises(SweepError, match="more than float noise"):
        carry_over(prev, a.scenario, b)


def test_a_gap_in_time_between_chained_cases_is_logged(tmp_path, caplog):
    a, b = cases_of(
        tmp_path,
        "chain: true\nset: {time.duration: 30min, controller.horizon: 1h}\n"
        "zip:\n  time.start: ['2026-07-15 15:00', '2026-07-15 16:00']\n",
    )
    with caplog.at_level("WARNING", logger="hvacsim.sweep"):
        carry_over(CaseResult(a, status="ok", kpis=_final(0.5)), a.scenario, b)
    assert "jumps in time" in caplog.text
