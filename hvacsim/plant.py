"""The plant: the building and its equipment driven by the true disturbances.

It sees only the applied control and the true disturbance of the step, never the
controller's internals, and records what a meter would see. Electric powers use
the true outdoor temperature; if the realised grid power would be negative (no
export), the surplus is curtailed PV, recorded as such, and the grid power is 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hvacsim.mpc.problem import Structure
from hvacsim.physics import battery, hvac, rc_network


@dataclass(frozen=True)
class PlantState:
    temps_c: np.ndarray  # node temperatures [°C]
    soc: float | None  # battery state of charge [-], None without battery


@dataclass(frozen=True)
class Control:
    flow_kg_s: np.ndarray  # supply-air flow of each zone [kg/s]
    battery_power_kw: float  # net battery power, > 0 charging [kW]


@dataclass(frozen=True)
class Disturbance:
    outdoor_temp_c: float
    solar_w_m2: float
    internal_gain_w: float
    load_kw: float
    pv_kw: float  # PV power available [kW]

    def thermal(self) -> np.ndarray:
        return np.array([self.outdoor_temp_c, self.solar_w_m2, self.internal_gain_w])


@dataclass(frozen=True)
class Meter:
    fan_power_kw: float
    chiller_power_kw: float
    hvac_power_kw: float
    load_kw: float
    pv_kw: float
    battery_power_kw: float
    grid_power_kw: float
    pv_curtailed_kw: float


class Plant:
    """Discrete-time building (the exact ZOH model; an MPC may predict with a pruned copy,
    hvacsim.controllers.prediction_structure) and equipment."""

    def __init__(self, structure: Structure) -> None:
        self.st = structure

    def step(self, state: PlantState, u: Control, dist: Disturbance) -> tuple[Meter, PlantState]:
        st = self.st
        th = st.thermal
        rooms = state.temps_c[th.zone_index]
        fan = float(
            np.sum(hvac.fan_power_kw(u.flow_kg_s, st.fan_rated_power_w, st.fan_rated_flow_kg_s))
        )
        chiller = hvac.chiller_power_kw(
            u.flow_kg_s,
            rooms,
            dist.outdoor_temp_c,
            st.supply_air_temp_c,
            st.cp_air_j_per_kg_k,
            st.cop,
            st.return_ratio,
        )
        p_hvac = fan + chiller
        net = p_hvac + dist.load_kw + u.battery_power_kw - dist.pv_kw
        curtailed = max(0.0, -net)
        meter = Meter(
            fan_power_kw=fan,
            chiller_power_kw=chiller,
            hvac_power_kw=p_hvac,
            load_kw=dist.load_kw,
            pv_kw=dist.pv_kw,
            battery_power_kw=u.battery_power_kw,
            grid_power_kw=max(0.0, net),
            pv_curtailed_kw=curtailed,
        )
        temps = rc_network.step_state(
            th, state.temps_c, u.flow_kg_s, st.supply_air_temp_c, dist.thermal()
        )
        soc = None
        bat = st.battery
        if bat is not None:
            if bat.model == "paper":
                soc = battery.soc_next_paper(
                    state.soc,
                    u.battery_power_kw,
                    st.dt_h,
                    bat.capacity_kwh,
                    bat.efficiency,
                    bat.decay_per_step,
                )
            else:
                ch, dis = battery.split_net_power(u.battery_power_kw)
                soc = battery.soc_next_split(
                    state.soc,
                    ch,
                    dis,
                    st.dt_h,
                    bat.capacity_kwh,
                    bat.charge_efficiency,
                    bat.discharge_efficiency,
                    bat.decay_per_step,
                )
        return meter, PlantState(temps, soc)
