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
from typing import Literal

import numpy as np
import pandas as pd

from hvacsim.components.pv import PVWeather
from hvacsim.errors import DataError
from hvacsim.io.epw import EpwLocation, read_epw_steps
from hvacsim.io.timeseries import read_csv_series
from hvacsim.physics import schedule, weather
from hvacsim.scenario import Scenario, parse_clock

log = logging.getLogger(__name__)

# the columns with a forecast error (forecast_error.std)
NoisyColumn = Literal["outdoor_temp_c", "solar_w_m2", "internal_gain_w", "load_kw"]
NOISY: tuple[NoisyColumn, ...] = ("outdoor_temp_c", "solar_w_m2", "internal_gain_w", "load_kw")
NON_NEGATIVE = ("solar_w_m2", "internal_gain_w", "load_kw")
DISTURBANCE_COLUMNS = ("outdoor_temp_c", "solar_w_m2", "internal_gain_w")
# weather columns that a CSV file may add (used by pv.model pvwatts)
WEATHER_OPTIONAL = ("dni_w_m2", "dhi_w_m2", "wind_speed_m_s")
HOUR = pd.Timedelta("1h")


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
    # occupied fraction of each step in [0, 1] (0/1 from daily intervals); None: occupied
    occupied_fraction: np.ndarray | None = None


def profile_length(scenario: Scenario) -> int:
    """Return the steps the profiles need: the run's and what its last window reaches."""
    n = scenario.time.n_steps
    if scenario.controller.horizon_mode == "shrinking":
        return n + 1
    return n + scenario.horizon_steps


def _columns_of(path: str) -> list[str]:
    """Return the header of a CSV file ([] if unreadable: read_csv_series then says why)."""
    try:
        return [c.strip() for c in pd.read_csv(path, nrows=0).columns]
    except Exception:
        return []


def _blend(fraction: np.ndarray, occupied: float, unoccupied: float) -> np.ndarray:
    """Return unoccupied + fraction · (occupied − unoccupied), exact at fractions 0 and 1."""
    mixed = unoccupied + fraction * (occupied - unoccupied)
    return np.where(fraction == 1.0, occupied, np.where(fraction == 0.0, unoccupied, mixed))


def _weather(
    scenario: Scenario, index: pd.DatetimeIndex, step: pd.Timedelta, minutes: np.ndarray
) -> tuple[pd.DataFrame, EpwLocation | None]:
    """Return the weather of each step of ``index`` and the weather file's location.

    The columns are the outdoor temperature and GHI (outdoor_temp_c, solar_w_m2) and, where
    the source has them, DNI, DHI and wind speed (dni_w_m2, dhi_w_m2, wind_speed_m_s).
    """
    w = scenario.weather
    out = pd.DataFrame(index=index)
    if w.builtin == "paper-summer-day":
        t_out, solar = weather.step_means(weather.paper_summer_day, minutes / 60.0, step / HOUR)
        out["outdoor_temp_c"], out["solar_w_m2"] = t_out, solar
        return out, None
    if w.epw is not None:
        year = scenario.time.index(1)[0].year if w.coerce_year else None
        data, location = read_epw_steps(w.epw, index[:-1], step, "weather.epw", year)
        return data.reindex(index), location
    csv = w.csv
    assert csv is not None  # the schema gives exactly one of builtin, epw and csv
    header = _columns_of(csv)
    optional = [c for c in WEATHER_OPTIONAL if c in header]
    if ("dni_w_m2" in optional) != ("dhi_w_m2" in optional):
        raise DataError(
            "give both dni_w_m2 and dhi_w_m2 (irradiance components), or neither",
            file=csv,
            key="weather.csv",
        )
    data = read_csv_series(
        csv, ["outdoor_temp_c", "solar_w_m2", *optional], index[:-1], step, "weather.csv"
    )
    for col in ("solar_w_m2", *optional):
        _non_negative(data[col], csv, "weather.csv", col)
    return data.reindex(index), None


def _non_negative(values: pd.Series, path: str, key: str, col: str) -> None:
    """Refuse a negative value of column ``col`` of the file ``path`` (scenario ``key``)."""
    neg = values.to_numpy(float) < 0
    if neg.any():
        at = values.index[np.flatnonzero(neg)[0]]
        raise DataError(
            f"{col} must not be negative; the step from {at.isoformat()} averages "
            f"{values.iloc[np.flatnonzero(neg)[0]]:g}",
            file=path,
            key=key,
        )


