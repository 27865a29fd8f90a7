"""The closed loop: ``data = loop.forecast()``, ``controller.step(data)``, ``plant.step(u, truth)``.

Read as the control engineer's sentence: the loop hands the controller the plant's
measurement and the forecast of the window, applies the controller's control to the
plant under the true disturbances, and records what the meters saw.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field, fields

import numpy as np
import pandas as pd

from hvacsim.components.heat_pump import HeatPumps
from hvacsim.controllers import Controller, make_controller
from hvacsim.errors import HvacsimError
from hvacsim.kpis import band_violation_k, billing_periods
from hvacsim.physics import rc_network
from hvacsim.plants import Plant, make_plant
from hvacsim.profiles import DISTURBANCE_COLUMNS, Profiles, build_profiles
from hvacsim.scenario import Scenario
from hvacsim.system import (
    Control,
    Decision,
    Disturbance,
    Measurement,
    Meter,
    Plan,
    StepData,
    Structure,
)

__all__ = ["CHECKPOINT_FORMAT", "ClosedLoop", "StepRecord", "structure_of", "thermal_model"]

# what a checkpoint holds; 2: the measurement, plant.* and controller.* (with the plant,
# estimator and controller protocols); 3: the plant keeps its equipment's limits and
# reports the supply air it delivered (trace.csv's supply_temp_<zone>_c and
# battery_power_kw_commanded); 4: the heat pumps' heat in the measurement's applied control
# and meter, and in the controllers' plans
CHECKPOINT_FORMAT = 4

log = logging.getLogger(__name__)


def thermal_model(scenario: Scenario) -> rc_network.DiscreteModel:
    """Return the building's discretised RC network."""
    return rc_network.discretise(scenario.building.network(), scenario.time.dt_s)


def structure_of(scenario: Scenario) -> Structure:
    """Return the building, its equipment and the controller's window of a scenario."""
    b = scenario.building
    return Structure(
        thermal=thermal_model(scenario),
        horizon_steps=scenario.horizon_steps,
        air_handler=b.air_handler(),
        battery=scenario.battery,
        comfort_penalty_per_kh=scenario.controller.comfort_penalty_per_kh,
        demand_charge_per_kw=scenario.tariff.demand_charge_per_kw,
        move_penalty_per_kg2_s2=scenario.controller.move_penalty_per_kg2_s2,
        heat_pumps=HeatPumps.of_zones({z: c.heating for z, c in b.zones.items()}),
        chiller_cop=b.chiller_cop(),
    )


@dataclass
class StepRecord:
    """What one closed-loop step produced (a trace row, before formatting)."""

    step: int
    measurement: Measurement  # at the start of the step
    decision: Decision
    meter: Meter
    truth: Disturbance
    forecast: Disturbance
    price_per_kwh: float
    cost: float
    comfort_violation_k: np.ndarray = field(default_factory=lambda: np.zeros(0))
    applied: Control | None = None  # what the plant applied over the step


