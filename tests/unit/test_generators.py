"""hvacsim.generators.row_of_rooms: valid scenarios with n zones and the shared walls."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hvacsim.generators import room_name, row_of_rooms, shared_wall_name
from hvacsim.scenario import load_scenario, validate_data
from hvacsim.simulate import thermal_model

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


@pytest.mark.parametrize("n", [1, 2, 4, 16])
def test_row_of_rooms_validates_with_n_zones(n):
    sc = validate_data(row_of_rooms(n))
    b = sc.building
    assert list(b.zones) == [room_name(i) for i in range(n)]
    assert len(b.nodes) == 6 * n + 1
    assert b.hvac_power_max_kw == pytest.approx(8.0 * n)
    assert sc.battery is not None and sc.pv is not None
    assert sum(node.internal_gain_fraction for node in b.nodes.values()) == pytest.approx(1.0)


@pytest.mark.parametrize("n", [1, 3, 16])
def test_neighbours_share_one_wall_node(n):
    b = validate_data(row_of_rooms(n)).building
    ends: dict[str, set[str]] = {}
    for a, c, _ in b.resistances_k_per_w:
        ends.setdefault(a, set()).add(c)
        ends.setdefault(c, set()).add(a)
    shared = [k for k in b.nodes if k.startswith("wall_") and "outdoor" not in ends[k]]
    assert sorted(shared) == sorted(shared_wall_name(i) for i in range(n - 1))
    for i in range(n - 1):
        assert ends[shared_wall_name(i)] == {room_name(i), room_name(i + 1)}
    for i in range(n):  # rooms touch each other only through walls
        rooms = {x for x in ends[room_name(i)] if x.startswith("room_")}
        assert rooms == set()
        own = {f"wall_n_{i}", f"wall_s_{i}", f"floor_{i}", f"ceiling_{i}", "outdoor"}
        assert own <= ends[room_name(i)]


def test_one_room_is_the_paper_building():
    paper = thermal_model(load_scenario(SCENARIOS / "paper-occupancy-2.yaml"))
    row = thermal_model(validate_data(row_of_rooms(1)))
    rename = {"wall_n": "wall_n_0", "wall_s": "wall_s_0", "floor": "floor_0"}
    rename |= {"ceiling": "ceiling_0", "room": "room_0"}
    perm = [row.node_names.index(rename.get(k, k)) for k in paper.node_names]
    np.testing.assert_allclose(row.a[np.ix_(perm, perm)], paper.a, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(row.b[perm], paper.b, rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(row.e[perm], paper.e, rtol=1e-12, atol=1e-18)


def test_rejects_bad_sizes():
    for bad in (0, -1, 2.0, True):
        with pytest.raises(ValueError):
            row_of_rooms(bad)
