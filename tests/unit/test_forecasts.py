"""Forecast-error models (hvacsim/forecasts.py): white as before, BOPTEST's AR(1) errors.

The AR(1) errors are checked against the theory of the process, written out here: with
e_0 of mean m0 and variance v0 and e_i = φ e_{i−1} + w_i, w_i of mean m and variance v,

    E[e_k]   = φ^k m0 + m (1 − φ^k) / (1 − φ)
    Var[e_k] = φ^{2k} v0 + v (1 − φ^{2k}) / (1 − φ²)
    corr(e_k, e_{k+1}) = φ √(Var[e_k] / Var[e_{k+1}])

(normal innovations N(μ, K²): v = K²; Laplace(a, b): mean a, v = 2 b², E|x − a| = b).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hvacsim.errors import ScenarioError
from hvacsim.forecasts import (
    BOPTEST_SOLAR,
    BOPTEST_TEMPERATURE,
    AR1ForecastError,
    ForecastBasis,
    SolarAR1,
    TemperatureAR1,
    WhiteForecastError,
    clear_sky_bound_w_m2,
    daily_maximum_bound_w_m2,
)
from hvacsim.profiles import build_profiles
from hvacsim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
EPW_SCENARIO = ROOT / "scenarios" / "epw-pvwatts-demand.yaml"
N_DRAWS = 10_000  # issue times per statistic
LEADS = 49  # BOPTEST's 48-hour horizon: leads 0 … 48 h
RATED_KW = 4.0

# forecast/forecast_uncertainty_params.json of ibpsa/project1-boptest, in BOPTEST's symbols
BOPTEST_JSON = {
    "temperature": {
        "low": {"F0": 0, "K0": 0.6, "F": 0.92, "K": 0.4, "mu": 0},
        "medium": {"F0": 0.15, "K0": 1.2, "F": 0.93, "K": 0.6, "mu": 0},
        "high": {"F0": -0.58, "K0": 1.5, "F": 0.95, "K": 0.7, "mu": -0.015},
    },
    "solar": {
        "low": {"ag0": 4.44, "bg0": 57.42, "phi": 0.62, "ag": 1.86, "bg": 45.64},
        "medium": {"ag0": 15.02, "bg0": 122.6, "phi": 0.63, "ag": 4.44, "bg": 91.97},
        "high": {"ag0": 32.09, "bg0": 119.94, "phi": 0.67, "ag": 10.63, "bg": 87.44},
    },
}


def theory(m0, v0, phi, m, v, k):
    """Mean, variance and lag-1 correlation (to k+1) of the AR(1) error at lead k."""
    k = np.asarray(k, dtype=float)
    mean = phi**k * m0 + m * (1 - phi**k) / (1 - phi)
    var = phi ** (2 * k) * v0 + v * (1 - phi ** (2 * k)) / (1 - phi**2)
    var_next = phi ** (2 * (k + 1)) * v0 + v * (1 - phi ** (2 * (k + 1))) / (1 - phi**2)
    return mean, var, phi * np.sqrt(var / var_next)


def ar1(level="medium", seed=7, **kw):
    return AR1ForecastError(model="ar1", seed=seed, uncertainty=level, **kw)


def draws(model, n=N_DRAWS):
    """The hourly errors issued at the steps 0 … n−1: temperature, solar, each (n, LEADS)."""
    pairs = [model.hourly_errors(t, LEADS) for t in range(n)]
    return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])


def basis(solar_w_m2, *, step="15min", temp_c=20.0, bound=None, start="2026-07-15 00:00"):
    """A basis of a hand-made nominal profile; PV is the paper model, 4 kW rated."""
    solar = np.asarray(solar_w_m2, dtype=float)
    index = pd.date_range(start, periods=len(solar), freq=step, tz="America/Los_Angeles")
    nominal = pd.DataFrame(
        {
            "outdoor_temp_c": temp_c + np.zeros(len(solar)),
            "solar_w_m2": solar,
            "internal_gain_w": 300.0,
            "load_kw": 1.0,
            "pv_kw": solar / 1000 * RATED_KW,
        },
        index=index,
    )

    def pv_kw(rows, weather):
        return weather["solar_w_m2"].to_numpy() / 1000 * RATED_KW

    step_h = pd.Timedelta(step) / pd.Timedelta("1h")
    bound = np.full(len(solar), np.inf) if bound is None else np.asarray(bound, dtype=float)
    return ForecastBasis(nominal, step_h, pv_kw, bound, "test")


# ------------------------------------------------------------------ parameter sets
def test_parameter_sets_are_boptests():
    for level, p in BOPTEST_JSON["temperature"].items():
        got = BOPTEST_TEMPERATURE[level]
        assert (got.initial_mean_k, got.initial_std_k, got.phi, got.std_k, got.mean_k) == (
            p["F0"],
            p["K0"],
            p["F"],
            p["K"],
            p["mu"],
        )
    for level, p in BOPTEST_JSON["solar"].items():
        got = BOPTEST_SOLAR[level]
        assert (
            got.initial_location_w_m2,
            got.initial_scale_w_m2,
            got.phi,
            got.location_w_m2,
            got.scale_w_m2,
        ) == (p["ag0"], p["bg0"], p["phi"], p["ag"], p["bg"])


def test_a_level_or_parameters_per_quantity():
    own = TemperatureAR1(initial_mean_k=0, initial_std_k=1, phi=0.5, std_k=0.2, mean_k=0)
    m = AR1ForecastError(model="ar1", uncertainty="low", outdoor_temp_c=own, solar_w_m2="high")
    assert m.temperature == own and m.solar == BOPTEST_SOLAR["high"]
    m = AR1ForecastError(model="ar1", outdoor_temp_c="none", solar_w_m2="medium")
    assert m.temperature is None and m.solar == BOPTEST_SOLAR["medium"]
    e_temp, e_solar = m.hourly_errors(3, 10)
    assert (e_temp == 0).all() and (e_solar != 0).all()


# ------------------------------------------------------------- AR(1) statistics
@pytest.mark.parametrize("level", ["low", "medium", "high"])
def test_temperature_errors_follow_the_ar1_theory(level):
    p = BOPTEST_JSON["temperature"][level]
    e, _ = draws(ar1(level))
    leads = np.arange(LEADS - 1)
    mean, var, corr = theory(p["F0"], p["K0"] ** 2, p["F"], p["mu"], p["K"] ** 2, leads)
    got_mean, got_var = e.mean(axis=0)[:-1], e.var(axis=0)[:-1]
    # 5 standard errors: of a mean √(var/N), of a normal variance var √(2/N)
    assert np.all(np.abs(got_mean - mean) < 5 * np.sqrt(var / N_DRAWS))
    assert np.all(np.abs(got_var / var - 1) < 5 * np.sqrt(2 / N_DRAWS))
    got_corr = [np.corrcoef(e[:, k], e[:, k + 1])[0, 1] for k in leads]
    assert np.all(np.abs(np.array(got_corr) - corr) < 5 * (1 - corr**2) / np.sqrt(N_DRAWS))
    # the lead-0 error is normal: E|e_0 − F0| = K0 √(2/π)
    mad = np.abs(e[:, 0] - p["F0"]).mean()
    assert mad == pytest.approx(p["K0"] * np.sqrt(2 / np.pi), rel=0.03)
    # the spread grows with the lead time (for all three of BOPTEST's sets)
    assert np.all(np.diff(var) > 0) and np.all(np.diff(got_var[::6]) > 0)


@pytest.mark.parametrize("level", ["low", "medium", "high"])
def test_solar_errors_follow_the_ar1_theory_with_laplace_innovations(level):
    p = BOPTEST_JSON["solar"][level]
    _, e = draws(ar1(level))
    leads = np.arange(LEADS - 1)
    v0, v = 2 * p["bg0"] ** 2, 2 * p["bg"] ** 2
    mean, var, corr = theory(p["ag0"], v0, p["phi"], p["ag"], v, leads)
    got_mean, got_var = e.mean(axis=0)[:-1], e.var(axis=0)[:-1]
    assert np.all(np.abs(got_mean - mean) < 5 * np.sqrt(var / N_DRAWS))
    # a Laplace variance's standard error is var √(5/N) (kurtosis 6); sums have less
    assert np.all(np.abs(got_var / var - 1) < 5 * np.sqrt(5 / N_DRAWS))
    got_corr = [np.corrcoef(e[:, k], e[:, k + 1])[0, 1] for k in leads]
    assert np.all(np.abs(np.array(got_corr) - corr) < 6 * (1 - corr**2) / np.sqrt(N_DRAWS))
    # the lead-0 error is Laplace, not normal: E|e_0 − ag0| = bg0 (a normal of that
    # variance would give √2 bg0 √(2/π) = 1.13 bg0)
    assert np.abs(e[:, 0] - p["ag0"]).mean() == pytest.approx(p["bg0"], rel=0.03)


def test_explicit_parameters_follow_the_theory():
    temp = TemperatureAR1(initial_mean_k=1.0, initial_std_k=0.0, phi=0.5, std_k=0.3, mean_k=0.1)
    solar = SolarAR1(
        initial_location_w_m2=0, initial_scale_w_m2=10, phi=0.0, location_w_m2=5, scale_w_m2=20
    )
    e_t, e_s = draws(AR1ForecastError(model="ar1", outdoor_temp_c=temp, solar_w_m2=solar))
    assert (e_t[:, 0] == 1.0).all()  # K0 = 0: the lead-0 error is F0 exactly
    mean, var, _ = theory(1.0, 0.0, 0.5, 0.1, 0.09, np.arange(1, 6))
    assert np.allclose(e_t.mean(axis=0)[1:6], mean, atol=5 * np.sqrt(var / N_DRAWS))
    # φ = 0: independent leads, each Laplace(5, 20) after the first
    assert np.abs(np.corrcoef(e_s[:, 3], e_s[:, 4])[0, 1]) < 5 / np.sqrt(N_DRAWS)
    assert e_s[:, 1:].var() == pytest.approx(2 * 20**2, rel=0.03)


# ------------------------------------------------------------------ the windows
def test_the_window_is_truth_minus_the_hourly_errors_interpolated():
    b = basis(np.full(200, 1.0e5), temp_c=25.0)  # irradiance far from every bound
    m = ar1("high")
    w = m.window(5, 96, b)
    e_temp, e_solar = m.hourly_errors(5, 25)
    lead_h = np.arange(96) * 0.25
    # rows on whole hours: truth − e_h; between them the straight line
    hours = np.arange(0, 96, 4)
    np.testing.assert_allclose(25.0 - w.outdoor_temp_c.to_numpy()[hours], e_temp[:24], atol=1e-12)
    np.testing.assert_allclose(1e5 - w.solar_w_m2.to_numpy()[hours], e_solar[:24], atol=1e-9)
    for j in range(96):
        lo, f = int(lead_h[j]), lead_h[j] % 1
        want = (1 - f) * e_temp[lo] + f * e_temp[min(lo + 1, 24)]
        assert 25.0 - w.outdoor_temp_c.iloc[j] == pytest.approx(want, abs=1e-12)
    # PV follows the told irradiance; gains and loads are the nominal
    np.testing.assert_allclose(w.pv_kw, w.solar_w_m2 / 1000 * RATED_KW, rtol=1e-12)
    assert (w.internal_gain_w == 300.0).all() and (w.load_kw == 1.0).all()
    assert list(w.index) == list(b.nominal.index[5:101])


def test_hourly_steps_take_the_ar1_errors_themselves():
    b = basis(np.full(60, 1.0e5), step="1h")
    m = ar1("medium")
    w = m.window(2, 48, b)
    e_temp, e_solar = m.hourly_errors(2, 48)
    np.testing.assert_allclose(20.0 - w.outdoor_temp_c.to_numpy(), e_temp, atol=1e-12)
    np.testing.assert_allclose(1e5 - w.solar_w_m2.to_numpy(), e_solar, atol=1e-9)


def test_no_sun_at_night_and_the_forecast_stays_within_its_bounds():
    hours = np.arange(4 * 72) / 4
    nominal = np.maximum(0.0, 900 * np.sin(np.pi * ((hours % 24) - 6) / 12))
    bound = np.full(len(nominal), 950.0)
    b = basis(nominal, bound=bound)
    m = ar1("high")
    night = nominal == 0
    for t in range(0, 4 * 48, 3):
        w = m.window(t, 96, b)
        s = w.solar_w_m2.to_numpy()
        assert (s[night[t : t + 96]] == 0).all()
        assert (w.pv_kw.to_numpy()[night[t : t + 96]] == 0).all()
        assert (s >= 0).all() and (s <= 950.0).all()
        day = ~night[t : t + 96]
        assert (s[day] > 0).any()
    # the counts of clipped values: recounted from the hourly errors
    windows = [(t, 96) for t in range(4 * 48)]
    counts = m.clipped_values(windows, b)
    below = above = daytime = 0
    for t, w in windows:
        _, e_solar = m.hourly_errors(t, 25)
        raw = nominal[t : t + w] - np.interp(np.arange(w) / 4, np.arange(25), e_solar)
        day = nominal[t : t + w] > 0
        below += int((day & (raw < 0)).sum())
        above += int((day & (raw > 950.0)).sum())
        daytime += int(day.sum())
    assert counts == {
        "solar_w_m2_negative": below,
        "solar_w_m2_above_bound": above,
        "solar_w_m2_daytime": daytime,
    }
    assert below > 0 and above > 0  # the high set does reach both bounds


def test_daily_maximum_bound():
    index = pd.date_range("2026-07-15", periods=6, freq="12h", tz="UTC")
    got = daily_maximum_bound_w_m2(index, np.array([0, 500, 0, 700, np.nan, 100]))
    np.testing.assert_array_equal(got, [500, 500, 700, 700, 100, 100])


def test_clear_sky_bound_is_pvlibs_clear_sky_and_never_below_the_nominal():
    import pvlib

    class Site:
        latitude, longitude, altitude_m = 34.05, -118.25, 71.0

    index = pd.date_range("2026-07-15", periods=96, freq="15min", tz="America/Los_Angeles")
    nominal = np.zeros(96)
    nominal[52] = 5000.0  # above any clear sky: the bound lets the truth be forecast
    got = clear_sky_bound_w_m2(index, pd.Timedelta("15min"), nominal, Site())
    loc = pvlib.location.Location(34.05, -118.25, altitude=71.0)
    mid = loc.get_clearsky(index + pd.Timedelta("7.5min"), model="ineichen")["ghi"].to_numpy()
    assert got[52] == 5000.0
    others = np.arange(96) != 52
    # the 8-point step mean against the step midpoint: within 1 % plus 2 W/m² at dawn
    np.testing.assert_allclose(got[others], mid[others], rtol=0.01, atol=2.0)
    assert got[:16].max() == 0.0 and got[44:56].min() > 800  # night; noon of a summer day


def test_a_scenario_with_an_epw_file_is_bounded_by_the_clear_sky():
    sc = load_scenario(
        EPW_SCENARIO,
        ["forecast_error={model: ar1, seed: 3, uncertainty: high}", "time.duration=48h"],
    )
    p = build_profiles(sc)
    assert p.basis is not None and p.basis.solar_bound == "clear-sky"
    bound, nominal = p.basis.solar_bound_w_m2, p.forecast.solar_w_m2.to_numpy()
    assert np.all(bound[:-1] >= nominal[:-1])
    for t in range(0, sc.time.n_steps, 7):
        w = p.told(t, sc.horizon_steps)
        s = w.solar_w_m2.to_numpy()
        assert (s >= 0).all() and (s <= bound[t : t + len(s)]).all()
        assert (s[nominal[t : t + len(s)] == 0] == 0).all()
        assert (w.pv_kw.to_numpy()[nominal[t : t + len(s)] == 0] == 0).all()
    assert set(p.forecast_clipped) == {
        "solar_w_m2_negative",
        "solar_w_m2_above_bound",
        "solar_w_m2_daytime",
    }


# ---------------------------------------------------------------- determinism
def test_each_issue_time_has_its_own_errors_and_the_same_ones_every_time():
    b = basis(np.full(300, 1.0e5))
    m = ar1("medium", seed=11)
    first = m.window(40, 96, b)
    for t in range(40):  # no state: windows issued before do not change it
        m.window(t, 96, b)
    pd.testing.assert_frame_equal(first, ar1("medium", seed=11).window(40, 96, b))
    pd.testing.assert_frame_equal(first.iloc[:10], m.window(40, 10, b))  # a shorter window
    assert not np.allclose(first.outdoor_temp_c, m.window(41, 96, b).outdoor_temp_c)
    assert not np.allclose(
        first.outdoor_temp_c, ar1("medium", seed=12).window(40, 96, b).iloc[:, 0]
    )
    # the errors come from default_rng([seed, t]): one spawned generator per quantity
    rng_temp, rng_solar = np.random.default_rng([11, 40]).spawn(2)
    z, lap = rng_temp.standard_normal(3), rng_solar.laplace(0.0, 1.0, 3)
    e_temp, e_solar = m.hourly_errors(40, 3)
    assert e_temp[0] == pytest.approx(0.15 + 1.2 * z[0], abs=1e-12)
    assert e_temp[1] == pytest.approx(0.93 * e_temp[0] + 0.6 * z[1], abs=1e-12)
    assert e_solar[0] == pytest.approx(15.02 + 122.6 * lap[0], abs=1e-9)
    assert e_solar[2] == pytest.approx(0.63 * e_solar[1] + 4.44 + 91.97 * lap[2], abs=1e-9)


# ------------------------------------------------------------ white, as before
def test_white_truth_is_the_nominal_plus_the_seeded_draws():
    sc = load_scenario(SMOKE)
    p = build_profiles(sc)
    assert isinstance(sc.forecast_error, WhiteForecastError)
    eps = np.random.default_rng(7).standard_normal((len(p.index), 4))
    for j, col in enumerate(["outdoor_temp_c", "solar_w_m2", "internal_gain_w", "load_kw"]):
        sigma = sc.forecast_error.std.get(col, 0.0)
        want = p.forecast[col].to_numpy() + sigma * eps[:, j]
        if col != "outdoor_temp_c":
            want = np.where(want < 0, 0.0, want)
        np.testing.assert_array_equal(p.truth[col].to_numpy(), want)
    # the controller is told the nominal rows
    pd.testing.assert_frame_equal(p.told(2, 5), p.forecast.iloc[2:7])


def test_ar1_truth_is_the_nominal_weather_with_white_gains():
    sc = load_scenario(
        SMOKE,
        ["forecast_error={model: ar1, seed: 7, uncertainty: low, std: {internal_gain_w: 2.0}}"],
    )
    p = build_profiles(sc)
    for col in ("outdoor_temp_c", "solar_w_m2", "load_kw"):
        np.testing.assert_array_equal(p.truth[col].to_numpy(), p.forecast[col].to_numpy())
    eps = np.random.default_rng(7).standard_normal((len(p.index), 4))
    np.testing.assert_array_equal(
        p.truth.internal_gain_w.to_numpy(), p.forecast.internal_gain_w.to_numpy() + 2.0 * eps[:, 2]
    )
    assert p.basis is not None and p.basis.solar_bound == "daily-maximum"
    # the built-in day's highest step mean bounds every irradiance forecast
    bound = p.basis.solar_bound_w_m2
    assert bound.max() == pytest.approx(p.forecast.solar_w_m2.max())


# ---------------------------------------------------------------- the scenario
@pytest.mark.parametrize(
    ("override", "key", "fragment"),
    [
        ("forecast_error.model=gaussian", "forecast_error.model", "'white' or 'ar1'"),
        ("forecast_error={model: ar1}", "forecast_error.uncertainty", "low, medium or high"),
        (
            "forecast_error={model: ar1, uncertainty: medium, std: {outdoor_temp_c: 1}}",
            "forecast_error.std.outdoor_temp_c",
            "std applies to internal_gain_w and load_kw only",
        ),
        (
            "forecast_error={model: ar1, uncertainty: extreme}",
            "forecast_error.uncertainty",
            "'low', 'medium' or 'high'",
        ),
        (
            "forecast_error={model: ar1, uncertainty: low, solar_w_m2: cloudy}",
            "forecast_error.solar_w_m2",
            "found 'cloudy'",
        ),
        (
            "forecast_error={model: ar1, outdoor_temp_c: {initial_mean_k: 0, initial_std_k: 1, "
            "phi: 1.5, std_k: 1, mean_k: 0}, solar_w_m2: none}",
            "forecast_error.outdoor_temp_c.phi",
            "less than or equal to 1",
        ),
        ("forecast_error.uncertainty=low", "forecast_error.uncertainty", "model 'ar1' only"),
        ("forecast_error.seed=-1", "forecast_error.seed", "greater than or equal to 0"),
    ],
)
def test_refused_forecast_errors_name_their_key(override, key, fragment):
    with pytest.raises(ScenarioError) as err:
        load_scenario(SMOKE, [override])
    assert f"key '{key}'" in str(err.value), str(err.value)
    assert fragment in str(err.value), str(err.value)


def test_the_resolved_scenario_names_the_model():
    from hvacsim.scenario import dump_scenario, yaml_load

    sc = load_scenario(SMOKE)
    assert yaml_load(dump_scenario(sc))["forecast_error"]["model"] == "white"
    ar = load_scenario(SMOKE, ["forecast_error={model: ar1, uncertainty: high, seed: 2}"])
    again = yaml_load(dump_scenario(ar))["forecast_error"]
    assert again["model"] == "ar1" and again["uncertainty"] == "high"
    json.dumps(ar.to_dict(), default=str)  # plain data


# ------------------------------------------------------------------ closed loop
def test_a_closed_loop_under_ar1_solves_optimally_and_resumes_with_the_same_forecasts():
    from hvacsim.simulate import ClosedLoop

    sc = load_scenario(SMOKE, ["forecast_error={model: ar1, seed: 5, uncertainty: high}"])
    loop = ClosedLoop(sc)
    records = [loop.advance() for _ in range(6)]
    saved = loop.checkpoint()
    records += [loop.advance() for _ in range(loop.n_steps - 6)]
    assert [r.decision.status for r in records] == ["optimal"] * sc.time.n_steps
    truth = np.array([r.truth.outdoor_temp_c for r in records])
    told = np.array([r.forecast.outdoor_temp_c for r in records])
    np.testing.assert_array_equal(truth, loop.profiles.forecast.outdoor_temp_c[: len(truth)])
    assert np.all(told != truth)  # every step is told its own, erroneous forecast
    # a loop restored from step 6 is told what the uninterrupted one was told
    again = ClosedLoop(sc)
    again.restore(saved)
    data = again.forecast()
    window = loop.profiles.told(6, sc.horizon_steps)
    np.testing.assert_array_equal(data.disturbances[:, 0], window.outdoor_temp_c.to_numpy())
    np.testing.assert_array_equal(data.pv_kw, window.pv_kw.to_numpy())
    assert again.advance().forecast == records[6].forecast


def test_a_perfect_forecast_is_the_truth_under_ar1():
    from hvacsim.simulate import ClosedLoop

    sc = load_scenario(
        SMOKE,
        [
            "forecast_error={model: ar1, seed: 5, uncertainty: high}",
            "controller.forecast=perfect",
            "controller.kind=thermostat",
            "battery=null",
        ],
    )
    loop = ClosedLoop(sc)
    data = loop.forecast()
    truth = loop.profiles.truth.iloc[: sc.horizon_steps]
    np.testing.assert_array_equal(data.disturbances[:, 0], truth.outdoor_temp_c.to_numpy())
    np.testing.assert_array_equal(data.pv_kw, truth.pv_kw.to_numpy())
