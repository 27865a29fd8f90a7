"""``controller.model: {building: FILE}``: the MPC predicts with another building's network.

With the plant's own building in the file, the closed loop is the one without the key (a
different code path to the same matrices); with another network, the Kalman filter is
required and the loop runs; misfits are refused naming the key.
"""

from __future__ import annotations

import copy
from pathlib import Path

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from hvacsim.cli import app
from hvacsim.errors import ScenarioError
from hvacsim.identify import named_template

ROOT = Path(__file__).resolve().parents[2]
COLUMNS = ["temp_room_c", "temp_floor_c", "flow_room_kg_s", "battery_power_kw", "cost"]


def _smoke() -> dict:
    from hvacsim.scenario import read_yaml  # hvacsim's YAML: 5.0e6 is a number

    return read_yaml(ROOT / "scenarios" / "smoke.yaml")[0]


def _run(tmp_path: Path, scenario: dict, name: str):
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(scenario, sort_keys=False))
    out = tmp_path / name
    return CliRunner().invoke(app, ["run", str(path), "--out", str(out), "-q"]), out


def _run_on_model(tmp_path: Path, model: dict, name: str, kalman: bool = True):
    """Run the smoke scenario with ``model`` as controller.model (model.yaml beside it)."""
    sc = _smoke()
    (tmp_path / "model.yaml").write_text(yaml.safe_dump({"building": model}, sort_keys=False))
    sc["controller"]["model"] = {"building": "model.yaml"}
    if kalman:
        sc["controller"]["estimator"] = {"kind": "kalman"}
    return _run(tmp_path, sc, name)


def test_the_plants_own_building_as_the_model_gives_the_same_loop(tmp_path, smoke_run):
    sc = _smoke()
    (tmp_path / "model.yaml").write_text(
        yaml.safe_dump({"building": sc["building"]}, sort_keys=False)
    )
    sc["controller"]["model"] = {"building": "model.yaml"}  # relative to the scenario
    r, out = _run(tmp_path, sc, "same")
    assert r.exit_code == 0, r.output
    mine = pd.read_csv(out / "trace.csv")[COLUMNS]
    reference = pd.read_csv(smoke_run[1].out_dir / "trace.csv")[COLUMNS]
    pd.testing.assert_frame_equal(mine, reference, rtol=0, atol=1e-9)


def test_a_model_with_other_numbers_controls_the_plant(tmp_path, smoke_run):
    model = copy.deepcopy(_smoke()["building"])
    model["nodes"]["room"]["capacitance_j_per_k"] *= 3.0  # a heavier room than the plant's
    model["resistances_k_per_w"][-1][2] *= 0.5  # and leakier windows
    r, out = _run_on_model(tmp_path, model, "mismatch")
    assert r.exit_code == 0, r.output
    trace = pd.read_csv(out / "trace.csv")
    reference = pd.read_csv(smoke_run[1].out_dir / "trace.csv")
    assert len(trace) == len(reference) == 12
    # another model, another plan: the flows differ from the plant-model loop's
    assert (trace["flow_room_kg_s"] - reference["flow_room_kg_s"]).abs().max() > 1e-3
    plan = pd.read_csv(out / "plan.csv")
    assert "temp_room_c" in plan.columns


def test_a_model_of_other_nodes_needs_the_kalman_filter(tmp_path):
    model = named_template("2r2c", ["room"]).building
    r, _ = _run_on_model(tmp_path, model, "other-nodes", kalman=False)
    assert r.exit_code == 2, r.output
    assert "key 'controller.estimator.kind'" in r.output and "kalman" in r.output
    assert "Traceback" not in r.output


def test_a_model_of_other_nodes_controls_the_plant_and_names_its_states(tmp_path):
    model = named_template("2r2c", ["room"]).building
    r, out = _run_on_model(tmp_path, model, "other-nodes")
    assert r.exit_code == 0, r.output
    trace = pd.read_csv(out / "trace.csv")
    assert not trace["solver_status"].str.startswith("fallback").any()
    # the trace keeps the plant's nodes, the plan the model's own
    plant_nodes = list(_smoke()["building"]["nodes"])
    assert all(f"temp_{n}_c" in trace.columns for n in plant_nodes)
    plan = pd.read_csv(out / "plan.csv")
    temps = [
        c for c in plan.columns if c.startswith("temp_") and c not in ("temp_min_c", "temp_max_c")
    ]
    assert temps == [f"temp_{n}_c" for n in model["nodes"]]


def test_a_model_with_other_zones_is_refused(tmp_path):
    from hvacsim.identify.model import model_network
    from hvacsim.scenario import validate_data

    scenario = validate_data(_smoke())
    path = tmp_path / "model.yaml"
    path.write_text(yaml.safe_dump({"building": named_template("1r1c", ["office"]).building}))
    with pytest.raises(ScenarioError) as exc:
        model_network(str(path), scenario.building)
    assert exc.value.key == "controller.model.building" and exc.value.file == str(path)
    assert "['office']" in exc.value.message


def test_the_thermostat_refuses_a_model():
    from hvacsim.scenario import validate_data

    sc = _smoke()
    sc["controller"] = {"kind": "thermostat", "model": {"building": "model.yaml"}}
    with pytest.raises(ScenarioError) as exc:
        validate_data(sc)
    assert exc.value.key == "controller.model"
