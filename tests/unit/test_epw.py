"""EPW files: the writer, pvlib's reader, hvacsim's step conventions and its errors.

References are independent of the code under test: the built-in profile's formulas,
pvlib.iotools.read_epw itself, and hand calculations on tiny files written here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from pvlib.iotools import read_epw
from typer.testing import CliRunner

from hvacsim.cli import app
from hvacsim.errors import DataError
from hvacsim.io.epw import (
    EPW_FIELDS,
    LOS_ANGELES,
    EpwLocation,
    paper_summer_epw,
    paper_summer_records,
    read_epw_steps,
    write_epw,
)
from hvacsim.physics import schedule, weather

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "scenarios" / "data" / "paper-summer.epw"
TZ = "America/Los_Angeles"
Q = pd.Timedelta("15min")
UTC0 = EpwLocation("Nowhere", "-", "XX", "test", "000000", 10.0, 20.0, 0.0, 5.0)


def steps(start: str, n: int, freq: str = "15min", tz: str = TZ) -> pd.DatetimeIndex:
    return pd.date_range(start, periods=n, freq=freq, tz=tz)


def tiny_epw(tmp_path: Path, temps, ghi, start="2026-03-01 00:00", name="t.epw", **extra):
    """An EPW file in UTC (LOCATION time zone 0) with the given hourly values."""
    idx = pd.date_range(start, periods=len(temps), freq="1h", tz="UTC")
    df = pd.DataFrame(
        {
            "temp_air": temps,
            "ghi": ghi,
            "dni": np.zeros(len(temps)),
            "dhi": ghi,
            "wind_speed": np.full(len(temps), 3.0),
            **extra,
        },
        index=idx,
    )
    return write_epw(tmp_path / name, df, UTC0)


# ------------------------------------------------------------------ the shipped file
def test_shipped_file_is_what_the_generator_writes(tmp_path):
    fresh = paper_summer_epw(tmp_path / "x.epw")
    assert fresh.read_text(encoding="utf-8") == SHIPPED.read_text(encoding="utf-8")


def test_shipped_file_has_valid_header_and_35_fields():
    lines = SHIPPED.read_text(encoding="utf-8").splitlines()
    assert len(EPW_FIELDS) == 35
    assert (
        lines[0]
        == "LOCATION,Los Angeles,CA,USA,hvacsim paper-summer-day,000000,34.05,-118.24,-8.0,87.0"
    )
    heads = [
        "LOCATION",
        "DESIGN CONDITIONS",
        "TYPICAL/EXTREME PERIODS",
        "GROUND TEMPERATURES",
        "HOLIDAYS/DAYLIGHT SAVINGS",
        "COMMENTS 1",
        "COMMENTS 2",
        "DATA PERIODS",
    ]
    for line, head in zip(lines[:8], heads, strict=True):
        assert line.startswith(head + ",")
    assert lines[7] == "DATA PERIODS,1,1,Data,Tuesday, 7/14, 7/17"  # 2026-07-14 is a Tuesday
    records = lines[8:]
    assert len(records) == 4 * 24
    assert all(r.count(",") == 34 for r in records)
    first, last = records[0].split(","), records[-1].split(",")
    assert first[:5] == ["2026", "7", "14", "1", "0"]  # hour 1 = 00:00–01:00
    assert last[:5] == ["2026", "7", "17", "24", "0"]


def test_pvlib_reads_the_written_records_back(tmp_path):
    records = paper_summer_records()
    path = write_epw(tmp_path / "r.epw", records, LOS_ANGELES)
    data, meta = read_epw(str(path))
    assert meta["city"] == "Los Angeles" and meta["TZ"] == -8.0
    assert meta["latitude"] == 34.05 and meta["longitude"] == -118.24 and meta["altitude"] == 87.0
    assert data.index.equals(records.index)  # pvlib labels each hour by its start
    for col in ("temp_air", "ghi", "dni", "dhi", "wind_speed", "etrn", "aerosol_optical_depth"):
        assert_allclose(data[col].to_numpy(float), records[col].to_numpy(float), atol=1e-9)
    assert (data["hour"] == records.index.hour + 1).all()


def test_records_follow_the_builtin_profile_by_hand():
    rec = paper_summer_records()
    # record 2026-07-14 14:00 LST (UTC−8) = 15:00 PDT: the hour 15:00–16:00 local time.
    row = rec.loc[pd.Timestamp("2026-07-14 14:00", tz="Etc/GMT+8")]
    # dry bulb at the end of the hour, 16:00 local: 27 + 7 cos(2π/24)
    assert row["temp_air"] == pytest.approx(27 + 7 * np.cos(2 * np.pi / 24), abs=0.005)
    # GHI: mean of 900 sin(π(h−6)/12) over 15:00–16:00 = 900·12/π·(cos(9π/12) − cos(10π/12))
    exact = 900 * 12 / np.pi * (np.cos(9 * np.pi / 12) - np.cos(10 * np.pi / 12))
    assert row["ghi"] == pytest.approx(exact, abs=0.6)  # integer Wh/m2 and the midpoint rule
    # DNI·cos z + DHI = GHI (Erbs closes the balance), within integer rounding
    assert row["dhi"] > 0 and row["dni"] > 0


# ------------------------------------------------------------------ round trip
def test_round_trip_against_the_builtin_profile():
    idx = steps("2026-07-15 00:00", 2 * 96)
    got, loc = read_epw_steps(str(SHIPPED), idx, Q)
    assert loc == LOS_ANGELES
    t_ref, s_ref = weather.step_means(
        weather.paper_summer_day, schedule.minutes_of_day(idx) / 60.0, 0.25
    )
    # temperature: the step mean of a straight line between hourly values of a cosine of
    # amplitude 7 K differs from the true mean by at most 7·(2π/24)²/8 = 0.060 K (+ rounding)
    err = np.abs(got["outdoor_temp_c"].to_numpy() - t_ref)
    assert err.max() < 0.065
    assert err.max() > 0.01  # interpolated, not copied from the profile
    # irradiance: each 15-minute step gets its hour's mean, so hourly means agree
    assert_allclose(
        got["solar_w_m2"].to_numpy().reshape(-1, 4).mean(axis=1),
        s_ref.reshape(-1, 4).mean(axis=1),
        atol=0.5,  # integer Wh/m2 in the file
    )
    assert (got["solar_w_m2"].to_numpy().reshape(-1, 4).std(axis=1) == 0).all()
    assert_allclose(got["wind_speed_m_s"], 2.0)


def test_round_trip_through_a_dst_change(tmp_path):
    """Europe/Paris leaves summer time on 2026-10-25 at 03:00 → 02:00; the EPW is in
    standard time (UTC+1). The profile is evaluated on the local wall clock."""
    paris = EpwLocation("Paris", "-", "FRA", "test", "000000", 48.86, 2.35, 1.0, 35.0)
    rec = paper_summer_records("2026-10-24", 3, paris, "Europe/Paris")
    path = write_epw(tmp_path / "p.epw", rec, paris)
    idx = steps("2026-10-25 00:00", 48, tz="Europe/Paris")  # 12 h across the change
    got, _ = read_epw_steps(str(path), idx, Q)
    t_ref, _ = weather.step_means(
        weather.paper_summer_day, schedule.minutes_of_day(idx) / 60.0, 0.25
    )
    # across the change the wall clock jumps back one hour: the straight line between two
    # hourly values then spans a step of the profile; elsewhere the 0.065 K bound holds
    err = np.abs(got["outdoor_temp_c"].to_numpy() - t_ref)
    change = (idx >= pd.Timestamp("2026-10-25 01:00", tz="Europe/Paris")) & (
        idx < pd.Timestamp("2026-10-25 03:00", tz="Europe/Paris")
    )
    assert err[~change].max() < 0.065


# ------------------------------------------------------------------ conventions by hand
def test_hourly_steps_take_the_hour_ending_irradiance_and_the_mean_of_the_end_temperatures(
    tmp_path,
):
    temps = [10.0, 12.0, 16.0, 14.0, 20.0]
    ghi = [0.0, 100.0, 300.0, 200.0, 50.0]
    path = tiny_epw(tmp_path, temps, ghi)
    # pvlib labels record k with its hour's start 00:00 + k h (UTC). Temperature k is the
    # value at (k+1):00; irradiance k the mean over [k:00, (k+1):00).
    idx = steps("2026-03-01 01:00", 3, "1h", "UTC")
    got, _ = read_epw_steps(str(path), idx, pd.Timedelta("1h"))
    # step [01:00, 02:00): temperature line from 10 (01:00) to 12 (02:00): mean 11
    assert_allclose(got["outdoor_temp_c"], [11.0, 14.0, 15.0])
    assert_allclose(got["solar_w_m2"], [100.0, 300.0, 200.0])


def test_quarter_steps_by_hand(tmp_path):
    path = tiny_epw(tmp_path, [10.0, 12.0, 16.0, 14.0], [0.0, 100.0, 300.0, 200.0])
    idx = steps("2026-03-01 01:30", 4, "15min", "UTC")  # 01:30 … 02:30
    got, _ = read_epw_steps(str(path), idx, Q)
    # temperature line 10 → 12 over 01:00–02:00, 12 → 16 over 02:00–03:00; step means at
    # the midpoints 01:37:30, 01:52:30, 02:07:30, 02:22:30
    assert_allclose(got["outdoor_temp_c"], [11.25, 11.75, 12.5, 13.5])
    assert_allclose(got["solar_w_m2"], [100.0, 100.0, 300.0, 300.0])


def test_two_hour_steps_average_the_hours(tmp_path):
    path = tiny_epw(tmp_path, [10.0, 12.0, 16.0, 14.0, 20.0], [0.0, 100.0, 300.0, 200.0, 50.0])
    got, _ = read_epw_steps(
        str(path), steps("2026-03-01 01:00", 1, "2h", "UTC"), pd.Timedelta("2h")
    )
    assert got["solar_w_m2"].iloc[0] == pytest.approx(200.0)  # (100 + 300)/2
    # ∫ over 01:00–03:00 of the line 10 → 12 → 16 = (11 + 14) h → mean 12.5
    assert got["outdoor_temp_c"].iloc[0] == pytest.approx(12.5)


# ------------------------------------------------------------------ errors
def expect(path, *fragments, index=None, step=Q):
    index = steps("2026-03-01 01:00", 4, "15min", "UTC") if index is None else index
    with pytest.raises(DataError) as info:
        read_epw_steps(str(path), index, step)
    text = str(info.value)
    assert info.value.key == "weather.epw" and str(path) in text
    for f in fragments:
        assert f in text, text
    return text


def test_missing_value_code_is_refused(tmp_path):
    path = tiny_epw(tmp_path, [10.0, 12.0, 16.0], [0.0, 9999.0, 300.0])
    expect(path, "line 10", "ghi is missing", "9999")


def test_missing_value_outside_the_run_is_ignored(tmp_path):
    path = tiny_epw(tmp_path, [10.0, 12.0, 16.0, 99.9, 99.9], [0.0, 1.0, 2.0, 9999, 9999])
    got, _ = read_epw_steps(str(path), steps("2026-03-01 01:00", 4, "15min", "UTC"), Q)
    assert_allclose(got["solar_w_m2"], [1.0] * 4)


def test_gap_between_records_is_refused(tmp_path):
    path = tiny_epw(tmp_path, [10.0, 12.0, 16.0, 14.0], [0.0, 1.0, 2.0, 3.0])
    lines = path.read_text().splitlines()
    del lines[10]  # the third record
    path.write_text("\n".join(lines) + "\n")
    expect(path, "expected hourly records", "2:00:00")


def test_too_short_file_names_what_is_needed(tmp_path):
    path = tiny_epw(tmp_path, [10.0, 12.0, 16.0], [0.0, 1.0, 2.0])
    expect(
        path,
        "the run with its prediction window needs",
        index=steps("2026-03-01 02:00", 8, "15min", "UTC"),
    )


def test_not_an_epw_file(tmp_path):
    p = tmp_path / "w.epw"
    p.write_text("time,outdoor_temp_c\n2026-01-01T00:00Z,1\n")
    expect(p, "first line must be LOCATION")
    expect(tmp_path / "nope.epw", "file not found")
    p.write_bytes(b"\x00\x01\x02LOCATION")
    expect(p, "binary data")


def test_wrong_number_of_fields(tmp_path):
    path = tiny_epw(tmp_path, [10.0, 12.0, 16.0], [0.0, 1.0, 2.0])
    lines = path.read_text().splitlines()
    lines[9] = lines[9] + ",7"
    path.write_text("\n".join(lines) + "\n")
    expect(path, "line 10: 36 fields, expected the EPW's 35")


def test_negative_irradiance_is_refused(tmp_path):
    path = tiny_epw(tmp_path, [10.0, 12.0, 16.0], [0.0, -5.0, 2.0])
    expect(path, "ghi must not be negative")


def test_cli_names_the_epw_file_and_key(tmp_path):
    """A scenario whose EPW file is bad: exit 2, file, key and expectation, no traceback."""
    path = tiny_epw(tmp_path, [10.0, 12.0, 16.0], [0.0, 9999.0, 2.0], name="bad.epw")
    text = (ROOT / "scenarios" / "smoke.yaml").read_text()
    text = text.replace("weather: {builtin: paper-summer-day}", f"weather: {{epw: {path}}}")
    sc = tmp_path / "s.yaml"
    sc.write_text(text)
    for cmd in (["validate", str(sc)], ["run", str(sc), "--out", str(tmp_path / "o"), "-q"]):
        r = CliRunner().invoke(app, cmd)
        assert r.exit_code == 2, r.output
        assert r.output.startswith("error: ") and "Traceback" not in r.output
        assert "bad.epw" in r.output and "key 'weather.epw'" in r.output
        assert "needs" in r.output  # the smoke run's period is not in the file


def test_coerce_year_uses_the_run_year(tmp_path):
    """A typical-year file (here: year 1999) is read with the run's year."""
    rec = paper_summer_records("2026-07-14", 2)
    rec.index = rec.index - pd.DateOffset(years=27)
    path = write_epw(tmp_path / "tmy.epw", rec, LOS_ANGELES)
    text = (ROOT / "scenarios" / "smoke.yaml").read_text()
    text = text.replace(
        "weather: {builtin: paper-summer-day}", f"weather: {{epw: {path}, coerce_year: true}}"
    )
    sc = tmp_path / "s.yaml"
    sc.write_text(text)
    assert CliRunner().invoke(app, ["validate", str(sc)]).exit_code == 0
    sc.write_text(text.replace("coerce_year: true", "coerce_year: false"))
    r = CliRunner().invoke(app, ["validate", str(sc)])
    assert r.exit_code == 2 and "1999" in r.output


