"""The air handler of each zone: supply-air fan and cooling coil (chiller), cooling only.

Each zone z receives supply air at the flow u_z [kg/s]. The mixed air (a share d_p of
return air at the room temperature y_z, the rest outdoor air) is cooled to the supply-air
set point T_s,z [°C] when it is warmer than that; when it is not, the coil does nothing
(free cooling) and the air is supplied at the mixed-air temperature. A chiller cannot
generate power, so its power is never negative::

    mixed air   m_z = d_p y_z + (1 − d_p) T_out
    coil        ΔT_z = max(0, m_z − T_s,z)              supply air  T_sa,z = m_z − ΔT_z
    fan         P_f = Σ_z P_rated,z (u_z / u_rated,z)³
    chiller     P_c = (c_a / COP) Σ_z u_z ΔT_z
    room input  v_z = u_z (T_sa,z − y_z)     (enters the RC network, x⁺ = A x + B v + E d)

The plant's air handler takes the exact max(0, ·). An optimisation model needs
derivatives, so the MPC's (:meth:`AirHandler.smoothed`) takes the smooth
(x + √(x² + ε²))/2 with ε = :data:`COIL_SMOOTHING_K`, for numbers and model terms alike (a
plan's powers are the model's): above the exact by ε²/(4|x|) away from the kink (2.5e-6 K
at |x| = 10 K) and by ε/2 = 0.005 K at x = 0. Where the mixed air stays warmer than the
set point (every shipped summer scenario) the model is the paper's to that accuracy.

The plant draws at most P_H,max: :meth:`AirHandler.deliver` gives the flows' supply-air
temperatures and powers with the chiller held to the power the fans leave (the supply air
then comes out warmer than its set point), as a capacity-limited chiller does.

The formulas are written once, with arithmetic only, so that the same methods give numbers
for numpy arrays (the plant, the rule-based controllers, an MPC's plan) and expressions for
Pyomo variables (the MPC models). Per-zone arguments are indexed by zone first: a sequence
of one entry per zone (Pyomo terms) or an array whose *last* axis is the zone (numpy; one
step ``(zones,)`` or several ``(steps, zones)``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

__all__ = ["COIL_SMOOTHING_K", "AirHandler", "Delivery"]

# ε of the smooth max(0, x) in optimisation models [K] (module docstring)
COIL_SMOOTHING_K = 0.01
# how far a command may exceed a limit by the solver's tolerances before it is refused
LIMIT_TOLERANCE = 1e-6


def _is_number(x: Any) -> bool:
    return isinstance(x, int | float | np.ndarray | np.floating)


def _positive_part(x: Any, smoothing_k: float) -> Any:
    """max(0, x), exact if ``smoothing_k`` is 0, else (x + √(x² + ε²))/2 (module docstring)."""
    if smoothing_k > 0.0:
        return 0.5 * (x + (x * x + smoothing_k**2) ** 0.5)
    if not _is_number(x):
        raise TypeError(
            "the exact max(0, x) has no derivative at 0: build optimisation models with "
            "AirHandler.smoothed()"
        )
    return np.maximum(0.0, x)


def _lower_of(limit: Any, x: Any, smoothing_k: float) -> Any:
    """min(limit, x) = x − max(0, x − limit); exactly ``limit`` above it when exact."""
    if smoothing_k == 0.0 and _is_number(x):
        return np.minimum(limit, x)
    return x - _positive_part(x - limit, smoothing_k)


def _by_zone(values: Any) -> Any:
    """Index ``values`` by zone first: an array's last axis moved to the front."""
    if isinstance(values, np.ndarray):
        return np.moveaxis(values, -1, 0)
    return values


