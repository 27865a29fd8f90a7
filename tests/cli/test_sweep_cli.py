"""`hvacsim sweep` through Typer's CliRunner: exit codes, messages, files."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hvacsim.cli import app

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
SHORT = "set: {time.duration: 30min, controller.horizon: 1h}\n"
TWO = SHORT + (
    "cases:\n"
    "  - {id: small, tags: {size: S, solar: none}, set: {battery.capacity_kwh: 3.0, pv: null}}\n"
    "  - {id: big, tags: {size: L, solar: none}, set: {battery.capacity_kwh: 9.0, pv: null}}\n"
)


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def sweep_file(tmp_path: Path, body: str) -> Path:
    p = tmp_path / "sweep.yaml"
    p.write_text(f"base: {SMOKE}\n{body}", encoding="utf-8")
    return p


@pytest.mark.parametrize(
    ("body", "extra", "fragments"),
    [
        ("grdi: {pv.rated_kw: [1.0]}\n", (), ("sweep.yaml:2", "did you mean 'grid'")),
        (
            "grid:\n  battery.capacity_kwh: [3.0, -1.0]\n",
            (),
            ("sweep.yaml:3", "case 'capacity_kwh=-1.0'", "key 'battery.capacity_kwh'"),
        ),
        (
            "zip: {pv.rated_kw: [1.0, 2.0], battery.capacity_kwh: [3.0]}\n",
            (),
            ("key 'zip'", "same length"),
        ),
        (
            "grid: {pv.rated_kw: [1.0]}\n",
            ("--pivot", "size", "pv.rated_kw", "total_cost"),
            ("--pivot", "'size' is not a parameter or tag", "pv.rated_kw"),
        ),
        (
            "grid: {pv.rated_kw: [1.0, 2.0]}\n",
            ("--pivot", "label", "case_id", "total_cost", "--workers", "-1"),
            ("--workers must be 0 or more",),
        ),
        (
            "cases: [{id: a, tags: {t: 1, u: x}}, {id: b, tags: {t: 1, u: x}}]\n",
            ("--pivot", "t", "u", "total_cost"),
            (
                "--pivot",
                "cases 'a' and 'b' both have",
            ),
        ),
    ],
)
def test_bad_sweeps_exit_2_before_anything_runs(tmp_path, body, extra, fragments):
    spec = sweep_file(tmp_path, body)
    out = tmp_path / "out"
    r = invoke("sweep", spec, "--out", out, *extra)
    assert r.exit_code == 2, r.output
    for f in fragments:
        assert f in r.output, (f, r.output)
    assert "Traceback" not in r.output
    assert not out.exists()


def test_missing_sweep_file_and_base(tmp_path):
    r = invoke("sweep", tmp_path / "nope.yaml")
    assert r.exit_code == 2 and "file not found" in r.output
    p = tmp_path / "s.yaml"
    p.write_text("base: missing.yaml\n")
    r = invoke("sweep", p)
    assert r.exit_code == 2 and "missing.yaml" in r.output and "key 'base'" in r.output


def test_a_sweep_of_the_epw_scenario_from_the_repository_root(tmp_path, monkeypatch):
    spec = tmp_path / "s.yaml"
    spec.write_text(
        f"base: {ROOT / 'scenarios' / 'epw-pvwatts-demand.yaml'}\ngrid: {{pv.rated_kw: [2.0]}}\n",
        encoding="utf-8",
    )
    monkeypatch.chdir(ROOT)
    r = invoke("sweep", spec, "--out", tmp_path / "out", "--dry-run")
    assert r.exit_code == 0, r.output
    assert "1 cases, 1 to run" in r.output


def test_dry_run_lists_cases_and_runs_nothing(tmp_path):
    out = tmp_path / "out"
    r = invoke("sweep", sweep_file(tmp_path, TWO), "--out", out, "--dry-run")
    assert r.exit_code == 0, r.output
    assert "small" in r.output and "big" in r.output and "2 cases, 2 to run" in r.output
    assert not out.exists()


def test_the_shipped_sweeps_validate(scenarios_dir, tmp_path):
    for f in [
        scenarios_dir / "paper-table.yaml",
        *sorted((scenarios_dir / "sweeps").glob("*.yaml")),
    ]:
        r = invoke("sweep", f, "--out", tmp_path / f.stem, "--dry-run")
        assert r.exit_code == 0, (f, r.output)
    r = invoke("sweep", scenarios_dir / "paper-table.yaml", "--out", tmp_path / "p", "--dry-run")
    assert "6 cases, 6 to run" in r.output


def test_sweep_runs_writes_summary_and_pivot_and_reruns_nothing(tmp_path):
    spec = sweep_file(tmp_path, TWO)
    out = tmp_path / "out"
    args = ("sweep", spec, "--out", out, "--workers", "2", "--no-plots")
    r = invoke(*args, "--pivot", "size", "solar", "total_cost")
    assert r.exit_code == 0, r.output
    assert "2 cases, 2 ok, 0 failed (2 run now, 0 complete before)" in r.output
    table = (out / "table.md").read_text()
    assert "| size | none |" in table and table in r.output + "\n"
    with open(out / "summary.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [(x["case_id"], x["size"], x["solar"], x["status"]) for x in rows] == [
        ("small", "S", "none", "ok"),
        ("big", "L", "none", "ok"),
    ]
    cost = {x["size"]: float(x["total_cost"]) for x in rows}
    assert f"| S | {cost['S']:.4g} |" in table and f"| L | {cost['L']:.4g} |" in table
    assert rows[0]["battery.capacity_kwh"] == "3.0" and rows[0]["pv"] == "null"
    r = invoke(*args)
    assert r.exit_code == 0 and "(0 run now, 2 complete before)" in r.output
    assert (out / "sweep.log").read_text().count("2 to run") == 1


def test_a_failed_case_gives_exit_1_and_is_named(tmp_path):
    if shutil.which("ipopt"):
        pytest.skip("an ipopt executable is on PATH: the injected failure would not fail")
    body = SHORT + "cases:\n  - {id: ok}\n  - {id: broken, set: {controller.solver.name: ipopt}}\n"
    r = invoke("sweep", sweep_file(tmp_path, body), "--out", tmp_path / "o", "-j", "0", "-q")
    assert r.exit_code == 1, r.output
    assert "1 failed" in r.output and "failed: broken: SolverUnavailableError" in r.output
    assert "Traceback" not in r.output


def test_help_names_the_options():
    r = invoke("sweep", "--help")
    assert r.exit_code == 0
    for opt in ("--out", "--workers", "--scheduler", "--chain", "--pivot", "--dry-run"):
        assert opt in r.output


def test_chain_flag_carries_the_state(tmp_path):
    import json

    out = tmp_path / "out"
    r = invoke("sweep", sweep_file(tmp_path, TWO), "--out", out, "--chain", "-j", "0", "-q")
    assert r.exit_code == 0, r.output
    done = json.loads((out / "cases" / "big" / "done.json").read_text())
    final = json.loads((out / "cases" / "small" / "kpis.json").read_text())["final_state"]
    assert done["carried"]["from_case"] == "small"
    assert done["carried"]["values"]["building.nodes.room.initial_temp_c"] == final["temp_room_c"]
    assert "carried" not in json.loads((out / "cases" / "small" / "done.json").read_text())
