"""The calibrated paper building (scenarios/paper-calibrated/) reproduces the paper's Table I.

The six cases run as ``hvacsim sweep scenarios/paper-calibrated/table.yaml`` runs them
(:func:`hvacsim.sweep.run_sweep`, in this process; about 25 s). Checked against the
paper, not against numbers the code wrote: each daily cost within 3 % of Table I, and the
behaviour the paper states (battery charging on cheap energy and discharging in the peak,
pattern 1's HVAC off in the occupied night, pattern 2's pre-cooling before occupancy, no
export, no curtailed PV). The fitted values are read from the scenario files and checked
against the bounds that scripts/calibrate_paper.py declares.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from hvacsim.sweep import run_sweep

ROOT = Path(__file__).resolve().parents[2]
FOLDER = ROOT / "scenarios" / "paper-calibrated"

# the source paper's Table I [USD per day]
TABLE_I = {
    "paper-calibrated-1-loads": 3.54,
    "paper-calibrated-1-battery": 3.38,
    "paper-calibrated-1-pv": 1.97,
    "paper-calibrated-2-loads": 3.98,
    "paper-calibrated-2-battery": 3.82,
    "paper-calibrated-2-pv": 2.41,
}
# Maasoumy/BluSTL room heat capacity, 22,839 BTU/°F at 1899.1 J/K per BTU/°F
MAASOUMY_ROOM_C_J_PER_K = 22839 * 1899.1


def _script_bounds() -> dict[str, tuple[float, float]]:
    spec = importlib.util.spec_from_file_location(
        "calibrate_paper", ROOT / "scripts" / "calibrate_paper.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return dict(mod.BOUNDS)


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper-calibrated") / "sweep"
    result = run_sweep(FOLDER / "table.yaml", out, workers=0, plots=False)
    assert not result.failed
    summary = pd.read_csv(out / "summary.csv").set_index("case_id")
    traces = {cid: pd.read_csv(out / "cases" / cid / "trace.csv") for cid in TABLE_I}
    return summary, traces


def _hour(trace: pd.DataFrame) -> np.ndarray:
    return trace["step"].to_numpy() * 0.25  # 15-minute steps from local midnight


@pytest.mark.parametrize("case", list(TABLE_I))
def test_daily_cost_within_3_percent_of_table_i(sweep, case):
    summary, _ = sweep
    assert summary.loc[case, "total_cost"] == pytest.approx(TABLE_I[case], rel=0.03)


def test_no_discomfort_no_export_no_curtailment(sweep):
    summary, traces = sweep
    for case, tr in traces.items():
        assert summary.loc[case, "thermal_discomfort_kh"] < 1e-3, case
        assert tr["grid_power_kw"].min() >= -1e-6, case
        assert tr["pv_curtailed_kw"].max() <= 1e-6, case


def test_pv_is_absorbed_whole(sweep):
    """Every kWh of pv.csv is used: PV used equals the profile's energy over the day."""
    summary, _ = sweep
    pv = pd.read_csv(FOLDER / "pv.csv")["pv_kw"].to_numpy()[:96]
    for case in ("paper-calibrated-1-pv", "paper-calibrated-2-pv"):
        assert summary.loc[case, "pv_energy_used_kwh"] == pytest.approx(pv.sum() * 0.25, rel=1e-3)


def test_battery_charges_cheap_and_discharges_in_the_peak(sweep):
    _, traces = sweep
    for case in TABLE_I:
        if case.endswith("loads"):
            continue
        tr = traces[case]
        h, pb = _hour(tr), tr["battery_power_kw"].to_numpy()
        assert (pb[h < 7] > 0).all(), f"{case}: not charging throughout 00:00-07:00"
        assert (pb[(h >= 17) & (h < 21)] < 0).all(), f"{case}: not discharging in 17-21"


def test_pattern_1_hvac_off_in_the_occupied_night(sweep):
    _, traces = sweep
    for case in ("paper-calibrated-1-loads", "paper-calibrated-1-battery", "paper-calibrated-1-pv"):
        tr = traces[case]
        night = _hour(tr) < 6
        assert (tr["occupied"].to_numpy()[night] == 1).all()
        assert tr["hvac_power_kw"].to_numpy()[night].max() < 1e-3, case


