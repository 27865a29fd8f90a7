"""Plain-data description of one MPC problem (no Pyomo): structure and per-step data."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hvacsim.physics.rc_network import DiscreteModel


@dataclass(frozen=True)
class BatteryParams:
    """Battery parameters; see :mod:`hvacsim.physics.battery`."""

    model: str  # "paper" or "split"
    capacity_kwh: float
    soc_min: float
    soc_max: float
    charge_max_kw: float
    discharge_max_kw: float
    efficiency: float
    charge_efficiency: float
    discharge_efficiency: float
    decay_per_step: float


@dataclass(frozen=True)
class Structure:
    """What stays fixed over a run: the building, the equipment, the window length."""

    thermal: DiscreteModel
    horizon_steps: int
    supply_air_temp_c: np.ndarray  # per zone [°C]
    flow_min_kg_s: np.ndarray
    flow_max_kg_s: np.ndarray
    fan_rated_power_w: np.ndarray
    fan_rated_flow_kg_s: np.ndarray
    cp_air_j_per_kg_k: float
    cop: float
    return_ratio: float
    hvac_power_max_kw: float
    battery: BatteryParams | None
    comfort_penalty_per_kh: float
    # demand charge on the billing window's peak grid power [currency/kW]; 0: none
    demand_charge_per_kw: float = 0.0

    @property
    def dt_h(self) -> float:
        return self.thermal.dt_s / 3600.0

    def with_horizon(self, horizon_steps: int) -> Structure:
        from dataclasses import replace

        return replace(self, horizon_steps=horizon_steps)


@dataclass(frozen=True)
class StepData:
    """The data of one solve: measured state and the forecast over the window.

    Row k of the W-long arrays is step t+k. Row k of ``temp_min_c``/``temp_max_c``
    is the band on the predicted room temperature at step t+k+1 (NaN = no limit).
    """

    x0: np.ndarray  # node temperatures [°C]
    soc0: float | None
    disturbances: np.ndarray  # W × 3: outdoor_temp_c, solar_w_m2, internal_gain_w
    price_per_kwh: np.ndarray  # W
    load_kw: np.ndarray  # W
    pv_kw: np.ndarray  # W
    temp_min_c: np.ndarray  # W × zones
    temp_max_c: np.ndarray  # W × zones
    # demand charge (Structure.demand_charge_per_kw > 0): the highest grid power already
    # metered in the current billing window [kW], and 1 where step t+k of the window is
    # billed in that window (None: every step is)
    peak_so_far_kw: float = 0.0
    demand_billed: np.ndarray | None = None  # W

    @property
    def horizon_steps(self) -> int:
        return len(self.price_per_kwh)


@dataclass
class Plan:
    """An open-loop plan: states at steps 0…W, controls and powers at steps 0…W−1."""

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

    def shifted(self, by: int = 1) -> Plan:
        """The plan shifted forward by ``by`` steps, the tail held at its last values."""

        def sh(a: np.ndarray) -> np.ndarray:
            return np.concatenate([a[by:], np.repeat(a[-1:], by, axis=0)], axis=0)

        return Plan(*(sh(getattr(self, f)) for f in PLAN_FIELDS), objective=float("nan"))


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
