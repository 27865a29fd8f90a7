"""Heating through every layer: the paper's cases unchanged bit for bit, a cold day under
the thermostat and the NL-EMPC, the heating KPIs and a resumed run.

The references of the paper's cases in tests/integration/heating_reference/ are the
closed loops of the code before heating existed (commit 54a9117), recorded with the
``record`` procedure below (trace rows through pandas, wall times left out). The two
NL-EMPC cases (paper-nl, two-zone-kalman) were recorded again, with the same columns, when
the room input u ∘ (T_sa − y) became a variable of the NLP with its own constraint (the
same program): against the 54a9117 references they moved by at most 7.6e-13 kW and 9.3e-9
of the objective; paper-nl took 105 Ipopt iterations over its 12 steps instead of 97. And
again when warm-started solves pushed their start 1e-6 off its bounds instead of 1e-9:
paper-nl moved by 2.2e-8 kW of battery power and 2.4e-8 of the objective (105 → 76
iterations), two-zone-kalman by 1.2e-13 kW (60 iterations either way). Expected
heating values are written out by hand from the trace (heat over the Carnot COP of the
true outdoor temperature).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from heating_by_hand import pi_heat_kw

from hvacsim.kpis import compute_kpis
from hvacsim.runner import trace_row
from hvacsim.scenario import load_scenario, validate_data, yaml_load
from hvacsim.simulate import ClosedLoop

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = Path(__file__).with_name("heating_reference")

# reference name -> (scenario, overrides)
PAPER_CASES = {
    "paper-nl": ("paper-occupancy-1-battery", ["time.duration=3h", "controller.horizon=6h"]),
    "two-zone-kalman": (
        "two-zone",
        ["time.duration=2h", "controller.horizon=4h", "controller.estimator.kind=kalman"],
    ),
    "two-zone-thermostat": ("two-zone", ["time.duration=6h", "controller.kind=thermostat"]),
    "paper-linear": (
        "paper-occupancy-2",
        ["time.duration=2h", "controller.horizon=4h", "controller.kind=linear-mpc"],
    ),
}
NEW_COLUMNS = ("heating_power_kw", "cooling_thermal_kw")


def record(loop: ClosedLoop) -> pd.DataFrame:
    rows: list[dict] = []
    loop.run(lambda rec: rows.append(trace_row(rec, loop)))
    df = pd.DataFrame(rows)
    return df[[c for c in df.columns if not c.endswith("time_s")]]


@pytest.mark.parametrize("name", list(PAPER_CASES))
def test_paper_cases_are_unchanged_bit_for_bit(name, tmp_path):
    scenario, overrides = PAPER_CASES[name]
    loop = ClosedLoop(load_scenario(ROOT / "scenarios" / f"{scenario}.yaml", overrides))
    assert loop.structure.heat_pumps is None and loop.structure.thermal.h is None
    record(loop).to_csv(tmp_path / "got.csv", index=False)
    got = pd.read_csv(tmp_path / "got.csv", dtype=str, keep_default_na=False)
    want = pd.read_csv(REFERENCE / f"{name}.csv", dtype=str, keep_default_na=False)
    assert len(got) == len(want)
    for col in want.columns:  # the same text of every number: the same bits
        assert (got[col] == want[col]).all(), f"{col}: first difference at row "
    heat_cols = [f"heat_{z}_kw" for z in loop.structure.thermal.zone_names]
    added = [c for c in got.columns if c not in want.columns]
    assert added == [*heat_cols, *NEW_COLUMNS]
    assert (got[[*heat_cols, "heating_power_kw"]] == "0.0").all().all()


def cold_scenario(tmp_path: Path, kind: str, hours: int = 24, **extra) -> object:
    """The paper's zone with a 6 kW heat pump on a day at −2 ± 4 °C."""
    idx = pd.date_range(
        "2026-01-14 00:00", periods=(hours + 30) * 4, freq="15min", tz="America/Los_Angeles"
    )
    h = idx.hour + idx.minute / 60
    pd.DataFrame(
        {
            "time": [t.isoformat() for t in idx],
            "outdoor_temp_c": -2.0 + 4.0 * np.cos(2 * np.pi * (h - 15) / 24),
            "solar_w_m2": np.where((h > 8) & (h < 16), 300 * np.sin(np.pi * (h - 8) / 8), 0.0),
        }
    ).to_csv(tmp_path / "cold.csv", index=False)
    data = yaml_load((ROOT / "scenarios" / "paper-occupancy-1.yaml").read_text())
    data["building"]["zones"]["room"]["heating"] = {"capacity_kw": 6.0}
    data["weather"] = {"csv": str(tmp_path / "cold.csv")}
    data["time"].update(start="2026-01-14 00:00", duration=f"{hours}h")
    data["controller"]["kind"] = kind
    for key, value in extra.items():
        data["controller"][key] = value
    return validate_data(data, file="cold.yaml")


