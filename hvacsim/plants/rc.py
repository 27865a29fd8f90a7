"""The RC plant: the building as the scenario's RC network, with its equipment.

It sees only the applied control and the true disturbance of the step, never the
controller's internals, and records what a meter would see. Electric powers use the true
outdoor temperature; if the realised grid power would be negative (no export), the
surplus is curtailed PV, recorded as such, and the grid power is 0. It simulates the exact
ZOH model (an MPC may predict with a pruned copy, :func:`hvacsim.controllers.prediction_structure`)
and reports its full state (``Measurement.node_temps_c``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hvacsim.physics import rc_network
from hvacsim.system import Control, Disturbance, Measurement, Meter, Structure

if TYPE_CHECKING:
    from hvacsim.scenario import Scenario

__all__ = ["RCPlant", "rc_plant"]


class RCPlant:
    """Discrete-time RC network, air handlers and battery driven by the true disturbances.

    Parameters
    ----------
    structure
        The building model and its equipment.
    initial_temps_c
        Node temperatures at the start [°C].
    soc_initial
        Battery SOC at the start [-]; None without a battery.
    """

    def __init__(
        self, structure: Structure, initial_temps_c: np.ndarray, soc_initial: float | None
    ) -> None:
        self.st = structure
        self.node_names = structure.thermal.node_names
        self._initial = (np.array(initial_temps_c, dtype=float), soc_initial)
        self.temps_c, self.soc = self._initial[0].copy(), soc_initial

    def measurement(
        self, meter: Meter | None = None, applied: Control | None = None
    ) -> Measurement:
        """Read the sensors now: every node's temperature and the SOC."""
        th = self.st.thermal
        return Measurement(
            room_temps_c=self.temps_c[th.zone_index],
            soc=self.soc,
            node_temps_c=self.temps_c.copy(),
            meter=meter,
            applied=applied,
        )

    def reset(self) -> Measurement:
        """Back to the initial state."""
        self.temps_c, self.soc = self._initial[0].copy(), self._initial[1]
        return self.measurement()

    def meter(self, u: Control, dist: Disturbance) -> Meter:
        """Return the meters over a step of control ``u`` under the disturbances ``dist``."""
        ahu = self.st.air_handler
        rooms = self.temps_c[self.st.thermal.zone_index]
        fan = float(ahu.fan_power_kw(u.flow_kg_s))
        chiller = float(ahu.chiller_power_kw(u.flow_kg_s, rooms, dist.outdoor_temp_c))
        p_hvac = fan + chiller
        net = p_hvac + dist.load_kw + u.battery_power_kw - dist.pv_kw
        return Meter(
            fan_power_kw=fan,
            chiller_power_kw=chiller,
            hvac_power_kw=p_hvac,
            load_kw=dist.load_kw,
            pv_kw=dist.pv_kw,
            battery_power_kw=u.battery_power_kw,
            grid_power_kw=max(0.0, net),
            pv_curtailed_kw=max(0.0, -net),
        )

    def step(self, control: Control, truth: Disturbance) -> Measurement:
        """Advance one step; return the meters over it and the sensors at its end."""
        meter = self.meter(control, truth)
        th = self.st.thermal
        v = self.st.air_handler.room_input(control.flow_kg_s, self.temps_c[th.zone_index])
        self.temps_c = rc_network.step_state(th, self.temps_c, v, truth.thermal())
        bat = self.st.battery
        if bat is not None:
            if self.soc is None:
                raise ValueError("the plant has a battery but no SOC")
            self.soc = bat.soc_next(self.soc, control.battery_power_kw, self.st.dt_h)
        applied = Control(np.array(control.flow_kg_s, dtype=float), control.battery_power_kw)
        return self.measurement(meter, applied)

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Node temperatures and SOC as arrays."""
        out = {"temps_c": self.temps_c.copy()}
        if self.soc is not None:
            out["soc"] = np.asarray(self.soc)
        return out

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint`."""
        self.temps_c = np.array(saved["temps_c"], dtype=float)
        self.soc = float(saved["soc"]) if "soc" in saved else None


def rc_plant(scenario: Scenario, structure: Structure) -> RCPlant:
    """Build the RC plant of a scenario, at its initial temperatures and SOC."""
    bat = scenario.battery
    return RCPlant(
        structure,
        np.array(scenario.building.initial_temps_c(), dtype=float),
        bat.soc_initial if bat is not None else None,
    )