class ClosedLoop:
    """A scenario's receding-horizon simulation, advanced one step at a time.

    Parameters
    ----------
    scenario
        The validated scenario: the period, profiles, tariff and comfort bands, and the
        plant and controller unless given.
    solver
        An :class:`~hvacsim.mpc.solver.IpoptSolver` for the scenario's controller instead
        of the configured one (tests inject failing solvers this way).
    plant
        A :class:`~hvacsim.plants.Plant` to use instead of the scenario's.
    controller
        A :class:`~hvacsim.controllers.base.Controller` to use instead of the scenario's.
    """

    def __init__(
        self,
        scenario: Scenario,
        solver=None,
        *,
        plant: Plant | None = None,
        controller: Controller | None = None,
    ) -> None:
        self.scenario = scenario
        self.structure = structure_of(scenario)
        self.profiles: Profiles = build_profiles(scenario)
        # what the controller is told: the forecast-error model's window, or the truth itself
        self.perfect = scenario.controller.forecast == "perfect"
        self.plant: Plant = (
            plant
            if plant is not None
            else make_plant(scenario, self.structure, scenario.plant.kind)
        )
        self.controller: Controller = (
            controller
            if controller is not None
            else make_controller(scenario, self.structure, solver)
        )
        self.measurement: Measurement = self.plant.reset()
        self.k = 0
        self.n_steps = scenario.time.n_steps
        self.first_plan: Plan | None = None
        self.first_data: StepData | None = None
        self.billing_period = billing_periods(self.profiles.index, scenario.tariff.billing_period)
        # each step's count of steps from its day's start (local midnight)
        idx = self.profiles.index
        self.step_of_day = np.asarray(
            (idx - idx.normalize()) // pd.Timedelta(seconds=self.structure.thermal.dt_s), dtype=int
        )
        # the highest grid power metered so far in the billing period of the last step [kW]
        # (the demand charge's peak; a new period starts from 0)
        self.peak_kw = 0.0

    def window(self) -> int:
        """Return the number of steps in the current prediction window."""
        if self.scenario.controller.horizon_mode == "shrinking":
            return self.n_steps - self.k
        return self.scenario.horizon_steps

    def forecast(self) -> StepData:
        """Return the controller's view at the current step: measurement and forecast."""
        k, w, p = self.k, self.window(), self.profiles
        sl = slice(k, k + w)
        fc = p.truth.iloc[sl] if self.perfect else p.told(k, w)
        m = self.structure.n_zones
        band = slice(k + 1, k + w + 1)
        dist = fc[list(DISTURBANCE_COLUMNS)].to_numpy(float)
        margin = self.scenario.controller.comfort_margin_k
        if np.isnan(dist).any() or fc[["load_kw", "pv_kw"]].isna().any().any():
            raise RuntimeError(f"profiles do not cover the window of step {k}")
        if np.isnan(p.price_per_kwh[sl]).any():
            raise RuntimeError(f"prices do not cover the window of step {k}")
        period = self.billing_period
        same = period[k : k + w] == period[k]
        billed = (same & (np.arange(k, k + w) < self.n_steps)).astype(float)
        same_period = k > 0 and period[k - 1] == period[k]
        occupied = p.occupied_fraction if p.occupied_fraction is not None else p.occupied
        return StepData(
            measurement=self.measurement,
            disturbances=dist,
            price_per_kwh=p.price_per_kwh[sl].copy(),
            load_kw=fc["load_kw"].to_numpy(float),
            pv_kw=fc["pv_kw"].to_numpy(float),
            temp_min_c=np.tile(p.temp_min_c[band][:, None] + margin, (1, m)),
            temp_max_c=np.tile(p.temp_max_c[band][:, None] - margin, (1, m)),
            occupied=np.asarray(occupied[sl], dtype=float),
            peak_so_far_kw=self.peak_kw if same_period else 0.0,
            demand_billed=billed,
            steps_to_end=self.n_steps - k,
            step_of_day=int(self.step_of_day[k]),
        )

    def advance(self) -> StepRecord:
        """Solve, apply the first control to the plant with the true disturbance, record."""
        k, p = self.k, self.profiles
        if k >= self.n_steps:
            raise RuntimeError(f"the run has ended: all {self.n_steps} steps are done")
        data = self.forecast()
        decision = self.controller.step(data)
        if k == 0:
            self.first_plan, self.first_data = decision.plan, data
        truth = Disturbance(**{c: float(p.truth.iloc[k][c]) for c in _DIST_FIELDS})
        told = zip(DISTURBANCE_COLUMNS, data.disturbances[0], strict=True)
        fcst = Disturbance(  # what the controller was told of this step
            **{c: float(v) for c, v in told},
            load_kw=float(data.load_kw[0]),
            pv_kw=float(data.pv_kw[0]),
        )
        now = self.measurement
        nxt = self.plant.step(decision.control, truth)
        if nxt.meter is None:
            raise RuntimeError("the plant's step returned a measurement without meter readings")
        _check_heat_applied(decision.control, nxt)
        meter = nxt.meter
        price = float(p.price_per_kwh[k])
        rooms = now.room_temps_c
        lo, hi = p.temp_min_c[k], p.temp_max_c[k]
        viol = band_violation_k(rooms, lo, hi)
        rec = StepRecord(
            step=k,
            measurement=now,
            decision=decision,
            meter=meter,
            truth=truth,
            forecast=fcst,
            price_per_kwh=price,
            cost=price * meter.grid_power_kw * self.structure.dt_h,
            comfort_violation_k=viol,
            applied=nxt.applied,
        )
        self.measurement = nxt
        period = self.billing_period
        before = self.peak_kw if k > 0 and period[k - 1] == period[k] else 0.0
        self.peak_kw = max(before, float(meter.grid_power_kw))
        self.k += 1
        log.debug(
            "step %d: %s, %s iterations, objective %.6g, %.3f s; flows %s kg/s, battery "
            "%.4g kW; grid %.4g kW, rooms %s °C",
            k,
            decision.status,
            decision.iterations,
            decision.objective,
            decision.solve_time_s,
            np.round(decision.control.flow_kg_s, 4).tolist(),
            decision.control.battery_power_kw,
            meter.grid_power_kw,
            np.round(now.room_temps_c, 3).tolist(),
        )
        return rec

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Everything the loop needs to continue from the current step, as arrays."""
        out = {
            "format": np.asarray(CHECKPOINT_FORMAT),
            "k": np.asarray(self.k),
            "peak_kw": np.asarray(self.peak_kw),
        }
        out.update({f"measurement.{k}": v for k, v in _measurement_arrays(self.measurement)})
        out.update({f"plant.{k}": v for k, v in self.plant.checkpoint().items()})
        out.update({f"controller.{k}": v for k, v in self.controller.checkpoint().items()})
        return out

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint` of a loop built from the same scenario.

        Raises
        ------
        HvacsimError
            If the checkpoint was written in another format (an earlier hvacsim).
        """
        found = int(saved["format"]) if "format" in saved else 1
        if found != CHECKPOINT_FORMAT:
            raise HvacsimError(
                f"the checkpoint was written by another version of hvacsim (format {found}, "
                f"this one reads {CHECKPOINT_FORMAT}); run the scenario again instead of "
                "resuming it"
            )
        self.k = int(saved["k"])
        if "peak_kw" not in saved:  # this format's checkpoints before the peak was kept
            raise HvacsimError(
                "the checkpoint was written by an earlier version of hvacsim (it holds no "
                "peak_kw); run the scenario again instead of resuming it"
            )
        self.peak_kw = float(saved["peak_kw"])
        self.plant.restore(_part(saved, "plant."))
        self.measurement = _measurement_of(_part(saved, "measurement."))
        self.controller.restore(_part(saved, "controller."))

    def run(self, on_step: Callable[[StepRecord], None] | None = None) -> Measurement:
        """Run to the end; ``on_step`` receives every step's record as it happens.

        Returns the plant's measurement after the last step.
        """
        while self.k < self.n_steps:
            rec = self.advance()
            if on_step is not None:
                on_step(rec)
        return self.measurement


