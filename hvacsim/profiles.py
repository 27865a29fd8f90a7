"""Per-step profiles of a run: schedules, the controller's forecast and the truth.

The forecast is the nominal profile (built-in or from files). The plant sees the
truth D = d + ε, ε ~ N(0, σ²) drawn once per step from a generator seeded with
``forecast_error.seed``; every column's errors are always drawn, so adding a σ for
one quantity does not change the others' draws. Irradiance, internal gains and
loads cannot be negative: where the error would make them so the truth is set to
zero, and the number of such steps is logged and reported.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from hvacsim.io.timeseries import read_csv_series
from hvacsim.physics import pv as pv_model
from hvacsim.physics import schedule, weather
from hvacsim.scenario import Scenario, parse_clock

log = logging.getLogger(__name__)

NOISY = ("outdoor_temp_c", "solar_w_m2", "internal_gain_w", "load_kw")
NON_NEGATIVE = ("solar_w_m2", "internal_gain_w", "load_kw")
DISTURBANCE_COLUMNS = ("outdoor_temp_c", "solar_w_m2", "internal_gain_w")


@dataclass(frozen=True)
class Profiles:
    """Everything indexed by step 0 … L−1 (the run plus its last prediction window).

    ``forecast`` and ``truth`` have the columns outdoor_temp_c, solar_w_m2,
    internal_gain_w, load_kw, pv_kw; ``temp_min_c``/``temp_max_c`` are NaN where
    there is no limit.
    """

    index: pd.DatetimeIndex
    occupied: np.ndarray
    temp_min_c: np.ndarray
    temp_max_c: np.ndarray
    price_per_kwh: np.ndarray
    forecast: pd.DataFrame
    truth: pd.DataFrame
    clipped_steps: dict[str, int] = field(default_factory=dict)


def profile_length(scenario: Scenario) -> int:
    """Steps needed: the run's plus what its last prediction window reaches."""
    n = scenario.time.n_steps
    if scenario.controller.horizon_mode == "shrinking":
        return n + 1
    return n + scenario.horizon_steps


def build_profiles(scenario: Scenario) -> Profiles:
    """Expand a scenario's schedules, weather, loads, PV and forecast error to steps."""
    length = profile_length(scenario)
    tc = scenario.time
    index = tc.index(length)
    step = tc.step_td
    step_h = tc.dt_s / 3600.0
    minutes = schedule.minutes_of_day(index)

    occ_spans = [(parse_clock(a), parse_clock(b)) for a, b in scenario.occupancy.occupied]
    occupied = schedule.in_intervals(minutes, occ_spans)
    band_unocc = scenario.occupancy.comfort_unoccupied_c
    lo, hi = schedule.comfort_bands(
        occupied,
        tuple(scenario.occupancy.comfort_occupied_c),
        tuple(band_unocc) if band_unocc is not None else None,
    )
    tou = [(parse_clock(a), parse_clock(b), float(p)) for a, b, p in scenario.tariff.tou]
    price = schedule.tou_prices(minutes, tou)

    fc = pd.DataFrame(index=index)
    w = scenario.weather
    if w.builtin == "paper-summer-day":
        t_out, solar = weather.step_means(weather.paper_summer_day, minutes / 60.0, step_h)
        fc["outdoor_temp_c"], fc["solar_w_m2"] = t_out, solar
    else:
        data = read_csv_series(
            w.csv, ["outdoor_temp_c", "solar_w_m2"], index[:-1], step, "weather.csv"
        )
        fc["outdoor_temp_c"] = data["outdoor_temp_c"].reindex(index)
        fc["solar_w_m2"] = data["solar_w_m2"].reindex(index)
    gains = scenario.occupancy.internal_gain_w
    fc["internal_gain_w"] = np.where(occupied, gains["occupied"], gains["unoccupied"])
    ld = scenario.loads
    if ld.inflexible_kw is not None:
        fc["load_kw"] = np.where(
            occupied, ld.inflexible_kw["occupied"], ld.inflexible_kw["unoccupied"]
        )
    else:
        fc["load_kw"] = read_csv_series(ld.csv, ["load_kw"], index[:-1], step, "loads.csv")[
            "load_kw"
        ].reindex(index)

    rng = np.random.default_rng(scenario.forecast_error.seed)
    eps = rng.standard_normal((length, len(NOISY)))
    sigma = np.array([scenario.forecast_error.std.get(c, 0.0) for c in NOISY])
    truth = fc.copy()
    clipped: dict[str, int] = {}
    for j, col in enumerate(NOISY):
        truth[col] = fc[col].to_numpy() + sigma[j] * eps[:, j]
        if col in NON_NEGATIVE:
            neg = truth[col].to_numpy() < 0
            if neg.any():
                clipped[col] = int(neg.sum())
                truth.loc[neg, col] = 0.0
    for col, count in clipped.items():
        log.info(
            "forecast error made the true %s negative in %d of %d steps; set to 0 there",
            col,
            count,
            length,
        )

    pv = scenario.pv
    if pv is None or (pv.rated_kw == 0 and pv.csv is None):
        fc["pv_kw"] = truth["pv_kw"] = 0.0
    elif pv.csv is not None:
        profile = read_csv_series(pv.csv, ["pv_kw"], index[:-1], step, "pv.csv")["pv_kw"]
        fc["pv_kw"] = truth["pv_kw"] = profile.reindex(index)
    else:
        fc["pv_kw"] = pv_model.pv_power_kw(fc["solar_w_m2"].fillna(0.0), pv.rated_kw)
        truth["pv_kw"] = pv_model.pv_power_kw(truth["solar_w_m2"].fillna(0.0), pv.rated_kw)
        fc.loc[fc["solar_w_m2"].isna(), "pv_kw"] = np.nan
        truth.loc[truth["solar_w_m2"].isna(), "pv_kw"] = np.nan
    return Profiles(index, occupied, lo, hi, price, fc, truth, clipped)
