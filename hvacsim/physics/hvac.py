"""HVAC electric power (cooling only): fans and chiller."""

from __future__ import annotations

import numpy as np


def fan_power_kw(
    flow_kg_s: np.ndarray, rated_power_w: np.ndarray, rated_flow_kg_s: np.ndarray
) -> np.ndarray:
    """P_f,i = P_rated,i · (u_i / u_rated,i)³ of each zone's fan [kW].

    flow_kg_s: u [kg/s]; rated_power_w: fan power at rated flow [W];
    rated_flow_kg_s: rated flow [kg/s].
    """
    return np.asarray(rated_power_w) * (np.asarray(flow_kg_s) / rated_flow_kg_s) ** 3 / 1000.0


def chiller_power_kw(
    flow_kg_s: np.ndarray,
    room_temp_c: np.ndarray,
    outdoor_temp_c: float | np.ndarray,
    supply_air_temp_c: np.ndarray,
    cp_air_j_per_kg_k: float,
    cop: float,
    return_ratio: float,
) -> float | np.ndarray:
    """P_c = (c_a/COP) · Σ_i u_i [d_p y_i + (1 − d_p) T_out − T_s,i] [kW].

    The mixed air (share d_p of return air at the room temperature y_i, the rest
    outdoor air) is cooled to the supply temperature T_s,i. The sum runs over the last
    axis (the zones): flows and room temperatures of several steps (steps × zones, with
    outdoor_temp_c as steps × 1) give one power per step; one step's give a float.
    """
    mixed = return_ratio * np.asarray(room_temp_c) + (1.0 - return_ratio) * np.asarray(
        outdoor_temp_c
    )
    heat_w = cp_air_j_per_kg_k * np.sum(
        np.asarray(flow_kg_s) * (mixed - supply_air_temp_c), axis=-1
    )
    power = heat_w / cop / 1000.0
    return float(power) if np.ndim(power) == 0 else power
