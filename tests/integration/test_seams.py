"""A plant and a controller written here, outside the package, plugged into ClosedLoop.

The toy plant is one room (a first-order model with its own explicit formula, which is
not hvacsim's RC network) that reports its room temperature only; the toy controller
is an on/off rule. Neither touches hvacsim's internals: they implement the Plant and
Controller protocols and nothing else.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hvacsim.controllers import Controller, register_controller
from hvacsim.plants import Plant
from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop
from hvacsim.system import Control, Decision, Disturbance, Measurement, Meter, StepData

DT_S = 900.0


class OneRoomPlant:
    """C dT/dt = (T_out − T)/R + a·I + Q_int + c_a u (T_s − T), exact over a step with
    everything held; a fan of 0.6 kW per kg/s, a chiller of COP 3."""

    node_names = ("room",)

    def __init__(self, temp_c: float = 26.0) -> None:
        self.c, self.r, self.a, self.ts = 4.0e6, 0.01, 2.0, 13.0
        self.t0 = temp_c
        self.temp_c = temp_c
        self.soc = None

    def _measure(self, meter: Meter | None = None) -> Measurement:
        return Measurement(room_temps_c=np.array([self.temp_c]), soc=None, meter=meter)

    def reset(self) -> Measurement:
        self.temp_c = self.t0
        return self._measure()

    def step(self, control: Control, truth: Disturbance) -> Measurement:
        u = float(control.flow_kg_s[0])
        g = 1.0 / self.r + 1005.0 * u  # W/K
        heat = truth.outdoor_temp_c / self.r + self.a * truth.solar_w_m2
        heat += truth.internal_gain_w + 1005.0 * u * self.ts
        t_eq = heat / g
        chiller = 1005.0 * u * (truth.outdoor_temp_c - self.ts) / 3.0 / 1000.0
        fan = 0.6 * u
        net = fan + chiller + truth.load_kw - truth.pv_kw
        meter = Meter(
            fan_power_kw=fan,
            chiller_power_kw=chiller,
            hvac_power_kw=fan + chiller,
            load_kw=truth.load_kw,
            pv_kw=truth.pv_kw,
            battery_power_kw=0.0,
            grid_power_kw=max(net, 0.0),
            pv_curtailed_kw=max(-net, 0.0),
        )
        self.temp_c = t_eq + (self.temp_c - t_eq) * math.exp(-g * DT_S / self.c)
        return self._measure(meter)

    def checkpoint(self) -> dict[str, np.ndarray]:
        return {"temp_c": np.asarray(self.temp_c)}

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        self.temp_c = float(saved["temp_c"])


class OnOff:
    """Full flow while the room is above the step's upper band, none otherwise."""

    def __init__(self) -> None:
        self.seen: list[StepData] = []

    def step(self, data: StepData) -> Decision:
        self.seen.append(data)
        hot = data.measurement.room_temps_c[0] > np.nan_to_num(data.temp_max_c[0, 0], nan=99.0)
        return Decision(
            control=Control(np.array([1.0 if hot else 0.0]), 0.0),
            plan=None,
            status="rule",
            iterations=None,
            objective=float("nan"),
            solve_time_s=0.0,
            solver_time_s=0.0,
        )

    def checkpoint(self) -> dict[str, np.ndarray]:
        return {}

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        pass


@pytest.fixture(scope="module")
def one_room_scenario(scenarios_dir):
    # the smoke scenario's period, tariff and profiles, without battery and PV
    return load_scenario(scenarios_dir / "smoke.yaml", ["battery=null", "pv=null"])


def test_the_toys_implement_the_protocols():
    assert isinstance(OneRoomPlant(), Plant)
    assert isinstance(OnOff(), Controller)


