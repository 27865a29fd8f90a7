"""CSV time series: validated, converted to the scenario's zone and resampled to its steps.

A file has a ``time`` column of time-zone-aware ISO timestamps (e.g.
``2026-07-15T00:00-07:00``) and one column per quantity, named as in trace.csv.
Rules: the samples must be sorted, unique, evenly spaced, every value a finite number
(no empty cell, NaN or infinity), with a spacing that divides the step. Powers,
irradiance and prices are averaged over each step [t, t + τ); temperatures are taken at
the step's start (linear interpolation between samples).
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd

from hvacsim.errors import DataError

_OFFSET = re.compile(r"(?:Z|[+-]\d\d:?\d\d)$")
INTERPOLATED = ("outdoor_temp_c",)


def read_csv_series(
    path: str, columns: list[str], index: pd.DatetimeIndex, step: pd.Timedelta, key: str
) -> pd.DataFrame:
    """Read ``columns`` of a CSV file onto the step start times ``index``.

    Parameters
    ----------
    path
        The CSV file.
    columns
        The required columns, named as in trace.csv (units in the names).
    index
        The steps' start times (time-zone aware).
    step
        The step τ.
    key
        The scenario key that names the file (for messages).

    Returns
    -------
    pandas.DataFrame
        One row per step of ``index``: temperatures at the step's start, the other
        columns averaged over the step.

    Raises
    ------
    DataError
        If the file breaks one of the rules of the module docstring or does not cover
        the steps.
    """

    def fail(msg: str) -> DataError:
        return DataError(msg, file=path, key=key)

    try:
        df = pd.read_csv(path, dtype={"time": str})
    except FileNotFoundError:
        raise fail("file not found") from None
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise fail(f"expected a CSV file with a header row ({type(exc).__name__})") from None
    missing = [c for c in ["time", *columns] if c not in df.columns]
    if missing:
        raise fail(f"missing column(s) {missing}; found {list(df.columns)}")
    if df.empty:
        raise fail("the file has a header but no rows")
    times = df["time"].astype(str).str.strip()
    naive = ~times.str.contains(_OFFSET)
    if naive.any():
        row = int(np.flatnonzero(naive.to_numpy())[0]) + 2
        raise fail(
            f"row {row}: time {times.iloc[row - 2]!r} has no UTC offset; write times as "
            "ISO 8601 with an offset, e.g. 2026-07-15T00:00-07:00"
        )
    try:
        # nanosecond resolution throughout, so that .asi8 values compare and convert as ns
        t = pd.DatetimeIndex(pd.to_datetime(times, utc=True, format="ISO8601")).as_unit("ns")
    except (ValueError, TypeError) as exc:
        raise fail(f"unparsable time ({exc})") from None
    values = df[columns].apply(pd.to_numeric, errors="coerce")
    finite = np.isfinite(values.to_numpy(float))
    if not finite.all():
        row = int(np.flatnonzero(~finite.all(axis=1))[0])
        col = columns[int(np.flatnonzero(~finite[row])[0])]
        cell, where = df[col].iloc[row], f"row {row + 2} (time {times.iloc[row]}), column {col!r}"
        if np.isnan(values[col].iloc[row]):
            shown = "(empty or NaN)" if isinstance(cell, float) else repr(str(cell)[:60])
            raise fail(f"{where}: missing or non-numeric value {shown}")
        raise fail(f"{where}: {str(cell)[:60]} is not a finite number")
    if t.has_duplicates:
        raise fail(f"duplicate timestamp {t[t.duplicated()][0].isoformat()}")
    if not t.is_monotonic_increasing:
        pos = int(np.flatnonzero(np.diff(t.asi8) < 0)[0]) + 1
        raise fail(f"row {pos + 2}: timestamps are not sorted; sort the file by time")
    if len(t) >= 2:
        gaps = np.diff(t.asi8)
        spacing = pd.Timedelta(int(gaps[0]), unit="ns")
        uneven = np.flatnonzero(gaps != gaps[0])
        if len(uneven):
            at = t[uneven[0] + 1].isoformat()
            raise fail(
                f"uneven spacing: {spacing} at the start but not at {at} (a gap or an extra "
                "row); fill or resample the data to an even spacing"
            )
    else:
        spacing = step
    if step % spacing != pd.Timedelta(0):
        raise fail(f"sample spacing {spacing} does not divide the step {step}")
    per_step = int(step / spacing)
    start, end = index[0].tz_convert("UTC"), index[-1].tz_convert("UTC") + step - spacing
    if t[0] > start or t[-1] < end:
        raise fail(
            f"data cover {t[0].isoformat()} … {t[-1].isoformat()} (UTC) but the run with its "
            f"prediction window needs {start.isoformat()} … {end.isoformat()}"
        )
    values.index = t
    out = pd.DataFrame(index=index)
    grid = index.tz_convert("UTC").as_unit("ns")
    for col in columns:
        series = values[col]
        if col in INTERPOLATED:
            out[col] = np.interp(grid.asi8, t.asi8, series.to_numpy(float))
        else:
            first = np.searchsorted(t.asi8, grid.asi8)  # each step's first sample
            if not np.array_equal(t.asi8[first], grid.asi8):
                raise fail("samples are not aligned with the steps' start times")
            arr = series.to_numpy(float)
            out[col] = np.array([arr[p : p + per_step].mean() for p in first])
    return out
