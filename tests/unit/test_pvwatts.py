"""pvwatts PV: hvacsim's wrapper against pvlib itself, the schema's checks, the profiles.

References: pvlib's ModelChain (its own orchestration of the same models: solar
position, transposition, IAM, SAPM cell temperature, PVWatts DC and inverter) and the
pvlib functions called one by one with the same inputs.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pvlib
import pytest
from numpy.testing import assert_allclose

from hvacsim.components.pv import LocationConfig, PaperPV, PVWattsPV
from hvacsim.errors import ScenarioError
from hvacsim.profiles import build_profiles
from hvacsim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
EPW_SCENARIO = ROOT / "scenarios" / "epw-pvwatts-demand.yaml"
# pvlib's ModelChain and clear-sky model (the references) ask pandas for `dayofyear`
pytestmark = pytest.mark.filterwarnings(
    "ignore:DatetimeIndex.dayofyear is deprecated:DeprecationWarning"
)
LAT, LON, ALT = 34.05, -118.24, 87.0
TZ = "America/Los_Angeles"


def pvwatts_power_kw(
    times,
    ghi,
    temp_air,
    wind,
    *,
    latitude,
    longitude,
    altitude_m=0.0,
    dni_w_m2=None,
    dhi_w_m2=None,
    **params,
):
    """The PVWatts chain of a PVWattsPV with ``params`` at a site given by its numbers [kW]."""
    pv = PVWattsPV(model="pvwatts", **params)
    site = LocationConfig(latitude=latitude, longitude=longitude, altitude_m=altitude_m)
    return pv.power_kw(times, ghi, temp_air, wind, site=site, dni_w_m2=dni_w_m2, dhi_w_m2=dhi_w_m2)


def clear_sky_day(date="2026-07-15", freq="15min"):
    times = pd.date_range(f"{date} 00:00", periods=96, freq=freq, tz=TZ) + pd.Timedelta("7.5min")
    loc = pvlib.location.Location(LAT, LON, TZ, ALT)
    cs = loc.get_clearsky(times)  # Ineichen: GHI, DNI, DHI
    temp = 25 + 6 * np.sin(np.linspace(0, 2 * np.pi, len(times)))
    return times, cs, temp


def model_chain_ac_kw(times, cs, temp, wind, *, tilt, azimuth, sky, dc_ac=1.2, gamma=-0.0037):
    system = pvlib.pvsystem.PVSystem(
        surface_tilt=tilt,
        surface_azimuth=azimuth,
        albedo=0.2,
        module_parameters={"pdc0": 5000.0, "gamma_pdc": gamma},
        inverter_parameters={"pdc0": 5000.0 / dc_ac / 0.96, "eta_inv_nom": 0.96},
        temperature_model_parameters=pvlib.temperature.TEMPERATURE_MODEL_PARAMETERS["sapm"][
            "open_rack_glass_polymer"
        ],
    )
    mc = pvlib.modelchain.ModelChain(
        system,
        pvlib.location.Location(LAT, LON, TZ, ALT),
        aoi_model="physical",
        spectral_model="no_loss",
        losses_model="no_loss",
        transposition_model=sky,
    )
    weather = pd.DataFrame(
        {
            "ghi": cs["ghi"],
            "dni": cs["dni"],
            "dhi": cs["dhi"],
            "temp_air": temp,
            "wind_speed": wind,
        },
        index=times,
    )
    mc.run_model(weather)
    return mc.results.ac.to_numpy(float) / 1000.0


@pytest.mark.parametrize("sky", ["isotropic", "haydavies", "perez"])
def test_matches_pvlib_modelchain(sky):
    times, cs, temp = clear_sky_day()
    ours = pvwatts_power_kw(
        times,
        cs["ghi"].to_numpy(),
        temp,
        2.0,
        dni_w_m2=cs["dni"].to_numpy(),
        dhi_w_m2=cs["dhi"].to_numpy(),
        rated_kw=5.0,
        tilt_deg=25.0,
        azimuth_deg=200.0,
        latitude=LAT,
        longitude=LON,
        altitude_m=ALT,
        losses_percent=0.0,
        sky_model=sky,
    )
    ref = model_chain_ac_kw(times, cs, temp, 2.0, tilt=25.0, azimuth=200.0, sky=sky)
    assert ours.max() > 3.0  # a sunny July day on 5 kW
    assert_allclose(ours, ref, rtol=1e-6, atol=1e-6)


def test_losses_and_clipping_against_pvlib_functions_by_hand():
    times, cs, temp = clear_sky_day()
    kw = dict(
        rated_kw=5.0,
        tilt_deg=20.0,
        azimuth_deg=180.0,
        latitude=LAT,
        longitude=LON,
        altitude_m=ALT,
        dni_w_m2=cs["dni"].to_numpy(),
        dhi_w_m2=cs["dhi"].to_numpy(),
    )
    ours = pvwatts_power_kw(
        times,
        cs["ghi"].to_numpy(),
        temp,
        1.0,
        losses_percent=10.0,
        dc_ac_ratio=1.5,
        sky_model="isotropic",
        **kw,
    )
    sun = pvlib.solarposition.get_solarposition(times, LAT, LON, altitude=ALT, temperature=temp)
    poa = pvlib.irradiance.get_total_irradiance(
        20.0,
        180.0,
        sun["apparent_zenith"],
        sun["azimuth"],
        cs["dni"],
        cs["ghi"],
        cs["dhi"],
        albedo=0.2,
        model="isotropic",
    )
    aoi = pvlib.irradiance.aoi(20.0, 180.0, sun["apparent_zenith"], sun["azimuth"])
    eff = poa["poa_direct"] * pvlib.iam.physical(aoi) + poa["poa_diffuse"]
    tc = pvlib.temperature.sapm_cell(poa["poa_global"], temp, 1.0, -3.56, -0.075, 3)
    dc = pvlib.pvsystem.pvwatts_dc(eff, tc, 5000.0, -0.0037) * 0.9
    ac = pvlib.inverter.pvwatts(dc, 5000.0 / 1.5 / 0.96, 0.96) / 1000.0
    assert_allclose(ours, np.nan_to_num(ac.to_numpy(float)), rtol=1e-9, atol=1e-9)
    # the inverter's AC rating 5 kW / 1.5 bounds the output, and it binds at noon
    assert ours.max() == pytest.approx(5.0 / 1.5, rel=1e-9)


def test_erbs_decomposition_when_only_ghi_is_known():
    times, cs, temp = clear_sky_day()
    ghi = cs["ghi"].to_numpy()
    kw = dict(
        rated_kw=4.0, tilt_deg=20.0, azimuth_deg=180.0, latitude=LAT, longitude=LON, altitude_m=ALT
    )
    ours = pvwatts_power_kw(times, ghi, temp, 1.0, **kw)
    sun = pvlib.solarposition.get_solarposition(times, LAT, LON, altitude=ALT, temperature=temp)
    doy = times.tz_convert("UTC").day_of_year.to_numpy()  # pvlib's own convention
    split = pvlib.irradiance.erbs(ghi, sun["zenith"].to_numpy(), doy)
    explicit = pvwatts_power_kw(
        times,
        ghi,
        temp,
        1.0,
        dni_w_m2=np.asarray(split["dni"]),
        dhi_w_m2=np.asarray(split["dhi"]),
        **kw,
    )
    assert_allclose(ours, explicit, rtol=1e-9, atol=1e-9)
    # Erbs on a clear sky gives a plausible split: the output is within 25 % of the one
    # from the clear-sky model's own DNI/DHI over the day
    truth = pvwatts_power_kw(
        times, ghi, temp, 1.0, dni_w_m2=cs["dni"].to_numpy(), dhi_w_m2=cs["dhi"].to_numpy(), **kw
    )
    assert ours.sum() == pytest.approx(truth.sum(), rel=0.25)


def test_night_is_zero_and_orientation_matters():
    times, cs, temp = clear_sky_day()
    kw = dict(
        rated_kw=4.0,
        tilt_deg=30.0,
        latitude=LAT,
        longitude=LON,
        altitude_m=ALT,
        dni_w_m2=cs["dni"].to_numpy(),
        dhi_w_m2=cs["dhi"].to_numpy(),
    )
    east = pvwatts_power_kw(times, cs["ghi"].to_numpy(), temp, 1.0, azimuth_deg=90.0, **kw)
    west = pvwatts_power_kw(times, cs["ghi"].to_numpy(), temp, 1.0, azimuth_deg=270.0, **kw)
    night = cs["ghi"].to_numpy() == 0
    assert night.sum() > 20 and (east[night] == 0).all()
    noon = times.hour + times.minute / 60 + 0.125  # local hour of the midpoint
    assert east[noon < 11].sum() > west[noon < 11].sum()
    assert west[noon > 15].sum() > east[noon > 15].sum()


def test_hotter_cells_give_less_power():
    times, cs, _ = clear_sky_day()
    kw = dict(
        rated_kw=4.0,
        tilt_deg=20.0,
        azimuth_deg=180.0,
        latitude=LAT,
        longitude=LON,
        dni_w_m2=cs["dni"].to_numpy(),
        dhi_w_m2=cs["dhi"].to_numpy(),
        dc_ac_ratio=0.8,
    )
    cool = pvwatts_power_kw(times, cs["ghi"].to_numpy(), 10.0, 1.0, **kw)
    hot = pvwatts_power_kw(times, cs["ghi"].to_numpy(), 40.0, 1.0, **kw)
    day = cs["ghi"].to_numpy() > 300
    assert (hot[day] < cool[day]).all()


def test_paper_model_is_alpha_times_rated():
    assert_allclose(PaperPV(rated_kw=4.0).power_kw([0.0, 500.0, 1000.0]), [0.0, 2.0, 4.0])


# --------------------------------------------------------------------------- schema
def error(path, overrides):
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, overrides)
    return info.value


PVWATTS = [
    "pv={rated_kw: 4.0, model: pvwatts, tilt_deg: 20, azimuth_deg: 180, "
    "location: {latitude: 34.05, longitude: -118.24, altitude_m: 87}}"
]


@pytest.mark.parametrize(
    "override, key, fragment",
    [
        ("pv.location.latitude=91", "pv.location.latitude", "less than or equal to 90"),
        ("pv.location.longitude=-181", "pv.location.longitude", "greater than or equal to -180"),
        ("pv.tilt_deg=95", "pv.tilt_deg", "less than or equal to 90"),
        ("pv.azimuth_deg=360", "pv.azimuth_deg", "less than 360"),
        ("pv.losses_percent=100", "pv.losses_percent", "less than 100"),
        ("pv.sky_model=klucher", "pv.sky_model", "'isotropic', 'haydavies' or 'perez'"),
        ("pv.mounting=roof", "pv.mounting", "open_rack_glass_glass"),
        ("pv.tilt_deg=null", "pv.tilt_deg", "pv.model 'pvwatts' needs tilt_deg"),
        ("pv.location=null", "pv.location", "needs pv.location"),
        ("pv.csv=pv.csv", "pv.csv", "replaces the model"),
    ],
)
def test_pvwatts_keys_are_validated(override, key, fragment):
    err = error(SMOKE, [*PVWATTS, override])
    assert err.key == key, str(err)
    assert fragment in str(err)


def test_paper_model_refuses_pvwatts_keys():
    err = error(SMOKE, ["pv.tilt_deg=20"])
    assert err.key == "pv.tilt_deg" and "apply to pv.model 'pvwatts' only" in str(err)


def test_each_model_holds_its_own_keys_only():
    paper = load_scenario(SMOKE).to_dict()["pv"]
    assert set(paper) == {"model", "rated_kw", "csv"}
    # csv: null is no profile; resolved files written before the split hold it
    pvwatts = load_scenario(SMOKE, [*PVWATTS, "pv.csv=null"]).to_dict()["pv"]
    assert pvwatts["model"] == "pvwatts" and "csv" not in pvwatts
    assert pvwatts["tilt_deg"] == 20.0 and pvwatts["wind_speed_m_s"] == 1.0


@pytest.mark.parametrize(
    "override, key, fragment",
    [
        ("pv.model=sandia", "pv.model", "expected pv.model 'paper' or 'pvwatts' (found 'sandia')"),
        ("pv=3", "pv", "valid dictionary"),
        ("pv.tilt=20", "pv.tilt", "unknown key"),
    ],
)
def test_pv_section_errors(override, key, fragment):
    err = error(SMOKE, [override])
    assert err.key == key and fragment in str(err), str(err)


def test_resolved_scenario_round_trips(tmp_path):
    from hvacsim.scenario import dump_scenario

    for sc in (load_scenario(SMOKE), load_scenario(SMOKE, PVWATTS), load_scenario(EPW_SCENARIO)):
        p = tmp_path / "r.yaml"
        p.write_text(dump_scenario(sc))
        assert load_scenario(p) == sc


# --------------------------------------------------------------------------- profiles
def test_profiles_use_pvwatts_with_the_epw_location_and_components():
    sc = load_scenario(
        EPW_SCENARIO, ["time.start='2026-07-15 11:00'", "time.duration=3h", "controller.horizon=3h"]
    )
    prof = build_profiles(sc)
    from hvacsim.io.epw import read_epw_steps

    idx = prof.index[:-1]
    met, loc = read_epw_steps(sc.weather.epw, idx, sc.time.step_td)
    pv = sc.pv
    ref = pvwatts_power_kw(
        idx + sc.time.step_td / 2,
        met["solar_w_m2"].to_numpy(),
        met["outdoor_temp_c"].to_numpy(),
        met["wind_speed_m_s"].to_numpy(),
        dni_w_m2=met["dni_w_m2"].to_numpy(),
        dhi_w_m2=met["dhi_w_m2"].to_numpy(),
        rated_kw=pv.rated_kw,
        tilt_deg=pv.tilt_deg,
        azimuth_deg=pv.azimuth_deg,
        latitude=loc.latitude,
        longitude=loc.longitude,
        altitude_m=loc.altitude_m,
        losses_percent=pv.losses_percent,
        sky_model=pv.sky_model,
    )
    assert_allclose(prof.forecast["pv_kw"].to_numpy()[:-1], ref, rtol=1e-12)
    assert ref.max() > 0.5
    # truth: the same chain on the true GHI (noisy), components scaled with it
    fc, tr = prof.forecast["solar_w_m2"].to_numpy()[:-1], prof.truth["solar_w_m2"].to_numpy()[:-1]
    assert not np.allclose(fc, tr)
    r = np.divide(tr, fc, out=np.zeros_like(tr), where=fc > 0)
    ref_t = pvwatts_power_kw(
        idx + sc.time.step_td / 2,
        tr,
        prof.truth["outdoor_temp_c"].to_numpy()[:-1],
        met["wind_speed_m_s"].to_numpy(),
        dni_w_m2=np.where(fc > 0, met["dni_w_m2"] * r, 0.0),
        dhi_w_m2=np.where(fc > 0, met["dhi_w_m2"] * r, tr),
        rated_kw=pv.rated_kw,
        tilt_deg=pv.tilt_deg,
        azimuth_deg=pv.azimuth_deg,
        latitude=loc.latitude,
        longitude=loc.longitude,
        altitude_m=loc.altitude_m,
        sky_model=pv.sky_model,
    )
    assert_allclose(prof.truth["pv_kw"].to_numpy()[:-1], ref_t, rtol=1e-12)


def test_profiles_pvwatts_on_the_builtin_day_decomposes_with_erbs():
    sc = load_scenario(SMOKE, PVWATTS)
    prof = build_profiles(sc)
    idx = prof.index
    ref = pvwatts_power_kw(
        idx + sc.time.step_td / 2,
        prof.forecast["solar_w_m2"].to_numpy(),
        prof.forecast["outdoor_temp_c"].to_numpy(),
        1.0,
        rated_kw=4.0,
        tilt_deg=20.0,
        azimuth_deg=180.0,
        latitude=34.05,
        longitude=-118.24,
        altitude_m=87.0,
    )
    assert_allclose(prof.forecast["pv_kw"].to_numpy(), ref, rtol=1e-12)
    # paper model on the same day is different (no losses, no geometry)
    paper = build_profiles(load_scenario(SMOKE)).forecast["pv_kw"].to_numpy()
    assert not np.allclose(paper, ref)
