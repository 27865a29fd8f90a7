"""The closed loop: u = controller.step(state, forecast); state = plant.step(u, truth)."""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from hvacsim.controllers import Decision, make_controller
from hvacsim.mpc.problem import BatteryParams, Plan, StepData, Structure
from hvacsim.physics import rc_network
from hvacsim.plant import Disturbance, Meter, Plant, PlantState
from hvacsim.profiles import DISTURBANCE_COLUMNS, Profiles, build_profiles
from hvacsim.scenario import Scenario

log = logging.getLogger(__name__)


def thermal_model(scenario: Scenario) -> rc_network.DiscreteModel:
    """The building's discretised RC network."""
    b = scenario.building
    cont = rc_network.continuous_model(
        capacitance_j_per_k={k: n.capacitance_j_per_k for k, n in b.nodes.items()},
        resistances_k_per_w=[tuple(r) for r in b.resistances_k_per_w],
        solar_aperture_m2={k: n.solar_aperture_m2 for k, n in b.nodes.items()},
        internal_gain_fraction={k: n.internal_gain_fraction for k, n in b.nodes.items()},
        zones=list(b.zones),
        cp_air_j_per_kg_k=b.cp_air_j_per_kg_k,
    )
    return rc_network.discretise(cont, scenario.time.dt_s)


def structure_of(scenario: Scenario) -> Structure:
    """The MPC's fixed structure for a scenario."""
    b = scenario.building
    zones = list(b.zones.values())
    bat = scenario.battery
    return Structure(
        thermal=thermal_model(scenario),
        horizon_steps=scenario.horizon_steps,
        supply_air_temp_c=np.array([z.supply_air_temp_c for z in zones]),
        flow_min_kg_s=np.array([z.flow_min_kg_s for z in zones]),
        flow_max_kg_s=np.array([z.flow_max_kg_s for z in zones]),
        fan_rated_power_w=np.array([z.fan_rated_power_w for z in zones]),
        fan_rated_flow_kg_s=np.array([z.fan_rated_flow_kg_s for z in zones]),
        cp_air_j_per_kg_k=b.cp_air_j_per_kg_k,
        cop=b.cop,
        return_ratio=b.return_ratio,
        hvac_power_max_kw=b.hvac_power_max_kw,
        battery=None
        if bat is None
        else BatteryParams(
            model=bat.model,
            capacity_kwh=bat.capacity_kwh,
            soc_min=bat.soc_min,
            soc_max=bat.soc_max,
            charge_max_kw=bat.charge_max_kw,
            discharge_max_kw=bat.discharge_max_kw,
            efficiency=bat.efficiency,
            charge_efficiency=bat.charge_efficiency,
            discharge_efficiency=bat.discharge_efficiency,
            decay_per_step=bat.decay_per_step,
        ),
        comfort_penalty_per_kh=scenario.controller.comfort_penalty_per_kh,
        demand_charge_per_kw=scenario.tariff.demand_charge_per_kw,
    )


@dataclass
class StepRecord:
    """What one closed-loop step produced (a trace row, before formatting)."""

    step: int
    state: PlantState
    decision: Decision
    meter: Meter
    truth: Disturbance
    forecast: Disturbance
    price_per_kwh: float
    cost: float
    comfort_violation_k: np.ndarray = field(default_factory=lambda: np.zeros(0))


