"""The air handler of each zone: supply-air fan and cooling coil (chiller), cooling only.

Each zone z receives supply air at the flow u_z [kg/s] and the temperature T_s,z [°C].
The mixed air (a share d_p of return air at the room temperature y_z, the rest outdoor
air) is cooled to T_s,z::

    fan         P_f = Σ_z P_rated,z (u_z / u_rated,z)³
    chiller     P_c = (c_a / COP) Σ_z u_z [d_p y_z + (1 − d_p) T_out − T_s,z]
    room input  v_z = u_z (T_s,z − y_z)       (enters the RC network, x⁺ = A x + B v + E d)

The formulas are written once, with arithmetic only, so that the same methods give numbers
for numpy arrays (the plant, the rule-based controllers, an MPC's plan) and expressions for
Pyomo variables (the MPC models). Per-zone arguments are indexed by zone first: a sequence
of one entry per zone (Pyomo terms) or an array whose *last* axis is the zone (numpy; one
step ``(zones,)`` or several ``(steps, zones)``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["AirHandler"]


def _by_zone(values: Any) -> Any:
    """Index ``values`` by zone first: an array's last axis moved to the front."""
    if isinstance(values, np.ndarray):
        return np.moveaxis(values, -1, 0)
    return values


@dataclass(frozen=True)
class AirHandler:
    """The zones' air handlers and the chiller that serves them.

    Parameters
    ----------
    supply_air_temp_c
        T_s of each zone [°C].
    flow_min_kg_s, flow_max_kg_s
        Bounds of each zone's supply-air flow u [kg/s].
    fan_rated_power_w, fan_rated_flow_kg_s
        Each fan's power at its rated flow [W] and that flow [kg/s].
    cp_air_j_per_kg_k
        c_a, heat capacity of air [J/(kg K)].
    cop
        Chiller coefficient of performance [-].
    return_ratio
        d_p, share of return air in the mixed air [-].
    power_max_kw
        P_H,max, the most fan + chiller power the plant can draw [kW].
    """

    supply_air_temp_c: np.ndarray
    flow_min_kg_s: np.ndarray
    flow_max_kg_s: np.ndarray
    fan_rated_power_w: np.ndarray
    fan_rated_flow_kg_s: np.ndarray
    cp_air_j_per_kg_k: float
    cop: float
    return_ratio: float
    power_max_kw: float

    # the per-zone parameters, as the scenario's building.zones.<zone> keys name them
    ZONE_KEYS = (
        "supply_air_temp_c",
        "flow_min_kg_s",
        "flow_max_kg_s",
        "fan_rated_power_w",
        "fan_rated_flow_kg_s",
    )

    @property
    def n_zones(self) -> int:
        """Number of zones served."""
        return len(self.supply_air_temp_c)

    def fan_power_kw(self, flow_kg_s: Any) -> Any:
        """Fan power Σ_z P_rated,z (u_z/u_rated,z)³ [kW] of the flows ``flow_kg_s`` [kg/s]."""
        u = _by_zone(flow_kg_s)
        return sum(
            self.fan_rated_power_w[z] / 1000.0 * (u[z] / self.fan_rated_flow_kg_s[z]) ** 3
            for z in range(self.n_zones)
        )

    def chiller_power_kw(self, flow_kg_s: Any, room_temp_c: Any, outdoor_temp_c: Any) -> Any:
        """Chiller power (c_a/COP) Σ_z u_z [d_p y_z + (1 − d_p) T_out − T_s,z] [kW].

        Parameters
        ----------
        flow_kg_s
            u of each zone [kg/s].
        room_temp_c
            y, the room temperature of each zone [°C].
        outdoor_temp_c
            T_out [°C]: a number (one step) or one value per step.
        """
        u, y = _by_zone(flow_kg_s), _by_zone(room_temp_c)
        dp = self.return_ratio
        kw_per_kg_s_k = self.cp_air_j_per_kg_k / self.cop / 1000.0
        return kw_per_kg_s_k * sum(
            u[z] * (dp * y[z] + (1.0 - dp) * outdoor_temp_c - self.supply_air_temp_c[z])
            for z in range(self.n_zones)
        )

    def power_kw(self, flow_kg_s: Any, room_temp_c: Any, outdoor_temp_c: Any) -> Any:
        """P_H = fan + chiller power [kW] (arguments as :meth:`chiller_power_kw`)."""
        return self.fan_power_kw(flow_kg_s) + self.chiller_power_kw(
            flow_kg_s, room_temp_c, outdoor_temp_c
        )

    def room_input(self, flow_kg_s: Any, room_temp_c: Any) -> Any:
        """v_z = u_z (T_s,z − y_z) of each zone [kg/s·K], the input of the RC network.

        A numpy array of flows gives an array shaped like it; a sequence of Pyomo terms
        gives a list of expressions.
        """
        if isinstance(flow_kg_s, np.ndarray):
            return flow_kg_s * (self.supply_air_temp_c - room_temp_c)
        return [
            flow_kg_s[z] * (self.supply_air_temp_c[z] - room_temp_c[z]) for z in range(self.n_zones)
        ]

    # ------------------------------------------------ first-order Taylor expansions
    def room_input_tangent(
        self, flow_kg_s: np.ndarray, room_temp_c: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """V ≈ dv_du ∘ u + dv_dy ∘ y + offset around (u0, y0) = (flow_kg_s, room_temp_c).

        Returns
        -------
        dv_du, dv_dy, offset
            T_s − y0 [K], −u0 [kg/s] and u0∘y0 [kg/s·K] of each zone.
        """
        u0, y0 = np.asarray(flow_kg_s, float), np.asarray(room_temp_c, float)
        return self.supply_air_temp_c - y0, -u0, u0 * y0

    def fan_tangent(self, flow_kg_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each fan's power ≈ intercept + slope · u around u0 = ``flow_kg_s``.

        Returns
        -------
        intercept_kw, slope_kw_per_kg_s
            −2 P_rated (u0/u_rated)³ [kW] and 3 P_rated u0² / u_rated³ [kW per kg/s].
        """
        u0 = np.asarray(flow_kg_s, dtype=float)
        pr_kw, ur = self.fan_rated_power_w / 1000.0, self.fan_rated_flow_kg_s
        return -2.0 * pr_kw * (u0 / ur) ** 3, 3.0 * pr_kw * u0**2 / ur**3

    def chiller_tangent(
        self, flow_kg_s: np.ndarray, room_temp_c: np.ndarray, outdoor_temp_c: float
    ) -> tuple[float, np.ndarray, np.ndarray, float]:
        """Expand the chiller power to first order around (u0, y0, T_out0).

        P_c ≈ c + Σ_z (c_u,z u_z + c_y,z y_z) + c_out T_out.

        Returns
        -------
        c_kw, c_u_kw_per_kg_s, c_y_kw_per_k, c_out_kw_per_k
            The intercept [kW], the slopes per zone in flow [kW per kg/s] and room
            temperature [kW/K], and the slope in outdoor temperature [kW/K].
        """
        u0, y0 = np.asarray(flow_kg_s, float), np.asarray(room_temp_c, float)
        t0 = float(outdoor_temp_c)
        k = self.cp_air_j_per_kg_k / self.cop / 1000.0  # kW per (kg/s · K)
        dp = self.return_ratio
        mixed_minus_supply = dp * y0 + (1.0 - dp) * t0 - self.supply_air_temp_c
        return (
            float(-k * np.sum(dp * u0 * y0) - k * (1.0 - dp) * np.sum(u0) * t0),
            k * mixed_minus_supply,
            k * dp * u0,
            float(k * (1.0 - dp) * np.sum(u0)),
        )

    def scaled_flows(self, flow_kg_s: np.ndarray, scale: float) -> np.ndarray:
        """Move the flows from the minimum towards ``flow_kg_s`` by ``scale`` ∈ [0, 1]."""
        return self.flow_min_kg_s + scale * (flow_kg_s - self.flow_min_kg_s)

    def parameters(self) -> dict[str, Any]:
        """Return the parameters as plain data (lists for the per-zone arrays)."""
        return {k: v.tolist() if isinstance(v, np.ndarray) else v for k, v in self.__dict__.items()}

    @classmethod
    def of_zones(cls, zones: Sequence[Any], **plant: Any) -> AirHandler:
        """Build the air handlers of the given zones.

        ``zones`` are per-zone settings (objects with the attributes :attr:`ZONE_KEYS`);
        ``plant`` holds ``cp_air_j_per_kg_k``, ``cop``, ``return_ratio``, ``power_max_kw``.
        """
        per_zone: dict[str, Any] = {
            k: np.array([getattr(z, k) for z in zones], dtype=float) for k in cls.ZONE_KEYS
        }
        return cls(**per_zone, **plant)
