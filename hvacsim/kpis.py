"""Key performance indicators of a run, computed from its trace."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from hvacsim.components.battery import Battery
from hvacsim.errors import TraceError
from hvacsim.io.results import zones_of_columns

# the trace's columns that the KPIs sum or compare, and that must therefore be finite
# (besides each zone's room temperature, flow and comfort violation)
SUMMED = (
    "fan_power_kw",
    "chiller_power_kw",
    "hvac_power_kw",
    "load_kw",
    "pv_kw",
    "pv_curtailed_kw",
    "battery_power_kw",
    "grid_power_kw",
    "price_per_kwh",
    "cost",
)


def fallback_warning(kpis: dict[str, Any]) -> str | None:
    """Return the warning a run's summary and report give when steps fell back.

    A step falls back when its solve ended without a usable point: the applied control is
    then the previous plan shifted or the safe rule, not the controller's plan of that
    step. None when no step fell back.

    Parameters
    ----------
    kpis
        The run's KPIs (``solver_failures`` and ``steps``).
    """
    failed, steps = int(kpis.get("solver_failures") or 0), int(kpis.get("steps") or 0)
    if failed == 0:
        return None
    text = (
        f"{failed} of {steps} steps ({100.0 * failed / max(steps, 1):.1f} %) fell back: "
        "their solve ended without a usable point and the control applied was the previous "
        "plan shifted or the safe rule (solver_status in trace.csv says which and why)"
    )
    if 2 * failed > steps:
        text += "; most steps fell back, so these results describe the fallback, not the controller"
    return text


def require_finite(trace: pd.DataFrame, columns: list[str] | tuple[str, ...]) -> None:
    """Refuse a trace whose ``columns`` hold NaN, an empty cell or ±infinity.

    Parameters
    ----------
    trace
        The closed loop's trace.csv, one row per step.
    columns
        The columns to check.

    Raises
    ------
    TraceError
        Naming the first column at fault, the first step where it is not finite, that
        step's time and the value.
    """
    for col in columns:
        values = pd.to_numeric(trace[col], errors="coerce").to_numpy(float)
        bad = ~np.isfinite(values)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            step = trace["step"].iloc[i] if "step" in trace else i
            when = f" ({trace['time'].iloc[i]})" if "time" in trace else ""
            raise TraceError(
                f"the trace's column {col!r} is not finite from step {step}{when} on "
                f"({int(bad.sum())} of {len(values)} steps; first {trace[col].iloc[i]!r}): "
                "the simulation failed numerically, and no KPI is computed from it"
            )


def band_violation_k(temps_c: Any, temp_min_c: Any, temp_max_c: Any) -> np.ndarray:
    """Return how far each temperature lies outside its comfort band [K].

    0 inside the band and where a limit is NaN (no limit); the lower and upper limits
    broadcast against the temperatures.
    """
    return np.maximum(np.nan_to_num(temp_min_c - temps_c, nan=0.0), 0.0) + np.maximum(
        np.nan_to_num(temps_c - temp_max_c, nan=0.0), 0.0
    )


def billing_periods(times: pd.DatetimeIndex, billing_period: str) -> np.ndarray:
    """Return the billing period of each time, the window of the demand charge.

    Parameters
    ----------
    times
        Time-zone-aware step start times, in the tariff's local time.
    billing_period
        ``"run"``: one period for the whole run; ``"month"``: each local calendar month.

    Returns
    -------
    numpy.ndarray
        One label per time: ``"run"``, or the month as ``"YYYY-MM"``.
    """
    if billing_period == "run":
        return np.full(len(times), "run", dtype=object)
    if billing_period == "month":
        return np.asarray(times.strftime("%Y-%m"), dtype=object)
    raise ValueError(f"unknown billing period {billing_period!r}")


def _stats(values: pd.Series) -> dict[str, float]:
    v = values.dropna().to_numpy(float)
    if len(v) == 0:
        return {"total": 0.0, "median": float("nan"), "p95": float("nan"), "max": float("nan")}
    return {
        "total": float(v.sum()),
        "median": float(np.median(v)),
        "p95": float(np.percentile(v, 95)),
        "max": float(v.max()),
    }


def battery_kpis(
    trace: pd.DataFrame, battery: Battery | None, dt_h: float, total_cost: float
) -> dict[str, Any]:
    """Value the energy a run leaves in the battery, and the cost adjusted for it.

    - ``battery_soc_start``, ``battery_soc_end`` [-]: the SOC at the start (the trace's
      first ``soc``) and after the last step (the battery's update of the last row's
      ``soc`` by its ``battery_power_kw``, what the plant metered).
    - ``battery_energy_change_kwh`` [kWh] = Q · (SOC_end − SOC_start): the stored
      energy at the end minus at the start (> 0: the run left more than it was given).
    - ``battery_value_per_kwh`` [currency/kWh]: the value v of a kWh stored,
      ``battery.terminal.value_per_kwh`` if set, else the run's lowest
      ``price_per_kwh`` divided by the energy stored per kWh charged (ρ or η_c): what
      it costs at the cheapest to buy the kWh back (:meth:`Battery.value_per_kwh`).
    - ``adjusted_cost`` [currency] = ``total_cost`` − v · ΔE: the energy cost with the
      change in stored energy bought back (ΔE < 0) or credited (ΔE > 0) at v, so that
      runs ending at different SOC compare on equal terms.

    Without a battery the change is 0, v is None and the adjusted cost is the cost.

    Parameters
    ----------
    trace
        The closed loop's trace.csv, one row per step.
    battery
        The run's battery, or None.
    dt_h
        The step [h].
    total_cost
        The run's energy cost [currency] (``total_cost``).

    Returns
    -------
    dict
        The keys above.

    Raises
    ------
    TraceError
        If the trace has a battery but its ``soc`` is not finite.
    """
    if battery is None:
        return {
            "battery_soc_start": None,
            "battery_soc_end": None,
            "battery_energy_change_kwh": 0.0,
            "battery_value_per_kwh": None,
            "adjusted_cost": float(total_cost),
        }
    require_finite(trace, ["soc", "battery_power_kw", "price_per_kwh"])
    soc = trace["soc"].to_numpy(float)
    power = trace["battery_power_kw"].to_numpy(float)
    start = float(soc[0])
    end = float(battery.soc_next(float(soc[-1]), float(power[-1]), dt_h))
    change = battery.capacity_kwh * (end - start)
    value = battery.value_per_kwh(float(trace["price_per_kwh"].astype(float).min()))
    return {
        "battery_soc_start": start,
        "battery_soc_end": end,
        "battery_energy_change_kwh": float(change),
        "battery_value_per_kwh": value,
        "adjusted_cost": float(total_cost - value * change),
    }


def energy_kpis(trace: pd.DataFrame, dt_h: float, zone_names: list[str]) -> dict[str, float]:
    """Return the heating and cooling energies of a trace [kWh].

    - ``heating_energy_kwh``: the heat pumps' thermal energy, Σ_z ∫ q_h,z dt
      (``heat_<zone>_kw``);
    - ``heating_electric_kwh``: their electric energy, ∫ Σ_z q_h,z / COP_h,z dt
      (``heating_power_kw``);
    - ``cooling_energy_kwh``: the coils' thermal energy, ∫ c_a Σ_z u_z (m_z − T_sa,z) dt
      (``cooling_thermal_kw``);
    - ``cooling_electric_kwh``: the chiller's electric energy (``chiller_power_kw``; the
      fans, which also ventilate, are in ``hvac_energy_kwh`` only).

    A trace without these columns (written before hvacsim metered them) gives none.

    Raises
    ------
    TraceError
        If a column summed holds NaN or ±infinity.
    """
    heat_cols = [f"heat_{z}_kw" for z in zone_names]
    needed = [*heat_cols, "heating_power_kw", "cooling_thermal_kw", "chiller_power_kw"]
    if any(c not in trace.columns for c in needed):
        return {}
    require_finite(trace, needed)
    heat = sum((trace[c].to_numpy(float) for c in heat_cols), np.zeros(len(trace)))
    return {
        "heating_energy_kwh": float(np.sum(heat) * dt_h),
        "heating_electric_kwh": float(trace["heating_power_kw"].sum() * dt_h),
        "cooling_energy_kwh": float(trace["cooling_thermal_kw"].sum() * dt_h),
        "cooling_electric_kwh": float(trace["chiller_power_kw"].sum() * dt_h),
    }


def compute_kpis(
    trace: pd.DataFrame, dt_h: float, zone_names: list[str], battery: Battery | None = None
) -> dict[str, Any]:
    """Compute the KPIs of a trace (the keys of kpis.json but the bill's).

    The heating and cooling energies are :func:`energy_kpis`'. thermal_discomfort_kh is
    BOPTEST's: the integral over occupied time of the
    room temperature's distance outside the comfort band, summed over zones [K·h]. The
    battery's energy change and the cost adjusted for it are :func:`battery_kpis`'.

    Parameters
    ----------
    trace
        The closed loop's trace.csv, one row per step.
    dt_h
        The step [h].
    zone_names
        The zones, whose ``comfort_violation_<zone>_k`` columns are summed.
    battery
        The run's battery (its capacity, update and terminal rule), or None.

    Returns
    -------
    dict
        KPI name to value: energies [kWh], powers [kW], costs [currency], discomfort
        [K·h]; ``solve_time_s``, ``ipopt_time_s`` and ``iterations`` are dicts of
        statistics (total, median, p95, max).

    Raises
    ------
    TraceError
        If a column that the KPIs sum (powers, cost) or a zone's temperature, flow or
        comfort violation holds NaN or ±infinity.
    """
    require_finite(
        trace,
        [
            *SUMMED,
            *(f"temp_{z}_c" for z in zone_names),
            *(f"flow_{z}_kg_s" for z in zone_names),
            *(f"comfort_violation_{z}_k" for z in zone_names),
        ],
    )
    occ = trace["occupied"].astype(bool).to_numpy()
    viol = np.zeros(len(trace))  # [K], summed over zones
    for z in zone_names:
        viol = viol + trace[f"comfort_violation_{z}_k"].to_numpy(float)
    status = trace["solver_status"].astype(str)
    iters = pd.to_numeric(trace["iterations"], errors="coerce").dropna()
    used_pv = trace["pv_kw"] - trace["pv_curtailed_kw"]
    bat = trace["battery_power_kw"]
    total_cost = float(trace["cost"].sum())
    return {
        "steps": int(len(trace)),
        "total_cost": total_cost,
        **battery_kpis(trace, battery, dt_h, total_cost),
        "energy_purchased_kwh": float(trace["grid_power_kw"].sum() * dt_h),
        "hvac_energy_kwh": float(trace["hvac_power_kw"].sum() * dt_h),
        **energy_kpis(trace, dt_h, zone_names),
        "load_energy_kwh": float(trace["load_kw"].sum() * dt_h),
        "pv_energy_used_kwh": float(used_pv.sum() * dt_h),
        "pv_curtailed_kwh": float(trace["pv_curtailed_kw"].sum() * dt_h),
        "battery_charged_kwh": float(bat.clip(lower=0).sum() * dt_h),
        "battery_discharged_kwh": float((-bat).clip(lower=0).sum() * dt_h),
        "peak_grid_power_kw": float(trace["grid_power_kw"].max()),
        "thermal_discomfort_kh": float(np.sum(viol[occ]) * dt_h),
        "max_comfort_violation_k": float(np.max(viol[occ])) if occ.any() else 0.0,
        "solver_failures": int(status.str.startswith("fallback").sum()),
        "solver_acceptable": int((status == "acceptable").sum()),
        "solver_cold_retries": int(trace["solver_retried_cold"].astype(bool).sum()),
        "solve_time_s": _stats(trace["solve_time_s"]),
        "ipopt_time_s": _stats(pd.to_numeric(trace["ipopt_time_s"], errors="coerce")),
        "iterations": {
            "median": float(iters.median()) if len(iters) else float("nan"),
            "max": int(iters.max()) if len(iters) else 0,
        },
    }


# the columns of a closed loop's trace that the monthly table reads, besides each zone's
# comfort violation (a trace without them, such as a bare bill's, gets no monthly table)
MONTHLY_COLUMNS = ("time", "cost", "grid_power_kw", "hvac_power_kw", "occupied")


def monthly_kpis(
    trace: pd.DataFrame,
    dt_h: float,
    zone_names: list[str],
    timezone: str = "UTC",
    demand_charge_per_kw: float = 0.0,
    billing_period: str = "run",
) -> list[dict[str, Any]]:
    """Return kpis.json's ``monthly`` table: the run's KPIs per local calendar month.

    A step belongs to the month of its start in ``timezone`` (the tariff's local time).
    With ``billing_period: month`` a month's demand cost is the demand charge times the
    month's highest grid power (the demand, as :func:`bill_kpis` bills it); with a
    demand charge billed over the run no month carries one (``demand_cost`` is None) and
    ``total_bill`` is the month's energy cost.

    Parameters
    ----------
    trace
        The closed loop's trace.csv, one row per step.
    dt_h
        The step [h].
    zone_names
        The zones, whose ``comfort_violation_<zone>_k`` columns are summed.
    timezone
        The zone whose calendar months are reported.
    demand_charge_per_kw
        The demand charge [currency/kW] per billing period; 0: none.
    billing_period
        ``"run"`` or ``"month"``, as the tariff bills the demand.

    Returns
    -------
    list of dict
        One row per month in time order: ``month`` ("YYYY-MM"), ``steps``,
        ``energy_purchased_kwh``, ``hvac_energy_kwh`` [kWh], ``energy_cost``,
        ``demand_cost``, ``total_bill`` [currency], ``peak_grid_power_kw`` [kW] and
        ``thermal_discomfort_kh`` [K·h, occupied steps only, as in :func:`compute_kpis`];
        where the trace meters heating and cooling (its ``heat_<zone>_kw``,
        ``heating_power_kw``, ``cooling_thermal_kw`` and ``chiller_power_kw``), also
        :func:`energy_kpis`' ``heating_energy_kwh``, ``heating_electric_kwh``,
        ``cooling_energy_kwh`` and ``cooling_electric_kwh`` [kWh] of the month.

    Raises
    ------
    TraceError
        If a column summed holds NaN or ±infinity.
    """
    viol_cols = [f"comfort_violation_{z}_k" for z in zone_names]
    require_finite(trace, ["cost", "grid_power_kw", "hvac_power_kw", *viol_cols])
    times = pd.DatetimeIndex(pd.to_datetime(trace["time"], format="ISO8601", utc=True))
    months = billing_periods(times.tz_convert(timezone), "month")
    occ = trace["occupied"].astype(bool).to_numpy()
    viol = np.zeros(len(trace))
    for col in viol_cols:
        viol = viol + trace[col].to_numpy(float)
    grid = trace["grid_power_kw"].to_numpy(float)
    hvac = trace["hvac_power_kw"].to_numpy(float)
    cost = trace["cost"].to_numpy(float)
    per_month = demand_charge_per_kw > 0 and billing_period == "month"
    rows: list[dict[str, Any]] = []
    for month in dict.fromkeys(months):  # in order of appearance
        sel = months == month
        energy_cost = float(cost[sel].sum())
        peak = float(grid[sel].max())
        demand = demand_charge_per_kw * peak if per_month else None
        rows.append(
            {
                "month": str(month),
                "steps": int(sel.sum()),
                "energy_purchased_kwh": float(grid[sel].sum() * dt_h),
                "hvac_energy_kwh": float(hvac[sel].sum() * dt_h),
                "energy_cost": energy_cost,
                "demand_cost": demand,
                "total_bill": energy_cost + (demand or 0.0),
                "peak_grid_power_kw": peak,
                "thermal_discomfort_kh": float(viol[sel & occ].sum() * dt_h),
                **energy_kpis(trace[sel], dt_h, zone_names),  # {} where not metered
            }
        )
    return rows


def bill_kpis(
    trace: pd.DataFrame,
    demand_charge_per_kw: float,
    billing_period: str = "run",
    timezone: str = "UTC",
    demand_interval_h: float = 0.25,
    dt_h: float = 0.25,
) -> dict[str, Any]:
    """Compute the electricity bill of a trace: energy cost, demand cost and their sum.

    The demand of a billing period (the run, or each local calendar month) is the
    highest mean grid power over one demand interval. With a demand charge the step
    must be a whole number of demand intervals (the schema refuses anything else): the
    grid power is held over each step, so every interval's mean is the grid power of the
    step that holds it and the demand is the period's highest ``grid_power_kw``.
    demand_cost = demand_charge_per_kw · Σ over periods of the period's demand.
    Without a demand charge nothing but energy is billed, and any step will do.

    Parameters
    ----------
    trace
        The closed loop's trace.csv, one row per step.
    demand_charge_per_kw
        The demand charge [currency/kW] per billing period; 0: none.
    billing_period
        ``"run"`` (one period) or ``"month"`` (local calendar months).
    timezone
        The zone whose calendar months are the billing periods.
    demand_interval_h
        The interval the demand is averaged over [h].
    dt_h
        The step [h]; with a demand charge, a whole number of demand intervals.

    Returns
    -------
    dict
        ``energy_cost``, ``demand_cost``, ``total_bill`` [currency],
        ``demand_charge_per_kw`` [currency/kW] and ``billing_periods``: per period its
        name, ``peak_demand_kw`` [kW] and ``demand_cost`` [currency] (empty without a
        demand charge); for a closed loop's trace (which has the columns
        :data:`MONTHLY_COLUMNS`) also ``monthly``, the table of :func:`monthly_kpis`.

    Raises
    ------
    ValueError
        If there is a demand charge and the step is not a whole number of demand
        intervals.
    TraceError
        If ``cost`` or ``grid_power_kw`` holds NaN or ±infinity.
    """
    require_finite(trace, ["cost", "grid_power_kw"])
    energy = float(trace["cost"].sum())
    periods: list[dict[str, Any]] = []  # kpis.json's billing_periods
    if demand_charge_per_kw > 0:
        intervals = dt_h / demand_interval_h  # demand intervals in a step
        if intervals < 1 - 1e-9 or abs(intervals - round(intervals)) > 1e-9:
            raise ValueError(
                f"a demand charge needs a step ({dt_h * 60:g} min) that is a whole number of "
                f"demand intervals ({demand_interval_h * 60:g} min)"
            )
        grid = trace["grid_power_kw"].astype(float).to_numpy()
        times = pd.DatetimeIndex(pd.to_datetime(trace["time"], format="ISO8601", utc=True))
        labels = billing_periods(times.tz_convert(timezone), billing_period)
        for label in dict.fromkeys(labels):  # in order of appearance
            peak = float(grid[labels == label].max())
            periods.append(
                {
                    "period": str(label),
                    "peak_demand_kw": peak,
                    "demand_cost": demand_charge_per_kw * peak,
                }
            )
    demand = float(sum(p["demand_cost"] for p in periods))
    bill: dict[str, Any] = {
        "energy_cost": energy,
        "demand_cost": demand,
        "total_bill": energy + demand,
        "demand_charge_per_kw": float(demand_charge_per_kw),
        "billing_periods": periods,
    }
    if set(MONTHLY_COLUMNS) <= set(trace.columns):  # a closed loop's trace.csv
        zones = zones_of_columns(list(trace.columns))
        bill["monthly"] = monthly_kpis(
            trace, dt_h, zones, timezone, demand_charge_per_kw, billing_period
        )
    return bill


# BOPTEST's core KPIs (ibpsa/project1-boptest, kpis/kpi_calculator.py and
# docs/design/source/core_kpi.rst; docs/year.md): the interval of pele_tot [h]
BOPTEST_PEAK_INTERVAL_H = 0.25


def boptest_kpis(
    trace: pd.DataFrame, dt_h: float, zone_names: list[str], floor_area_m2: float
) -> dict[str, float]:
    """Return BOPTEST's normalised core KPIs of a trace (those hvacsim has the data for).

    As BOPTEST's KPI calculator defines them, with hvacsim's electric consumers (the
    HVAC, fan and chiller, and the inflexible load; PV and battery are not consumers):

    - ``tdis_tot`` [K·h/zone]: (1/N) Σ_zones ∫ (max(0, T_lower − T_z) + max(0, T_z −
      T_upper)) dt, the trapezoidal integral over the recorded room temperatures (the
      states at the steps' starts) with the band of each step, all hours (a band that
      has no limit while unoccupied adds nothing); N the number of zones.
    - ``ener_tot`` [kWh/m²]: ∫ P dt / A, P = hvac_power_kw + load_kw held over each step
      (the exact integral of the held powers).
    - ``cost_tot`` [currency/m²]: ∫ price(t) · P(t) dt / A.
    - ``pele_tot`` [kW/m²]: the highest 15-minute mean of P, the intervals counted from
      the run's start, / A.
    - ``time_rat`` [-]: the mean over the steps of the controller's time for the step
      (``solve_time_s``) / the step.

    Parameters
    ----------
    trace
        The closed loop's trace.csv, one row per step.
    dt_h
        The step [h].
    zone_names
        The zones.
    floor_area_m2
        A, the conditioned floor area [m²] (> 0).

    Returns
    -------
    dict
        ``tdis_tot``, ``ener_tot``, ``cost_tot``, ``pele_tot`` and ``time_rat``.

    Raises
    ------
    ValueError
        If the floor area is not positive.
    TraceError
        If a column used holds NaN or ±infinity.
    """
    if not floor_area_m2 > 0:
        raise ValueError(f"the floor area must be positive, found {floor_area_m2}")
    viol_cols = [f"comfort_violation_{z}_k" for z in zone_names]
    used = ["hvac_power_kw", "load_kw", "price_per_kwh", "solve_time_s", *viol_cols]
    require_finite(trace, used)
    n = len(trace)
    t_h = np.arange(n) * dt_h  # the samples' times from the start [h]
    tdis = sum(float(np.trapezoid(trace[c].to_numpy(float), t_h)) for c in viol_cols)
    power = (trace["hvac_power_kw"] + trace["load_kw"]).to_numpy(float)
    price = trace["price_per_kwh"].to_numpy(float)
    # 15-minute means of the held power: differences of its cumulative energy [kWh]
    energy_at = np.concatenate([[0.0], np.cumsum(power * dt_h)])
    step_ends = np.arange(n + 1) * dt_h
    bins = np.arange(0.0, n * dt_h + 1e-9, BOPTEST_PEAK_INTERVAL_H)
    if bins[-1] < n * dt_h - 1e-9:  # a last, partial interval (pandas' resample keeps it)
        bins = np.append(bins, n * dt_h)
    cum = np.interp(bins, step_ends, energy_at)
    means = np.diff(cum) / np.diff(bins)
    solve = trace["solve_time_s"].to_numpy(float)
    return {
        "tdis_tot": tdis / len(zone_names),
        "ener_tot": float(power.sum() * dt_h) / floor_area_m2,
        "cost_tot": float((price * power).sum() * dt_h) / floor_area_m2,
        "pele_tot": float(means.max()) / floor_area_m2,
        "time_rat": float(np.mean(solve / (dt_h * 3600.0))),
    }
