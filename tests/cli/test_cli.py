"""The command line through Typer's CliRunner: exit codes, messages, files."""

from __future__ import annotations

import json
import shutil

import pytest
from typer.testing import CliRunner

from hvacsim.cli import app

runner = CliRunner()


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_validate_ok(scenarios_dir):
    r = invoke("validate", scenarios_dir / "paper-occupancy-2.yaml")
    assert r.exit_code == 0, r.output
    assert "96 steps" in r.output


def _is_sweep(path) -> bool:
    import yaml

    return "base" in (yaml.safe_load(path.read_text()) or {})


def test_every_shipped_scenario_validates(scenarios_dir):
    files = [f for f in sorted(scenarios_dir.glob("*.yaml")) if not _is_sweep(f)]
    assert len(files) >= 9
    for f in files:
        r = invoke("validate", f)
        assert r.exit_code == 0, (f, r.output)
        assert "warning" not in r.output, (f, r.output)


@pytest.mark.parametrize(
    ("override", "fragment", "key"),
    [
        ("battery.capcity_kwh=3", "did you mean 'capacity_kwh'", "battery.capcity_kwh"),
        ("battery.soc_min=0.99", "soc_min (0.99) must not exceed soc_max", "battery"),
        ("building.nodes.room.capacitance_j_per_k=-1", "greater than 0", "capacitance_j_per_k"),
        ("controller.horizon=5min", "shorter than one step", None),
        ("time.timezone=Mars/Olympus", "IANA time zone", "time.timezone"),
        ("tariff.tou=[['00:00','12:00',0.1]]", "must cover the whole day", "tariff.tou"),
    ],
)
def test_bad_input_exits_2_with_a_clear_message(scenarios_dir, override, fragment, key):
    r = invoke("validate", scenarios_dir / "paper-occupancy-2.yaml", "--set", override)
    assert r.exit_code == 2
    assert fragment in r.output
    assert "paper-occupancy-2.yaml" in r.output
    if key:
        assert key in r.output
    assert "Traceback" not in r.output


