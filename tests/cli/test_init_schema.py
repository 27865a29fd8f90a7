"""`hvacsim init`, `hvacsim schema`, `hvacsim report` and the progress bar of `run`."""

from __future__ import annotations

import json
import os
import pty
import subprocess
import sys
import threading
from pathlib import Path

import jsonschema
import pytest
import yaml
from typer.testing import CliRunner

from hvacsim.cli import TEMPLATES, app
from hvacsim.scenario import load_scenario, read_yaml

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
runner = CliRunner()


# --------------------------------------------------------------------------- init
@pytest.mark.parametrize("template", TEMPLATES)
def test_init_writes_a_commented_scenario_that_validates(template, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = runner.invoke(app, ["init", "my-site", "--template", template])
    assert r.exit_code == 0, r.output
    path = tmp_path / "my-site.yaml"
    text = path.read_text(encoding="utf-8")
    assert "__NAME__" not in text
    assert sum(line.lstrip().startswith("#") for line in text.splitlines()) >= 5
    assert text.count("# ") >= 20  # comments on the keys too
    sc = load_scenario(path)
    assert sc.name == "my-site"
    v = runner.invoke(app, ["validate", str(path)])
    assert v.exit_code == 0 and "ok" in v.output, v.output


def test_init_refuses_to_overwrite(tmp_path):
    path = tmp_path / "x.yaml"
    path.write_text("keep me\n")
    r = runner.invoke(app, ["init", str(path)])
    assert r.exit_code == 2 and r.output.startswith("error: ")
    assert "exists" in r.output and "x.yaml" in r.output
    assert path.read_text() == "keep me\n"
    # NAME without suffix names NAME.yaml
    r = runner.invoke(app, ["init", str(tmp_path / "x")])
    assert r.exit_code == 2 and path.read_text() == "keep me\n"


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["init", "a", "--template", "castle"], "unknown template 'castle'"),
        (["init", "bad name!"], "expected a name of letters"),
        (["init", "no/such/folder/a"], "does not exist"),
    ],
)
def test_init_bad_arguments(args, fragment, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = runner.invoke(app, args)
    assert r.exit_code == 2 and fragment in r.output and "Traceback" not in r.output
    assert not list(tmp_path.iterdir())


def test_office_template_runs(tmp_path, monkeypatch):
    """The office template (pvwatts PV, demand charge) on a short run."""
    monkeypatch.chdir(tmp_path)
    assert runner.invoke(app, ["init", "office", "-t", "office"]).exit_code == 0
    r = runner.invoke(
        app,
        [
            "run",
            "office.yaml",
            "--out",
            "run",
            "-q",
            "--no-plots",
            "--set",
            "time.duration=2h",
            "--set",
            "controller.horizon=2h",
            "--set",
            "time.start='2026-07-15 11:00'",
        ],
    )
    assert r.exit_code == 0, r.output
    k = json.loads((tmp_path / "run" / "kpis.json").read_text())
    assert k["demand_cost"] == pytest.approx(0.5 * k["peak_grid_power_kw"])
    assert k["pv_energy_used_kwh"] > 5.0  # 8 kW around noon for 2 h


# --------------------------------------------------------------------------- schema
@pytest.fixture(scope="module")
def schema():
    r = runner.invoke(app, ["schema"])
    assert r.exit_code == 0
    return json.loads(r.output)


def test_schema_is_valid_json_schema_with_units(schema):
    jsonschema.Draft202012Validator.check_schema(schema)
    defs = schema["$defs"]
    tariff = defs["TariffConfig"]["properties"]
    assert "[currency/kW]" in tariff["demand_charge_per_kw"]["description"]
    assert "[currency/kWh]" in tariff["csv"]["description"]
    # pv: one schema per PV model (hvacsim.components.pv), chosen by `model`
    pv_models = {d["properties"]["model"]["const"]: d for d in (defs["PaperPV"], defs["PVWattsPV"])}
    assert set(pv_models) == {"paper", "pvwatts"}
    assert "[degrees]" in pv_models["pvwatts"]["properties"]["tilt_deg"]["description"]
    assert "tilt_deg" not in pv_models["paper"]["properties"]
    loc = defs["LocationConfig"]["properties"]
    assert loc["latitude"]["minimum"] == -90 and loc["latitude"]["maximum"] == 90
    assert "epw" in defs["WeatherConfig"]["properties"]
    assert "csv" in defs["OccupancyConfig"]["properties"]
    # every numeric key carries a unit: in its name (…_kw, …_c, …) or in brackets
    suffixes = (
        "_kw",
        "_kwh",
        "_c",
        "_k",
        "_w",
        "_m2",
        "_s",
        "_kg_s",
        "_j_per_k",
        "_deg",
        "_m",
        "_m_s",
        "_percent",
        "_per_k",
        "_per_kw",
        "_per_kh",
        "_j_per_kg_k",
    )
    for name, d in defs.items():
        for key, prop in d.get("properties", {}).items():
            types = {prop.get("type")} | {a.get("type") for a in prop.get("anyOf", [])}
            if types & {"number"}:
                desc = prop.get("description", "")
                assert key.endswith(suffixes) or "[" in desc, f"{name}.{key}: {desc!r}"


def test_scenario_files_validate_against_the_schema(schema):
    v = jsonschema.Draft202012Validator(schema)
    files = [
        *sorted((ROOT / "scenarios").glob("*.yaml")),
        *sorted((ROOT / "hvacsim" / "templates").glob("*.yaml")),
    ]
    checked = 0
    for f in files:
        data, _ = read_yaml(f)
        if "cases" in data:  # a sweep file, not a scenario
            continue
        errors = [e.message for e in v.iter_errors(data)]
        assert not errors, (f.name, errors)
        checked += 1
    assert checked >= 10
    bad, _ = read_yaml(SMOKE)
    bad["tariff"]["demand_charge_per_kw"] = -1
    bad["batery"] = {}
    assert len(list(v.iter_errors(bad))) == 2


def test_schema_to_file(tmp_path):
    out = tmp_path / "s.json"
    r = runner.invoke(app, ["schema", "-o", str(out)])
    assert r.exit_code == 0 and json.loads(out.read_text())["title"] == "hvacsim scenario"


# --------------------------------------------------------------------------- progress
def run_on_a_terminal(args: list[str], cwd: Path) -> tuple[int, str, str]:
    """Run hvacsim with stderr on a pseudo-terminal; (status, stdout, terminal text)."""
    master, slave = pty.openpty()
    chunks: list[bytes] = []

    def read() -> None:
        while True:
            try:
                data = os.read(master, 65536)
            except OSError:
                return
            if not data:
                return
            chunks.append(data)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    env = {**os.environ, "COLUMNS": "200", "TERM": "xterm"}
    proc = subprocess.run(
        [sys.executable, "-m", "hvacsim.cli", *args],
        cwd=cwd,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=slave,
        env=env,
        timeout=300,
        check=False,
    )
    os.close(slave)
    reader.join(timeout=10)
    os.close(master)
    return proc.returncode, proc.stdout.decode(), b"".join(chunks).decode(errors="replace")


# one hour of the smoke building from 18:00 without battery: 4 steps that cost something
SHORT = [
    "--no-plots",
    "--set",
    "time.duration=1h",
    "--set",
    "controller.horizon=1h",
    "--set",
    "time.start='2026-07-15 18:00'",
    "--set",
    "battery=null",
]


def test_run_shows_a_progress_bar_on_a_terminal(tmp_path):
    code, out, term = run_on_a_terminal(
        ["run", str(SMOKE), "--out", str(tmp_path / "r"), *SHORT], tmp_path
    )
    assert code == 0, term
    assert "0/4" in term and "4/4" in term  # steps done of the run's steps
    assert "2026-07-15 18:45" in term  # simulated local time of the last step
    assert "solve " in term and " s" in term
    cost = json.loads((tmp_path / "r" / "kpis.json").read_text())["total_cost"]
    assert cost > 0.01
    assert f"cost {cost:.4f} USD" in term  # the cost so far, at the end the run's
    assert "\r" not in out and "cost" in out  # the summary on stdout, no bar there


def test_quiet_shows_no_bar(tmp_path):
    code, out, term = run_on_a_terminal(
        ["run", str(SMOKE), "--out", str(tmp_path / "r"), *SHORT, "-q"], tmp_path
    )
    assert code == 0
    assert "4/4" not in term and "cost" not in term
    assert "solver failures 0" in out


def test_no_bar_when_stderr_is_not_a_terminal(tmp_path):
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "hvacsim.cli",
            "run",
            str(SMOKE),
            "--out",
            str(tmp_path / "r"),
            *SHORT,
        ],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert r.returncode == 0 and "4/4" not in r.stderr and "\r" not in r.stderr


