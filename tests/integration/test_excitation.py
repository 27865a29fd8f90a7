"""The identification experiment (``controller.kind: excitation``).

Its sequences are checked against their definition (levels within the equipment's limits,
holds within [hold_min, hold_max], reproducible by seed, independent between zones), its
guard against the trace's own room temperatures and band, and its purpose by an
identification: on the trace of an RC plant whose two rooms share a wall of known
resistance, ``hvacsim identify`` recovers that resistance.
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from hvacsim.cli import app
from hvacsim.controllers import make_controller
from hvacsim.controllers.excitation import GUARD_STATUS, STATUS, Excitation
from hvacsim.runner import trace_row
from hvacsim.scenario import validate_data, yaml_load
from hvacsim.simulate import ClosedLoop, structure_of

ROOT = Path(__file__).resolve().parents[2]

# the wall between the two rooms of the identification test [K/W]
COUPLING_K_PER_W = 0.02
# each room's flow limits [kg/s]: at most some 2.5 kW of cooling of a 23 °C room
FLOW_MIN_KG_S, FLOW_MAX_KG_S = 0.02, 0.25


def two_rooms(tmp_path: Path, excitation: dict, days: int = 3, heating: bool = False) -> dict:
    """Two one-node rooms joined by a wall of COUPLING_K_PER_W, under the experiment.

    The weather is a CSV of a warm spell (26 ± 6 °C, sun up to 800 W/m²); the gains are
    the occupancy's (500 W occupied, 100 W not).
    """
    idx = pd.date_range(
        "2026-07-01 00:00", periods=(days + 2) * 96, freq="15min", tz="America/Los_Angeles"
    )
    h = idx.hour + idx.minute / 60
    pd.DataFrame(
        {
            "time": [t.isoformat() for t in idx],
            "outdoor_temp_c": 26.0 + 6.0 * np.cos(2 * np.pi * (h - 15) / 24),
            "solar_w_m2": np.clip(800.0 * np.sin(np.pi * (h - 6) / 12), 0.0, None),
        }
    ).to_csv(tmp_path / "warm.csv", index=False)
    data = yaml_load((ROOT / "scenarios" / "two-zone.yaml").read_text())
    zone = {
        "supply_air_temp_c": 13.0,
        "flow_min_kg_s": FLOW_MIN_KG_S,
        "flow_max_kg_s": FLOW_MAX_KG_S,
        "fan_rated_power_w": 350,
        "fan_rated_flow_kg_s": 0.6,
    }
    if heating:
        zone = {**zone, "heating": {"capacity_kw": 3.0}}
    data["building"] = {
        "cp_air_j_per_kg_k": 1005,
        "cop": 3.5,
        "return_ratio": 0.0,
        "hvac_power_max_kw": 20.0,
        "initial_temp_c": 24.0,
        "nodes": {
            "a": {
                "capacitance_j_per_k": 3.0e6,
                "solar_aperture_m2": 2.0,
                "internal_gain_fraction": 0.4,
            },
            "b": {
                "capacitance_j_per_k": 2.0e6,
                "solar_aperture_m2": 3.0,
                "internal_gain_fraction": 0.6,
            },
        },
        "resistances_k_per_w": [
            ["a", "outdoor", 0.01],
            ["b", "outdoor", 0.015],
            ["a", "b", COUPLING_K_PER_W],
        ],
        "zones": {"a": zone, "b": copy.deepcopy(zone)},
    }
    data["occupancy"]["internal_gain_w"] = {"occupied": 500, "unoccupied": 100}
    data["weather"] = {"csv": str(tmp_path / "warm.csv")}
    data["time"].update(start="2026-07-01 00:00", duration=f"{days}d")
    data["controller"] = {"kind": "excitation", "excitation": excitation}
    return data


def run_rows(scenario) -> pd.DataFrame:
    loop = ClosedLoop(scenario)
    rows: list[dict] = []
    loop.run(lambda rec: rows.append(trace_row(rec, loop)))
    return pd.DataFrame(rows)


def runs(x: np.ndarray) -> list[int]:
    """Lengths of the runs of equal consecutive values."""
    change = np.flatnonzero(np.diff(x) != 0) + 1
    edges = np.concatenate([[0], change, [len(x)]])
    return np.diff(edges).tolist()


def experiment(seed: int = 3, n_zones: int = 2, hold=(4, 16)) -> Excitation:
    """An experiment on the two rooms' structure (the sequences need only the zone count)."""
    sc = validate_data(two_rooms_data_only(), file="two.yaml")
    st = structure_of(sc)
    assert st.n_zones == n_zones
    return Excitation(st, seed, hold[0], hold[1], (18.0, 28.0))