def build_profiles(scenario: Scenario) -> Profiles:
    """Expand a scenario's schedules, weather, loads, PV and forecast error to steps.

    Parameters
    ----------
    scenario
        The validated scenario; its data files are read here.

    Returns
    -------
    Profiles
        The run's steps and its last prediction window's (:func:`profile_length`).

    Raises
    ------
    DataError
        If a data file is malformed, does not cover the steps or holds values out of
        range (negative irradiance, loads or gains; occupied fractions outside [0, 1]).
    """
    length = profile_length(scenario)
    tc = scenario.time
    index = tc.index(length)
    step = tc.step_td
    minutes = schedule.minutes_of_day(index)

    occ = scenario.occupancy
    if occ.csv is not None:
        frac_s = read_csv_series(occ.csv, ["occupied"], index, step, "occupancy.csv")["occupied"]
        bad = (frac_s < 0) | (frac_s > 1)
        if bad.any():
            i = int(np.flatnonzero(bad.to_numpy())[0])
            raise DataError(
                "occupied must be 0/1 or a fraction in [0, 1]; the step from "
                f"{index[i].isoformat()} averages {frac_s.iloc[i]:g}",
                file=occ.csv,
                key="occupancy.csv",
            )
        fraction = frac_s.to_numpy(float)
        occupied = fraction > 0
    else:
        assert occ.occupied is not None  # the schema gives exactly one of occupied and csv
        occ_spans = [(parse_clock(a), parse_clock(b)) for a, b in occ.occupied]
        occupied = schedule.in_intervals(minutes, occ_spans)
        fraction = occupied.astype(float)
    band_occ, band_unocc = occ.comfort_occupied_c, occ.comfort_unoccupied_c
    lo, hi = schedule.comfort_bands(
        occupied,
        (band_occ[0], band_occ[1]),  # the schema checks that a band has two values
        (band_unocc[0], band_unocc[1]) if band_unocc is not None else None,
    )
    tariff = scenario.tariff
    if tariff.csv is not None:
        price = (
            read_csv_series(tariff.csv, ["price_per_kwh"], index[:-1], step, "tariff.csv")[
                "price_per_kwh"
            ]
            .reindex(index)
            .to_numpy(float)
        )
        negative = int((price[:-1] < 0).sum())
        if negative:
            log.info("tariff.csv: %d steps have a negative energy price", negative)
    else:
        assert tariff.tou is not None  # the schema gives exactly one of tou and csv
        tou = [(parse_clock(a), parse_clock(b), float(p)) for a, b, p in tariff.tou]
        price = schedule.tou_prices(minutes, tou)

    fc = pd.DataFrame(index=index)
    met, epw_location = _weather(scenario, index, step, minutes)
    fc["outdoor_temp_c"], fc["solar_w_m2"] = met["outdoor_temp_c"], met["solar_w_m2"]
    if occ.internal_gain_csv is not None:
        gains_s = read_csv_series(
            occ.internal_gain_csv,
            ["internal_gain_w"],
            index[:-1],
            step,
            "occupancy.internal_gain_csv",
        )["internal_gain_w"]
        _non_negative(
            gains_s, occ.internal_gain_csv, "occupancy.internal_gain_csv", "internal_gain_w"
        )
        fc["internal_gain_w"] = gains_s.reindex(index)
    else:
        gains = occ.internal_gain_w
        assert gains is not None  # the schema gives exactly one of these two sources
        fc["internal_gain_w"] = _blend(fraction, gains["occupied"], gains["unoccupied"])
    ld = scenario.loads
    if ld.inflexible_kw is not None:
        fc["load_kw"] = _blend(
            fraction, ld.inflexible_kw["occupied"], ld.inflexible_kw["unoccupied"]
        )
    else:
        load_csv = ld.csv
        assert load_csv is not None  # the schema gives exactly one of inflexible_kw and csv
        load_s = read_csv_series(load_csv, ["load_kw"], index[:-1], step, "loads.csv")["load_kw"]
        _non_negative(load_s, load_csv, "loads.csv", "load_kw")
        fc["load_kw"] = load_s.reindex(index)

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

    pv = scenario.pv
    if pv is None:
        fc["pv_kw"] = truth["pv_kw"] = 0.0
    elif pv.profile_csv is not None:
        csv = pv.profile_csv
        profile = read_csv_series(csv, ["pv_kw"], index[:-1], step, "pv.csv")["pv_kw"]
        _non_negative(profile, csv, "pv.csv", "pv_kw")
        fc["pv_kw"] = truth["pv_kw"] = profile.reindex(index)
    else:
        weather_pv = PVWeather(fc, truth, met, step, epw_location)
        fc["pv_kw"], truth["pv_kw"] = pv.profiles_kw(weather_pv)
    return Profiles(index, occupied, lo, hi, price, fc, truth, clipped, fraction)