# --------------------------------------------------------------------------- report
def test_report_command_rewrites_the_page(smoke_run, tmp_path):
    out = smoke_run[1].out_dir
    page = out / "report.html"
    before = page.read_text(encoding="utf-8")
    page.unlink()
    r = runner.invoke(app, ["report", str(out)])
    assert r.exit_code == 0 and page.read_text(encoding="utf-8") == before
    r = runner.invoke(app, ["report", str(tmp_path)])
    assert r.exit_code == 2 and "not a finished run folder" in r.output
    assert yaml.safe_load((out / "scenario.resolved.yaml").read_text())["name"] == "smoke"


def test_resume_on_a_terminal_counts_the_steps_and_cost_before_the_interruption(tmp_path):
    from hvacsim.runner import run_scenario

    sc = load_scenario(SMOKE, [a for a in SHORT[1:] if a != "--set"])
    out = tmp_path / "r"

    def interrupt(row: dict) -> None:
        if row["step"] == 1:  # after two complete steps (trace rows and checkpoint)
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_scenario(sc, out, plots=False, on_step=interrupt)
    code, stdout, term = run_on_a_terminal(["run", "--resume", str(out), "--no-plots"], tmp_path)
    assert code == 0, term
    cost = json.loads((out / "kpis.json").read_text())["total_cost"]
    assert "4/4" in term and f"cost {cost:.4f} USD" in term