def two_rooms_data_only() -> dict:
    data = yaml_load((ROOT / "scenarios" / "two-zone.yaml").read_text())
    data["controller"] = {"kind": "excitation"}
    return data


def shares(ex: Excitation, steps: int) -> tuple[np.ndarray, np.ndarray]:
    flow, heat = [], []
    for _ in range(steps):
        ex.advance()
        flow.append(ex.flow_share.copy())
        heat.append(ex.heat_share.copy())
    return np.array(flow), np.array(heat)


def test_holds_lie_between_hold_min_and_hold_max():
    flow, heat = shares(experiment(hold=(4, 16)), 5000)
    for z in range(2):
        lengths = runs(flow[:, z])
        assert len(lengths) > 300
        # every run but the last (cut by the end) is a whole hold
        assert min(lengths[:-1]) >= 4 and max(lengths) <= 16
        # both ends of the range occur (holds are uniform on 4..16: 1/13 each)
        assert {4, 16} <= set(lengths[:-1])
        # the heat changes with the flow, never within a hold
        assert runs(heat[:, z]) == lengths


def test_levels_are_uniform_shares_of_the_range():
    flow, heat = shares(experiment(), 20000)
    levels = flow[np.r_[True, np.any(np.diff(flow, axis=0) != 0, axis=1)]]
    assert (flow >= 0).all() and (flow <= 1).all() and (heat >= 0).all() and (heat <= 1).all()
    # uniform on [0, 1]: mean 1/2, variance 1/12; ~2000 levels per zone, so the sample
    # mean's standard error is 0.29/sqrt(2000) = 0.0065: 0.03 is > 4 of them
    assert levels.mean(axis=0) == pytest.approx([0.5, 0.5], abs=0.03)
    assert levels.var(axis=0) == pytest.approx([1 / 12, 1 / 12], abs=0.01)


def test_the_zones_sequences_are_independent():
    flow, heat = shares(experiment(), 20000)
    # 20000 steps of holds of 10 steps on average: some 2000 independent levels per zone.
    # For independent sequences the sample correlation is ~N(0, 1/n_eff) with n_eff of the
    # order of the levels (held values are repeated, which at most doubles the variance
    # for the overlap of two holds): its standard deviation is below
    # sqrt(2/2000) = 0.032, and 0.1 is three of them. Zones sharing a stream would give 1;
    # the thermostat's zones on the EnergyPlus office correlate at 0.95-1.00.
    r = np.corrcoef(np.column_stack([flow, heat]).T)
    off = r[~np.eye(4, dtype=bool)]
    assert np.abs(off).max() < 0.1
    # and the zones do not change level at the same steps
    changes = np.diff(flow, axis=0) != 0
    assert (changes[:, 0] & changes[:, 1]).sum() < 0.3 * changes[:, 0].sum()


def test_the_sequences_are_reproducible_by_seed_and_resume():
    a, _ = shares(experiment(seed=5), 500)
    b, _ = shares(experiment(seed=5), 500)
    c, _ = shares(experiment(seed=6), 500)
    np.testing.assert_array_equal(a, b)
    assert np.mean(a != c) > 0.9
    # a checkpoint taken half-way continues the same sequence in a controller configured
    # the same way (a resumed run's)
    first = experiment(seed=5)
    shares(first, 250)
    resumed = experiment(seed=5)
    resumed.restore(first.checkpoint())
    rest, _ = shares(resumed, 250)
    np.testing.assert_array_equal(rest, a[250:])


