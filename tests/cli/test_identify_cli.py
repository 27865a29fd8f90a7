"""``hvacsim identify`` through the command line: the output, a trace as input, bad data.

Every refused data file exits with status 2, names the file and what is wrong, prints no
traceback and writes no output; the cases are declared in :data:`BAD_DATA` (an edit of a
good data file, the expected message fragment and the column named, as the bad-input
corpus of tests/bad_inputs declares its cases).
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from hvacsim.cli import app
from hvacsim.identify.synthetic import excitation_data
from hvacsim.scenario import validate_data

ROOT = Path(__file__).resolve().parents[2]
TRUTH = {
    "cp_air_j_per_kg_k": 1005.0,
    "cop": 3.5,
    "return_ratio": 0.0,
    "hvac_power_max_kw": 8.0,
    "initial_temp_c": 24.0,
    "nodes": {
        "room": {
            "capacitance_j_per_k": 3.0e6,
            "solar_aperture_m2": 3.0,
            "internal_gain_fraction": 1.0,
        },
        "room_mass": {"capacitance_j_per_k": 2.0e7, "solar_aperture_m2": 1.0},
    },
    "resistances_k_per_w": [["room", "room_mass", 0.004], ["room_mass", "outdoor", 0.025]],
    "zones": {
        "room": {
            "supply_air_temp_c": 13.0,
            "flow_max_kg_s": 1.0,
            "fan_rated_power_w": 600,
            "fan_rated_flow_kg_s": 1.0,
        }
    },
}
TRAIN = "2026-07-01T00:00-07:00/2026-07-02T00:00-07:00"
VALIDATE = "2026-07-02T00:00-07:00/2026-07-03T00:00-07:00"


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


@pytest.fixture(scope="module")
def good_frame() -> pd.DataFrame:
    df = excitation_data(TRUTH, days=2.0, seed=2, noise_std_k=0.02)
    return df[[c for c in df.columns if not c.startswith("true_")]]


@pytest.fixture
def good_csv(good_frame, tmp_path) -> Path:
    path = tmp_path / "data.csv"
    good_frame.to_csv(path, index=False)
    return path


def _scenario_with(building: dict) -> dict:
    raw = yaml.safe_load((ROOT / "scenarios" / "smoke.yaml").read_text())
    raw["building"] = building
    return raw


def test_identify_writes_a_building_section_that_run_accepts(good_csv, tmp_path):
    out, report = tmp_path / "identified.yaml", tmp_path / "report"
    r = invoke(
        "identify", good_csv, "--building", "2r2c", "--train", TRAIN, "--validate", VALIDATE,
        "-o", out, "--report", report, "--starts", 1,
    )  # fmt: skip
    assert r.exit_code == 0, r.output
    text = out.read_text()
    assert "# train free run: RMSE" in text and "# validate free run: RMSE" in text
    doc = yaml.safe_load(text)
    assert list(doc) == ["building"]
    # the section as it is, in the smoke scenario, passes the scenario's validation
    scenario = validate_data(_scenario_with(doc["building"]))
    assert list(scenario.building.zones) == ["room"]
    # and `hvacsim validate` of a scenario file holding it
    sc_file = tmp_path / "scenario.yaml"
    sc_file.write_text(yaml.safe_dump(_scenario_with(doc["building"]), sort_keys=False))
    assert invoke("validate", sc_file).exit_code == 0
    # the fit found the truth's network: the room's capacitance within 5 %
    c_room = doc["building"]["nodes"]["room"]["capacitance_j_per_k"]
    assert c_room == pytest.approx(3.0e6, rel=0.05)
    names = {p.name for p in report.iterdir()}
    assert names == {"fit.json", "parameters.csv", "fit_room.png", "residuals.png"}
    table = pd.read_csv(report / "parameters.csv")
    assert set(table["parameter"]) >= {"C[room]", "R[room–room_mass]"}
    fit = json.loads((report / "fit.json").read_text())
    assert fit["metrics"]["validate"]["free_run"]["rmse_k"] < 0.1


def test_a_template_file_with_bounds_and_fixed_values(good_csv, tmp_path):
    b = copy.deepcopy(TRUTH)
    b["nodes"]["room"]["capacitance_j_per_k"] = {"value": 2.0e6, "min": 5e5, "max": 1e7}
    b["nodes"]["room_mass"]["capacitance_j_per_k"] = {"value": 2.0e7, "fixed": True}
    template = tmp_path / "template.yaml"
    template.write_text(yaml.safe_dump({"building": b}))
    out = tmp_path / "identified.yaml"
    r = invoke("identify", good_csv, "--building", template, "-o", out, "--starts", 1)
    assert r.exit_code == 0, r.output
    nodes = yaml.safe_load(out.read_text())["building"]["nodes"]
    assert nodes["room_mass"]["capacitance_j_per_k"] == 2.0e7  # fixed
    assert nodes["room"]["capacitance_j_per_k"] == pytest.approx(3.0e6, rel=0.05)


def test_a_trace_is_valid_input_as_it_is(smoke_run, tmp_path):
    trace = smoke_run[1].out_dir / "trace.csv"
    out = tmp_path / "identified.yaml"
    r = invoke("identify", trace, "--building", "1r1c", "-o", out, "--starts", 1)
    assert r.exit_code == 0, r.output
    assert "room" in yaml.safe_load(out.read_text())["building"]["zones"]


def test_an_existing_output_is_kept_without_force(good_csv, tmp_path):
    out = tmp_path / "identified.yaml"
    out.write_text("keep me\n")
    r = invoke("identify", good_csv, "--building", "1r1c", "-o", out, "--starts", 1)
    assert r.exit_code == 2 and "--force" in r.output
    assert out.read_text() == "keep me\n"
    r = invoke("identify", good_csv, "--building", "1r1c", "-o", out, "--starts", 1, "--force")
    assert r.exit_code == 0, r.output
    assert "building" in yaml.safe_load(out.read_text())


def _drop_row(df):
    return df.drop(index=30)


def _blank(df):
    df = df.copy()
    df.loc[40, "outdoor_temp_c"] = float("nan")
    return df


def _constant_inputs(df):
    df = df.copy()
    for c in ("outdoor_temp_c", "solar_w_m2", "internal_gain_w"):
        df[c] = df[c].iloc[0]
    df["flow_room_kg_s"] = 0.5
    df["supply_temp_room_c"] = 13.0
    return df


def _no_room(df):
    return df.drop(columns=["temp_room_c"])


def _no_solar(df):
    return df.drop(columns=["solar_w_m2"])


def _naive_times(df):
    df = df.copy()
    df["time"] = df["time"].str.slice(0, 16)
    return df


def _kelvin(df):
    df = df.copy()
    df["temp_room_c"] = df["temp_room_c"] + 273.15
    return df


def _text_cell(df):
    df = df.copy().astype({"flow_room_kg_s": object})
    df.loc[5, "flow_room_kg_s"] = "n/a"
    return df


# (case, edit of the good data, fragment of the message, column named or None)
BAD_DATA = [
    ("gap", _drop_row, "uneven spacing", "time"),
    ("nan", _blank, "missing or non-numeric value", "outdoor_temp_c"),
    ("constant-inputs", _constant_inputs, "nothing excites", None),
    ("zone-without-measurement", _no_room, "zone 'room' has no measurement", None),
    ("missing-column", _no_solar, "missing column(s) ['solar_w_m2']", None),
    ("no-utc-offset", _naive_times, "has no UTC offset", "time"),
    ("kelvin", _kelvin, "temp_room_c", "temp_room_c"),
    ("text-in-a-number-column", _text_cell, "'n/a'", "flow_room_kg_s"),
]


@pytest.mark.parametrize(
    ("case", "edit", "fragment", "column"), BAD_DATA, ids=[c[0] for c in BAD_DATA]
)
def test_bad_data_exits_2_naming_the_file(good_frame, tmp_path, case, edit, fragment, column):
    path = tmp_path / f"{case}.csv"
    edit(good_frame).to_csv(path, index=False)
    out = tmp_path / "identified.yaml"
    r = invoke("identify", path, "--building", "2r2c", "-o", out, "--starts", 1)
    assert r.exit_code == 2, r.output
    assert r.output.startswith("error: ") and "Traceback" not in r.output
    assert str(path) in r.output and fragment in r.output, r.output
    if column:
        assert f"key '{column}'" in r.output
    assert not out.exists()


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["--building", "4r4c"], "neither a file nor a ready template"),
        (["--building", "2r2c", "--train", "2027-01-01/2027-01-02"], "holds 0 sample(s)"),
        (["--building", "2r2c", "--validate", "2026-07-01"], "expected START/END"),
        (["--building", "2r2c", "--loss", "l3"], "--loss 'l3': expected linear"),
        (["--building", "2r2c", "--couple", "room"], "--couple 'room': expected ZONE:ZONE"),
        (["--building", "2r2c", "--couple", "room:attic"], "expected two different zones"),
    ],
)
def test_bad_options_exit_2(good_csv, tmp_path, args, fragment):
    out = tmp_path / "identified.yaml"
    r = invoke("identify", good_csv, *args, "-o", out, "--starts", 1)
    assert r.exit_code == 2, r.output
    assert fragment in r.output and "Traceback" not in r.output
    assert not out.exists()


def test_a_template_hvacsim_run_would_refuse_names_its_key(good_csv, tmp_path):
    b = copy.deepcopy(TRUTH)
    b["zones"]["room"]["flow_min_kg_s"] = 2.0  # above flow_max_kg_s
    template = tmp_path / "template.yaml"
    template.write_text(yaml.safe_dump({"building": b}))
    r = invoke("identify", good_csv, "--building", template, "-o", tmp_path / "x.yaml")
    assert r.exit_code == 2, r.output
    assert "template.yaml" in r.output and "key 'building.zones.room" in r.output


def test_couple_joins_two_zones_rooms(tmp_path):
    two = copy.deepcopy(TRUTH)
    two["nodes"] = {
        z: {"capacitance_j_per_k": 3.0e6, "solar_aperture_m2": 2.0, "internal_gain_fraction": 0.5}
        for z in ("a", "b")
    }
    two["resistances_k_per_w"] = [["a", "outdoor", 0.01], ["b", "outdoor", 0.01], ["a", "b", 0.02]]
    two["zones"] = {z: TRUTH["zones"]["room"] for z in ("a", "b")}
    path = tmp_path / "two.csv"
    excitation_data(two, days=2.0, seed=4, noise_std_k=0.02).to_csv(path, index=False)
    out = tmp_path / "identified.yaml"
    r = invoke("identify", path, "--building", "1r1c", "--couple", "a:b", "-o", out, "--starts", 1)
    assert r.exit_code == 0, r.output
    text = out.read_text()
    # the comments hold what it takes to fit it again
    assert "# template: 1r1c\n# options: --starts 1 --seed 0 --loss linear --couple a:b\n" in text
    rows = yaml.safe_load(text)["building"]["resistances_k_per_w"]
    (coupling,) = [row for row in rows if row[:2] == ["a", "b"]]
    assert coupling[2] == pytest.approx(0.02, rel=0.05)
