"""The conventional baseline: a room thermostat and a time-of-use battery rule.

No optimisation and no prediction. Each step:

- **HVAC**: while the step is occupied, a proportional-integral (PI) law on the measured
  room temperature y of each zone sets its supply-air flow,
  ``u = clip(u_min + K_p (e + I / T_i), u_min, u_max)`` with ``e = y − T_set`` [K] and
  ``I = Σ e τ`` [K·s] the error integrated over the occupied steps so far (not integrated
  while the flow is held at a limit in the direction of the error: anti-windup). Without
  ``T_i`` the law is proportional only. The flows are scaled down together if the HVAC
  power, at the step's forecast outdoor temperature, would exceed P_H,max. While unoccupied
  the HVAC is off: zero flow (even if u_min > 0) and the integral reset.
- **Battery**: charge at full rate in the steps at the tariff's cheapest price, discharge
  at full rate in the steps at its most expensive price, idle otherwise. With real-time
  prices (``tariff.csv``), the cheapest and dearest prices are those of the prices known
  for the step's window (``controller.horizon``, the day ahead by default). The rate is cut so
  that the SOC stays in [E⁻, E⁺] after the step, and a discharge is cut to the step's
  forecast demand (HVAC + load − PV), since the surplus could not be exported. With a flat
  tariff the battery stays idle.
- **PV** is used as it comes (surplus is curtailed by the plant).

See docs/controllers.md for why these choices.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from hvacsim.components.air_handler import AirHandler
from hvacsim.components.battery import Battery
from hvacsim.errors import ScenarioError
from hvacsim.scenario import Scenario
from hvacsim.system import Control, Decision, StepData, Structure

log = logging.getLogger(__name__)

STATUS = "rule"


@dataclass(frozen=True)
class ThermostatLaw:
    """The PI law's parameters.

    setpoint_c: T_set [°C]; proportional_gain_kg_s_per_k: K_p [kg/s per K];
    integral_time_s: T_i [s], None for a proportional law.
    """

    setpoint_c: float
    proportional_gain_kg_s_per_k: float
    integral_time_s: float | None


def limit_hvac_power(
    ahu: AirHandler, flow_kg_s: np.ndarray, rooms_c: np.ndarray, t_out_c: float
) -> np.ndarray:
    """Scale the flows [kg/s] down together towards u_min until P_H ≤ P_H,max.

    The power is taken at the given room and outdoor temperatures [°C]; flows that
    already respect the limit are returned unchanged.
    """

    def excess(scale: float) -> float:
        flows = ahu.scaled_flows(flow_kg_s, scale)
        return float(ahu.power_kw(flows, rooms_c, t_out_c)) - ahu.power_max_kw

    if excess(1.0) <= 0.0:
        return flow_kg_s
    if excess(0.0) >= 0.0:  # even the minimum flow is too much: run at the minimum
        return ahu.flow_min_kg_s.copy()
    s = brentq(excess, 0.0, 1.0, xtol=1e-12)
    return ahu.scaled_flows(flow_kg_s, s)


def pi_flow(
    law: ThermostatLaw,
    ahu: AirHandler,
    rooms_c: np.ndarray,
    integral_k_s: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Apply the PI law of one occupied step, before the power limit.

    rooms_c: measured room temperature of each zone [°C]; integral_k_s: the error
    integrated so far [K·s]. Returns the unclipped flow [kg/s], the clipped flow [kg/s]
    and the error e = y − T_set [K].
    """
    e = rooms_c - law.setpoint_c
    i_term = 0.0 if law.integral_time_s is None else integral_k_s / law.integral_time_s
    raw = ahu.flow_min_kg_s + law.proportional_gain_kg_s_per_k * (e + i_term)
    return raw, np.clip(raw, ahu.flow_min_kg_s, ahu.flow_max_kg_s), e


def battery_rule_kw(
    bat: Battery,
    soc: float,
    price_per_kwh: float,
    cheapest_per_kwh: float,
    dearest_per_kwh: float,
    dt_h: float,
    demand_kw: float,
) -> float:
    """Net battery power of the step [kW], > 0 charging.

    Full charge rate at the cheapest price, full discharge rate at the most expensive
    one, cut so that the SOC after the step stays in [E⁻, E⁺] and a discharge does
    not exceed ``demand_kw`` (the rest would be wasted: no export); 0 otherwise.
    soc [-]; prices [currency/kWh]; dt_h: step [h]; demand_kw: forecast HVAC + load − PV.
    """
    if dearest_per_kwh <= cheapest_per_kwh:
        return 0.0
    if np.isclose(price_per_kwh, cheapest_per_kwh, rtol=0.0, atol=1e-12):
        return bat.charge_limit_kw(soc, dt_h)
    if np.isclose(price_per_kwh, dearest_per_kwh, rtol=0.0, atol=1e-12):
        return -float(min(bat.discharge_limit_kw(soc, dt_h), max(0.0, demand_kw)))
    return 0.0


