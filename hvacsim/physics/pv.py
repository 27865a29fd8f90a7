"""PV generation: the paper's α·P_rated and pvlib's PVWatts chain."""

from __future__ import annotations

import numpy as np
import pandas as pd

STC_IRRADIANCE_W_M2 = 1000.0


def pv_power_kw(solar_w_m2: np.ndarray, rated_kw: float) -> np.ndarray:
    """Compute the paper's PV power P_pv = α · P_pv,rated with α = irradiance / 1000 W/m².

    Parameters
    ----------
    solar_w_m2 : np.ndarray
        Irradiance [W/m²], ≥ 0 (negative irradiance is not physical).
    rated_kw : float
        P_pv,rated at 1000 W/m² [kW].

    Returns
    -------
    np.ndarray
        PV power [kW].

    Raises
    ------
    ValueError
        An irradiance is negative.
    """
    solar = np.asarray(solar_w_m2, dtype=float)
    if np.any(solar < 0):
        raise ValueError("irradiance must not be negative")
    return solar / STC_IRRADIANCE_W_M2 * rated_kw


def pvwatts_power_kw(
    times: pd.DatetimeIndex,
    ghi_w_m2: np.ndarray,
    temp_air_c: np.ndarray,
    wind_speed_m_s: np.ndarray | float,
    *,
    rated_kw: float,
    tilt_deg: float,
    azimuth_deg: float,
    latitude: float,
    longitude: float,
    altitude_m: float = 0.0,
    dni_w_m2: np.ndarray | None = None,
    dhi_w_m2: np.ndarray | None = None,
    losses_percent: float = 14.08,
    temp_coefficient_per_k: float = -0.0037,
    dc_ac_ratio: float = 1.2,
    inverter_efficiency: float = 0.96,
    albedo: float = 0.2,
    sky_model: str = "haydavies",
    mounting: str = "open_rack_glass_polymer",
) -> np.ndarray:
    """Compute the AC power of a PV array by pvlib's PVWatts chain.

    The chain: solar position (NREL SPA), plane-of-array irradiance
    (``get_total_irradiance`` with ``sky_model``), the physical incidence-angle modifier
    on the beam part, SAPM cell temperature, PVWatts DC power with P_dc0 = rated_kw, DC
    losses ``losses_percent``, and the PVWatts inverter of AC rating
    rated_kw / dc_ac_ratio.

    Parameters
    ----------
    times : pd.DatetimeIndex
        When the sun's position is taken (hvacsim passes each step's midpoint),
        time-zone aware.
    ghi_w_m2 : np.ndarray
        Global horizontal irradiance, one value per time [W/m²].
    temp_air_c : np.ndarray
        Air temperature [°C].
    wind_speed_m_s : np.ndarray or float
        Wind speed [m/s].
    rated_kw : float
        DC rating P_dc0 [kW].
    tilt_deg : float
        Tilt of the array from the horizontal [°].
    azimuth_deg : float
        Azimuth the array faces, clockwise from north [°].
    latitude : float
        Latitude of the site [°].
    longitude : float
        Longitude of the site [°].
    altitude_m : float
        Altitude of the site [m].
    dni_w_m2 : np.ndarray or None
        Direct normal irradiance [W/m²]; without it and ``dhi_w_m2``, GHI is split by
        pvlib's Erbs model.
    dhi_w_m2 : np.ndarray or None
        Diffuse horizontal irradiance [W/m²]; given together with ``dni_w_m2``.
    losses_percent : float
        DC losses [%].
    temp_coefficient_per_k : float
        Temperature coefficient of the DC power [1/K].
    dc_ac_ratio : float
        DC rating over AC rating [-].
    inverter_efficiency : float
        Nominal inverter efficiency [-].
    albedo : float
        Ground albedo [-].
    sky_model : str
        pvlib's sky-diffuse model for ``get_total_irradiance``.
    mounting : str
        The SAPM cell-temperature parameters of the mounting.

    Returns
    -------
    np.ndarray
        AC power of each time [kW], within [0, AC rating].

    Raises
    ------
    ValueError
        Times without a time zone, GHI not one value per time, a negative irradiance,
        only one of DNI and DHI, or a non-finite power.
    """
    import pvlib

    times = pd.DatetimeIndex(times)
    if times.tz is None:
        raise ValueError("pvwatts_power_kw needs time-zone-aware times")
    ghi = np.asarray(ghi_w_m2, dtype=float)
    n = len(times)
    if ghi.shape != (n,):
        raise ValueError("ghi_w_m2 must have one value per time")
    if np.any(ghi < 0):
        raise ValueError("irradiance must not be negative")
    temp_air = np.broadcast_to(np.asarray(temp_air_c, dtype=float), (n,))
    wind = np.broadcast_to(np.asarray(wind_speed_m_s, dtype=float), (n,))
    if (dni_w_m2 is None) != (dhi_w_m2 is None):
        raise ValueError("give both dni_w_m2 and dhi_w_m2, or neither")
    # the air temperature enters the refraction correction (as in pvlib's ModelChain)
    sun = pvlib.solarposition.get_solarposition(
        times, latitude, longitude, altitude=altitude_m, temperature=temp_air
    )
    zenith = sun["zenith"].to_numpy(float)
    app_zenith = sun["apparent_zenith"].to_numpy(float)
    sun_azimuth = sun["azimuth"].to_numpy(float)
    if dni_w_m2 is None:
        doy = times.tz_convert("UTC").day_of_year.to_numpy(float)
        split = pvlib.irradiance.erbs(ghi, zenith, doy)
        dni, dhi = np.asarray(split["dni"], float), np.asarray(split["dhi"], float)
    else:
        dni, dhi = np.asarray(dni_w_m2, dtype=float), np.asarray(dhi_w_m2, dtype=float)
        if np.any(dni < 0) or np.any(dhi < 0):
            raise ValueError("irradiance must not be negative")
    doy = times.tz_convert("UTC").day_of_year.to_numpy(float)
    dni_extra = np.asarray(pvlib.irradiance.get_extra_radiation(doy), dtype=float)
    airmass = np.asarray(pvlib.atmosphere.get_relative_airmass(app_zenith), dtype=float)
    poa = pvlib.irradiance.get_total_irradiance(
        tilt_deg,
        azimuth_deg,
        app_zenith,
        sun_azimuth,
        dni,
        ghi,
        dhi,
        dni_extra=dni_extra,
        airmass=airmass,
        albedo=albedo,
        model=sky_model,
    )
    poa_global = np.nan_to_num(np.asarray(poa["poa_global"], dtype=float), nan=0.0)
    poa_direct = np.nan_to_num(np.asarray(poa["poa_direct"], dtype=float), nan=0.0)
    poa_diffuse = np.nan_to_num(np.asarray(poa["poa_diffuse"], dtype=float), nan=0.0)
    aoi = pvlib.irradiance.aoi(tilt_deg, azimuth_deg, app_zenith, sun_azimuth)
    iam = np.nan_to_num(np.asarray(pvlib.iam.physical(aoi), dtype=float), nan=0.0)
    effective = poa_direct * iam + poa_diffuse
    params = pvlib.temperature.TEMPERATURE_MODEL_PARAMETERS["sapm"][mounting]
    temp_cell = pvlib.temperature.sapm_cell(poa_global, temp_air, wind, **params)
    pdc0_w = rated_kw * 1000.0
    pdc = pvlib.pvsystem.pvwatts_dc(effective, temp_cell, pdc0_w, temp_coefficient_per_k)
    pdc = np.asarray(pdc, dtype=float) * (1.0 - losses_percent / 100.0)
    pac0_w = pdc0_w / dc_ac_ratio
    pac = pvlib.inverter.pvwatts(pdc, pac0_w / inverter_efficiency, inverter_efficiency)
    pac = np.asarray(pac, dtype=float)
    if not np.all(np.isfinite(pac)):
        bad = int(np.flatnonzero(~np.isfinite(pac))[0])
        raise ValueError(f"pvwatts gave a non-finite power at {times[bad].isoformat()}")
    return pac / 1000.0  # pvlib bounds the inverter output to [0, AC rating]