class ClosedLoop:
    """A scenario's receding-horizon simulation, advanced one step at a time."""

    def __init__(self, scenario: Scenario, solver=None) -> None:
        self.scenario = scenario
        self.structure = structure_of(scenario)
        self.profiles: Profiles = build_profiles(scenario)
        # what the controller is told: the forecast, or the truth itself
        perfect = scenario.controller.forecast == "perfect"
        self.told = self.profiles.truth if perfect else self.profiles.forecast
        self.plant = Plant(self.structure)
        self.controller = make_controller(scenario, self.structure, solver)
        bat = scenario.battery
        self.state = PlantState(
            np.array(scenario.building.initial_temps_c(), dtype=float),
            bat.soc_initial if bat is not None else None,
        )
        self.k = 0
        self.n_steps = scenario.time.n_steps
        self.first_plan: Plan | None = None
        self.first_data: StepData | None = None
        # the metered grid power of every step so far [kW] (the demand charge's peak)
        self.grid_kw: list[float] = []
        self.billing_period = billing_periods(self.profiles.index, scenario.tariff.billing_period)

    def window(self) -> int:
        if self.scenario.controller.horizon_mode == "shrinking":
            return self.n_steps - self.k
        return self.scenario.horizon_steps

    def forecast(self) -> StepData:
        """The controller's view at the current step: measured state and forecast."""
        k, w, p = self.k, self.window(), self.profiles
        sl = slice(k, k + w)
        fc = self.told.iloc[sl]
        m = len(self.structure.supply_air_temp_c)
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
        metered = [g for j, g in enumerate(self.grid_kw[:k]) if period[j] == period[k]]
        return StepData(
            x0=self.state.temps_c.copy(),
            soc0=self.state.soc,
            disturbances=dist,
            price_per_kwh=p.price_per_kwh[sl].copy(),
            load_kw=fc["load_kw"].to_numpy(float),
            pv_kw=fc["pv_kw"].to_numpy(float),
            temp_min_c=np.tile(p.temp_min_c[band][:, None] + margin, (1, m)),
            temp_max_c=np.tile(p.temp_max_c[band][:, None] - margin, (1, m)),
            peak_so_far_kw=max(metered, default=0.0),
            demand_billed=billed,
        )

    def advance(self) -> StepRecord:
        """Solve, apply the first control to the plant with the true disturbance, record."""
        k, p = self.k, self.profiles
        if k >= self.n_steps:
            raise RuntimeError(f"the run has ended: all {self.n_steps} steps are done")
        data = self.forecast()
        decision = self.controller.step(self.state, data)
        if k == 0:
            self.first_plan, self.first_data = decision.plan, data
        truth = Disturbance(**{c: float(p.truth.iloc[k][c]) for c in _DIST_FIELDS})
        fcst = Disturbance(**{c: float(self.told.iloc[k][c]) for c in _DIST_FIELDS})
        meter, nxt = self.plant.step(self.state, decision.control, truth)
        price = float(p.price_per_kwh[k])
        rooms = self.state.temps_c[self.structure.thermal.zone_index]
        lo, hi = p.temp_min_c[k], p.temp_max_c[k]
        viol = np.maximum(np.nan_to_num(lo - rooms, nan=0.0), 0.0) + np.maximum(
            np.nan_to_num(rooms - hi, nan=0.0), 0.0
        )
        rec = StepRecord(
            step=k,
            state=self.state,
            decision=decision,
            meter=meter,
            truth=truth,
            forecast=fcst,
            price_per_kwh=price,
            cost=price * meter.grid_power_kw * self.structure.dt_h,
            comfort_violation_k=viol,
        )
        self.state = nxt
        self.grid_kw.append(float(meter.grid_power_kw))
        self.k += 1
        return rec

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Everything the loop needs to continue from the current step, as arrays."""
        out = {"k": np.asarray(self.k), "temps_c": self.state.temps_c.copy()}
        out["grid_kw"] = np.asarray(self.grid_kw, dtype=float)
        if self.state.soc is not None:
            out["soc"] = np.asarray(self.state.soc)
        save = getattr(self.controller, "checkpoint", None)
        if save is not None:
            out.update({f"controller.{k}": v for k, v in save().items()})
        return out

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint` of a loop built from the same scenario."""
        self.k = int(saved["k"])
        soc = float(saved["soc"]) if "soc" in saved else None
        self.state = PlantState(np.array(saved["temps_c"], dtype=float), soc)
        if "grid_kw" in saved:
            self.grid_kw = [float(g) for g in np.atleast_1d(saved["grid_kw"])]
        elif self.structure.demand_charge_per_kw > 0 and self.k > 0:
            raise ValueError("the checkpoint lacks the metered grid powers the demand charge needs")
        else:  # a checkpoint written before they were kept; nothing depends on them
            self.grid_kw = [0.0] * self.k
        if len(self.grid_kw) != self.k:
            raise ValueError(
                f"the checkpoint holds {len(self.grid_kw)} grid powers for step {self.k}"
            )
        ctl = {
            k.removeprefix("controller."): v
            for k, v in saved.items()
            if k.startswith("controller.")
        }
        load = getattr(self.controller, "restore", None)
        if load is not None:
            load(ctl)
        elif ctl:
            raise ValueError("the checkpoint holds controller state this controller cannot load")

    def run(self, on_step: Callable[[StepRecord], None] | None = None) -> PlantState:
        """Run to the end; ``on_step`` receives every step's record as it happens."""
        while self.k < self.n_steps:
            rec = self.advance()
            if on_step is not None:
                on_step(rec)
        return self.state


_DIST_FIELDS = ("outdoor_temp_c", "solar_w_m2", "internal_gain_w", "load_kw", "pv_kw")


def billing_periods(index, billing_period: str) -> np.ndarray:
    """Billing window of each step: 0 for the whole run ("run"), or year·12 + month of
    the step's local start time ("month")."""
    if billing_period == "run":
        return np.zeros(len(index), dtype=int)
    if billing_period == "month":
        return (index.year * 12 + index.month - 1).to_numpy(dtype=int)
    raise ValueError(f"unknown billing period {billing_period!r}")