def carnot_cop(t_out_c: np.ndarray) -> np.ndarray:
    """The default heat pump's COP by hand: 0.45 · 308.15 K / max(35 − T_out, 5 K), ≤ 7."""
    return np.minimum(0.45 * 308.15 / np.maximum(35.0 - t_out_c, 5.0), 7.0)


def check_heating_meters(df: pd.DataFrame) -> None:
    t_out = df["outdoor_temp_c"].to_numpy(float)  # the truth, which the plant meters with
    heat = df["heat_room_kw"].to_numpy(float)
    assert (heat >= 0).all() and (heat <= 6.0).all()
    np.testing.assert_allclose(df["heating_power_kw"], heat / carnot_cop(t_out), rtol=1e-13)
    np.testing.assert_allclose(
        df["hvac_power_kw"],
        df["fan_power_kw"] + df["chiller_power_kw"] + df["heating_power_kw"],
        rtol=1e-13,
        atol=1e-15,
    )


def test_thermostat_heats_a_cold_day_with_its_pi_law(tmp_path):
    sc = cold_scenario(tmp_path, "thermostat")
    loop = ClosedLoop(sc)
    df = record(loop)
    check_heating_meters(df)
    occ = df["occupied"].astype(bool).to_numpy()
    room = df["temp_room_c"].to_numpy(float)
    heat = df["heat_room_kw"].to_numpy(float)
    # unoccupied with no band: no heat; the room cools
    assert (heat[~occ] == 0).all()
    # occupied: the law by hand, q = clip(1.5 kW/K · (22 − y + I/3600), 0, 6) with the
    # integral of the error over the occupied steps since occupancy began (anti-windup)
    expected = pi_heat_kw(occ, room, setpoint_c=22.0, gain_kw_per_k=1.5, capacity_kw=6.0)
    np.testing.assert_allclose(heat, expected, rtol=1e-12, atol=1e-12)
    # the band's lower limit 21 °C is reached again within the occupied hours and kept
    late = occ & (np.arange(len(df)) >= 21 * 4)  # 21:00-24:00, three hours after 18:00
    assert room[late].min() > 21.0
    assert heat[occ].max() == 6.0  # full heat while recovering from the unoccupied day
    kpis = compute_kpis(pd.read_csv(_write(df, tmp_path)), 0.25, ["room"])
    assert kpis["heating_energy_kwh"] == pytest.approx(heat.sum() * 0.25, rel=1e-12)
    assert kpis["heating_electric_kwh"] == pytest.approx(
        np.sum(heat / carnot_cop(df["outdoor_temp_c"].to_numpy(float))) * 0.25, rel=1e-12
    )
    assert kpis["cooling_energy_kwh"] == 0.0 and kpis["cooling_electric_kwh"] == 0.0


def _write(df: pd.DataFrame, tmp_path: Path) -> Path:
    path = tmp_path / "trace.csv"
    df.assign(solve_time_s=0.0, solver_time_s=0.0, ipopt_time_s=np.nan).to_csv(path, index=False)
    return path


def test_nl_empc_heats_a_cold_day_without_failures_or_discomfort(tmp_path):
    sc = cold_scenario(tmp_path, "nl-empc", hours=24, horizon="12h")
    loop = ClosedLoop(sc)
    df = record(loop)
    check_heating_meters(df)
    assert not df["solver_status"].str.startswith("fallback").any()
    occ = df["occupied"].astype(bool).to_numpy()
    discomfort_kh = float(df["comfort_violation_room_k"].to_numpy(float)[occ].sum() * 0.25)
    assert discomfort_kh < 0.05
    heat = df["heat_room_kw"].to_numpy(float)
    assert heat.sum() * 0.25 > 10.0  # some 24 kWh of heat on this day
    # the plan's first heat is what was applied, and its power used the forecast COP
    plan = loop.first_plan
    assert plan is not None and plan.heat_kw is not None
    assert plan.heat_kw[0, 0] == pytest.approx(heat[0], abs=1e-6)
    t_fc = loop.first_data.disturbances[:, 0]
    np.testing.assert_allclose(
        plan.heating_power_kw, plan.heat_kw[:, 0] / carnot_cop(t_fc), rtol=1e-12, atol=1e-12
    )