def _check_heat_applied(control: Control, measurement: Measurement) -> None:
    """Refuse a plant that was commanded heat and does not report the heat it applied.

    A plant without heat pumps (EnergyPlus, so far) would otherwise drop the heat of a
    scenario with ``building.zones.<zone>.heating`` silently.

    Raises
    ------
    HvacsimError
        Heat was commanded and the plant's ``Measurement.applied.heat_kw`` is None.
    """
    heat = control.heat_kw
    if heat is None or not np.any(np.asarray(heat, dtype=float) > 0.0):
        return
    if measurement.applied is None or measurement.applied.heat_kw is None:
        raise HvacsimError(
            "the plant does not apply the heat pumps' heat (its measurement reports no "
            "applied heat_kw): it cannot simulate building.zones.<zone>.heating; use "
            "plant.kind: rc, or a plant that heats"
        )


def _measurement_arrays(m: Measurement):
    """Yield a measurement's fields as (name, array) pairs (those that are not None)."""
    yield "room_temps_c", np.asarray(m.room_temps_c, dtype=float)
    if m.soc is not None:
        yield "soc", np.asarray(m.soc)
    if m.node_temps_c is not None:
        yield "node_temps_c", np.asarray(m.node_temps_c, dtype=float)
    if m.meter is not None:
        yield "meter", np.array([getattr(m.meter, f.name) for f in fields(Meter)])
    if m.applied is not None:
        yield "applied_flow_kg_s", np.asarray(m.applied.flow_kg_s, dtype=float)
        yield "applied_battery_power_kw", np.asarray(m.applied.battery_power_kw)
        if m.applied.supply_temp_c is not None:
            yield "applied_supply_temp_c", np.asarray(m.applied.supply_temp_c, dtype=float)
        if m.applied.heat_kw is not None:
            yield "applied_heat_kw", np.asarray(m.applied.heat_kw, dtype=float)


def _measurement_of(saved: dict[str, np.ndarray]) -> Measurement:
    """Rebuild the measurement of :func:`_measurement_arrays`."""
    meter = saved.get("meter")
    return Measurement(
        room_temps_c=np.array(saved["room_temps_c"], dtype=float),
        soc=float(saved["soc"]) if "soc" in saved else None,
        node_temps_c=np.array(saved["node_temps_c"], dtype=float)
        if "node_temps_c" in saved
        else None,
        meter=None if meter is None else Meter(*(float(v) for v in meter)),
        applied=Control(
            np.array(saved["applied_flow_kg_s"], dtype=float),
            float(saved["applied_battery_power_kw"]),
            np.array(saved["applied_supply_temp_c"], dtype=float)
            if "applied_supply_temp_c" in saved
            else None,
            np.array(saved["applied_heat_kw"], dtype=float) if "applied_heat_kw" in saved else None,
        )
        if "applied_flow_kg_s" in saved
        else None,
    )


def _part(saved: dict[str, np.ndarray], prefix: str) -> dict[str, np.ndarray]:
    return {k.removeprefix(prefix): v for k, v in saved.items() if k.startswith(prefix)}


_DIST_FIELDS = ("outdoor_temp_c", "solar_w_m2", "internal_gain_w", "load_kw", "pv_kw")
