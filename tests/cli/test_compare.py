"""`hvacsim compare`: several controllers on one scenario, table and figure."""

from __future__ import annotations

import json
import math
import os

import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from hvacsim.cli import app
from hvacsim.compare import comparison_table, flatten, parse_controllers
from hvacsim.io import results

runner = CliRunner()
SHORT = ("--set", "time.duration=1h", "--set", "controller.horizon=1h")
CONTROLLERS = "nl-empc,linear-mpc,thermostat,nl-empc-perfect"


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def _dotted(d: dict, prefix: str = "") -> dict:
    """Reference flattening of kpis.json: nested keys joined by dots."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_dotted(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


@pytest.fixture(scope="module")
def compared(scenarios_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("cmp") / "out"
    r = invoke("compare", scenarios_dir / "smoke.yaml", "--controllers", CONTROLLERS,
               "--out", out, "--no-plots", "-q", *SHORT)  # fmt: skip
    assert r.exit_code == 0, r.output
    return out, r.output


def test_compare_writes_one_row_per_controller_matching_kpis(compared):
    out, output = compared
    table = pd.read_csv(out / "comparison.csv")
    names = CONTROLLERS.split(",")
    assert table["controller"].tolist() == names
    assert table.columns[0] == "controller"
    for name in names:
        kpis = json.loads((out / name / "kpis.json").read_text())
        row = table.set_index("controller").loc[name]
        flat = _dotted(kpis)
        assert "solve_time_s.median" in flat and "final_state.soc" in flat
        for key, val in flat.items():
            got = row[key]
            if val is None:
                assert pd.isna(got), key
            elif isinstance(val, str):
                assert got == val, key
            elif isinstance(val, list):  # a table (kpis.json's monthly): compact JSON
                assert json.loads(got) == val, key
            else:
                assert float(got) == pytest.approx(float(val), rel=1e-12, abs=1e-15), key
        assert name in output
    # nothing but the kpis and the three relative columns
    extra = set(table.columns) - {"controller"}
    relative = {
        "cost_saving_vs_thermostat",
        "cost_saving_vs_thermostat_pct",
        "discomfort_vs_thermostat_kh",
    }
    assert relative <= extra


def _adjusted_by_hand(run_dir) -> float:
    """The energy cost with the battery's change in stored energy bought back.

    Written out from the smoke battery (6 kWh, ρ = 0.95) and the run's lowest price
    (15:00-16:00: 0.14 USD/kWh), with the end SOC the plant reported (final_state).
    """
    k = json.loads((run_dir / "kpis.json").read_text())
    trace = pd.read_csv(run_dir / "trace.csv")
    change_kwh = 6.0 * (k["final_state"]["soc"] - trace["soc"].iloc[0])
    return trace["cost"].sum() - 0.14 / 0.95 * change_kwh


def test_compare_relative_columns_by_hand(compared):
    out, _ = compared
    table = pd.read_csv(out / "comparison.csv").set_index("controller")
    ref = json.loads((out / "thermostat" / "kpis.json").read_text())
    ref_cost = _adjusted_by_hand(out / "thermostat")
    costs = {}
    for name in table.index:
        k = json.loads((out / name / "kpis.json").read_text())
        costs[name] = _adjusted_by_hand(out / name)
        saving = ref_cost - costs[name]
        row = table.loc[name]
        assert row.adjusted_cost == pytest.approx(costs[name], abs=1e-12)
        assert row.cost_saving_vs_thermostat == pytest.approx(saving, abs=1e-12)
        assert row.cost_saving_vs_thermostat_pct == pytest.approx(100 * saving / ref_cost, rel=1e-9)
        assert row.discomfort_vs_thermostat_kh == pytest.approx(
            k["thermal_discomfort_kh"] - ref["thermal_discomfort_kh"], abs=1e-12
        )
    assert table.loc["thermostat"].cost_saving_vs_thermostat == 0.0
    # ranked by the adjusted cost, 1 the cheapest
    order = sorted(costs, key=costs.get)
    assert [int(table.loc[n, "rank"]) for n in order] == sorted(table["rank"])
    assert int(table.loc[order[0], "rank"]) == 1


def test_compare_runs_see_identical_truth_and_their_own_controller(compared):
    out, _ = compared
    traces = {n: pd.read_csv(out / n / "trace.csv") for n in CONTROLLERS.split(",")}
    truth = ["outdoor_temp_c", "solar_w_m2", "internal_gain_w", "load_kw", "pv_kw", "price_per_kwh"]
    first = traces["nl-empc"]
    for name, t in traces.items():
        pd.testing.assert_frame_equal(t[truth], first[truth], check_exact=True)
        resolved = yaml.safe_load((out / name / "scenario.resolved.yaml").read_text())
        assert resolved["controller"]["kind"] == name.removesuffix("-perfect")
        assert resolved["controller"]["forecast"] == (
            "perfect" if name.endswith("-perfect") else "noisy"
        )
    # the perfect-forecast run is told the truth, the others the noisy forecast
    perfect, noisy = traces["nl-empc-perfect"], traces["nl-empc"]
    np.testing.assert_array_equal(perfect.outdoor_temp_c_forecast, perfect.outdoor_temp_c)
    assert (noisy.outdoor_temp_c_forecast != noisy.outdoor_temp_c).any()
    assert (traces["thermostat"].solver_status == "rule").all()
    assert (traces["linear-mpc"].solver_status == "optimal").all()


def test_compare_figure_and_no_run_figures(compared):
    out, _ = compared
    fig = out / "fig_comparison.png"
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not (out / "nl-empc" / "fig_temperature.png").exists()  # --no-plots


def test_compare_refuses_to_overwrite_then_force(compared, scenarios_dir):
    out, _ = compared
    args = ("compare", scenarios_dir / "smoke.yaml", "--controllers", "thermostat", "--out", out)
    r = invoke(*args, "-q", *SHORT)
    assert r.exit_code == 2
    assert "--force" in r.output and "Traceback" not in r.output
    before = (out / "comparison.csv").read_text()
    r = invoke(*args, "-q", "--force", *SHORT)
    assert r.exit_code == 0, r.output
    table = pd.read_csv(out / "comparison.csv")
    assert table["controller"].tolist() == ["thermostat"]
    assert before != (out / "comparison.csv").read_text()


def test_compare_without_thermostat_leaves_relative_columns_empty(scenarios_dir, tmp_path):
    r = invoke("compare", scenarios_dir / "smoke.yaml", "--controllers", "linear-mpc",
               "--out", tmp_path / "c", "-q", "--set", "time.duration=30min",
               "--set", "controller.horizon=1h")  # fmt: skip
    assert r.exit_code == 0, r.output
    table = pd.read_csv(tmp_path / "c" / "comparison.csv")
    assert table.cost_saving_vs_thermostat.isna().all()
    assert table.discomfort_vs_thermostat_kh.isna().all()
    # without --no-plots each run's figures are drawn too
    assert (tmp_path / "c" / "linear-mpc" / "fig_temperature.png").exists()


def test_compare_with_a_prediction_model_runs_the_thermostat_without_it(scenarios_dir, tmp_path):
    # a scenario whose MPC predicts with a reduced model (or an identified one): the
    # thermostat, which predicts nothing and refuses both keys, runs the same building
    r = invoke("compare", scenarios_dir / "smoke.yaml", "--controllers", "nl-empc,thermostat",
               "--out", tmp_path / "c", "-q", "--no-plots", "--set", "time.duration=30min",
               "--set", "controller.horizon=1h",
               "--set", "controller.reduction={order: 3}")  # fmt: skip
    assert r.exit_code == 0, r.output
    resolved = {
        kind: yaml.safe_load((tmp_path / "c" / kind / "scenario.resolved.yaml").read_text())
        for kind in ("nl-empc", "thermostat")
    }
    assert resolved["nl-empc"]["controller"]["reduction"]["order"] == 3
    assert resolved["thermostat"]["controller"]["reduction"] is None
    assert resolved["thermostat"]["building"] == resolved["nl-empc"]["building"]


def test_compare_with_stages_runs_the_other_kinds_without_them(scenarios_dir, tmp_path):
    # controller.stages is the NL-EMPC's alone: the linear MPC and the thermostat, which
    # refuse it, run the same building on every step
    r = invoke("compare", scenarios_dir / "smoke.yaml", "--controllers",
               "nl-empc,linear-mpc,thermostat", "--out", tmp_path / "c", "-q", "--no-plots",
               "--set", "time.duration=30min", "--set", "controller.horizon=2h",
               "--set", "controller.stages={fine: 30min, coarse: 1h}")  # fmt: skip
    assert r.exit_code == 0, r.output
    resolved = {
        kind: yaml.safe_load((tmp_path / "c" / kind / "scenario.resolved.yaml").read_text())
        for kind in ("nl-empc", "linear-mpc", "thermostat")
    }
    assert resolved["nl-empc"]["controller"]["stages"] == {"fine": "30min", "coarse": "1h"}
    assert resolved["linear-mpc"]["controller"]["stages"] is None
    assert resolved["thermostat"]["controller"]["stages"] is None


@pytest.mark.parametrize(
    ("controllers", "fragment"),
    [
        ("nl-empc,pid", "unknown controller 'pid'"),
        ("thermostat,thermostat", "listed twice"),
        (" , ", "no controller given"),
        ("nl-empc-psychic", "unknown controller"),
    ],
)
def test_compare_bad_controller_list_exits_2(scenarios_dir, tmp_path, controllers, fragment):
    r = invoke("compare", scenarios_dir / "smoke.yaml", "--controllers", controllers,
               "--out", tmp_path / "x")  # fmt: skip
    assert r.exit_code == 2
    assert fragment in r.output
    assert "Traceback" not in r.output
    assert not (tmp_path / "x").exists()


def test_compare_bad_input_exits_2(scenarios_dir, tmp_path):
    r = invoke("compare", scenarios_dir / "smoke.yaml", "--controllers", "thermostat",
               "--out", tmp_path / "x", "--set", "battery.capcity_kwh=3")  # fmt: skip
    assert r.exit_code == 2 and "did you mean 'capacity_kwh'" in r.output
    r = invoke("compare", scenarios_dir / "smoke.yaml", "--controllers", "thermostat",
               "--out", tmp_path / "y", "--set", "controller.thermostat.setpoint_c=30",
               *SHORT)  # fmt: skip
    assert r.exit_code == 2
    assert "controller.thermostat.setpoint_c" in r.output and "Traceback" not in r.output
    r = invoke("compare", tmp_path / "missing.yaml", "--controllers", "thermostat")
    assert r.exit_code == 2 and "file not found" in r.output


def test_parse_and_flatten_and_table():
    v = parse_controllers("thermostat, nl-empc-perfect,linear-mpc-noisy")
    assert [(x.name, x.kind, x.forecast) for x in v] == [
        ("thermostat", "thermostat", None),
        ("nl-empc-perfect", "nl-empc", "perfect"),
        ("linear-mpc-noisy", "linear-mpc", "noisy"),
    ]
    assert v[1].overrides() == ["controller.kind=nl-empc", "controller.forecast=perfect"]
    assert flatten({"a": 1, "b": {"c": 2, "d": {"e": 3}}}) == {"a": 1, "b.c": 2, "b.d.e": 3}
    kpis = {
        "thermostat": {"total_cost": 4.0, "adjusted_cost": 4.0, "thermal_discomfort_kh": 1.5},
        "nl-empc": {"total_cost": 3.0, "adjusted_cost": 3.0, "thermal_discomfort_kh": 0.0},
    }
    t = comparison_table(kpis, "thermostat").set_index("controller")
    assert t.loc["nl-empc"].cost_saving_vs_thermostat == 1.0
    assert t.loc["nl-empc"].cost_saving_vs_thermostat_pct == 25.0
    assert t.loc["nl-empc"].discomfort_vs_thermostat_kh == -1.5
    free = comparison_table(
        {"thermostat": {"total_cost": 0.0, "adjusted_cost": 0.0, "thermal_discomfort_kh": 0}},
        "thermostat",
    )
    assert math.isnan(free.cost_saving_vs_thermostat_pct[0])


def test_the_table_compares_and_ranks_adjusted_costs():
    # the MPC is cheaper by its energy cost, but it spent 3 kWh of stored energy that the
    # thermostat kept; at 0.10 USD/kWh the thermostat is 0.10 USD cheaper in fact
    kpis = {
        "nl-empc": {"total_cost": 2.0, "adjusted_cost": 2.0 + 0.10 * 3.0,
                    "battery_energy_change_kwh": -3.0, "thermal_discomfort_kh": 0.0},
        "thermostat": {"total_cost": 2.2, "adjusted_cost": 2.2,
                       "battery_energy_change_kwh": 0.0, "thermal_discomfort_kh": 0.0},
    }  # fmt: skip
    t = comparison_table(kpis, "thermostat").set_index("controller")
    assert t.loc["nl-empc"].cost_saving_vs_thermostat == pytest.approx(2.2 - 2.3)
    assert t.loc["nl-empc"].cost_saving_vs_thermostat_pct == pytest.approx(-0.1 / 2.2 * 100)
    assert t.loc["thermostat", "rank"] == 1 and t.loc["nl-empc", "rank"] == 2
    with pytest.raises(KeyError, match="adjusted_cost"):
        comparison_table({"thermostat": {"total_cost": 1.0, "thermal_discomfort_kh": 0}}, None)


def test_compare_force_takes_the_folder_lock_before_removing_anything(compared, scenarios_dir):
    out, _ = compared
    before = (out / "comparison.csv").read_bytes()
    with results.FolderLock(out, what="comparison"):  # another comparison writes it
        r = invoke("compare", scenarios_dir / "smoke.yaml", "--controllers", "thermostat",
                   "--out", out, "-q", "--force", "--no-plots", *SHORT)  # fmt: skip
        assert r.exit_code == 2, r.output
        assert f"PID {os.getpid()}" in r.output and "Traceback" not in r.output
        # nothing of the comparison in use was removed
        assert (out / "comparison.csv").read_bytes() == before
        assert (out / "fig_comparison.png").exists()
        assert (out / "thermostat" / "trace.csv").exists()
    assert not (out / results.LOCK).exists()
