"""Built-in weather profiles."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

SUBSAMPLES = 8


def paper_summer_day(hour_of_day: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the outdoor temperature [°C] and irradiance [W/m²] of the paper's summer day.

    T_out = 27 + 7 cos(2π (h − 15)/24);  I = max(0, 900 sin(π (h − 6)/12)).

    Parameters
    ----------
    hour_of_day
        Hours of day [h], any shape.

    Returns
    -------
    tuple of numpy.ndarray
        T_out [°C] and I [W/m²], of the shape of ``hour_of_day``.
    """
    h = np.asarray(hour_of_day, dtype=float)
    t_out = 27.0 + 7.0 * np.cos(2.0 * np.pi * (h - 15.0) / 24.0)
    solar = np.maximum(0.0, 900.0 * np.sin(np.pi * (h - 6.0) / 12.0))
    return t_out, solar


def step_means(
    profile: Callable[[np.ndarray], tuple[np.ndarray, ...]],
    start_hour: np.ndarray,
    step_h: float,
) -> tuple[np.ndarray, ...]:
    """Average a daily profile over each step [start, start + step) by the midpoint rule.

    Parameters
    ----------
    profile
        A function of the hour of day [h] (an array) returning a tuple of arrays of
        its shape, e.g. :func:`paper_summer_day`.
    start_hour
        The steps' start hours of day [h].
    step_h
        The step [h].

    Returns
    -------
    tuple of numpy.ndarray
        One array per output of ``profile``: its mean over each step, in its unit.
    """
    offsets = (np.arange(SUBSAMPLES) + 0.5) / SUBSAMPLES * step_h
    hours = (np.asarray(start_hour)[:, None] + offsets[None, :]) % 24.0
    values = profile(hours)
    return tuple(v.mean(axis=1) for v in values)
