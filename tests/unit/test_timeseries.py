"""CSV time series: validation messages and resampling onto the scenario's steps.

Expected values are worked out by hand from the small files written here.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import pandas as pd
import pytest
from numpy.testing import assert_allclose

from hvacsim.errors import DataError, ScenarioError
from hvacsim.io.timeseries import read_csv_series

TZ = "America/Los_Angeles"
STEP = pd.Timedelta("15min")
KEY = "weather.csv"
COLS = ["outdoor_temp_c", "solar_w_m2"]
HEADER = "time,outdoor_temp_c,solar_w_m2"


def run_index(n: int = 4) -> pd.DatetimeIndex:
    """Step starts 00:00, 00:15, … local time on 2026-07-15 (PDT, UTC−7)."""
    return pd.date_range("2026-07-15 00:00", periods=n, freq="15min", tz=TZ)


def sample_times(n: int, freq: str = "5min", start: str = "2026-07-15 00:00"):
    return pd.date_range(start, periods=n, freq=freq, tz=TZ)


def weather_rows(times, temp=lambda k: 20.0 + 0.1 * k, solar=lambda k: 10.0 * k):
    return [f"{t.isoformat()},{temp(k)},{solar(k)}" for k, t in enumerate(times)]


def write(tmp_path: Path, name: str, lines: list[str]) -> Path:
    p = tmp_path / name
    p.write_text("\n".join(lines) + "\n")
    return p


def read(path: Path, columns=COLS, index=None, step=STEP, optional=()):
    index = run_index() if index is None else index
    return read_csv_series(str(path), list(columns), index, step, KEY, optional)


def expect_error(path: Path, *fragments: str, columns=COLS, index=None) -> DataError:
    with pytest.raises(DataError) as info:
        read(path, columns, index)
    err = info.value
    assert isinstance(err, ScenarioError)
    text = str(err)
    assert str(path) in text
    assert f"key '{KEY}'" in text
    assert err.file == str(path)
    assert err.key == KEY
    for frag in fragments:
        assert frag in text, f"{frag!r} not in {text!r}"
    return err


# ------------------------------------------------------------------ valid files
def test_temperature_taken_at_step_start_with_utc_offset_times(tmp_path):
    # 13 samples every 5 min, 00:00–01:00 local, written with a +00:00 offset
    times = sample_times(13).tz_convert("UTC")
    p = write(tmp_path, "w.csv", [HEADER, *weather_rows(times)])
    out = read(p, ["outdoor_temp_c"])
    assert out.index.equals(run_index())
    # steps start at samples 0, 3, 6, 9: 20 + 0.1 k
    assert_allclose(out["outdoor_temp_c"], [20.0, 20.3, 20.6, 20.9], rtol=0, atol=1e-12)


def test_temperature_linearly_interpolated_between_samples(tmp_path):
    # samples at 23:57:30 + 5 k min with value k²: each step start lies halfway
    # between samples k and k+1 (k = 0, 3, 6, 9) → (k² + (k+1)²)/2
    times = sample_times(20, start="2026-07-14 23:57:30")
    lines = ["time,outdoor_temp_c", *[f"{t.isoformat()},{k * k}" for k, t in enumerate(times)]]
    out = read(write(tmp_path, "t.csv", lines), ["outdoor_temp_c"])
    assert_allclose(out["outdoor_temp_c"], [0.5, 12.5, 42.5, 90.5], rtol=0, atol=1e-9)


def test_times_in_another_offset_are_converted(tmp_path):
    # the same instants written as +02:00 wall-clock times
    times = sample_times(13).tz_convert("Europe/Paris")
    assert times[0].isoformat().endswith("+02:00")
    out = read(write(tmp_path, "w.csv", [HEADER, *weather_rows(times)]), ["outdoor_temp_c"])
    assert_allclose(out["outdoor_temp_c"], [20.0, 20.3, 20.6, 20.9], rtol=0, atol=1e-12)


def test_powers_averaged_over_the_step(tmp_path):
    # solar_w_m2 = 10 k; step j averages samples 3j, 3j+1, 3j+2 → 10 (3j + 1)
    times = sample_times(13)
    out = read(write(tmp_path, "w.csv", [HEADER, *weather_rows(times)]))
    assert_allclose(out["solar_w_m2"], [10.0, 40.0, 70.0, 100.0], rtol=0, atol=1e-12)
    assert_allclose(out["outdoor_temp_c"], [20.0, 20.3, 20.6, 20.9], rtol=0, atol=1e-12)


def test_file_that_exactly_covers_the_run_is_accepted(tmp_path):
    # the last step [00:45, 01:00) needs samples up to 00:55 with a 5-min spacing
    times = sample_times(12)
    out = read(write(tmp_path, "w.csv", [HEADER, *weather_rows(times)]))
    assert_allclose(out["solar_w_m2"], [10.0, 40.0, 70.0, 100.0], rtol=0, atol=1e-12)


def test_samples_at_the_step_spacing(tmp_path):
    # one sample per step: the values are taken as they are
    times = sample_times(4, "15min")
    out = read(write(tmp_path, "w.csv", [HEADER, *weather_rows(times)]))
    assert_allclose(out["solar_w_m2"], [0.0, 10.0, 20.0, 30.0], rtol=0, atol=1e-12)


def test_nanosecond_index_gives_same_result(tmp_path):
    times = sample_times(13)
    p = write(tmp_path, "w.csv", [HEADER, *weather_rows(times)])
    out = read(p, ["outdoor_temp_c"], index=run_index().as_unit("ns"))
    assert_allclose(out["outdoor_temp_c"], [20.0, 20.3, 20.6, 20.9], rtol=0, atol=1e-12)


def test_no_user_warning(tmp_path):
    p = write(tmp_path, "w.csv", [HEADER, *weather_rows(sample_times(13))])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        read(p, ["outdoor_temp_c"])
    assert [str(w.message) for w in caught if issubclass(w.category, UserWarning)] == []


def test_spaces_around_header_names_are_ignored(tmp_path):
    # an optional column written " dni_w_m2" is read, not silently left out
    times = sample_times(13)
    lines = ["time, outdoor_temp_c, solar_w_m2, dni_w_m2"]
    lines += [f"{t.isoformat()},20,{k},{2 * k}" for k, t in enumerate(times)]
    out = read(write(tmp_path, "w.csv", lines), optional=["dni_w_m2", "dhi_w_m2"])
    assert list(out.columns) == ["outdoor_temp_c", "solar_w_m2", "dni_w_m2"]
    assert_allclose(out["dni_w_m2"], [2.0, 8.0, 14.0, 20.0], rtol=0, atol=1e-12)


# ------------------------------------------------------------------------ errors
def test_missing_column(tmp_path):
    p = write(tmp_path, "w.csv", ["time,outdoor_temp_c", "2026-07-15T00:00-07:00,20"])
    expect_error(p, "missing column", "solar_w_m2")


def test_missing_time_column(tmp_path):
    p = write(tmp_path, "w.csv", ["when,outdoor_temp_c,solar_w_m2", "x,1,2"])
    expect_error(p, "missing column", "'time'")


def test_nan_value(tmp_path):
    lines = [HEADER, *weather_rows(sample_times(13))]
    lines[3] = lines[3].rsplit(",", 1)[0] + ","  # data row 2 (file row 4): empty solar
    expect_error(write(tmp_path, "w.csv", lines), "row 4", "missing or non-numeric")


def test_non_numeric_value(tmp_path):
    lines = [HEADER, *weather_rows(sample_times(13))]
    lines[6] = lines[6].split(",")[0] + ",warm,0"  # file row 7
    expect_error(write(tmp_path, "w.csv", lines), "row 7", "missing or non-numeric")


def test_naive_timestamps(tmp_path):
    times = sample_times(13).tz_localize(None)
    lines = [HEADER, *weather_rows(times)]
    assert "+" not in lines[1] and lines[1].count("-") == 2
    expect_error(write(tmp_path, "w.csv", lines), "row 2", "no UTC offset")


def test_one_naive_timestamp_among_aware_ones(tmp_path):
    lines = [HEADER, *weather_rows(sample_times(13))]
    lines[5] = lines[5].replace("-07:00", "", 1)  # file row 6
    expect_error(write(tmp_path, "w.csv", lines), "row 6", "no UTC offset")


def test_duplicate_timestamp(tmp_path):
    lines = [HEADER, *weather_rows(sample_times(13))]
    lines.insert(3, lines[2])  # 00:05 twice
    expect_error(write(tmp_path, "w.csv", lines), "duplicate timestamp", "07:05:00")


def test_unsorted(tmp_path):
    lines = [HEADER, *weather_rows(sample_times(13))]
    lines[3], lines[4] = lines[4], lines[3]  # data rows 2 and 3 swapped
    # data row 3 (00:10) is the first one earlier than its predecessor: file row 5
    expect_error(write(tmp_path, "w.csv", lines), "not sorted", "row 5")


def test_uneven_spacing_gap(tmp_path):
    lines = [HEADER, *weather_rows(sample_times(13))]
    del lines[5]  # drop 00:20; 00:25 (07:25 UTC) follows a 10-min gap
    expect_error(write(tmp_path, "w.csv", lines), "uneven spacing", "07:25:00+00:00")


def test_data_too_short(tmp_path):
    times = sample_times(9)  # 00:00–00:40, the run needs data to 00:55
    err = expect_error(
        write(tmp_path, "w.csv", [HEADER, *weather_rows(times)]), "data cover", "needs"
    )
    assert "07:40:00+00:00" in err.message  # the last sample, in UTC


def test_data_starting_too_late(tmp_path):
    times = sample_times(13, start="2026-07-15 00:05")
    expect_error(write(tmp_path, "w.csv", [HEADER, *weather_rows(times)]), "data cover")


def test_header_only(tmp_path):
    expect_error(write(tmp_path, "w.csv", [HEADER]), "header but no rows")


def test_zero_bytes(tmp_path):
    p = tmp_path / "w.csv"
    p.write_bytes(b"")
    expect_error(p, "header row")


def test_file_not_found(tmp_path):
    expect_error(tmp_path / "absent.csv", "file not found")


# ------------------------------------- samples coarser than the step, or not lined up with it
# A sample of a held quantity is the mean over the interval [t, t + spacing) that starts at
# its time; a step's value is the overlap-weighted mean of the samples it overlaps. The
# expected values below are the overlaps worked out by hand.
def one_column(tmp_path: Path, column: str, times, values) -> Path:
    rows = [f"{t.isoformat()},{v}" for t, v in zip(times, values, strict=True)]
    lines = [f"time,{column}", *rows]
    return write(tmp_path, f"{column}.csv", lines)


def test_hourly_prices_are_held_over_the_quarter_hours_exactly(tmp_path):
    # day-ahead prices for 00:00 and 01:00: each 15-minute step lies inside one hour
    p = one_column(tmp_path, "price_per_kwh", sample_times(2, "1h"), [0.137, 0.291])
    out = read(p, ["price_per_kwh"], index=run_index(8))
    assert out["price_per_kwh"].tolist() == [0.137] * 4 + [0.291] * 4  # exactly, not ≈


def test_hourly_temperatures_are_interpolated_at_the_step_starts(tmp_path):
    # 20 °C at 00:00, 24 °C at 01:00, 22 °C at 02:00; steps start every 15 minutes
    p = one_column(tmp_path, "outdoor_temp_c", sample_times(3, "1h"), [20.0, 24.0, 22.0])
    out = read(p, ["outdoor_temp_c"], index=run_index(8))
    expected = [20.0, 21.0, 22.0, 23.0, 24.0, 23.5, 23.0, 22.5]
    assert_allclose(out["outdoor_temp_c"], expected, rtol=0, atol=1e-12)


def test_hourly_weather_file_at_quarter_hour_steps(tmp_path):
    # temperature interpolated, irradiance held: the weather CSV of an hourly station
    times = sample_times(3, "1h")
    lines = [HEADER, *[f"{t.isoformat()},{20 + 4 * k},{300 * k}" for k, t in enumerate(times)]]
    out = read(write(tmp_path, "w.csv", lines), index=run_index(8))
    assert out["solar_w_m2"].tolist() == [0.0] * 4 + [300.0] * 4
    assert_allclose(out["outdoor_temp_c"], 20 + 4 * (pd.RangeIndex(8) / 4), rtol=0, atol=1e-12)


def test_steps_straddling_two_samples_not_lined_up_with_them(tmp_path):
    # 30-minute samples at 23:40, 00:10, 00:40, 01:10 (each holds for 30 min from its time)
    times = sample_times(4, "30min", start="2026-07-14 23:40")
    p = one_column(tmp_path, "load_kw", times, [1.0, 2.0, 4.0, 8.0])
    out = read(p, ["load_kw"])
    # [00:00, 00:15): 10 min of 1.0 (23:40–00:10), 5 min of 2.0 → (10 + 10)/15
    # [00:15, 00:30): inside 00:10–00:40 → 2.0
    # [00:30, 00:45): 10 min of 2.0, 5 min of 4.0 → (20 + 20)/15
    # [00:45, 01:00): inside 00:40–01:10 → 4.0
    got = out["load_kw"].to_numpy()
    assert_allclose(got, [20 / 15, 2.0, 40 / 15, 4.0], rtol=1e-15, atol=0)
    assert got[1] == 2.0 and got[3] == 4.0  # a step inside one sample: its value, exactly


def test_spacing_that_neither_divides_nor_is_a_multiple_of_the_step(tmp_path):
    # 7-minute samples k = 0, 1, … at 7k minutes: solar 10 k (held), temperature k² (at
    # its time). 15-minute steps overlap three samples each:
    # [0, 15): k=0 for 7 min, k=1 for 7, k=2 for 1     → (0·7 + 10·7 + 20·1)/15 = 90/15
    # [15, 30): k=2 for 6, k=3 for 7, k=4 for 2        → (120 + 210 + 80)/15 = 410/15
    # [30, 45): k=4 for 5, k=5 for 7, k=6 for 3        → (200 + 350 + 180)/15 = 730/15
    # [45, 60): k=6 for 4, k=7 for 7, k=8 for 4        → (240 + 490 + 320)/15 = 1050/15
    times = sample_times(10, "7min")
    lines = [HEADER, *[f"{t.isoformat()},{k * k},{10 * k}" for k, t in enumerate(times)]]
    out = read(write(tmp_path, "w.csv", lines))
    assert_allclose(out["solar_w_m2"], [6.0, 410 / 15, 730 / 15, 70.0], rtol=1e-14, atol=0)
    # temperatures at 0, 15, 30, 45 min: between samples 2 (14 min) and 3 (21 min), 4 (28)
    # and 5 (35), 6 (42) and 7 (49)
    expected = [0.0, 4 + 5 * 1 / 7, 16 + 9 * 2 / 7, 36 + 13 * 3 / 7]
    assert_allclose(out["outdoor_temp_c"], expected, rtol=0, atol=1e-12)


def test_two_hour_steps_average_half_hour_samples(tmp_path):
    p = one_column(tmp_path, "pv_kw", sample_times(4, "30min"), [1.0, 2.0, 3.0, 6.0])
    out = read(p, ["pv_kw"], index=run_index(1), step=pd.Timedelta("2h"))
    assert out["pv_kw"].iloc[0] == pytest.approx(3.0, rel=1e-15)


def test_constant_samples_give_their_value_exactly(tmp_path):
    # 5-minute samples of 0.1 (not a binary fraction): every step mean is 0.1 exactly, so
    # an occupied fraction of 1 stays 1 and 0 stays 0
    p = one_column(tmp_path, "occupied", sample_times(12), [0.1] * 6 + [1] * 3 + [0] * 3)
    out = read(p, ["occupied"])
    assert out["occupied"].tolist() == [0.1, 0.1, 1.0, 0.0]


def test_hourly_file_must_reach_the_last_temperature(tmp_path):
    # held prices need the 01:00 sample only (it holds to 02:00); the temperature at the
    # last step's start, 01:45, needs a sample at or after 01:45
    times = sample_times(2, "1h")
    lines = [HEADER, *[f"{t.isoformat()},20,0" for t in times]]
    err = expect_error(write(tmp_path, "w.csv", lines), "data cover", index=run_index(8))
    assert "08:45:00+00:00" in err.message  # 01:45 PDT in UTC
    assert "interpolated" in err.message
    p = one_column(tmp_path, "price_per_kwh", times, [0.1, 0.2])
    assert read(p, ["price_per_kwh"], index=run_index(8))["price_per_kwh"].iloc[-1] == 0.2


@pytest.mark.parametrize("fault", ["gap", "unsorted", "duplicate"])
def test_hourly_files_with_gaps_or_disorder_stay_errors(tmp_path, fault):
    lines = [HEADER, *weather_rows(sample_times(4, "1h"))]
    if fault == "gap":
        del lines[2]  # 01:00 missing
        fragment = "uneven spacing"
    elif fault == "unsorted":
        lines[2], lines[3] = lines[3], lines[2]
        fragment = "not sorted"
    else:
        lines.insert(2, lines[2])
        fragment = "duplicate timestamp"
    expect_error(write(tmp_path, "w.csv", lines), fragment, index=run_index(8))


# ------------------------------------------------------------ files that are not regular files
def test_a_directory_is_refused(tmp_path):
    folder = tmp_path / "weather.csv"
    folder.mkdir()
    expect_error(folder, "expected a CSV file, found a directory")


def _read_in_thread(path: Path) -> BaseException | None:
    """Read ``path`` in a thread; fail (and unblock it) if the read has not ended in 10 s."""
    import os
    import threading

    outcome: list[BaseException | None] = []

    def target() -> None:
        try:
            read(path)
            outcome.append(None)
        except BaseException as exc:  # noqa: BLE001 - handed to the test
            outcome.append(exc)

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(10.0)
    if thread.is_alive():
        # a writer that opens and closes the FIFO lets the blocked open return
        fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
        os.close(fd)
        thread.join(10.0)
        pytest.fail(f"reading the FIFO {path} blocked")
    return outcome[0]


def test_a_fifo_is_refused_without_blocking(tmp_path):
    import os

    fifo = tmp_path / "prices.csv"
    os.mkfifo(fifo)
    err = _read_in_thread(fifo)
    assert isinstance(err, DataError), err
    assert err.file == str(fifo) and err.key == KEY
    assert "expected a CSV file, found a FIFO" in str(err)


def test_a_character_device_is_refused():
    # /dev/zero never ends: read as a file it would fill the memory
    err = expect_error(Path("/dev/zero"), "expected a CSV file, found a character device")
    assert err.file == "/dev/zero"
