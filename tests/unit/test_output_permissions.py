"""Every file of a run folder has the permissions a plain open() gives: the atomic writer's
temporary file (mkstemp: 0o600) does not leave kpis.json, plan.csv or the figures
unreadable to the group and others."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from hvacsim.io import results
from hvacsim.runner import run_scenario
from hvacsim.scenario import load_scenario

SMOKE = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.yaml"


@pytest.fixture
def umask():
    """Set the process's umask for a test; the one before is restored."""
    before = os.umask(0o022)
    os.umask(before)

    def set_to(mask: int) -> None:
        os.umask(mask)

    yield set_to
    os.umask(before)


def _mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def _plain_open_mode(folder: Path) -> int:
    """The mode that open(…, "w") gives a new file here: the reference."""
    probe = folder / "probe.txt"
    with open(probe, "w") as fh:
        fh.write("x")
    mode = _mode(probe)
    probe.unlink()
    return mode


@pytest.mark.parametrize("mask", [0o022, 0o027, 0o002], ids=["022", "027", "002"])
def test_every_file_of_a_run_has_the_mode_of_a_plain_open(tmp_path, umask, mask):
    umask(mask)
    sc = load_scenario(SMOKE, ["controller.kind=linear-mpc"])
    out = run_scenario(sc, tmp_path / "run", plots=True).out_dir
    reference = _plain_open_mode(out)
    assert reference == 0o666 & ~mask
    files = sorted(p.name for p in out.iterdir())
    for name in (results.KPIS, results.PLAN, results.RESOLVED, results.INPUTS, "report.html"):
        assert name in files
    assert set(results.FIGURES) <= set(files)
    modes = {name: oct(_mode(out / name)) for name in files}
    assert modes == {name: oct(reference) for name in files}


def test_replacing_a_file_keeps_its_mode_as_open_does(tmp_path, umask):
    umask(0o022)
    path = tmp_path / "kpis.json"
    path.write_text("{}")
    path.chmod(0o600)
    results.write_atomic(path, "{}\n")
    assert _mode(path) == 0o600
    path.chmod(0o664)
    results.write_json(path, {"a": 1})
    assert _mode(path) == 0o664
    assert path.read_text() == '{\n  "a": 1\n}\n'


def test_a_new_file_honours_the_umask(tmp_path, umask):
    for mask in (0o077, 0o022):
        umask(mask)
        path = tmp_path / f"new-{mask:o}.csv"
        results.write_atomic(path, "a\n")
        assert _mode(path) == 0o666 & ~mask == _plain_open_mode(tmp_path)
    assert not list(tmp_path.glob(".*.tmp"))
