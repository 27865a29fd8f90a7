"""scenarios/year: the heat-pump year and its two weeks are one building, tariff and
controller; the year is 35,040 local 15-minute steps; the heat pump's sizing comment
holds (the zone's steady-state loss by hand against the RC network's)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import solve

from hvacsim.scenario import load_scenario
from hvacsim.simulate import structure_of

YEAR = Path(__file__).resolve().parents[2] / "scenarios" / "year"
NAMES = ["chicago-heat-pump", "chicago-heat-pump-winter-week", "chicago-heat-pump-summer-week"]


@pytest.fixture(scope="module")
def scenarios():
    return {n: load_scenario(YEAR / f"{n}.yaml") for n in NAMES}


def test_the_weeks_are_the_years_building(scenarios):
    year = scenarios["chicago-heat-pump"].model_dump()
    for name in NAMES[1:]:
        week = scenarios[name].model_dump()
        for section in ("weather", "tariff", "occupancy", "loads", "pv", "battery", "controller"):
            assert week[section] == year[section], (name, section)
        assert {**week["building"], "initial_temp_c": None} == {
            **year["building"],
            "initial_temp_c": None,
        }
        assert scenarios[name].time.n_steps == 7 * 96
    assert scenarios["chicago-heat-pump"].time.n_steps == 365 * 96  # 2025: no leap day


def test_the_heat_pump_covers_the_design_loss(scenarios):
    sc = scenarios["chicago-heat-pump"]
    # by hand: four walls of two 0.0333 K/W layers, floor 0.08 + 0.01, ceiling
    # 0.045 + 0.012, windows 0.0128 K/W, all in parallel between room and outdoor air
    ua_w_k = 4 / (2 * 0.0333) + 1 / 0.09 + 1 / 0.057 + 1 / 0.0128
    assert ua_w_k == pytest.approx(166.8, abs=0.05)
    # the discretised plant's steady state with the heat pump at 1 kW, no supply air, the
    # outdoor air at 0 and no gains: x = A x + H q, so the room settles 1000 W / UA above
    th = structure_of(sc).thermal
    assert th.h is not None
    x = solve(np.eye(len(th.node_names)) - th.a, th.h[:, 0] * 1.0)
    rise_k = x[th.node_names.index("room")]
    assert 1000.0 / rise_k == pytest.approx(ua_w_k, rel=1e-6)
    # 6.8 kW at 21 °C indoors and -20 °C outdoors; the 9 kW heat pump covers it
    assert ua_w_k * 41 / 1e3 == pytest.approx(6.84, abs=0.01)
    assert sc.building.zones["room"].heating.capacity_kw == 9.0


def test_the_five_room_year_is_the_generator_s_row_with_heat_pumps():
    from hvacsim.generators import row_of_rooms
    from hvacsim.scenario import validate_data

    sc = load_scenario(YEAR / "row-of-five-rooms.yaml")
    gen = validate_data(row_of_rooms(5))
    assert sc.building.nodes == gen.building.nodes
    assert sc.building.resistances_k_per_w == gen.building.resistances_k_per_w
    assert sc.battery == gen.battery and sc.pv == gen.pv and sc.tariff == gen.tariff
    for name, zone in sc.building.zones.items():
        assert zone.heating is not None and zone.heating.capacity_kw == 9.0
        assert zone.model_dump(exclude={"heating"}) == gen.building.zones[name].model_dump(
            exclude={"heating"}
        )
    assert sc.time.n_steps == 365 * 96
    assert (
        sc.weather.model_dump()
        == load_scenario(YEAR / "chicago-heat-pump.yaml").weather.model_dump()
    )
    assert sc.controller.reduction is not None and sc.controller.reduction.tolerance_k == 0.05
