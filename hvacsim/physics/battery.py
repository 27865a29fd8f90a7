"""Battery state of charge.

Model "paper": SOC⁺ = (1 − ν) SOC + ρ P_b τ / Q, with P_b > 0 charging. The same
factor ρ multiplies charge and discharge, so on discharge the battery loses less
than it delivers; it is kept because the source paper uses it.
Model "split": SOC⁺ = (1 − ν) SOC + (η_c P_ch − P_dis / η_d) τ / Q with
P_ch, P_dis ≥ 0: losses on both directions, the physically right one.
"""

from __future__ import annotations


def soc_next_paper(
    soc: float, power_kw: float, dt_h: float, capacity_kwh: float, efficiency: float, decay: float
) -> float:
    """Next SOC [-] for net battery power power_kw (> 0 charging) [kW] over dt_h [h]."""
    return (1.0 - decay) * soc + efficiency * power_kw * dt_h / capacity_kwh


def soc_next_split(
    soc: float,
    charge_kw: float,
    discharge_kw: float,
    dt_h: float,
    capacity_kwh: float,
    charge_efficiency: float,
    discharge_efficiency: float,
    decay: float,
) -> float:
    """Next SOC [-] for charge and discharge powers (both ≥ 0) [kW] over dt_h [h]."""
    stored = charge_efficiency * charge_kw - discharge_kw / discharge_efficiency
    return (1.0 - decay) * soc + stored * dt_h / capacity_kwh


def split_net_power(power_kw: float) -> tuple[float, float]:
    """Charge and discharge parts (both ≥ 0) of a net battery power [kW]."""
    return max(power_kw, 0.0), max(-power_kw, 0.0)
