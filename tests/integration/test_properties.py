"""Property-based tests: random valid scenarios, a few closed-loop steps each, and the
invariants that every trace must satisfy whatever the building, tariff or equipment."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hvacsim.physics import battery as battery_model
from hvacsim.physics import hvac
from hvacsim.runner import trace_row
from hvacsim.scenario import validate_data
from hvacsim.simulate import ClosedLoop, thermal_model

CLOCK = [f"{h:02d}:00" for h in range(25)]


@st.composite
def scenarios(draw):
    n_zones = draw(st.integers(1, 5))
    rooms = [f"room{i}" for i in range(n_zones)]
    nodes, resistances, zones = {}, [], {}
    pos = st.floats(0.005, 0.1)
    for r in rooms:
        wall = f"wall_{r}"
        nodes[wall] = {
            "capacitance_j_per_k": draw(st.floats(1e6, 2e7)),
            "solar_aperture_m2": draw(st.floats(0, 2)),
        }
        nodes[r] = {
            "capacitance_j_per_k": draw(st.floats(3e5, 5e6)),
            "solar_aperture_m2": draw(st.floats(0, 4)),
            "internal_gain_fraction": 1.0 / n_zones,
        }
        resistances += [[wall, "outdoor", draw(pos)], [wall, r, draw(pos)]]
        if draw(st.booleans()):
            resistances.append([r, "outdoor", draw(pos)])
        flow_max = draw(st.floats(0.2, 1.5))
        zones[r] = {
            "supply_air_temp_c": draw(st.floats(10, 16)),
            "flow_min_kg_s": 0.0,
            "flow_max_kg_s": flow_max,
            "fan_rated_power_w": draw(st.floats(50, 900)),
            "fan_rated_flow_kg_s": flow_max,
        }
    for a, b in zip(rooms, rooms[1:], strict=False):  # shared walls
        resistances.append([a, b, draw(pos)])
    cuts = sorted(draw(st.sets(st.integers(1, 23), min_size=0, max_size=4)))
    bounds = [0, *cuts, 24]
    prices = [draw(st.floats(0.0, 0.5)) for _ in bounds[1:]]
    spans = zip(bounds[:-1], bounds[1:], prices, strict=True)
    tou = [[CLOCK[a], CLOCK[b], p] for a, b, p in spans]
    start_h = draw(st.integers(0, 23))
    occ_a = draw(st.integers(0, 22))
    occ_b = draw(st.integers(occ_a + 1, 24))
    data = {
        "name": "random",
        "time": {
            "start": f"2026-07-15 {start_h:02d}:00",
            "timezone": draw(st.sampled_from(["UTC", "Europe/Paris", "America/Los_Angeles"])),
            "step": "15min",
            "duration": draw(st.sampled_from(["30min", "45min"])),
        },
        "building": {
            "cp_air_j_per_kg_k": 1005.0,
            "cop": draw(st.floats(2.0, 6.0)),
            "return_ratio": draw(st.floats(0.0, 0.8)),
            "hvac_power_max_kw": draw(st.floats(2.0, 20.0)),
            "initial_temp_c": draw(st.floats(20.0, 30.0)),
            "nodes": nodes,
            "resistances_k_per_w": resistances,
            "zones": zones,
        },
        "occupancy": {
            "occupied": [[CLOCK[occ_a], CLOCK[occ_b]]],
            "comfort_occupied_c": [21.0, 25.0],
            "comfort_unoccupied_c": draw(st.sampled_from([None, [16.0, 30.0]])),
            "internal_gain_w": {
                "occupied": draw(st.floats(0, 2000)),
                "unoccupied": draw(st.floats(0, 500)),
            },
        },
        "weather": {"builtin": "paper-summer-day"},
        "tariff": {"currency": "USD", "tou": tou},
        "loads": {
            "inflexible_kw": {
                "occupied": draw(st.floats(0, 3)),
                "unoccupied": draw(st.floats(0, 1)),
            }
        },
        "pv": {"rated_kw": draw(st.floats(0, 8))},
        "forecast_error": {
            "seed": draw(st.integers(0, 2**31)),
            "std": {
                "outdoor_temp_c": draw(st.floats(0, 3)),
                "solar_w_m2": draw(st.floats(0, 50)),
                "internal_gain_w": draw(st.floats(0, 50)),
                "load_kw": draw(st.floats(0, 0.3)),
            },
        },
        "controller": {"horizon": draw(st.sampled_from(["1h", "2h"]))},
    }
    if draw(st.booleans()):
        lo = draw(st.floats(0.0, 0.4))
        hi = draw(st.floats(0.6, 1.0))
        model = draw(st.sampled_from(["paper", "split"]))
        data["battery"] = {
            "model": model,
            "capacity_kwh": draw(st.floats(1, 20)),
            "soc_initial": draw(st.floats(lo, hi)),
            "soc_min": lo,
            "soc_max": hi,
            "charge_max_kw": draw(st.floats(0.5, 5)),
            "discharge_max_kw": draw(st.floats(0.5, 5)),
            "decay_per_step": draw(st.floats(0, 1e-3)),
        }
    return validate_data(data)


@settings(
    max_examples=30,
    derandomize=True,  # the same examples on every run, so that CI is reproducible
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(scenarios())
def test_invariants_hold_on_random_scenarios(sc):
    loop = ClosedLoop(sc)
    model = thermal_model(sc)
    zone_names = list(sc.building.zones)
    zones = list(sc.building.zones.values())
    ts = np.array([z.supply_air_temp_c for z in zones])
    dt_h = sc.time.dt_s / 3600
    rows, records = [], []
    while loop.k < loop.n_steps:
        rec = loop.advance()
        records.append(rec)
        rows.append(trace_row(rec, loop))
    final = loop.state
    for i, (rec, row) in enumerate(zip(records, rows, strict=True)):
        # every row complete, no NaN except where there is nothing (no battery, no band)
        for key, value in row.items():
            if key in ("soc", "temp_min_c", "temp_max_c", "objective", "ipopt_time_s"):
                continue
            assert value is not None and not (isinstance(value, float) and np.isnan(value)), key
        m = rec.meter
        balance = m.hvac_power_kw + m.load_kw + m.battery_power_kw - m.pv_kw + m.pv_curtailed_kw
        assert abs(m.grid_power_kw - balance) < 1e-9
        assert m.grid_power_kw >= 0 and m.pv_curtailed_kw >= 0
        assert abs(rec.cost - rec.price_per_kwh * m.grid_power_kw * dt_h) < 1e-12
        u = rec.decision.control.flow_kg_s
        for z, zone in enumerate(zones):
            assert zone.flow_min_kg_s - 1e-8 <= u[z] <= zone.flow_max_kg_s + 1e-8
        # metered powers from the recorded flows and the true outdoor temperature
        fan = hvac.fan_power_kw(
            u, [z.fan_rated_power_w for z in zones], [z.fan_rated_flow_kg_s for z in zones]
        ).sum()
        assert abs(m.fan_power_kw - fan) < 1e-9
        rooms = rec.state.temps_c[model.zone_index]
        chiller = hvac.chiller_power_kw(
            u,
            rooms,
            rec.truth.outdoor_temp_c,
            ts,
            sc.building.cp_air_j_per_kg_k,
            sc.building.cop,
            sc.building.return_ratio,
        )
        assert abs(m.chiller_power_kw - chiller) < 1e-9
        # the plant's next state from the recorded control and the true disturbance
        nxt = records[i + 1].state if i + 1 < len(records) else final
        v = u * (ts - rooms)
        d = np.array([rec.truth.outdoor_temp_c, rec.truth.solar_w_m2, rec.truth.internal_gain_w])
        expected = model.a @ rec.state.temps_c + model.b @ v + model.e @ d
        np.testing.assert_allclose(nxt.temps_c, expected, atol=1e-9)
        bat = sc.battery
        if bat is None:
            assert rec.state.soc is None and m.battery_power_kw == 0.0
            continue
        if bat.model == "paper":
            soc = battery_model.soc_next_paper(
                rec.state.soc,
                m.battery_power_kw,
                dt_h,
                bat.capacity_kwh,
                bat.efficiency,
                bat.decay_per_step,
            )
        else:
            ch, dis = battery_model.split_net_power(m.battery_power_kw)
            soc = battery_model.soc_next_split(
                rec.state.soc,
                ch,
                dis,
                dt_h,
                bat.capacity_kwh,
                bat.charge_efficiency,
                bat.discharge_efficiency,
                bat.decay_per_step,
            )
        assert abs(nxt.soc - soc) < 1e-12
        if not rec.decision.failed:
            assert -bat.discharge_max_kw - 1e-7 <= m.battery_power_kw <= bat.charge_max_kw + 1e-7
            # optimal plans keep the SOC in bounds (up to the solver's bound relaxation
            # and self-discharge of an idle battery at its lower bound)
            assert bat.soc_min - 1e-6 <= nxt.soc <= bat.soc_max + 1e-6
    assert [r["step"] for r in rows] == list(range(loop.n_steps))
    assert len(zone_names) == len(zones)
