"""PV generation."""

from __future__ import annotations

import numpy as np

STC_IRRADIANCE_W_M2 = 1000.0


def pv_power_kw(solar_w_m2: np.ndarray, rated_kw: float) -> np.ndarray:
    """P_pv = α · P_pv,rated with α = irradiance / 1000 W/m² [kW].

    Negative irradiance is not physical and is not accepted here.
    """
    solar = np.asarray(solar_w_m2, dtype=float)
    if np.any(solar < 0):
        raise ValueError("irradiance must not be negative")
    return solar / STC_IRRADIANCE_W_M2 * rated_kw
