"""Billing periods: one function serves the closed loop's demand peak and the bill."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hvacsim.kpis import bill_kpis, billing_periods


def test_months_follow_local_wall_clock_time():
    # 23:45 and 00:00 local on either side of the month change are both April in UTC
    times = pd.DatetimeIndex(
        ["2026-03-31 23:30", "2026-03-31 23:45", "2026-04-01 00:00"]
    ).tz_localize("America/Chicago")
    assert list(billing_periods(times, "month")) == ["2026-03", "2026-03", "2026-04"]
    assert list(billing_periods(times, "run")) == ["run"] * 3
    with pytest.raises(ValueError, match="unknown billing period"):
        billing_periods(times, "week")


def test_the_bill_charges_each_local_month_its_own_peak():
    times = pd.date_range("2026-03-31 22:00", periods=16, freq="15min", tz="America/Chicago")
    grid = np.array([1.0] * 7 + [5.0] + [2.0] * 8)  # March peaks at 5 kW, April at 2 kW
    trace = pd.DataFrame(
        {"time": [t.isoformat() for t in times], "grid_power_kw": grid, "cost": 0.1}
    )
    bill = bill_kpis(trace, 10.0, "month", "America/Chicago", 0.25, 0.25)
    assert [p["period"] for p in bill["billing_periods"]] == ["2026-03", "2026-04"]
    assert bill["demand_cost"] == pytest.approx(10.0 * (5.0 + 2.0), rel=1e-12)
    assert bill["total_bill"] == pytest.approx(1.6 + 70.0, rel=1e-12)