def test_a_resumed_heating_run_gives_the_uninterrupted_trace(tmp_path):
    for kind, extra in (("thermostat", {}), ("nl-empc", {"horizon": "4h"})):
        sc = cold_scenario(tmp_path, kind, hours=6, **extra)
        whole = record(ClosedLoop(sc))
        first = ClosedLoop(sc)
        for _ in range(10):
            first.advance()
        saved = first.checkpoint()
        resumed = ClosedLoop(sc)
        resumed.restore(saved)
        assert resumed.measurement.applied.heat_kw is not None
        tail = record(resumed)
        pd.testing.assert_frame_equal(
            tail[whole.columns].reset_index(drop=True),
            whole.iloc[10:].reset_index(drop=True),
            check_exact=True,
        )


def test_linear_mpc_heats_a_cold_day_too(tmp_path):
    sc = cold_scenario(tmp_path, "linear-mpc", hours=6, horizon="6h")
    loop = ClosedLoop(sc)
    df = record(loop)
    check_heating_meters(df)
    assert not df["solver_status"].str.startswith("fallback").any()
    assert df["heat_room_kw"].sum() * 0.25 > 1.0
    plan = loop.first_plan
    t_fc = loop.first_data.disturbances[:, 0]
    np.testing.assert_allclose(
        plan.heating_power_kw, plan.heat_kw[:, 0] / carnot_cop(t_fc), rtol=1e-12, atol=1e-12
    )


def test_a_chiller_cop_table_is_metered_and_planned_at_the_outdoor_temperature():
    table = [[20.0, 4.5], [30.0, 3.5], [40.0, 2.5]]
    sc = load_scenario(
        ROOT / "scenarios" / "paper-occupancy-1.yaml",
        [
            "time.duration=3h",
            "time.start=2026-07-15 12:00",
            "controller.horizon=3h",
            f"building.cop={{model: table, points: {table}}}",
        ],
    )
    loop = ClosedLoop(sc)
    df = record(loop)
    assert not df["solver_status"].str.startswith("fallback").any()

    def cop(t):  # the table by hand: 4.5 − 0.1 (T − 20) between 20 and 40 °C
        return np.clip(4.5 - 0.1 * (np.asarray(t) - 20.0), 2.5, 4.5)

    # the plant: (c_a/COP(T_out,true)) u (T_out − T_sa), the coil on all-outdoor air
    t_out, u = df["outdoor_temp_c"].to_numpy(float), df["flow_room_kg_s"].to_numpy(float)
    cooling = 1005.0 / 1000.0 * u * (t_out - df["supply_temp_room_c"].to_numpy(float))
    np.testing.assert_allclose(df["cooling_thermal_kw"], cooling, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(df["chiller_power_kw"], cooling / cop(t_out), rtol=1e-12, atol=1e-12)
    assert df["chiller_power_kw"].sum() > 0
    # the plan: its chiller power at the forecast temperatures' COP
    plan, data = loop.first_plan, loop.first_data
    t_fc = data.disturbances[:, 0]
    coil = np.maximum(0.0, t_fc - 13.0)  # the coil's drop on all-outdoor air (smooth: ±0.005 K)
    np.testing.assert_allclose(
        plan.chiller_power_kw,
        1.005 * plan.flow_kg_s[:, 0] * coil / cop(t_fc),
        rtol=1e-5,
        atol=1e-6,
    )


class _PlantThatDropsHeat:
    """The RC plant, reporting no heat applied: a plant without heat pumps."""

    def __init__(self, plant):
        self.inner, self.node_names = plant, plant.node_names

    def reset(self):
        return self.inner.reset()

    def step(self, control, truth):
        from dataclasses import replace

        m = self.inner.step(replace(control, heat_kw=None), truth)
        return replace(m, applied=replace(m.applied, heat_kw=None))

    def checkpoint(self):
        return self.inner.checkpoint()

    def restore(self, saved):
        self.inner.restore(saved)


def test_a_plant_that_does_not_heat_is_refused_when_heat_is_commanded(tmp_path):
    from hvacsim.errors import HvacsimError
    from hvacsim.plants.rc import rc_plant
    from hvacsim.simulate import structure_of

    sc = cold_scenario(tmp_path, "thermostat", hours=2)
    loop = ClosedLoop(sc, plant=_PlantThatDropsHeat(rc_plant(sc, structure_of(sc))))
    with pytest.raises(HvacsimError, match="does not apply the heat pumps' heat"):
        loop.run()