class Thermostat:
    """The rule-based baseline controller (no optimisation).

    Parameters
    ----------
    structure
        The building's equipment (air handlers, battery) and step.
    law
        The PI law.
    cheapest_per_kwh, dearest_per_kwh
        The prices at which the battery charges and discharges [currency/kWh] (a TOU
        tariff's lowest and highest); None: the lowest and highest price of each step's
        window (real-time prices).
    """

    def __init__(
        self,
        structure: Structure,
        law: ThermostatLaw,
        cheapest_per_kwh: float | None,
        dearest_per_kwh: float | None,
    ) -> None:
        self.st = structure
        self.law = law
        self.cheapest_per_kwh = None if cheapest_per_kwh is None else float(cheapest_per_kwh)
        self.dearest_per_kwh = None if dearest_per_kwh is None else float(dearest_per_kwh)
        self.integral_k_s = np.zeros(structure.n_zones)

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return what the thermostat carries to the next step: its integral."""
        return {"integral_k_s": self.integral_k_s.copy()}

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint` (a resumed run)."""
        self.integral_k_s = np.array(saved["integral_k_s"], dtype=float)

    def step(self, data: StepData) -> Decision:
        """Decide the step: the PI law while occupied, HVAC off otherwise, the TOU battery rule."""
        t0 = time.perf_counter()
        st, ahu = self.st, self.st.air_handler
        rooms = np.asarray(data.measurement.room_temps_c, dtype=float)
        t_out = float(data.disturbances[0, 0])
        if data.occupied[0] > 0:
            raw, flow, e = pi_flow(self.law, ahu, rooms, self.integral_k_s)
            flow = limit_hvac_power(ahu, flow, rooms, t_out)
            # anti-windup: integrate only where the flow is not held at a limit that
            # the error pushes against
            pushing_up = (e > 0) & (flow < raw - 1e-12)
            pushing_down = (e < 0) & (flow > raw + 1e-12)
            hold = pushing_up | pushing_down
            self.integral_k_s = np.where(
                hold, self.integral_k_s, self.integral_k_s + e * st.thermal.dt_s
            )
        else:
            flow = np.zeros_like(rooms)
            self.integral_k_s = np.zeros_like(rooms)
        p_bat = 0.0
        if st.battery is not None:
            soc = data.measurement.soc
            if soc is None:
                raise ValueError("the structure has a battery but the measurement no SOC")
            demand = (
                float(ahu.power_kw(flow, rooms, t_out))
                + float(data.load_kw[0])
                - float(data.pv_kw[0])
            )
            window = np.asarray(data.price_per_kwh, dtype=float)
            cheapest = self.cheapest_per_kwh
            dearest = self.dearest_per_kwh
            p_bat = battery_rule_kw(
                st.battery,
                soc,
                float(window[0]),
                float(window.min()) if cheapest is None else cheapest,
                float(window.max()) if dearest is None else dearest,
                st.dt_h,
                demand,
            )
        return Decision(
            control=Control(flow_kg_s=flow, battery_power_kw=p_bat),
            plan=None,
            status=STATUS,
            iterations=None,
            objective=float("nan"),
            solve_time_s=time.perf_counter() - t0,
            solver_time_s=0.0,
        )


def setpoint_of(scenario: Scenario) -> float:
    """Return the configured set-point [°C], or three quarters up the occupied band.

    A set-point outside that band is a :class:`~hvacsim.errors.ScenarioError`.
    """
    lo, hi = scenario.occupancy.comfort_occupied_c
    sp = scenario.controller.thermostat.setpoint_c
    if sp is None:
        return lo + 0.75 * (hi - lo)
    if not lo <= sp <= hi:
        raise ScenarioError(
            f"the thermostat set-point {sp} °C lies outside the occupied comfort band "
            f"[{lo}, {hi}] °C (occupancy.comfort_occupied_c)",
            key="controller.thermostat.setpoint_c",
        )
    return float(sp)


def make_thermostat(scenario: Scenario, structure: Structure, solver: object = None) -> Thermostat:
    """Build the thermostat of a scenario: its law and the tariff's extreme prices.

    ``solver`` is not used: the thermostat solves nothing.
    """
    cfg = scenario.controller.thermostat
    law = ThermostatLaw(
        setpoint_c=setpoint_of(scenario),
        proportional_gain_kg_s_per_k=cfg.proportional_gain_kg_s_per_k,
        integral_time_s=cfg.integral_time_s,
    )
    tou = scenario.tariff.tou
    law_text = (
        f"thermostat: set-point {law.setpoint_c:.2f} °C, K_p "
        f"{law.proportional_gain_kg_s_per_k:.3g} kg/s per K, T_i "
        + ("none" if law.integral_time_s is None else f"{law.integral_time_s:g} s")
    )
    if tou is None:  # real-time prices: the extremes of each step's window
        log.info(
            "%s; battery charges at the lowest and discharges at the highest price of the "
            "prices known for each step's window (%s)",
            law_text,
            scenario.controller.horizon,
        )
        return Thermostat(structure, law, None, None)
    prices = [float(p) for _, _, p in tou]
    log.info(
        "%s; battery charges at %.4g and discharges at %.4g %s/kWh",
        law_text,
        min(prices),
        max(prices),
        scenario.tariff.currency,
    )
    return Thermostat(structure, law, min(prices), max(prices))