def test_yaml_syntax_error_names_the_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ntime: {start: [\n  oops: 1\n")
    r = invoke("run", bad)
    assert r.exit_code == 2
    assert "bad.yaml:" in r.output and "YAML syntax error" in r.output
    assert "Traceback" not in r.output


def test_missing_file(tmp_path):
    r = invoke("run", tmp_path / "nope.yaml")
    assert r.exit_code == 2
    assert "file not found" in r.output


def test_run_writes_outputs_and_refuses_to_overwrite(scenarios_dir, tmp_path):
    out = tmp_path / "run"
    args = ("run", scenarios_dir / "smoke.yaml", "--out", out, "--no-plots", "-q")
    args += ("--set", "time.duration=30min", "--set", "controller.horizon=1h")
    r = invoke(*args)
    assert r.exit_code == 0, r.output
    assert "cost" in r.output
    for name in ("trace.csv", "plan.csv", "kpis.json", "scenario.resolved.yaml", "run.log"):
        assert (out / name).exists()
    kpis = json.loads((out / "kpis.json").read_text())
    assert kpis["steps"] == 2
    before = (out / "trace.csv").read_bytes()
    (out / "notes.txt").write_text("mine")
    r = invoke(*args)
    assert r.exit_code == 2
    assert "--force" in r.output
    assert (out / "trace.csv").read_bytes() == before
    r = invoke(*args, "--force")
    assert r.exit_code == 0, r.output
    assert (out / "notes.txt").read_text() == "mine"  # not ours: left alone


def test_plot_redraws_figures(smoke_run, tmp_path):
    _, result = smoke_run
    copy = tmp_path / "copy"
    shutil.copytree(result.out_dir, copy)
    for f in copy.glob("fig_*.png"):
        f.unlink()
    r = invoke("plot", copy)
    assert r.exit_code == 0, r.output
    assert len(list(copy.glob("fig_*.png"))) == 3


def test_export_problem(scenarios_dir, smoke_run, tmp_path):
    sc, result = smoke_run
    out = tmp_path / "problem.json"
    r = invoke("export", scenarios_dir / "smoke.yaml", "-o", out)
    assert r.exit_code == 0, r.output
    p = json.loads(out.read_text())
    w = p["horizon_steps"]
    assert w == 12 and p["dt_s"] == 900.0
    assert len(p["A"]) == len(p["node_names"]) == 7
    assert len(p["d_forecast"]) == w and len(p["temp_max_c"]) == w
    kpis = json.loads((result.out_dir / "kpis.json").read_text())
    assert p["objective_value"] == pytest.approx(kpis["first_solve_objective"], abs=1e-9)
    r = invoke("export", scenarios_dir / "smoke.yaml", "-o", out)
    assert r.exit_code == 2 and "--force" in r.output


def test_export_later_step(scenarios_dir, smoke_run, tmp_path):
    _, result = smoke_run
    out = tmp_path / "p3.json"
    r = invoke("export", scenarios_dir / "smoke.yaml", "-o", out, "--step", 3)
    assert r.exit_code == 0, r.output
    p = json.loads(out.read_text())
    import pandas as pd

    trace = pd.read_csv(result.out_dir / "trace.csv")
    assert p["x0"][-1] == pytest.approx(trace.temp_room_c[3], abs=1e-12)
    assert p["objective_value"] == pytest.approx(trace.objective[3], rel=1e-6, abs=1e-9)
    r = invoke("export", scenarios_dir / "smoke.yaml", "-o", tmp_path / "x.json", "--step", 99)
    assert r.exit_code == 2 and "--step" in r.output


def test_export_gives_the_stages_of_the_step_s_window(scenarios_dir, tmp_path):
    # smoke.yaml starts at 15:00 with a 3-hour window of 15-minute steps; step 1 (15:15)
    # with 1 h fine and hourly stages: fine to 17:00 (7 steps), then 17:00-18:00 (4) and
    # the window's last step, 18:00-18:15 (1)
    out = tmp_path / "p.json"
    stages = ("--set", "controller.stages={fine: 1h, coarse: 1h}")
    r = invoke("export", scenarios_dir / "smoke.yaml", "-o", out, "--step", 1, *stages)
    assert r.exit_code == 0, r.output
    assert json.loads(out.read_text())["stage_lengths"] == [1] * 7 + [4, 1]
    r = invoke("export", scenarios_dir / "smoke.yaml", "-o", tmp_path / "single.json")
    assert r.exit_code == 0, r.output
    assert json.loads((tmp_path / "single.json").read_text())["stage_lengths"] is None


def test_export_carries_the_demand_charge(scenarios_dir, tmp_path):
    """At step 6 of the smoke run with a demand charge, the exported peak so far is the
    highest grid power the run metered in steps 0-5, and every step of the window that
    lies in the run is billed (billing period: the run)."""
    import pandas as pd

    from hvacsim.runner import run_scenario
    from hvacsim.scenario import load_scenario

    charge = ["--set", "tariff.demand_charge_per_kw=0.5"]
    sc = load_scenario(scenarios_dir / "smoke.yaml", ["tariff.demand_charge_per_kw=0.5"])
    trace = pd.read_csv(run_scenario(sc, tmp_path / "run", plots=False).out_dir / "trace.csv")
    out = tmp_path / "p6.json"
    r = invoke("export", scenarios_dir / "smoke.yaml", "-o", out, "--step", 6, *charge)
    assert r.exit_code == 0, r.output
    p = json.loads(out.read_text())
    assert p["demand_charge_per_kw"] == 0.5 and p["billing_period"] == "run"
    assert p["peak_so_far_kw"] == pytest.approx(trace.grid_power_kw[:6].max(), abs=1e-9)
    w = p["horizon_steps"]
    assert p["demand_billed"] == [1.0] * 6 + [0.0] * (w - 6)  # 12-step run, 12-step window


def test_doctor():
    import sys
    from importlib import metadata
    from pathlib import Path

    r = invoke("doctor")
    assert r.exit_code == 0, r.output
    info = json.loads(r.output)
    assert info["status"] == "optimal"
    # where `make install` built cyipopt against CasADi's Ipopt, that build is in use
    if list((Path(sys.prefix) / "lib" / "hvacsim-wheels").glob("*.whl")):
        assert info["fast_build_in_use"] is True
        assert info["ipopt_version"] == "3.14.19"
        assert metadata.version("cyipopt-wheels") == "1.7.0.dev0+ipopt3.14.19.typed"


@pytest.mark.parametrize("extra", [b"", b"\0"])
def test_doctor_compares_the_imported_ipopt_interface_with_the_kept_wheel(
    extra, tmp_path, monkeypatch
):
    import sys
    import zipfile
    from pathlib import Path

    import cyipopt

    from hvacsim.mpc import solver

    binary = Path(sys.modules[cyipopt.Problem.__module__].__file__)
    member = binary.relative_to(Path(cyipopt.__file__).parents[1]).as_posix()
    with zipfile.ZipFile(tmp_path / "cyipopt_wheels-0-py3-none-any.whl", "w") as whl:
        whl.writestr(member, binary.read_bytes() + extra)
    monkeypatch.setattr(solver, "FAST_WHEEL_DIR", tmp_path)
    r = invoke("doctor")
    if extra:  # another binary than the imported one: exit 1, saying so
        assert r.exit_code == 1, r.output
        assert "is not the build in" in r.output
    else:
        assert r.exit_code == 0, r.output
        assert json.loads(r.output)["fast_build_in_use"] is True


def test_version_and_verbose(scenarios_dir, tmp_path):
    from hvacsim import __version__

    r = invoke("--version")
    assert r.exit_code == 0 and r.output.strip() == f"hvacsim {__version__}"
    short = ["--set", "time.duration=30min", "--set", "controller.horizon=1h", "--no-plots"]
    r = invoke("run", scenarios_dir / "smoke.yaml", "--out", tmp_path / "v", "-v", *short)
    assert r.exit_code == 0, r.output
    debug = [ln for ln in r.output.splitlines() if ln.startswith("DEBUG: step ")]
    assert len(debug) == 2 and "optimal" in debug[0] and "rooms [" in debug[0]
    r = invoke("run", scenarios_dir / "smoke.yaml", "--out", tmp_path / "d", *short)
    assert r.exit_code == 0 and "DEBUG" not in r.output
