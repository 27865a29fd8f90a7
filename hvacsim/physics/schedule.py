"""Daily schedules: time-of-use prices, occupancy, comfort bands, gains and loads.

Times of day are local wall-clock minutes after midnight; a step takes the value
of the interval that holds its start time.
"""

from __future__ import annotations

import numpy as np
import pandas as pd


def minutes_of_day(index: pd.DatetimeIndex) -> np.ndarray:
    """Return the local wall-clock minutes after midnight of each time [min]."""
    return (index.hour * 60 + index.minute + index.second / 60.0).to_numpy(dtype=float)


def in_intervals(minutes: np.ndarray, intervals: list[tuple[int, int]]) -> np.ndarray:
    """Tell which times of day lie in one of the half-open intervals [a, b).

    Parameters
    ----------
    minutes
        Times of day [min after midnight].
    intervals
        Pairs (a, b) [min after midnight], each a half-open interval [a, b).

    Returns
    -------
    numpy.ndarray
        Booleans, one per time: True inside an interval.
    """
    out = np.zeros(len(minutes), dtype=bool)
    for a, b in intervals:
        out |= (minutes >= a) & (minutes < b)
    return out


def tou_prices(minutes: np.ndarray, tou: list[tuple[int, int, float]]) -> np.ndarray:
    """Return the time-of-use price of each step [currency/kWh].

    Parameters
    ----------
    minutes
        The steps' start times of day [min after midnight].
    tou
        Sorted, non-overlapping periods (a, b, price): [a, b) [min after midnight] and
        its price [currency/kWh].

    Returns
    -------
    numpy.ndarray
        The price of the period that holds each step's start [currency/kWh].

    Raises
    ------
    ValueError
        If a time of day is in no period.
    """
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
    """Return the lower and upper comfort limits of each step [°C].

    Parameters
    ----------
    occupied
        Booleans, one per step.
    band_occupied
        (lower, upper) limits while occupied [°C].
    band_unoccupied
        (lower, upper) limits while unoccupied [°C], or None for no limits then.

    Returns
    -------
    tuple of numpy.ndarray
        The lower and the upper limits per step [°C]; NaN where there is no limit.
    """
    lo = np.where(occupied, band_occupied[0], np.nan)
    hi = np.where(occupied, band_occupied[1], np.nan)
    if band_unoccupied is not None:
        lo = np.where(occupied, lo, band_unoccupied[0])
        hi = np.where(occupied, hi, band_unoccupied[1])
    return lo, hi
