"""Daily schedules: time-of-use prices, occupancy, comfort bands, gains and loads.

Times of day are local wall-clock minutes after midnight; a step takes the value
of the interval that holds its start time.
"""

from __future__ import annotations

import numpy as np
import pandas as pd


def minutes_of_day(index: pd.DatetimeIndex) -> np.ndarray:
    """Local wall-clock minutes after midnight of each time [min]."""
    return (index.hour * 60 + index.minute + index.second / 60.0).to_numpy(dtype=float)


def in_intervals(minutes: np.ndarray, intervals: list[tuple[int, int]]) -> np.ndarray:
    """True where a time of day lies in one of the half-open intervals [a, b)."""
    out = np.zeros(len(minutes), dtype=bool)
    for a, b in intervals:
        out |= (minutes >= a) & (minutes < b)
    return out


def tou_prices(minutes: np.ndarray, tou: list[tuple[int, int, float]]) -> np.ndarray:
    """Price per kWh of each step from sorted, non-overlapping TOU periods [currency/kWh]."""
    price = np.full(len(minutes), np.nan)
    for a, b, p in tou:
        price[(minutes >= a) & (minutes < b)] = p
    if np.isnan(price).any():
        raise ValueError("TOU periods do not cover every time of day")
    return price


def comfort_bands(
    occupied: np.ndarray,
    band_occupied: tuple[float, float],
    band_unoccupied: tuple[float, float] | None,
) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper comfort limits per step [°C]; NaN where there is no limit."""
    lo = np.where(occupied, band_occupied[0], np.nan)
    hi = np.where(occupied, band_occupied[1], np.nan)
    if band_unoccupied is not None:
        lo = np.where(occupied, lo, band_unoccupied[0])
        hi = np.where(occupied, hi, band_unoccupied[1])
    return lo, hi