@dataclass(frozen=True)
class Delivery:
    """What the air handlers delivered over a step (:meth:`AirHandler.deliver`).

    Parameters
    ----------
    flow_kg_s
        Supply-air flow of each zone [kg/s], within its bounds.
    supply_temp_c
        Supply-air temperature of each zone [°C].
    fan_power_kw, chiller_power_kw
        Fan and chiller power [kW].
    """

    flow_kg_s: np.ndarray
    supply_temp_c: np.ndarray
    fan_power_kw: float
    chiller_power_kw: float

    def room_input(self, room_temp_c: np.ndarray) -> np.ndarray:
        """v_z = u_z (T_sa,z − y_z) of each zone [kg/s·K] with the delivered air."""
        return self.flow_kg_s * (self.supply_temp_c - room_temp_c)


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
    coil_smoothing_k
        ε of the coil's max(0, ·) [K]: 0 (exact, the plant) or > 0 (smooth, an
        optimisation model; :meth:`smoothed`).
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
    coil_smoothing_k: float = 0.0

    # the per-zone parameters, as the scenario's building.zones.<zone> keys name them
    ZONE_KEYS = (
        "supply_air_temp_c",
        "flow_min_kg_s",
        "flow_max_kg_s",
        "fan_rated_power_w",
        "fan_rated_flow_kg_s",
    )

    def smoothed(self) -> AirHandler:
        """Return this air handler with the smooth coil of optimisation models (ε > 0)."""
        if self.coil_smoothing_k > 0.0:
            return self
        return replace(self, coil_smoothing_k=COIL_SMOOTHING_K)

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

    def mixed_air_temp_c(self, room_temp_c: Any, outdoor_temp_c: Any) -> list[Any]:
        """m_z = d_p y_z + (1 − d_p) T_out of each zone [°C] (a list, zone first).

        Parameters
        ----------
        room_temp_c
            y, the room temperature of each zone [°C].
        outdoor_temp_c
            T_out [°C]: a number (one step) or one value per step.
        """
        y, dp = _by_zone(room_temp_c), self.return_ratio
        return [dp * y[z] + (1.0 - dp) * outdoor_temp_c for z in range(self.n_zones)]

    def coil_drop_k(self, room_temp_c: Any, outdoor_temp_c: Any) -> list[Any]:
        """ΔT_z = max(0, m_z − T_s,z), the cooling coil's temperature drop [K] (zone first)."""
        mixed = self.mixed_air_temp_c(room_temp_c, outdoor_temp_c)
        eps = self.coil_smoothing_k
        return [
            _positive_part(mixed[z] - self.supply_air_temp_c[z], eps) for z in range(self.n_zones)
        ]

    def supply_temp_c(self, room_temp_c: Any, outdoor_temp_c: Any) -> list[Any]:
        """T_sa,z = min(T_s,z, m_z), the supply-air temperature of each zone [°C] (zone first)."""
        mixed = self.mixed_air_temp_c(room_temp_c, outdoor_temp_c)
        eps = self.coil_smoothing_k
        return [_lower_of(self.supply_air_temp_c[z], mixed[z], eps) for z in range(self.n_zones)]

    def chiller_power_kw(self, flow_kg_s: Any, room_temp_c: Any, outdoor_temp_c: Any) -> Any:
        """Chiller power (c_a/COP) Σ_z u_z max(0, m_z − T_s,z) [kW], never negative.

        Parameters
        ----------
        flow_kg_s
            u of each zone [kg/s].
        room_temp_c
            y, the room temperature of each zone [°C].
        outdoor_temp_c
            T_out [°C]: a number (one step) or one value per step.
        """
        u = _by_zone(flow_kg_s)
        drop = self.coil_drop_k(room_temp_c, outdoor_temp_c)
        kw_per_kg_s_k = self.cp_air_j_per_kg_k / self.cop / 1000.0
        return kw_per_kg_s_k * sum(u[z] * drop[z] for z in range(self.n_zones))

    def power_kw(self, flow_kg_s: Any, room_temp_c: Any, outdoor_temp_c: Any) -> Any:
        """P_H = fan + chiller power [kW] (arguments as :meth:`chiller_power_kw`)."""
        return self.fan_power_kw(flow_kg_s) + self.chiller_power_kw(
            flow_kg_s, room_temp_c, outdoor_temp_c
        )

    def room_input(self, flow_kg_s: Any, room_temp_c: Any, outdoor_temp_c: Any) -> Any:
        """v_z = u_z (T_sa,z − y_z) of each zone [kg/s·K], the input of the RC network.

        A numpy array of flows gives an array shaped like it; a sequence of Pyomo terms
        gives a list of expressions. ``outdoor_temp_c`` as in :meth:`chiller_power_kw`.
        """
        supply = self.supply_temp_c(room_temp_c, outdoor_temp_c)
        if isinstance(flow_kg_s, np.ndarray):
            return flow_kg_s * (np.moveaxis(np.asarray(supply, dtype=float), 0, -1) - room_temp_c)
        return [flow_kg_s[z] * (supply[z] - room_temp_c[z]) for z in range(self.n_zones)]

    def deliver(
        self, flow_kg_s: np.ndarray, room_temp_c: np.ndarray, outdoor_temp_c: float
    ) -> Delivery:
        """Return what the air handlers deliver over a step at the flows ``flow_kg_s`` [kg/s].

        The chiller draws at most what the fans leave of P_H,max: when the coils would need
        more, every coil's drop is scaled by the same factor and the supply air comes out
        warmer than its set point.

        A zone's air handler may also be off (flow 0, below a positive minimum). Commands
        within :data:`LIMIT_TOLERANCE` of a flow bound or of 0 (a solver's bound relaxation)
        are delivered there.

        Parameters
        ----------
        flow_kg_s
            u of each zone [kg/s], within its bounds or 0.
        room_temp_c
            y, the room temperature of each zone [°C].
        outdoor_temp_c
            T_out [°C].

        Returns
        -------
        Delivery
            The flows, the supply-air temperatures and the fan and chiller power.

        Raises
        ------
        ValueError
            A flow outside its bounds, or flows whose fans alone draw more than
            P_H,max (beyond the solver's tolerance :data:`LIMIT_TOLERANCE`): a
            controller's command the equipment cannot follow.
        """
        u = np.asarray(flow_kg_s, dtype=float)
        tol = LIMIT_TOLERANCE
        off = np.abs(u) <= tol  # an air handler switched off (a thermostat's night)
        if np.any(~off & ((u < self.flow_min_kg_s - tol) | (u > self.flow_max_kg_s + tol))):
            raise ValueError(
                f"flows {u.tolist()} kg/s outside their bounds [{self.flow_min_kg_s.tolist()}, "
                f"{self.flow_max_kg_s.tolist()}] (or 0, off)"
            )
        u = np.where(off, 0.0, np.clip(u, self.flow_min_kg_s, self.flow_max_kg_s))
        fan = float(self.fan_power_kw(u))
        if fan > self.power_max_kw + tol:
            raise ValueError(
                f"flows {u.tolist()} kg/s need {fan:.6g} kW of fan power, more than "
                f"hvac_power_max_kw = {self.power_max_kw:.6g}"
            )
        mixed = np.asarray(self.mixed_air_temp_c(room_temp_c, outdoor_temp_c), dtype=float)
        drop = np.asarray(self.coil_drop_k(room_temp_c, outdoor_temp_c), dtype=float)
        chiller = float(self.chiller_power_kw(u, room_temp_c, outdoor_temp_c))
        supply = np.minimum(self.supply_air_temp_c, mixed)
        room_left_kw = max(0.0, self.power_max_kw - fan)
        if chiller > room_left_kw:
            share = room_left_kw / chiller
            supply = mixed - share * drop
            chiller = room_left_kw
        return Delivery(
            flow_kg_s=u, supply_temp_c=supply, fan_power_kw=fan, chiller_power_kw=chiller
        )

    # ------------------------------------------------ first-order Taylor expansions
    def room_input_tangent(
        self, flow_kg_s: np.ndarray, room_temp_c: np.ndarray, outdoor_temp_c: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """V ≈ dv_du ∘ u + dv_dy ∘ y + dv_dout T_out + offset around (u0, y0, T_out0).

        The tangent of the branch the coil is on at the point: a coil that cools
        (m_z > T_s,z) supplies T_s,z; one that does nothing supplies m_z.

        Returns
        -------
        dv_du, dv_dy, dv_dout, offset
            Per zone: [K], [kg/s], [kg/s] and [kg/s·K].
        """
        u0, y0 = np.asarray(flow_kg_s, float), np.asarray(room_temp_c, float)
        t0 = float(outdoor_temp_c)
        cools = self._cools(y0, t0)
        dp = self.return_ratio
        supply = np.where(cools, self.supply_air_temp_c, dp * y0 + (1.0 - dp) * t0)
        dv_du = supply - y0
        dv_dy = np.where(cools, -u0, -(1.0 - dp) * u0)
        dv_dout = np.where(cools, 0.0, (1.0 - dp) * u0)
        offset = u0 * (supply - y0) - dv_du * u0 - dv_dy * y0 - dv_dout * t0
        return dv_du, dv_dy, dv_dout, offset

    def _cools(self, room_temp_c: np.ndarray, outdoor_temp_c: float) -> np.ndarray:
        """Whether each zone's coil cools (mixed air warmer than its set point)."""
        mixed = np.asarray(self.mixed_air_temp_c(room_temp_c, outdoor_temp_c), dtype=float)
        return mixed > self.supply_air_temp_c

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

        P_c ≈ c + Σ_z (c_u,z u_z + c_y,z y_z) + c_out T_out, on the branch each coil is on
        at the point (a coil that does nothing adds nothing).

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
        on = self._cools(y0, t0).astype(float)
        mixed_minus_supply = dp * y0 + (1.0 - dp) * t0 - self.supply_air_temp_c
        return (
            float(-k * np.sum(on * dp * u0 * y0) - k * (1.0 - dp) * np.sum(on * u0) * t0),
            k * on * mixed_minus_supply,
            k * on * dp * u0,
            float(k * (1.0 - dp) * np.sum(on * u0)),
        )

    def scaled_flows(self, flow_kg_s: np.ndarray, scale: float) -> np.ndarray:
        """Move the flows from the minimum towards ``flow_kg_s`` by ``scale`` ∈ [0, 1]."""
        return self.flow_min_kg_s + scale * (flow_kg_s - self.flow_min_kg_s)

    def flows_within_limit(
        self,
        flow_kg_s: np.ndarray,
        power_kw: Callable[[np.ndarray], float],
        xtol: float = 1e-12,
    ) -> tuple[np.ndarray, float | None]:
        """Scale the flows down together towards u_min until ``power_kw(flows)`` ≤ P_H,max.

        Parameters
        ----------
        flow_kg_s
            The flows wanted [kg/s].
        power_kw
            The power the limit applies to, of the flows [kW] (the fans alone, or the
            fans and the chiller at given temperatures).
        xtol
            Tolerance of the scale (Brent's method).

        Returns
        -------
        tuple
            The flows and the scale s ∈ [0, 1] that :meth:`scaled_flows` applied: the flows
            themselves and 1.0 where they respect the limit; the flows themselves and None
            where even the minimum flows (s = 0) do not, which is the caller's to handle.
        """
        from scipy.optimize import brentq

        def excess(scale: float) -> float:
            return float(power_kw(self.scaled_flows(flow_kg_s, scale))) - self.power_max_kw

        if excess(1.0) <= 0.0:
            return flow_kg_s, 1.0
        if excess(0.0) >= 0.0:
            return flow_kg_s, None
        s = float(brentq(excess, 0.0, 1.0, xtol=xtol))
        return self.scaled_flows(flow_kg_s, s), s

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
