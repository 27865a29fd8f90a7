"""Scenario generators: scenario data (plain dicts, as read from YAML) built by code.

:func:`row_of_rooms` makes buildings of any number of zones for the scaling benchmark
(benchmarks/bench.py) and for experiments. Its output validates with
:func:`hvacsim.scenario.validate_data`.
"""

from __future__ import annotations

from typing import Any

# The paper building's envelope (scenarios/paper-occupancy-2.yaml, scenarios/README.md):
# every room of the row gets the same room node, floor, ceiling and outer wall layers.
WALL_C_J_PER_K = 5.0e6
WALL_R_K_PER_W = 0.0333  # each layer: outdoor–wall and wall–room
FLOOR_C_J_PER_K = 1.2e7
CEILING_C_J_PER_K = 8.0e6
ROOM_C_J_PER_K = 2.0e6
APERTURE_M2 = {"n": 0.6, "e": 0.9, "s": 0.9, "w": 0.9, "ceiling": 2.5, "room": 4.0}


def room_name(i: int) -> str:
    """Return the node (and zone) name of room ``i`` (0-based) of a row."""
    return f"room_{i}"


def shared_wall_name(i: int) -> str:
    """Return the node name of the wall between room ``i`` and room ``i + 1``."""
    return f"wall_{i}_{i + 1}"


