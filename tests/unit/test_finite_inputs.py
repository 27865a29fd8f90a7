"""NaN and infinity are refused wherever a number enters: the scenario's every numeric
key, the RC network's discretisation, CSV and EPW cells, and the KPIs of a trace.

The references are independent of the code under test: every numeric leaf of a full
scenario dump is mutated (no list of the schema's float fields is consulted), the ZOH
matrices are checked against the invariant that a uniform temperature stays uniform, and
the one-node network against its closed form e^{−τ/RC}.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hvacsim.errors import DataError, HvacsimError, ScenarioError, TraceError
from hvacsim.io.epw import EpwLocation, read_epw_steps, write_epw
from hvacsim.io.timeseries import read_csv_series
from hvacsim.kpis import bill_kpis, compute_kpis
from hvacsim.physics.rc_network import DiscretisationError, continuous_model, discretise
from hvacsim.scenario import load_scenario, validate_data

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
GOLDEN_SMOKE = ROOT / "tests" / "golden" / "traces" / "smoke.csv"
TZ = "America/Los_Angeles"

# smoke.yaml with every optional numeric key given: PVWatts with a site, the split
# battery, a thermostat set-point, the linearisation's operating point, a node's own
# initial temperature and warm-start options
EVERY_SECTION = [
    "pv={model: pvwatts, rated_kw: 4.0, tilt_deg: 20.0, azimuth_deg: 180.0, "
    "location: {latitude: 34.05, longitude: -118.24, altitude_m: 87.0}}",
    "battery={model: split, capacity_kwh: 6.0, soc_initial: 0.6, soc_min: 0.25, "
    "soc_max: 0.95, charge_max_kw: 1.5, discharge_max_kw: 1.5}",
    "controller.thermostat.setpoint_c=24.0",
    "controller.linearisation={flow_kg_s: 0.5, room_temp_c: 23.0, outdoor_temp_c: 30.0}",
    "building.nodes.floor.initial_temp_c=22.0",
    "controller.solver.warm_options={mu_init: 1.0e-6}",
    "occupancy.comfort_unoccupied_c=[15.0, 30.0]",
    "tariff.demand_charge_per_kw=2.0",
]


def numeric_leaves(data, path=()):
    """Yield the key path of every number (not a boolean) in raw scenario data."""
    if isinstance(data, dict):
        for k, v in data.items():
            yield from numeric_leaves(v, (*path, k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from numeric_leaves(v, (*path, i))
    elif isinstance(data, int | float) and not isinstance(data, bool):
        yield path


def full_dump(overrides: list[str]) -> dict:
    return load_scenario(SMOKE, overrides).to_dict()


BASES = {"smoke": full_dump([]), "every-section": full_dump(EVERY_SECTION)}
LEAVES = [(base, path) for base, data in BASES.items() for path in numeric_leaves(data)]


def test_the_dumps_hold_the_numbers_to_mutate():
    assert len(LEAVES) > 150
    keys = {".".join(map(str, p)) for _, p in LEAVES}
    for key in (
        "building.initial_temp_c",
        "building.cp_air_j_per_kg_k",
        "building.nodes.room.solar_aperture_m2",
        "building.zones.room.flow_max_kg_s",
        "pv.location.altitude_m",
        "battery.charge_efficiency",
        "forecast_error.std.outdoor_temp_c",
        "controller.thermostat.setpoint_c",
    ):
        assert key in keys


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
@pytest.mark.parametrize(
    ("base", "path"), LEAVES, ids=[f"{b}:{'.'.join(map(str, p))}" for b, p in LEAVES]
)
def test_every_numeric_key_refuses_a_non_finite_value(base, path, value):
    data = copy.deepcopy(BASES[base])
    node = data
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value
    with pytest.raises(ScenarioError) as info:
        validate_data(data, file="s.yaml")
    err = info.value
    dotted = ".".join(map(str, path))
    assert err.key is not None and (dotted + ".").startswith(err.key + "."), (err.key, dotted)
    assert "s.yaml" in str(err)


@pytest.mark.parametrize(
    ("override", "key"),
    [
        ("building.initial_temp_c=.nan", "building.initial_temp_c"),
        ("building.cp_air_j_per_kg_k=.inf", "building.cp_air_j_per_kg_k"),
        ("building.nodes.room.solar_aperture_m2=.inf", "building.nodes.room.solar_aperture_m2"),
        ("occupancy.internal_gain_w.occupied=.inf", "occupancy.internal_gain_w.occupied"),
        ("building.zones.room.flow_max_kg_s=.inf", "building.zones.room.flow_max_kg_s"),
        ("building.zones.room.fan_rated_power_w=.inf", "building.zones.room.fan_rated_power_w"),
        ("loads.inflexible_kw.occupied=.inf", "loads.inflexible_kw.occupied"),
        ("pv.rated_kw=.inf", "pv.rated_kw"),
        ("forecast_error.std.outdoor_temp_c=.inf", "forecast_error.std.outdoor_temp_c"),
        ("battery.capacity_kwh=1e400", "battery.capacity_kwh"),
    ],
)
def test_the_reported_non_finite_overrides_are_refused(override, key):
    with pytest.raises(ScenarioError) as info:
        load_scenario(SMOKE, [override])
    assert info.value.key == key
    assert "finite number" in str(info.value)


# ------------------------------------------------------------ the RC network's ZOH
def one_node(c_j_per_k: float, r_k_per_w: float = 0.0333):
    return continuous_model(
        {"room": c_j_per_k}, [("room", "outdoor", r_k_per_w)], {}, {}, ["room"], 1005.0
    )


@pytest.mark.parametrize("c", [1e3, 1.0, 1e-3])
def test_a_fast_node_discretises_to_its_closed_form(c):
    # C dT/dt = (T_out − T)/R: A = e^{−τ/RC}, E_out = 1 − A (here A underflows to 0 or not)
    d = discretise(one_node(c), 900.0)
    a = math.exp(-900.0 / (0.0333 * c))
    assert d.a[0, 0] == pytest.approx(a, abs=1e-7)
    assert d.e[0, 0] == pytest.approx(1.0 - a, abs=1e-7)


def uniform_temperature_error(model) -> float:
    """Largest |row sum of [A, E_out] − 1|: a uniform temperature must stay uniform."""
    return float(np.abs(model.a.sum(axis=1) + model.e[:, 0] - 1.0).max())


@pytest.mark.parametrize(
    "override",
    [
        "building.nodes.room.capacitance_j_per_k=1e-300",
        "building.nodes.room.capacitance_j_per_k=1e-30",
        # finite matrices, but the ZOH has lost a uniform temperature's invariance
        "building.nodes.room.capacitance_j_per_k=1e-12",
        "building.nodes.room.capacitance_j_per_k=1e-8",
    ],
)
def test_a_node_too_fast_for_floating_point_is_refused(override):
    with pytest.raises(ScenarioError) as info:
        load_scenario(SMOKE, [override])
    err = info.value
    assert err.key == "building.nodes.room"
    assert "time constant" in str(err)


def test_a_tiny_resistance_is_refused_at_the_node_it_joins():
    sc = load_scenario(SMOKE)
    rows = [list(r) for r in sc.building.resistances_k_per_w]
    rows[0][2] = 1e-300  # wall_n – outdoor
    text = "[" + ", ".join(f"[{a}, {b}, {r!r}]" for a, b, r in rows) + "]"
    with pytest.raises(ScenarioError) as info:
        load_scenario(SMOKE, [f"building.resistances_k_per_w={text}"])
    assert info.value.key == "building.nodes.wall_n"


def test_the_discretisation_error_names_the_fast_node():
    # a wall of 1 MJ/K behind a room of 1e-30 J/K: the room is the node at fault
    network = continuous_model(
        {"wall": 1e6, "room": 1e-30},
        [("wall", "outdoor", 0.03), ("wall", "room", 0.03), ("room", "outdoor", 0.01)],
        {"wall": 1.0},
        {"room": 1.0},
        ["room"],
        1005.0,
    )
    with pytest.raises(DiscretisationError) as info:
        discretise(network, 900.0)
    assert info.value.node == "room"
    # its time constant, C / ΣG = 1e-30 / (1/0.03 + 1/0.01), by hand
    assert f"{1e-30 / (1 / 0.03 + 1 / 0.01):.3g} s" in str(info.value)


def test_the_shipped_networks_keep_a_uniform_temperature():
    # the bound of the check is far from what the shipped scenarios reach
    for path in sorted((ROOT / "scenarios").glob("*.yaml")):
        if path.name == "paper-table.yaml":  # a sweep
            continue
        from hvacsim.simulate import thermal_model

        assert uniform_temperature_error(thermal_model(load_scenario(path))) < 1e-12


# ------------------------------------------------------------------------ CSV cells
def weather_csv(tmp_path: Path, bad_row: int, column: str, cell: str) -> Path:
    times = pd.date_range("2026-07-15 00:00", periods=8, freq="15min", tz=TZ)
    lines = ["time,outdoor_temp_c,solar_w_m2"]
    for k, t in enumerate(times):
        temp, solar = "20.0", "100.0"
        if k == bad_row:
            temp, solar = (cell, solar) if column == "outdoor_temp_c" else (temp, cell)
        lines.append(f"{t.isoformat()},{temp},{solar}")
    p = tmp_path / "w.csv"
    p.write_text("\n".join(lines) + "\n")
    return p


@pytest.mark.parametrize("cell", ["inf", "-inf", "1e400", "Infinity"])
@pytest.mark.parametrize("column", ["outdoor_temp_c", "solar_w_m2"])
def test_a_csv_cell_that_is_not_finite_is_refused(tmp_path, cell, column):
    p = weather_csv(tmp_path, 3, column, cell)
    index = pd.date_range("2026-07-15 00:00", periods=4, freq="15min", tz=TZ)
    with pytest.raises(DataError) as info:
        read_csv_series(
            str(p), ["outdoor_temp_c", "solar_w_m2"], index, pd.Timedelta("15min"), "weather.csv"
        )
    text = str(info.value)
    assert str(p) in text and "key 'weather.csv'" in text
    assert f"column '{column}'" in text
    assert "2026-07-15T00:45:00-07:00" in text  # the first bad row's time
    assert "not a finite number" in text


def test_a_missing_csv_cell_names_its_column_and_time(tmp_path):
    p = weather_csv(tmp_path, 2, "solar_w_m2", "")
    index = pd.date_range("2026-07-15 00:00", periods=4, freq="15min", tz=TZ)
    with pytest.raises(DataError) as info:
        read_csv_series(
            str(p), ["outdoor_temp_c", "solar_w_m2"], index, pd.Timedelta("15min"), "weather.csv"
        )
    text = str(info.value)
    assert "missing or non-numeric value" in text
    assert "column 'solar_w_m2'" in text and "2026-07-15T00:30:00-07:00" in text


def test_the_first_bad_cell_is_the_one_named(tmp_path):
    times = pd.date_range("2026-07-15 00:00", periods=8, freq="15min", tz=TZ)
    cells = {2: ("20.0", "inf"), 5: ("inf", "100.0")}
    lines = ["time,outdoor_temp_c,solar_w_m2"] + [
        f"{t.isoformat()},{','.join(cells.get(k, ('20.0', '100.0')))}" for k, t in enumerate(times)
    ]
    p = tmp_path / "w.csv"
    p.write_text("\n".join(lines) + "\n")
    index = times[:4]
    with pytest.raises(DataError) as info:
        read_csv_series(
            str(p), ["outdoor_temp_c", "solar_w_m2"], index, pd.Timedelta("15min"), "weather.csv"
        )
    assert "column 'solar_w_m2'" in str(info.value) and "T00:30:00" in str(info.value)


# ------------------------------------------------------------------------ EPW cells
UTC0 = EpwLocation("Nowhere", "-", "XX", "test", "000000", 10.0, 20.0, 0.0, 5.0)


def tiny_epw(tmp_path: Path, temps, name="t.epw", location=UTC0) -> Path:
    idx = pd.date_range("2026-03-01 00:00", periods=len(temps), freq="1h", tz="UTC")
    n = len(temps)
    df = pd.DataFrame(
        {
            "temp_air": temps,
            "ghi": np.zeros(n),
            "dni": np.zeros(n),
            "dhi": np.zeros(n),
            "wind_speed": np.full(n, 3.0),
        },
        index=idx,
    )
    return write_epw(tmp_path / name, df, location)


@pytest.mark.parametrize("cell", ["inf", "-inf", "nan", "1e400"])
def test_an_epw_cell_that_is_not_finite_is_refused(tmp_path, cell):
    p = tiny_epw(tmp_path, [10.0] * 6)
    lines = p.read_text().splitlines()
    fields = lines[8 + 2].split(",")  # the third record: 2026-03-01, hour 3
    fields[6] = cell  # dry-bulb temperature
    lines[8 + 2] = ",".join(fields)
    p.write_text("\n".join(lines) + "\n")
    index = pd.date_range("2026-03-01 01:00", periods=4, freq="15min", tz="UTC")
    with pytest.raises(DataError) as info:
        read_epw_steps(str(p), index, pd.Timedelta("15min"))
    text = str(info.value)
    assert str(p) in text and "key 'weather.epw'" in text
    assert "temp_air" in text and "not a finite number" in text
    assert "line 11" in text and "2026-03-01 hour 3" in text


def test_an_epw_location_that_is_not_finite_is_refused(tmp_path):
    p = tiny_epw(tmp_path, [10.0] * 6)
    text = p.read_text().replace(
        "LOCATION,Nowhere,-,XX,test,000000,10.00,20.00,0.0,5.0",
        "LOCATION,Nowhere,-,XX,test,000000,10.00,20.00,0.0,inf",
    )
    p.write_text(text)
    index = pd.date_range("2026-03-01 01:00", periods=4, freq="15min", tz="UTC")
    with pytest.raises(DataError) as info:
        read_epw_steps(str(p), index, pd.Timedelta("15min"))
    assert "elevation" in str(info.value) and "finite" in str(info.value)


# --------------------------------------------------------------------------- KPIs
def golden_trace() -> pd.DataFrame:
    """The smoke run's recorded trace, with the wall-time columns it leaves out."""
    t = pd.read_csv(GOLDEN_SMOKE)
    for col in ("solve_time_s", "solver_time_s", "ipopt_time_s"):
        t[col] = 0.1
    return t