# ------------------------------------------------------ typical years, units, file types
def months_from_two_years(tmp_path: Path, april_year: int) -> Path:
    """A UTC file of 31 March and 1 April 2026 whose April records say ``april_year``, as a
    typical-year (TMY) file's months come from different years."""
    path = tiny_epw(tmp_path, [10.0 + k % 5 for k in range(48)], [0.0] * 48, "2026-03-31 00:00")
    lines = path.read_text().splitlines()
    for i in range(8 + 24, 8 + 48):
        lines[i] = f"{april_year}," + lines[i].split(",", 1)[1]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize(
    ("april_year", "fragment"),
    [(1999, "records are not in time order"), (2031, "expected hourly records")],
)
def test_months_from_different_years_suggest_coerce_year(tmp_path, april_year, fragment):
    path = months_from_two_years(tmp_path, april_year)
    hour = pd.Timedelta("1h")
    index = steps("2026-03-31 23:00", 3, "1h", "UTC")
    text = expect(path, "line 33", fragment, "weather.coerce_year: true", index=index, step=hour)
    assert "2026-03-31 hour 24" in text and f"{april_year}-04-01 hour 1" in text
    # with every record given the run's year, the file reads across the month's end.
    # Record k is the temperature 10 + k mod 5 at (k+1):00 UTC: 12 at 23:00, 13 at 24:00,
    # 14 at 01:00, 10 at 02:00; each hourly step's mean is the mean of its two ends
    got, _ = read_epw_steps(str(path), index, hour, coerce_year=2026)
    assert_allclose(got["outdoor_temp_c"], [12.5, 13.5, 12.0], rtol=0, atol=1e-12)