def row_of_rooms(
    n_zones: int,
    *,
    horizon: str = "24h",
    start: str = "2026-07-15 00:00",
    duration: str = "24h",
    battery: bool = True,
    pv: bool = True,
) -> dict[str, Any]:
    """Build the scenario data of rooms in a row (west to east), each with its own supply air.

    Every room is the paper's room (scenarios/paper-occupancy-2.yaml): its own north and
    south outer walls, floor and ceiling, windows to the outdoor air. Neighbours share one
    wall node (``wall_<i>_<i+1>``, joined to both rooms and not to the outdoor air); the
    first room has a west and the last an east outer wall. ``row_of_rooms(1)`` is the paper
    building (the same network under other node names). That is 6 n + 1 nodes for n rooms.

    What scales with n: internal gains (each room gets 1/n of them, so each has the paper
    room's), inflexible loads, ``hvac_power_max_kw`` (8 kW per room), PV (4 kW per room)
    and the battery (6 kWh and ±1.5 kW per room). Occupancy pattern 2 of the paper
    (06:00–18:00), its TOU tariff, weather and forecast error.

    Parameters
    ----------
    n_zones
        The number of rooms n, at least 1.
    horizon
        ``controller.horizon``, a duration such as ``"24h"``.
    start
        ``time.start``, local wall-clock time in America/Los_Angeles.
    duration
        ``time.duration``.
    battery, pv
        False leaves the battery or the PV out.

    Returns
    -------
    dict
        The scenario as :func:`hvacsim.scenario.validate_data` takes it.

    Raises
    ------
    ValueError
        If ``n_zones`` is not a positive integer.
    """
    if not isinstance(n_zones, int) or isinstance(n_zones, bool) or n_zones < 1:
        raise ValueError(f"n_zones must be a positive integer, found {n_zones!r}")
    n = n_zones
    nodes: dict[str, dict[str, Any]] = {}
    res: list[list[Any]] = []
    zones: dict[str, dict[str, Any]] = {}

    def outer_wall(name: str, room: str, aperture: float) -> None:
        nodes[name] = {"capacitance_j_per_k": WALL_C_J_PER_K, "solar_aperture_m2": aperture}
        res.append([name, "outdoor", WALL_R_K_PER_W])
        res.append([name, room, WALL_R_K_PER_W])

    for i in range(n):
        room = room_name(i)
        outer_wall(f"wall_n_{i}", room, APERTURE_M2["n"])
        outer_wall(f"wall_s_{i}", room, APERTURE_M2["s"])
        if i == 0:
            outer_wall("wall_w", room, APERTURE_M2["w"])
        if i == n - 1:
            outer_wall("wall_e", room, APERTURE_M2["e"])
        nodes[f"floor_{i}"] = {"capacitance_j_per_k": FLOOR_C_J_PER_K}
        res += [[f"floor_{i}", "outdoor", 0.08], [f"floor_{i}", room, 0.01]]
        nodes[f"ceiling_{i}"] = {
            "capacitance_j_per_k": CEILING_C_J_PER_K,
            "solar_aperture_m2": APERTURE_M2["ceiling"],
        }
        res += [[f"ceiling_{i}", "outdoor", 0.045], [f"ceiling_{i}", room, 0.012]]
        if i > 0:  # the wall shared with the room to the west
            wall = shared_wall_name(i - 1)
            nodes[wall] = {"capacitance_j_per_k": WALL_C_J_PER_K}
            res += [[wall, room_name(i - 1), WALL_R_K_PER_W], [wall, room, WALL_R_K_PER_W]]
        nodes[room] = {
            "capacitance_j_per_k": ROOM_C_J_PER_K,
            "solar_aperture_m2": APERTURE_M2["room"],
            "internal_gain_fraction": 1.0 / n,
        }
        res.append([room, "outdoor", 0.0128])  # windows + infiltration
        zones[room] = {
            "supply_air_temp_c": 13.0,
            "flow_min_kg_s": 0.0,
            "flow_max_kg_s": 1.0,
            "fan_rated_power_w": 600.0,
            "fan_rated_flow_kg_s": 1.0,
        }

    data: dict[str, Any] = {
        "name": f"row-of-rooms-{n}",
        "description": f"{n} rooms in a row sharing walls, each with its own supply air "
        "(hvacsim.generators.row_of_rooms)",
        "time": {
            "start": start,
            "timezone": "America/Los_Angeles",
            "step": "15min",
            "duration": duration,
        },
        "building": {
            "cp_air_j_per_kg_k": 1005.0,
            "cop": 3.5,
            "return_ratio": 0.0,
            "hvac_power_max_kw": 8.0 * n,
            "initial_temp_c": 23.5,
            "nodes": nodes,
            "resistances_k_per_w": res,
            "zones": zones,
        },
        "occupancy": {
            "occupied": [["06:00", "18:00"]],
            "comfort_occupied_c": [21.0, 25.0],
            "comfort_unoccupied_c": None,
            "internal_gain_w": {"occupied": 500.0 * n, "unoccupied": 150.0 * n},
        },
        "weather": {"builtin": "paper-summer-day"},
        "tariff": {
            "currency": "USD",
            "tou": [
                ["00:00", "07:00", 0.10],
                ["07:00", "17:00", 0.14],
                ["17:00", "21:00", 0.22],
                ["21:00", "22:00", 0.14],
                ["22:00", "24:00", 0.10],
            ],
        },
        "loads": {"inflexible_kw": {"occupied": 1.0 * n, "unoccupied": 0.3 * n}},
        "forecast_error": {
            "seed": 7,
            "std": {"outdoor_temp_c": 1.4142, "solar_w_m2": 1.4142, "internal_gain_w": 1.4142},
        },
        "controller": {
            "kind": "nl-empc",
            "horizon": horizon,
            "horizon_mode": "receding",
            "comfort_penalty_per_kh": 10.0,
            "solver": {"name": "cyipopt", "options": {"tol": 1.0e-8}},
        },
    }
    if pv:
        data["pv"] = {"rated_kw": 4.0 * n}
    if battery:
        data["battery"] = {
            "model": "paper",
            "capacity_kwh": 6.0 * n,
            "soc_initial": 0.25,
            "soc_min": 0.25,
            "soc_max": 0.95,
            "charge_max_kw": 1.5 * n,
            "discharge_max_kw": 1.5 * n,
            "efficiency": 0.95,
            "decay_per_step": 1.0e-4,
        }
    return data
