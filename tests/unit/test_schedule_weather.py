"""Daily schedules (times of day, TOU prices, comfort bands) and the built-in weather."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad

from hvacsim.physics.schedule import comfort_bands, in_intervals, minutes_of_day, tou_prices
from hvacsim.physics.weather import paper_summer_day, step_means
from hvacsim.scenario import parse_clock

TZ = "America/Los_Angeles"


# ------------------------------------------------------------------ minutes_of_day
def test_minutes_of_day_across_dst_start_are_local_wall_clock():
    # 2026-03-08: clocks jump from 02:00 PST to 03:00 PDT. Hourly steps in UTC
    # starting at local midnight (08:00 UTC) read 00:00, 01:00, 03:00, 04:00 locally.
    utc = pd.date_range("2026-03-08 08:00", periods=4, freq="1h", tz="UTC")
    local = utc.tz_convert(TZ)
    assert_allclose(minutes_of_day(local), [0.0, 60.0, 180.0, 240.0], rtol=0, atol=0)


def test_minutes_of_day_across_dst_end_repeat_the_hour():
    # 2026-11-01: 01:00–02:00 happens twice (PDT then PST)
    utc = pd.date_range("2026-11-01 07:30", periods=4, freq="1h", tz="UTC")
    local = utc.tz_convert(TZ)
    # 00:30 PDT, 01:30 PDT, 01:30 PST, 02:30 PST
    assert_allclose(minutes_of_day(local), [30.0, 90.0, 90.0, 150.0], rtol=0, atol=0)


def test_minutes_of_day_are_not_utc_minutes():
    local = pd.DatetimeIndex([pd.Timestamp("2026-07-15 06:15", tz=TZ)])
    # 06:15 PDT is 13:15 UTC: the local value is wanted
    assert_allclose(minutes_of_day(local), [6 * 60 + 15], rtol=0, atol=0)


def test_minutes_of_day_counts_seconds():
    idx = pd.DatetimeIndex([pd.Timestamp("2026-07-15 23:59:30", tz=TZ)])
    assert_allclose(minutes_of_day(idx), [23 * 60 + 59.5], rtol=0, atol=1e-12)


# ------------------------------------------------------------------- in_intervals
def test_in_intervals_half_open():
    a, b = 360, 1080  # 06:00–18:00
    minutes = np.array([0.0, 359.0, 359.99, 360.0, 720.0, 1079.0, 1079.99, 1080.0, 1439.0])
    got = in_intervals(minutes, [(a, b)])
    assert got.tolist() == [False, False, False, True, True, True, True, False, False]


def test_in_intervals_union_of_several():
    minutes = np.array([0.0, 60.0, 120.0, 600.0, 1380.0, 1439.0])
    got = in_intervals(minutes, [(0, 60), (600, 660), (1380, 1440)])
    assert got.tolist() == [True, False, False, True, True, True]


def test_in_intervals_empty_list_is_never():
    assert not in_intervals(np.array([0.0, 500.0]), []).any()


# --------------------------------------------------------------------- tou_prices
PAPER_TOU = [
    ("00:00", "07:00", 0.10),
    ("07:00", "17:00", 0.14),
    ("17:00", "21:00", 0.22),
    ("21:00", "22:00", 0.14),
    ("22:00", "24:00", 0.10),
]


def paper_tou():
    return [(parse_clock(a), parse_clock(b), p) for a, b, p in PAPER_TOU]


def test_tou_prices_at_boundaries():
    minutes = np.array([0, 419, 420, 421, 1019, 1020, 1259, 1260, 1319, 1320, 1439.99])
    expected = [0.10, 0.10, 0.14, 0.14, 0.14, 0.22, 0.22, 0.14, 0.14, 0.10, 0.10]
    assert_allclose(tou_prices(minutes, paper_tou()), expected, rtol=0, atol=1e-15)


def test_tou_prices_over_a_day_of_quarter_hours():
    minutes = np.arange(96) * 15.0
    price = tou_prices(minutes, paper_tou())
    # 28 steps at 0.10 before 07:00, 40 at 0.14, 16 at 0.22, 4 at 0.14, 8 at 0.10
    expected = np.r_[[0.10] * 28, [0.14] * 40, [0.22] * 16, [0.14] * 4, [0.10] * 8]
    assert_allclose(price, expected, rtol=0, atol=1e-15)


def test_tou_prices_gap_raises():
    with pytest.raises(ValueError, match="cover"):
        tou_prices(np.array([0.0, 450.0, 500.0]), [(0, 420, 0.1), (480, 1440, 0.2)])


def test_parse_clock_values():
    assert parse_clock("00:00") == 0
    assert parse_clock("07:30") == 450
    assert parse_clock("24:00") == 1440
    for bad in ("24:30", "25:00", "7", "07:00:00", "ab:cd", "12:60"):
        with pytest.raises(ValueError, match="time of day"):
            parse_clock(bad)


# ------------------------------------------------------------------ comfort_bands
def test_comfort_bands_without_unoccupied_band():
    occ = np.array([True, False, True, False])
    lo, hi = comfort_bands(occ, (21.0, 25.0), None)
    assert_allclose(lo, [21.0, np.nan, 21.0, np.nan], rtol=0, atol=0, equal_nan=True)
    assert_allclose(hi, [25.0, np.nan, 25.0, np.nan], rtol=0, atol=0, equal_nan=True)
    assert np.isnan(lo[~occ]).all() and np.isnan(hi[~occ]).all()


def test_comfort_bands_with_unoccupied_band():
    occ = np.array([True, False, False, True])
    lo, hi = comfort_bands(occ, (21.0, 25.0), (18.0, 28.0))
    assert_allclose(lo, [21.0, 18.0, 18.0, 21.0], rtol=0, atol=0)
    assert_allclose(hi, [25.0, 28.0, 28.0, 25.0], rtol=0, atol=0)
    assert not np.isnan(lo).any()


# ------------------------------------------------------------------------ weather
def test_paper_summer_day_at_15h():
    t, i = paper_summer_day(np.array([15.0]))
    assert t[0] == pytest.approx(34.0, abs=1e-12)
    assert i[0] == pytest.approx(900.0 * math.sin(math.pi * 9.0 / 12.0), rel=1e-12)
    assert i[0] == pytest.approx(900.0 / math.sqrt(2.0), rel=1e-12)


def test_paper_summer_day_at_3h_is_dark_and_coolest():
    t, i = paper_summer_day(np.array([3.0]))
    assert t[0] == pytest.approx(20.0, abs=1e-12)  # 27 + 7 cos(−π)
    assert i[0] == pytest.approx(0.0, abs=0)


def test_paper_summer_day_noon_and_night():
    h = np.array([0.0, 6.0, 12.0, 18.0, 21.0])
    t, i = paper_summer_day(h)
    assert_allclose(i, [0.0, 0.0, 900.0, 0.0, 0.0], rtol=0, atol=1e-9)
    assert np.all(i >= 0.0)
    assert t[2] == pytest.approx(27.0 + 7.0 * math.cos(2 * math.pi * (12 - 15) / 24), abs=1e-12)


def test_step_means_of_linear_profile_is_midpoint_value():
    def linear(h):
        return 2.0 * h + 1.0, -0.5 * h

    start = np.array([0.0, 3.25, 10.0, 23.0])
    step = 0.5
    a, b = step_means(linear, start, step)
    mid = start + step / 2
    assert_allclose(a, 2.0 * mid + 1.0, rtol=1e-13, atol=1e-13)
    assert_allclose(b, -0.5 * mid, rtol=1e-13, atol=1e-13)


def test_step_means_of_paper_day_close_to_exact_integral():
    start = np.arange(96) * 0.25
    t_mean, i_mean = step_means(paper_summer_day, start, 0.25)
    for k in (0, 30, 36, 60, 71, 95):
        s = start[k]
        t_ref = quad(lambda h: paper_summer_day(np.array([h]))[0][0], s, s + 0.25)[0] / 0.25
        i_ref = quad(lambda h: paper_summer_day(np.array([h]))[1][0], s, s + 0.25)[0] / 0.25
        assert t_mean[k] == pytest.approx(t_ref, abs=1e-4)
        assert i_mean[k] == pytest.approx(i_ref, abs=0.05)
