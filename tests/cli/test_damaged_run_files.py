"""`hvacsim plot`, `report` and `export` on damaged or wrong files: exit status 2 naming
the file (and the row or column) and what was expected, never a traceback; nothing is
written where the user did not ask."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hvacsim.cli import app
from hvacsim.io import results

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A finished smoke run of the linear MPC (it writes plan.csv), without figures."""
    out = tmp_path_factory.mktemp("finished") / "run"
    r = invoke("run", SMOKE, "--out", out, "--set", "controller.kind=linear-mpc", "--no-plots")
    assert r.exit_code == 0, r.output
    assert (out / results.PLAN).exists()
    return out


@pytest.fixture
def run_dir(finished, tmp_path):
    out = tmp_path / "run"
    shutil.copytree(finished, out)
    return out


def _lines(path: Path) -> list[str]:
    return path.read_text().split("\n")


def _replace_cell(path: Path, row: int, column: str, value: str) -> None:
    lines = _lines(path)
    header = lines[0].split(",")
    fields = lines[row].split(",")
    fields[header.index(column)] = value
    lines[row] = ",".join(fields)
    path.write_text("\n".join(lines))


def _refused(r, path: Path, fragment: str) -> None:
    assert r.exit_code == 2, r.output
    assert "Traceback" not in r.output
    assert r.output.startswith(f"error: {path}"), r.output
    assert fragment in r.output, r.output


TRACE_DAMAGE = {
    "empty": (lambda p: p.write_bytes(b""), "the file is empty", None),
    "binary": (lambda p: p.write_bytes(bytes(range(128, 256)) * 20), "not UTF-8 text", None),
    "other columns": (lambda p: p.write_text("a,b\n1,2\n"), "missing column(s) time, step", None),
    "header only": (lambda p: p.write_text(_lines(p)[0] + "\n"), "a header but no rows", 2),
    "text in a number column": (
        lambda p: _replace_cell(p, 3, "grid_power_kw", "lots"),
        "row 3, column 'grid_power_kw': expected a number, found 'lots'",
        4,
    ),
    "a time that is none": (
        lambda p: _replace_cell(p, 2, "time", "yesterday"),
        "row 2, column 'time': expected an ISO 8601 time with UTC offset, found 'yesterday'",
        3,
    ),
    "a zone without its temperature": (
        lambda p: p.write_text(
            "\n".join(
                ",".join(f for f in line.split(",") if f != "temp_room_c") if i == 0 else line
                for i, line in enumerate(_lines(p))
            )
        ),
        "missing column(s) temp_room_c",
        None,
    ),
}


@pytest.mark.parametrize("damage", list(TRACE_DAMAGE), ids=list(TRACE_DAMAGE))
def test_plot_on_a_damaged_trace(run_dir, damage):
    spoil, fragment, line = TRACE_DAMAGE[damage]
    trace = run_dir / results.TRACE
    spoil(trace)
    r = invoke("plot", run_dir)
    where = f"{trace}:{line}" if line else str(trace)
    _refused(r, Path(where), fragment)
    assert not any((run_dir / f).exists() for f in results.FIGURES)


def test_plot_on_a_damaged_plan(run_dir):
    plan = run_dir / results.PLAN
    plan.write_bytes(b"\xff\xfe garbage")
    _refused(invoke("plot", run_dir), plan, "not UTF-8 text")


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        (b"\x00\x01binary", "found binary data"),
        (b"- a\n- b\n", "expected the mapping of scenario keys that a run writes, found list"),
        (b"time: {timezone: Mars/Olympus}\n", "expected an IANA time zone"),
    ],
)
def test_plot_on_a_damaged_resolved_scenario(run_dir, text, fragment):
    resolved = run_dir / results.RESOLVED
    resolved.write_bytes(text)
    _refused(invoke("plot", run_dir), resolved, fragment)


def test_plot_on_an_intact_run_draws_every_figure(run_dir):
    r = invoke("plot", run_dir)
    assert r.exit_code == 0, r.output
    for f in results.FIGURES:
        assert (run_dir / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("name", "text", "fragment"),
    [
        (results.KPIS, b"", "unreadable (Expecting value"),
        (results.KPIS, b"\xff\xfe", "unreadable ('utf-8' codec"),
        (results.KPIS, b"[1, 2]\n", "expected the JSON object a finished run writes, found list"),
        (results.RESOLVED, b"\xff\xfe", "found binary data"),
        (results.RESOLVED, b"time: 5\n", "not the scenario a run writes"),
    ],
)
def test_report_on_damaged_files(run_dir, name, text, fragment):
    (run_dir / name).write_bytes(text)
    (run_dir / "report.html").unlink(missing_ok=True)
    _refused(invoke("report", run_dir), run_dir / name, fragment)
    assert not (run_dir / "report.html").exists()


def test_report_needs_no_trace(run_dir):
    """The page is written from kpis.json, scenario.resolved.yaml and the figures: a
    garbage trace.csv does not stop it (plot names it)."""
    (run_dir / results.TRACE).write_bytes(bytes(range(256)))
    r = invoke("report", run_dir)
    assert r.exit_code == 0, r.output
    assert "Key performance indicators" in (run_dir / "report.html").read_text()


@pytest.mark.parametrize("force", [False, True])
def test_export_onto_a_folder_is_refused(tmp_path, force):
    folder = tmp_path / "a-folder"
    folder.mkdir()
    (folder / "keep.txt").write_text("mine")
    r = invoke("export", SMOKE, "-o", folder, *(["--force"] if force else []))
    _refused(r, folder, "is a folder; expected the path of a file to write (-o FILE)")
    assert sorted(p.name for p in folder.iterdir()) == ["keep.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-folder"]


def test_export_into_a_missing_folder_is_refused(tmp_path):
    out = tmp_path / "nowhere" / "problem.json"
    _refused(invoke("export", SMOKE, "-o", out), out, "its folder")
    assert not (tmp_path / "nowhere").exists()


def test_export_onto_a_fifo_is_refused_even_with_force(tmp_path):
    """A FIFO stands for any file that is no regular file (a device such as /dev/null,
    which the atomic rename would replace by a regular file)."""
    import os

    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    _refused(invoke("export", SMOKE, "-o", fifo, "--force"), fifo, "exists and is no regular file")
    assert fifo.is_fifo()


def test_export_force_replaces_a_file(tmp_path):
    import json

    out = tmp_path / "problem.json"
    out.write_text("old")
    r = invoke("export", SMOKE, "-o", out, "--force")
    assert r.exit_code == 0, r.output
    assert json.loads(out.read_text())["objective_value"] is not None


def test_schema_onto_a_folder_is_refused(tmp_path):
    _refused(invoke("schema", "-o", tmp_path), tmp_path, "is a folder")