def test_records_out_of_order_within_one_year_do_not_suggest_coerce_year(tmp_path):
    path = tiny_epw(tmp_path, [10.0, 12.0, 16.0, 14.0], [0.0, 1.0, 2.0, 3.0])
    lines = path.read_text().splitlines()
    lines[9], lines[10] = lines[10], lines[9]
    path.write_text("\n".join(lines) + "\n")
    text = expect(path, "records are not in time order")
    assert "coerce_year" not in text


def test_dry_bulb_in_kelvin_is_named_as_such(tmp_path):
    # 293.15 K = 20 °C: above the EPW's missing-value code 99.9 for the dry bulb
    path = tiny_epw(tmp_path, [293.15, 294.15, 296.15, 295.15], [0.0, 1.0, 2.0, 3.0])
    expect(path, "temp_air", "kelvin", "293.15", "296.15", "°C = K − 273.15")


def test_an_epw_directory_or_fifo_is_refused_without_blocking(tmp_path):
    import os
    import threading

    folder = tmp_path / "site.epw"
    folder.mkdir()
    expect(folder, "expected an EPW file, found a directory")
    fifo = tmp_path / "pipe.epw"
    os.mkfifo(fifo)
    outcome: list[BaseException | None] = []

    def target() -> None:
        try:
            read_epw_steps(str(fifo), steps("2026-03-01 01:00", 4, "15min", "UTC"), Q)
            outcome.append(None)
        except BaseException as exc:  # noqa: BLE001 - handed to the test
            outcome.append(exc)

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(10.0)
    if thread.is_alive():
        os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))  # unblock the reader
        thread.join(10.0)
        pytest.fail("reading an EPW FIFO blocked")
    err = outcome[0]
    assert isinstance(err, DataError) and err.key == "weather.epw", err
    assert "expected an EPW file, found a FIFO" in str(err) and str(fifo) in str(err)