def test_pattern_2_precools_before_occupancy(sweep):
    _, traces = sweep
    for case in ("paper-calibrated-2-loads", "paper-calibrated-2-battery", "paper-calibrated-2-pv"):
        tr = traces[case]
        h = _hour(tr)
        early = (h >= 4) & (h < 6)
        assert (tr["occupied"].to_numpy()[early] == 0).all()
        hvac = tr["hvac_power_kw"].to_numpy()
        # cooling in pulses (the cubic fan law, the noisy truth): at least 0.25 kWh in 2 h
        assert hvac[early].sum() * 0.25 >= 0.25, f"{case}: no pre-cooling in 04:00-06:00"
        # on cheap energy: the cheapest price of the day
        price = tr["price_per_kwh"].to_numpy()
        assert price[early].max() == pytest.approx(price.min())


def test_fitted_values_lie_within_the_declared_bounds():
    bounds = _script_bounds()
    sc = {
        (p, s): yaml.safe_load((FOLDER / f"paper-calibrated-{p}-{s}.yaml").read_text())
        for p in (1, 2)
        for s in ("loads", "battery", "pv")
    }
    got: dict[str, float] = {}
    room_c = sc[(1, "loads")]["building"]["nodes"]["room"]["capacitance_j_per_k"]
    got["room_scale"] = room_c / MAASOUMY_ROOM_C_J_PER_K
    tou = sc[(1, "loads")]["tariff"]["tou"]
    by_start = {start: price for start, _, price in tou}
    got["price_low_per_kwh"] = by_start["00:00"]
    got["price_mid_per_kwh"] = by_start["07:00"]
    got["price_peak_per_kwh"] = by_start["17:00"]
    # the peak 17-21 is the dearest and 00-07 the cheapest
    assert got["price_peak_per_kwh"] == max(p for *_, p in tou)
    assert got["price_low_per_kwh"] == min(p for *_, p in tou)
    pv = pd.read_csv(FOLDER / "pv.csv")
    got["pv_alpha_max"] = pv["pv_kw"].max() / sc[(1, "pv")]["pv"]["rated_kw"]
    hours = np.arange(len(pv)) * 0.25 % 24
    # α(t) is a sun shape: zero at night, largest near noon
    assert pv["pv_kw"].to_numpy()[(hours < 6) | (hours >= 18)].max() == 0.0
    assert 11.0 <= hours[int(pv["pv_kw"].to_numpy().argmax())] <= 13.0
    day = (hours >= 6) & (hours < 18)
    l1 = pd.read_csv(FOLDER / "loads-pattern-1.csv")["load_kw"].to_numpy()
    l2 = pd.read_csv(FOLDER / "loads-pattern-2.csv")["load_kw"].to_numpy()
    got["load_day_kw"] = float(np.unique(l1[day]).item())  # pattern 1: day unoccupied
    got["load_night_kw"] = float(np.unique(l2[~day]).item())  # pattern 2: night unoccupied
    got["load_occupied_extra_kw"] = float(np.unique(l2[day]).item()) - got["load_day_kw"]
    assert float(np.unique(l1[~day]).item()) - got["load_night_kw"] == pytest.approx(
        got["load_occupied_extra_kw"], abs=1e-6
    )
    bat = sc[(1, "battery")]["battery"]
    assert bat["charge_max_kw"] == bat["discharge_max_kw"]
    got["battery_power_kw"] = bat["charge_max_kw"]
    # the paper's battery: 6 kWh, starting at its minimum SOC 0.25; PV rated 4 kW
    assert (bat["capacity_kwh"], bat["soc_initial"], bat["soc_min"]) == (6.0, 0.25, 0.25)
    assert sc[(2, "pv")]["pv"]["rated_kw"] == 4.0
    assert set(got) == set(bounds)
    for name, value in got.items():
        lo, hi = bounds[name]
        assert lo <= value <= hi, f"{name} = {value} outside [{lo}, {hi}]"


def test_each_sweep_case_is_the_scenario_file_of_its_name():
    """table.yaml's overrides of its base simulate paper-calibrated-<case>.yaml (name and
    description aside: the scenario hash leaves them out and hashes data-file contents)."""
    from hvacsim.scenario import load_scenario
    from hvacsim.sweep.spec import expand_cases, load_sweep, scenario_hash

    cases = expand_cases(load_sweep(FOLDER / "table.yaml"))
    assert sorted(c.id for c in cases) == sorted(TABLE_I)
    for case in cases:
        file = load_scenario(FOLDER / f"{case.id}.yaml")
        assert scenario_hash(case.scenario) == scenario_hash(file), case.id