def test_the_golden_trace_is_summarised():
    t = golden_trace()
    k = compute_kpis(t, 0.25, ["room"])
    assert k["hvac_energy_kwh"] == pytest.approx(t["hvac_power_kw"].sum() * 0.25, rel=1e-12)


@pytest.mark.parametrize(
    ("column", "value"),
    [
        ("temp_room_c", math.nan),
        ("hvac_power_kw", math.nan),
        ("chiller_power_kw", math.inf),
        ("grid_power_kw", -math.inf),
        ("cost", math.nan),
        ("comfort_violation_room_k", math.inf),
        ("flow_room_kg_s", math.nan),
    ],
)
def test_kpis_refuse_a_trace_with_a_non_finite_value(column, value):
    t = golden_trace()
    t.loc[5:, column] = value
    with pytest.raises(TraceError) as info:
        compute_kpis(t, 0.25, ["room"])
    text = str(info.value)
    assert isinstance(info.value, HvacsimError)
    assert f"'{column}'" in text and "step 5" in text and t["time"].iloc[5] in text


def test_the_bill_refuses_a_non_finite_grid_power():
    t = golden_trace()
    t.loc[2, "grid_power_kw"] = math.inf
    with pytest.raises(TraceError) as info:
        bill_kpis(t, 2.0, "run", TZ, 0.25, 0.25)
    assert "'grid_power_kw'" in str(info.value) and "step 2" in str(info.value)
