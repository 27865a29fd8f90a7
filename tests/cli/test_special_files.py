"""A data file that is a directory, a FIFO or a device: exit status 2 naming the file and
its key, at once. A FIFO is never opened for a blocking read (with no writer, that would
hang the command for ever)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hvacsim.cli import app

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
HVACSIM = Path(sys.executable).with_name("hvacsim")

# (key, the smoke scenario's text it replaces, its replacement with {path})
KEYS = {
    "weather.csv": ("weather: {builtin: paper-summer-day}", "weather: {{csv: {path}}}"),
    "weather.epw": ("weather: {builtin: paper-summer-day}", "weather: {{epw: {path}}}"),
    "tariff.csv": ("  tou: [", "  csv: {path}\n  #tou: ["),
}


def scenario_naming(tmp_path: Path, key: str, path: Path) -> Path:
    old, new = KEYS[key]
    text = SMOKE.read_text()
    assert old in text
    out = tmp_path / "s.yaml"
    out.write_text(text.replace(old, new.format(path=path), 1))
    return out


def run_cli(args: list[str], unblock: Path) -> subprocess.CompletedProcess[str]:
    """Run hvacsim; if it has not ended within 20 s, unblock the FIFO and fail."""
    proc = subprocess.Popen(
        [str(HVACSIM), *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    try:
        out, _ = proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        os.close(os.open(unblock, os.O_WRONLY | os.O_NONBLOCK))
        proc.kill()
        proc.communicate()
        pytest.fail(f"hvacsim {' '.join(args)} blocked on the FIFO {unblock}")
    return subprocess.CompletedProcess(args, proc.returncode, out, "")


@pytest.mark.parametrize("key", list(KEYS))
@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_fifo_data_file_is_refused_at_once(tmp_path, key, command):
    fifo = tmp_path / ("pipe.epw" if key.endswith("epw") else "pipe.csv")
    os.mkfifo(fifo)
    sc = scenario_naming(tmp_path, key, fifo)
    args = [command, str(sc)]
    if command == "run":
        args += ["--out", str(tmp_path / "out"), "-q", "--no-plots"]
    r = run_cli(args, fifo)
    assert r.returncode == 2, r.stdout
    assert r.stdout.startswith("error: ") and "Traceback" not in r.stdout
    assert str(fifo) in r.stdout and f"key '{key}'" in r.stdout
    assert "found a FIFO" in r.stdout
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("key", list(KEYS))
def test_a_directory_data_file_is_refused(tmp_path, key):
    folder = tmp_path / "data"
    folder.mkdir()
    r = CliRunner().invoke(app, ["validate", str(scenario_naming(tmp_path, key, folder))])
    assert r.exit_code == 2, r.output
    assert r.output.startswith("error: ") and "Traceback" not in r.output
    assert str(folder) in r.output and f"key '{key}'" in r.output
    assert "found a directory" in r.output