def test_a_toy_plant_and_controller_run_in_the_closed_loop(one_room_scenario):
    sc = one_room_scenario
    plant, ctl = OneRoomPlant(26.0), OnOff()
    loop = ClosedLoop(sc, plant=plant, controller=ctl)
    records = []
    while loop.k < loop.n_steps:
        records.append(loop.advance())
    assert len(records) == sc.time.n_steps == len(ctl.seen)
    # the controller saw exactly what the plant reported, step by step
    expected = 26.0
    for rec, data in zip(records, ctl.seen, strict=True):
        assert data.measurement is rec.measurement
        assert rec.measurement.room_temps_c[0] == pytest.approx(expected, abs=1e-12)
        t = rec.truth
        u = float(rec.decision.control.flow_kg_s[0])
        g = 100.0 + 1005.0 * u
        t_eq = (100.0 * t.outdoor_temp_c + 2.0 * t.solar_w_m2 + t.internal_gain_w + 13065 * u) / g
        expected = t_eq + (expected - t_eq) * math.exp(-g * DT_S / 4.0e6)
        # the loop bills the plant's meter
        m = rec.meter
        assert m.grid_power_kw == pytest.approx(max(m.hvac_power_kw + m.load_kw - m.pv_kw, 0))
        assert rec.cost == pytest.approx(rec.price_per_kwh * m.grid_power_kw * 0.25, rel=1e-12)
    assert loop.measurement.room_temps_c[0] == pytest.approx(expected, abs=1e-12)
    # the room started above the band, so the rule cooled at first
    assert records[0].decision.control.flow_kg_s[0] == 1.0


def test_the_loop_checkpoints_a_toy_plant(one_room_scenario):
    loop = ClosedLoop(one_room_scenario, plant=OneRoomPlant(), controller=OnOff())
    for _ in range(3):
        loop.advance()
    saved = loop.checkpoint()
    tail = [loop.advance().measurement.room_temps_c[0] for _ in range(4)]
    again = ClosedLoop(one_room_scenario, plant=OneRoomPlant(), controller=OnOff())
    again.restore(saved)
    assert again.k == 3
    assert [again.advance().measurement.room_temps_c[0] for _ in range(4)] == tail


def test_a_registered_controller_kind_is_built_by_name(one_room_scenario, monkeypatch):
    from hvacsim import controllers

    monkeypatch.setitem(
        controllers.CONTROLLERS, "thermostat", controllers.CONTROLLERS["thermostat"]
    )
    register_controller("thermostat", lambda scenario, structure, solver: OnOff())
    sc = one_room_scenario.model_copy(
        update={
            "controller": one_room_scenario.controller.model_copy(update={"kind": "thermostat"})
        }
    )
    assert isinstance(ClosedLoop(sc, plant=OneRoomPlant()).controller, OnOff)


def test_the_nl_empc_with_a_kalman_filter_controls_a_plant_it_does_not_model(scenarios_dir):
    """The MPC predicts with the smoke scenario's 7-node network but acts on the one-room
    toy plant, which reports its room only: the Kalman filter supplies the 7 nodes."""
    sc = load_scenario(
        scenarios_dir / "smoke.yaml",
        ["battery=null", "pv=null", "controller.estimator.kind=kalman"],
    )
    loop = ClosedLoop(sc, plant=OneRoomPlant(24.5))
    records = [loop.advance() for _ in range(loop.n_steps)]
    assert all(r.decision.status in ("optimal", "acceptable") for r in records)
    assert any(r.decision.control.flow_kg_s[0] > 0.01 for r in records)


def test_the_full_state_estimator_refuses_a_plant_that_reports_rooms_only(one_room_scenario):
    loop = ClosedLoop(one_room_scenario, plant=OneRoomPlant())
    with pytest.raises(ValueError, match="estimator.kind: kalman"):
        loop.advance()


def test_the_scenario_kinds_are_the_registered_ones():
    from typing import get_args

    from hvacsim.controllers import CONTROLLERS
    from hvacsim.plants import PLANTS
    from hvacsim.scenario import ControllerConfig, PlantConfig

    assert set(get_args(ControllerConfig.model_fields["kind"].annotation)) == set(CONTROLLERS)
    assert set(get_args(PlantConfig.model_fields["kind"].annotation)) == set(PLANTS)
