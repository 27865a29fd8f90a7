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
- **Heating** (zones with a heat pump): a PI law on the same room temperature with its own
  set-point, ``q = clip(K_h (e_h + I_h / T_i), 0, Q_h,max)`` with ``e_h = T_heat − y`` [K]
  and the same anti-windup. While occupied T_heat is
  ``controller.thermostat.heating_setpoint_c``, by default a quarter of the way up the
  occupied band (22 °C for [21, 25]); while unoccupied it is the unoccupied band's lower
  limit (the setback, ``occupancy.comfort_unoccupied_c``), or no heating where that band is
  not given. K_h is ``heating_gain_per_k`` (default 0.25 per K) times each heat pump's
  capacity (full heat 4 K below the set-point, before the integral's share). The
  heating integral is reset when the occupancy changes. Between T_heat and the cooling
  set-point (the dead band) the room is neither heated nor cooled beyond the minimum flow.
- **PV** is used as it comes (surplus is curtailed by the plant).

See docs/controllers.md for why these choices.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np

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


# the default heating set-point's place in the occupied band (0 its lower, 1 its upper
# limit; controller.thermostat.heating_setpoint_c: null)
HEATING_SETPOINT_SHARE = 0.25
# the heating law's default gain (controller.thermostat.heating_gain_per_k: null): this
# share of a heat pump's capacity per K below the set-point (full heat 4 K below it).
# With 1 (full heat 1 K below) the two-zone rooms (C = 1e6 J/K, 5 kW, 15-min steps: some
# 0.8 K per kW and step) swung by 5 K from step to step.
HEATING_GAIN_PER_K = 0.25


@dataclass(frozen=True)
class HeatingLaw:
    """The heating PI law's parameters (zones with a heat pump).

    setpoint_c: T_heat while occupied [°C]; setback_c: while unoccupied [°C], None for no
    heating then; gain_kw_per_k: K_h of each zone [kW/K] (0 without a heat pump);
    integral_time_s: T_i [s], None for a proportional law.
    """

    setpoint_c: float
    setback_c: float | None
    gain_kw_per_k: np.ndarray
    integral_time_s: float | None


def pi_heat(
    law: HeatingLaw,
    setpoint_c: float,
    capacity_kw: np.ndarray,
    rooms_c: np.ndarray,
    integral_k_s: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Apply the heating PI law of one step.

    Returns the unclipped heat [kW], the heat clipped to [0, Q_h,max] [kW] and the error
    e_h = T_heat − y [K].
    """
    e = setpoint_c - rooms_c
    i_term = 0.0 if law.integral_time_s is None else integral_k_s / law.integral_time_s
    raw = law.gain_kw_per_k * (e + i_term)
    return raw, np.clip(raw, 0.0, capacity_kw), e


def _anti_windup(
    integral_k_s: np.ndarray, e: np.ndarray, raw: np.ndarray, applied: np.ndarray, dt_s: float
) -> np.ndarray:
    """Integrate e over the step except where ``applied`` is held at a limit e pushes on."""
    pushing_up = (e > 0) & (applied < raw - 1e-12)
    pushing_down = (e < 0) & (applied > raw + 1e-12)
    return np.where(pushing_up | pushing_down, integral_k_s, integral_k_s + e * dt_s)


def limit_hvac_power(
    ahu: AirHandler, flow_kg_s: np.ndarray, rooms_c: np.ndarray, t_out_c: float
) -> np.ndarray:
    """Scale the flows [kg/s] down together towards u_min until P_H ≤ P_H,max.

    The power is taken at the given room and outdoor temperatures [°C]; flows that
    already respect the limit are returned unchanged, and the minimum flows where even
    they exceed it.
    """
    flows, scale = ahu.flows_within_limit(flow_kg_s, lambda f: ahu.power_kw(f, rooms_c, t_out_c))
    return ahu.flow_min_kg_s.copy() if scale is None else flows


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
    heating
        The heating law, or None (a building without heat pumps).
    """

    def __init__(
        self,
        structure: Structure,
        law: ThermostatLaw,
        cheapest_per_kwh: float | None,
        dearest_per_kwh: float | None,
        heating: HeatingLaw | None = None,
    ) -> None:
        self.st = structure
        self.law = law
        self.heating = heating
        self.cheapest_per_kwh = None if cheapest_per_kwh is None else float(cheapest_per_kwh)
        self.dearest_per_kwh = None if dearest_per_kwh is None else float(dearest_per_kwh)
        self.integral_k_s = np.zeros(structure.n_zones)
        self.heat_integral_k_s = np.zeros(structure.n_zones)
        self.was_occupied: bool | None = None  # occupancy of the last step (heating reset)

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return what the thermostat carries to the next step: its integrals."""
        out = {"integral_k_s": self.integral_k_s.copy()}
        if self.heating is not None:
            out["heat_integral_k_s"] = self.heat_integral_k_s.copy()
            out["was_occupied"] = np.asarray(
                -1 if self.was_occupied is None else int(self.was_occupied)
            )
        return out

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint` (a resumed run)."""
        self.integral_k_s = np.array(saved["integral_k_s"], dtype=float)
        if "heat_integral_k_s" in saved:
            self.heat_integral_k_s = np.array(saved["heat_integral_k_s"], dtype=float)
            flag = int(saved["was_occupied"])
            self.was_occupied = None if flag < 0 else bool(flag)

    def heat_kw(self, data: StepData, rooms_c: np.ndarray) -> np.ndarray | None:
        """Return the heat of each zone over the step [kW] (None without heat pumps).

        Updates the heating integral (reset when the occupancy changes).
        """
        law, hp = self.heating, self.st.heat_pumps
        if law is None or hp is None:
            return None
        occupied = bool(data.occupied[0] > 0)
        if self.was_occupied is not None and occupied != self.was_occupied:
            self.heat_integral_k_s = np.zeros_like(rooms_c)
        self.was_occupied = occupied
        setpoint = law.setpoint_c if occupied else law.setback_c
        if setpoint is None:
            self.heat_integral_k_s = np.zeros_like(rooms_c)
            return np.zeros_like(rooms_c)
        raw, heat, e = pi_heat(law, setpoint, hp.capacity_kw, rooms_c, self.heat_integral_k_s)
        self.heat_integral_k_s = np.where(
            hp.heats,
            _anti_windup(self.heat_integral_k_s, e, raw, heat, self.st.thermal.dt_s),
            0.0,
        )
        return heat

    def step(self, data: StepData) -> Decision:
        """Decide the step: the PI law while occupied, HVAC off otherwise, the TOU battery rule."""
        t0 = time.perf_counter()
        st = self.st
        rooms = np.asarray(data.measurement.room_temps_c, dtype=float)
        t_out = float(data.disturbances[0, 0])
        ahu = st.air_handler_at(t_out)
        heat = self.heat_kw(data, rooms)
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
            if heat is not None and st.heat_pumps is not None:
                demand += float(
                    st.heat_pumps.electric_power_kw(heat, st.heat_pumps.inverse_cop(t_out))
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
            control=Control(flow_kg_s=flow, battery_power_kw=p_bat, heat_kw=heat),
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


def heating_law_of(
    scenario: Scenario, structure: Structure, cooling_setpoint_c: float
) -> HeatingLaw | None:
    """Return the heating law of a building with heat pumps (None without any).

    The occupied set-point is ``controller.thermostat.heating_setpoint_c``, by default a
    quarter of the way up the occupied band, and K_h is ``heating_gain_per_k`` (default
    0.25 per K) times each heat pump's capacity.

    Raises
    ------
    ScenarioError
        If a configured heating set-point lies outside the occupied band, if the heating
        set-point does not lie below the cooling set-point (a dead band between them), or
        if a heating key is given for a building without heat pumps (it would do nothing).
    """
    cfg = scenario.controller.thermostat
    hp = structure.heat_pumps
    if hp is None:
        for key in ("heating_setpoint_c", "heating_gain_per_k"):
            if getattr(cfg, key) is not None:
                raise ScenarioError(
                    f"controller.thermostat.{key} applies to zones with a heat pump, and no "
                    "zone has one: expected building.zones.<zone>.heating, or no "
                    f"{key}",
                    key=f"controller.thermostat.{key}",
                )
        return None
    lo, hi = scenario.occupancy.comfort_occupied_c
    if cfg.heating_setpoint_c is None:
        setpoint = lo + HEATING_SETPOINT_SHARE * (hi - lo)
        where = f"a quarter of the way up the occupied band [{lo}, {hi}] °C"
        key = "controller.thermostat.setpoint_c"
    else:
        setpoint = float(cfg.heating_setpoint_c)
        where = "controller.thermostat.heating_setpoint_c"
        key = "controller.thermostat.heating_setpoint_c"
        if not lo <= setpoint <= hi:
            raise ScenarioError(
                f"the thermostat's heating set-point {setpoint} °C lies outside the occupied "
                f"comfort band [{lo}, {hi}] °C (occupancy.comfort_occupied_c)",
                key=key,
            )
    if not setpoint < cooling_setpoint_c:
        raise ScenarioError(
            f"the thermostat's cooling set-point {cooling_setpoint_c} °C does not lie above its "
            f"heating set-point {setpoint:.4g} °C ({where}): expected a cooling set-point "
            "above it, leaving a dead band",
            key=key,
        )
    unocc = scenario.occupancy.comfort_unoccupied_c
    share = HEATING_GAIN_PER_K if cfg.heating_gain_per_k is None else cfg.heating_gain_per_k
    return HeatingLaw(  # K_h: the share of the capacity per K
        setpoint_c=float(setpoint),
        setback_c=None if unocc is None else float(unocc[0]),
        gain_kw_per_k=float(share) * hp.capacity_kw,
        integral_time_s=cfg.integral_time_s,
    )


def make_thermostat(scenario: Scenario, structure: Structure, solver: object = None) -> Thermostat:
    """Build the thermostat of a scenario: its laws and the tariff's extreme prices.

    ``solver`` is not used: the thermostat solves nothing.
    """
    cfg = scenario.controller.thermostat
    law = ThermostatLaw(
        setpoint_c=setpoint_of(scenario),
        proportional_gain_kg_s_per_k=cfg.proportional_gain_kg_s_per_k,
        integral_time_s=cfg.integral_time_s,
    )
    heating = heating_law_of(scenario, structure, law.setpoint_c)
    if heating is not None:
        share = cfg.heating_gain_per_k
        log.info(
            "thermostat heating: set-point %.2f °C occupied, %s unoccupied, K_h = %.3g of "
            "the capacity per K",
            heating.setpoint_c,
            "none" if heating.setback_c is None else f"{heating.setback_c:.2f} °C",
            HEATING_GAIN_PER_K if share is None else share,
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
        return Thermostat(structure, law, None, None, heating)
    prices = [float(p) for _, _, p in tou]
    log.info(
        "%s; battery charges at %.4g and discharges at %.4g %s/kWh",
        law_text,
        min(prices),
        max(prices),
        scenario.tariff.currency,
    )
    return Thermostat(structure, law, min(prices), max(prices), heating)
