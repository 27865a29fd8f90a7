"""CSV time series for every profile: occupancy fractions, internal gains, real-time
prices, weather with irradiance components. Expected values are worked out by hand."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from hvacsim.components.pv import LocationConfig, PVWattsPV
from hvacsim.errors import DataError
from hvacsim.profiles import build_profiles
from hvacsim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
TZ = "America/Los_Angeles"


def write_csv(path: Path, header: str, values, freq="5min", start="2026-07-15 14:00", n=None):
    n = n if n is not None else int(pd.Timedelta("8h") / pd.Timedelta(freq))
    times = pd.date_range(start, periods=n, freq=freq, tz=TZ)
    rows = [header] + [f"{t.isoformat()},{values(k, t)}" for k, t in enumerate(times)]
    path.write_text("\n".join(rows) + "\n")
    return path


def test_occupancy_fractions_blend_gains_and_loads(tmp_path):
    # 5-minute samples; the fraction is the mean over each 15-minute step:
    # samples 1, 0, 0 → 1/3 in the step from 15:00
    def frac(k, t):
        if t.hour == 15 and t.minute < 15:
            return [1, 0, 0][t.minute // 5]
        return 0 if t.hour >= 16 else 1

    p = write_csv(tmp_path / "occ.csv", "time,occupied", frac)
    sc = load_scenario(SMOKE, [f"occupancy.csv={p}", "occupancy.occupied=null"])
    prof = build_profiles(sc)
    f = prof.occupied_fraction
    assert f[0] == pytest.approx(1 / 3)
    assert (f[4:] == 0).all() and f[1:4].tolist() == [1.0, 1.0, 1.0]
    # gains 150 + f (500 − 150), load 0.3 + f (1.0 − 0.3)
    assert prof.forecast["internal_gain_w"].iloc[0] == pytest.approx(150 + 350 / 3)
    assert prof.forecast["load_kw"].iloc[0] == pytest.approx(0.3 + 0.7 / 3)
    assert prof.forecast["internal_gain_w"].iloc[5] == 150.0
    # the comfort band applies wherever someone is there
    assert prof.occupied[:4].all() and not prof.occupied[4:].any()
    assert prof.temp_min_c[0] == 21.0 and np.isnan(prof.temp_min_c[5])


def test_occupancy_csv_must_cover_the_last_band(tmp_path):
    # the band of the last predicted state is one step later than the other data
    # 15:00 … 20:30 (23 steps) is what the other data need; occupancy needs 20:45 too
    p = write_csv(
        tmp_path / "occ.csv",
        "time,occupied",
        lambda k, t: 1,
        freq="15min",
        start="2026-07-15 15:00",
        n=23,
    )
    sc = load_scenario(SMOKE, [f"occupancy.csv={p}", "occupancy.occupied=null"])
    with pytest.raises(DataError) as info:
        build_profiles(sc)
    assert info.value.key == "occupancy.csv" and "needs" in str(info.value)
    p = write_csv(
        tmp_path / "occ.csv",
        "time,occupied",
        lambda k, t: 1,
        freq="15min",
        start="2026-07-15 15:00",
        n=24,
    )
    assert build_profiles(sc).occupied.all()


def test_internal_gains_from_csv_are_step_means(tmp_path):
    p = write_csv(tmp_path / "g.csv", "time,internal_gain_w", lambda k, t: 100 * (k % 3))
    sc = load_scenario(
        SMOKE, [f"occupancy.internal_gain_csv={p}", "occupancy.internal_gain_w=null"]
    )
    prof = build_profiles(sc)
    # samples 0, 100, 200 in every step → 100
    assert_allclose(prof.forecast["internal_gain_w"].to_numpy()[:-1], 100.0)
    assert np.isnan(prof.forecast["internal_gain_w"].iloc[-1])  # beyond what the run uses


def test_real_time_prices_from_csv_are_step_means(tmp_path):
    p = write_csv(tmp_path / "p.csv", "time,price_per_kwh", lambda k, t: [0.1, 0.2, 0.6][k % 3])
    sc = load_scenario(SMOKE, [f"tariff.csv={p}", "tariff.tou=null"])
    prof = build_profiles(sc)
    assert_allclose(prof.price_per_kwh[:-1], 0.3)


def test_csv_prices_equal_to_the_tou_give_the_same_run(tmp_path, smoke_run):
    """The smoke run with its TOU prices written out as a CSV: the same trace."""
    from hvacsim.runner import run_scenario

    tou = {h: 0.14 if h < 17 else 0.22 for h in range(14, 24)}
    tou.update({21: 0.14, 22: 0.10, 23: 0.10})
    p = write_csv(tmp_path / "p.csv", "time,price_per_kwh", lambda k, t: tou[t.hour])
    sc = load_scenario(SMOKE, [f"tariff.csv={p}", "tariff.tou=null"])
    res = run_scenario(sc, tmp_path / "run", plots=False)
    a = pd.read_csv(res.out_dir / "trace.csv")
    b = pd.read_csv(smoke_run[1].out_dir / "trace.csv")
    for col in ("price_per_kwh", "cost", "grid_power_kw", "battery_power_kw", "temp_room_c"):
        assert_allclose(a[col], b[col], rtol=1e-9, atol=1e-9)


def test_weather_csv_components_feed_pvwatts(tmp_path):
    p = write_csv(
        tmp_path / "w.csv",
        "time,outdoor_temp_c,solar_w_m2,dni_w_m2,dhi_w_m2,wind_speed_m_s",
        lambda k, t: "30.0,600.0,500.0,200.0,4.0",
    )
    sc = load_scenario(
        SMOKE,
        [
            f"weather={{csv: {p}}}",
            "pv={rated_kw: 4, model: pvwatts, tilt_deg: 10, azimuth_deg: 180, "
            "location: {latitude: 34.05, longitude: -118.24}}",
        ],
    )
    prof = build_profiles(sc)
    idx = prof.index[:-1]
    n = len(idx)
    pv = PVWattsPV(model="pvwatts", rated_kw=4.0, tilt_deg=10.0, azimuth_deg=180.0)
    ref = pv.power_kw(
        idx + pd.Timedelta("7.5min"),
        np.full(n, 600.0),
        np.full(n, 30.0),
        np.full(n, 4.0),
        site=LocationConfig(latitude=34.05, longitude=-118.24),
        dni_w_m2=np.full(n, 500.0),
        dhi_w_m2=np.full(n, 200.0),
    )
    assert_allclose(prof.forecast["pv_kw"].to_numpy()[:-1], ref, rtol=1e-12)
    assert ref[0] > 1.0


def test_negative_weather_component_is_refused(tmp_path):
    p = write_csv(
        tmp_path / "w.csv",
        "time,outdoor_temp_c,solar_w_m2,dni_w_m2,dhi_w_m2",
        lambda k, t: "30.0,600.0,-5.0,200.0",
    )
    sc = load_scenario(SMOKE, [f"weather={{csv: {p}}}"])
    with pytest.raises(DataError) as info:
        build_profiles(sc)
    assert info.value.key == "weather.csv" and "dni_w_m2 must not be negative" in str(info.value)


def test_relative_csv_paths_resolve_from_the_scenario_folder(tmp_path):
    write_csv(tmp_path / "occ.csv", "time,occupied", lambda k, t: 1)
    write_csv(tmp_path / "p.csv", "time,price_per_kwh", lambda k, t: 0.1)
    write_csv(tmp_path / "g.csv", "time,internal_gain_w", lambda k, t: 300)
    text = SMOKE.read_text()
    text = text.replace('  occupied: [["06:00", "18:00"]]', "  csv: occ.csv")
    text = text.replace(
        "  internal_gain_w: {occupied: 500, unoccupied: 150}", "  internal_gain_csv: g.csv"
    )
    text = text.replace(
        '  tou: [["00:00","07:00",0.10]', '  csv: p.csv\n  #tou: [["00:00","07:00",0.10]'
    )
    (tmp_path / "s.yaml").write_text(text)
    sc = load_scenario(tmp_path / "s.yaml")
    assert sc.occupancy.csv == str(tmp_path / "occ.csv")
    assert sc.tariff.csv == str(tmp_path / "p.csv")
    assert sc.occupancy.internal_gain_csv == str(tmp_path / "g.csv")
    prof = build_profiles(sc)
    assert prof.occupied.all() and prof.forecast["internal_gain_w"].iloc[0] == 300.0