def test_a_closed_loop_keeps_the_limits_and_the_guard_acts(tmp_path):
    # a narrow guard band, so that the rooms leave it on both sides
    guard_c = [23.0, 26.0]
    data = two_rooms(
        tmp_path,
        {"seed": 2, "hold_min": "1h", "hold_max": "4h", "guard_c": guard_c},
        days=2,
        heating=True,
    )
    sc = validate_data(data, file="two.yaml")
    assert isinstance(make_controller(sc, structure_of(sc)), Excitation)
    df = run_rows(sc)
    status = df["solver_status"].astype(str)
    assert (df["battery_power_kw_commanded"] == 0).all()
    for z in ("a", "b"):
        flow = df[f"flow_{z}_kg_s"].to_numpy(float)
        heat = df[f"heat_{z}_kw"].to_numpy(float)
        room = df[f"temp_{z}_c"].to_numpy(float)
        assert (flow >= FLOW_MIN_KG_S - 1e-12).all() and (flow <= FLOW_MAX_KG_S + 1e-12).all()
        assert (heat >= 0).all() and (heat <= 3.0).all()
        hot, cold = room > guard_c[1], room < guard_c[0]
        assert hot.sum() > 3 and cold.sum() > 3  # the guard had work on both sides
        np.testing.assert_allclose(flow[hot], FLOW_MAX_KG_S)
        np.testing.assert_allclose(heat[hot], 0.0)
        np.testing.assert_allclose(flow[cold], FLOW_MIN_KG_S)
        np.testing.assert_allclose(heat[cold], 3.0)
        named = [
            s.startswith(f"{GUARD_STATUS}: ") and z in s.split(": ", 1)[1].split(",")
            for s in status
        ]
        np.testing.assert_array_equal(named, hot | cold)
        # inside the band the levels are the sequence's, strictly inside the limits
        inside = ~(hot | cold)
        assert ((flow[inside] > FLOW_MIN_KG_S) & (flow[inside] < FLOW_MAX_KG_S)).mean() > 0.99
    both = df[["temp_a_c", "temp_b_c"]].to_numpy(float)
    ok = ((both >= guard_c[0]) & (both <= guard_c[1])).all(axis=1)
    np.testing.assert_array_equal((status == STATUS).to_numpy(), ok)


def test_identify_recovers_the_wall_between_two_rooms(tmp_path):
    # the chain experiment -> trace.csv -> fit; on this noise-free plant of the template's
    # own structure the thermostat's data recover the wall too (0.0200 K/W): the need for
    # the experiment shows on EnergyPlus (docs/identify.md), not here
    data = two_rooms(tmp_path, {"seed": 1, "hold_min": "1h", "hold_max": "4h"}, days=3)
    path = tmp_path / "two.yaml"
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "run"
    r = CliRunner().invoke(app, ["run", str(path), "--out", str(out), "-q", "--no-plots"])
    assert r.exit_code == 0, r.output
    log = (out / "run.log").read_text()  # a controller without plans is not a failed solve
    assert "the excitation controller makes no plan: no plan.csv" in log
    assert "first solve failed" not in log and not (out / "plan.csv").exists()
    trace = pd.read_csv(out / "trace.csv")
    flows = trace[["flow_a_kg_s", "flow_b_kg_s"]].to_numpy(float)
    # the two rooms' inputs apart (what correlation there is comes from the guard, which
    # cools both rooms at full flow on the hottest afternoons: 0.23 with this seed)
    assert abs(np.corrcoef(flows.T)[0, 1]) < 0.3
    ident = tmp_path / "identified.yaml"
    r = CliRunner().invoke(
        app,
        [
            "identify",
            str(out / "trace.csv"),
            "--building",
            "1r1c",
            "--couple",
            "a:b",
            "-o",
            str(ident),
            "--starts",
            "1",
        ],
    )
    assert r.exit_code == 0, r.output
    rows = yaml.safe_load(ident.read_text())["building"]["resistances_k_per_w"]
    (coupling,) = [row for row in rows if row[:2] == ["a", "b"]]
    assert coupling[2] == pytest.approx(COUPLING_K_PER_W, rel=0.05)
