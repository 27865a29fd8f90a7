"""The types that flow between the plant, the estimator and the controller.

They belong to none of them: the plant (:mod:`hvacsim.plants`), the controllers
(:mod:`hvacsim.controllers`) and the MPC models (:mod:`hvacsim.mpc`) all import them from
here. One closed-loop step reads::

    data = loop.forecast()                 # StepData: measurement + forecast of the window
    decision = controller.step(data)       # Decision: the Control of the step (+ its plan)
    measurement = plant.step(decision.control, truth)   # Measurement: meter + sensors
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from hvacsim.components.air_handler import AirHandler
from hvacsim.components.battery import Battery
from hvacsim.components.cop import COPModel
from hvacsim.components.heat_pump import HeatPumps
from hvacsim.mpc.stages import StageGrid, Stages
from hvacsim.physics.rc_network import DiscreteModel

__all__ = [
    "PLAN_FIELDS",
    "PLAN_HEAT_FIELDS",
    "Control",
    "Decision",
    "Disturbance",
    "Measurement",
    "Meter",
    "Plan",
    "StepData",
    "Structure",
]


@dataclass(frozen=True)
class Structure:
    """What stays fixed over a run: the building model, its equipment, the window length.

    Parameters
    ----------
    thermal
        The discretised RC network (the model a controller predicts with).
    horizon_steps
        W, steps in the prediction window.
    air_handler
        The zones' air handlers and chiller.
    battery
        The battery, or None.
    comfort_penalty_per_kh
        Price of comfort-band violation [currency per K·h].
    demand_charge_per_kw
        Demand charge on the billing window's peak grid power [currency/kW]; 0: none.
    move_penalty_per_kg2_s2
        Price of changing a zone's supply-air flow from one step to the next,
        penalty · (u_k − u_{k−1})² [currency per (kg/s)²]; 0: none.
    heat_pumps
        The zones' heat pumps, or None when no zone heats (``thermal.h`` is then None).
    chiller_cop
        The chiller's COP as a function of the outdoor temperature, or None: the
        constant ``air_handler.cop`` (a number in the scenario, the paper's).
    stages
        A multi-rate window (``controller.stages``, :mod:`hvacsim.mpc.stages`), or None:
        every stage of the NL-EMPC's window is one step.
    """

    thermal: DiscreteModel
    horizon_steps: int
    air_handler: AirHandler
    battery: Battery | None
    comfort_penalty_per_kh: float
    demand_charge_per_kw: float = 0.0
    move_penalty_per_kg2_s2: float = 0.0
    heat_pumps: HeatPumps | None = None
    chiller_cop: COPModel | None = None
    stages: Stages | None = None

    @property
    def stage_grid(self) -> StageGrid | None:
        """The stages of the window (None: one per step)."""
        return None if self.stages is None else self.stages.grid(self.horizon_steps)

    def air_handler_at(self, outdoor_temp_c: float) -> AirHandler:
        """Return the air handlers with the chiller's COP at ``outdoor_temp_c`` [°C].

        The configured air handlers themselves when the chiller's COP is a number.
        """
        if self.chiller_cop is None:
            return self.air_handler
        return replace(self.air_handler, cop=float(self.chiller_cop.cop(float(outdoor_temp_c))))

    def chiller_inverse_cop(self, outdoor_temp_c: Any) -> Any:
        """Return 1/COP of the chiller at the outdoor temperature(s) [°C]."""
        if self.chiller_cop is None:
            return 1.0 / self.air_handler.cop + 0.0 * np.asarray(outdoor_temp_c, dtype=float)
        return self.chiller_cop.inverse_cop(np.asarray(outdoor_temp_c, dtype=float))

    @property
    def dt_h(self) -> float:
        """Step τ [h]."""
        return self.thermal.dt_s / 3600.0

    @property
    def n_zones(self) -> int:
        """Number of zones."""
        return len(self.thermal.zone_names)

    def with_horizon(self, horizon_steps: int) -> Structure:
        """Return the same structure with a window of ``horizon_steps`` steps."""
        return replace(self, horizon_steps=horizon_steps)


@dataclass(frozen=True)
class Control:
    """What a controller applies over one step (or what a plant applied).

    Parameters
    ----------
    flow_kg_s
        Supply-air flow of each zone [kg/s].
    battery_power_kw
        Net battery power, > 0 charging [kW].
    supply_temp_c
        Supply-air temperature of each zone [°C]. A controller leaves it None (the air
        handlers' set points); a plant reports what it delivered (the mixed air where
        the coil does nothing, warmer than the set point where the chiller is at its
        power limit).
    heat_kw
        Thermal power of each zone's heat pump [kW] (0 for a zone without one); None:
        no heating (a controller that does not heat, or a building without heat pumps).
    """

    flow_kg_s: np.ndarray
    battery_power_kw: float
    supply_temp_c: np.ndarray | None = None
    heat_kw: np.ndarray | None = None


@dataclass(frozen=True)
class Disturbance:
    """The uncontrolled inputs of one step (true or forecast).

    Parameters
    ----------
    outdoor_temp_c
        Outdoor air temperature [°C].
    solar_w_m2
        Global horizontal irradiance [W/m²].
    internal_gain_w
        Internal heat gains [W].
    load_kw
        Inflexible electric load [kW].
    pv_kw
        PV power available [kW].
    """

    outdoor_temp_c: float
    solar_w_m2: float
    internal_gain_w: float
    load_kw: float
    pv_kw: float

    def thermal(self) -> np.ndarray:
        """Return the RC network's disturbance vector d = [T_out °C, I_sol W/m², Q_int W]."""
        return np.array([self.outdoor_temp_c, self.solar_w_m2, self.internal_gain_w])


@dataclass(frozen=True)
class Meter:
    """What the meters saw over one step, each the step's mean power [kW].

    ``hvac_power_kw`` is fans + chiller + heat pumps (``heating_power_kw``, electric);
    ``cooling_kw`` is the coils' thermal power c_a Σ_z u_z (m_z − T_sa,z), ``heat_kw``
    the heat pumps' total thermal power.
    """

    fan_power_kw: float
    chiller_power_kw: float
    hvac_power_kw: float
    load_kw: float
    pv_kw: float
    battery_power_kw: float
    grid_power_kw: float
    pv_curtailed_kw: float
    heating_power_kw: float = 0.0
    heat_kw: float = 0.0
    cooling_kw: float = 0.0


@dataclass(frozen=True)
class Measurement:
    """What the plant reports at the start of a step.

    Parameters
    ----------
    room_temps_c
        Room air temperature of each zone [°C].
    soc
        Battery state of charge [-]; None without a battery.
    node_temps_c
        Every node's temperature [°C], when the plant can report its full state (a
        simulated RC network); None otherwise (a real building, EnergyPlus).
    meter
        The meters over the step that just ended; None before the first step.
    applied
        The control the plant applied over the step that just ended (the actuators'
        positions); None before the first step or where the plant does not report it.
    """

    room_temps_c: np.ndarray
    soc: float | None
    node_temps_c: np.ndarray | None = None
    meter: Meter | None = None
    applied: Control | None = None


@dataclass(frozen=True)
class StepData:
    """Everything a controller is given at a step.

    That is the measurement and the forecast of the window.

    Row k of the W-long arrays is step t+k. Row k of ``temp_min_c``/``temp_max_c`` is the
    band on the predicted room temperature at step t+k+1 (NaN = no limit).

    Parameters
    ----------
    measurement
        What the plant reported at the start of step t.
    disturbances
        W × 3: outdoor_temp_c [°C], solar_w_m2 [W/m²], internal_gain_w [W].
    price_per_kwh
        Energy price of each step [currency/kWh].
    load_kw, pv_kw
        Inflexible load and available PV power of each step [kW].
    temp_min_c, temp_max_c
        W × zones comfort band the controller plans for [°C].
    occupied
        1 where step t+k is occupied (the occupied fraction, 0 … 1).
    peak_so_far_kw
        With a demand charge: the highest grid power already metered in the current
        billing window [kW].
    demand_billed
        1 where step t+k is billed in that window (None: every step is).
    steps_to_end
        Steps from step t to the run's end, N − t (None: not known; a controller then
        takes the window's end for it). The battery's terminal rule acts on the state
        min(W, steps_to_end) steps ahead.
    step_of_day
        Steps from the day's start (local midnight) to step t (None: not known). A
        multi-rate window starts its coarse stages on the hour with it.
    """

    measurement: Measurement
    disturbances: np.ndarray
    price_per_kwh: np.ndarray
    load_kw: np.ndarray
    pv_kw: np.ndarray
    temp_min_c: np.ndarray
    temp_max_c: np.ndarray
    occupied: np.ndarray
    peak_so_far_kw: float = 0.0
    demand_billed: np.ndarray | None = None
    steps_to_end: int | None = None
    step_of_day: int | None = None

    @property
    def horizon_steps(self) -> int:
        """W, the window's length in steps."""
        return len(self.price_per_kwh)


@dataclass
class Plan:
    """An open-loop plan: states at steps 0…W, controls and powers at steps 0…W−1.

    ``heat_kw`` (W × zones) and ``heating_power_kw`` (W, electric) are None when the
    building does not heat; ``hvac_power_kw`` includes the heating power.
    """

    temps_c: np.ndarray  # (W+1) × nodes
    soc: np.ndarray  # W+1 (NaN without battery)
    flow_kg_s: np.ndarray  # W × zones
    battery_power_kw: np.ndarray  # W (net, > 0 charging)
    fan_power_kw: np.ndarray  # W
    chiller_power_kw: np.ndarray  # W
    hvac_power_kw: np.ndarray  # W
    grid_power_kw: np.ndarray  # W
    pv_curtailed_kw: np.ndarray  # W
    slack_k: np.ndarray  # (W+1) × zones (row 0 is zero: the measured state is fixed)
    objective: float
    heat_kw: np.ndarray | None = None  # W × zones, thermal
    heating_power_kw: np.ndarray | None = None  # W, electric

    def fields_present(self) -> tuple[str, ...]:
        """Return the trajectory fields the plan has (the heat fields when it heats)."""
        heat = tuple(f for f in PLAN_HEAT_FIELDS if getattr(self, f) is not None)
        return PLAN_FIELDS + heat

    def shifted(self, by: int = 1) -> Plan:
        """Return the plan shifted forward by ``by`` steps, the tail held at its last values."""

        def sh(a: np.ndarray) -> np.ndarray:
            return np.concatenate([a[by:], np.repeat(a[-1:], by, axis=0)], axis=0)

        return replace(
            self,
            **{f: sh(getattr(self, f)) for f in self.fields_present()},
            objective=float("nan"),
        )

    def trimmed(self, horizon: int) -> Plan:
        """Return the plan's first ``horizon`` steps (a shrinking window)."""
        w = len(self.battery_power_kw)
        if w == horizon:
            return self
        if w < horizon:
            raise ValueError("a plan cannot be lengthened")
        states = {"temps_c", "soc", "slack_k"}
        return replace(
            self,
            **{f: getattr(self, f)[: horizon + (f in states)] for f in self.fields_present()},
        )

    def first_control(self) -> Control:
        """Return the control of the plan's first step."""
        heat = None if self.heat_kw is None else self.heat_kw[0].copy()
        return Control(self.flow_kg_s[0].copy(), float(self.battery_power_kw[0]), heat_kw=heat)


PLAN_FIELDS = (
    "temps_c",
    "soc",
    "flow_kg_s",
    "battery_power_kw",
    "fan_power_kw",
    "chiller_power_kw",
    "hvac_power_kw",
    "grid_power_kw",
    "pv_curtailed_kw",
    "slack_k",
)
# the plan's trajectories of a building that heats (None otherwise)
PLAN_HEAT_FIELDS = ("heat_kw", "heating_power_kw")


@dataclass(frozen=True)
class Decision:
    """What a controller returns for a step: the control, and how it was found."""

    control: Control
    plan: Plan | None  # the solve's plan (None when it fell back, or no plan is made)
    status: str  # 'optimal', 'acceptable', 'rule', 'fallback-shifted-plan: …', …
    iterations: int | None
    objective: float
    solve_time_s: float  # wall time of the whole controller step [s]
    solver_time_s: float  # wall time of the solver call alone [s]
    ipopt_time_s: float | None = None  # of which inside Ipopt, without model callbacks [s]
    retried_cold: bool = False  # the warm-started solve failed and was solved again cold

    @property
    def failed(self) -> bool:
        """The step fell back (no usable solve)."""
        return self.status.startswith("fallback")
