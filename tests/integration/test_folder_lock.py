"""A run or sweep folder is written by one hvacsim process at a time.

The first process to claim a folder holds an OS file lock (``.hvacsim.lock``, with its
PID) until it ends; a second ``run --resume``, ``run --force`` or ``sweep`` of that
folder exits with status 2 naming the holder's PID and touches nothing, and the first
finishes with the trace of an undisturbed run. A lock left by a killed process does
not block: the OS releases it with the process.

The holder is a child process that stops inside its run (at a chosen step, or before
the sweep's first case) until the test lets it go, so that the second process always
meets a folder in use.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hvacsim.errors import DataError, OutputExistsError
from hvacsim.io import results
from hvacsim.runner import resume_run, run_scenario
from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
TIMING = ["solve_time_s", "solver_time_s", "ipopt_time_s"]
HOLD_AT = 6  # the holder stops after writing this step (of the smoke run's 12)
CHECKPOINT_AT = 3  # an interrupted run: the checkpoint after 3 steps

# A child that runs (or resumes) a run and stops after step HOLD_AT until the file
# ``gate`` exists; it creates ``gate.waiting`` once it waits there.
HOLDER = """
import sys, time
from pathlib import Path
from hvacsim.runner import resume_run, run_scenario
from hvacsim.scenario import load_scenario
gate, hold_at, mode, scenario, out = sys.argv[1:6]
gate = Path(gate)
def on_step(row):
    if row["step"] == int(hold_at):
        gate.with_name(gate.name + ".waiting").write_text("")
        while not gate.exists():
            time.sleep(0.01)
if mode == "resume":
    resume_run(Path(out), plots=False, on_step=on_step)
else:
    run_scenario(load_scenario(scenario), Path(out), plots=False, on_step=on_step)
"""

# A child that runs a sweep and stops before its first case until ``gate`` exists.
SWEEP_HOLDER = """
import sys, time
from pathlib import Path
from hvacsim.sweep import run_sweep
gate, spec, out = sys.argv[1:4]
gate = Path(gate)
def on_progress(progress, case):
    if case is None:
        gate.with_name(gate.name + ".waiting").write_text("")
        while not gate.exists():
            time.sleep(0.01)
res = run_sweep(spec, out, workers=0, plots=False, on_progress=on_progress)
sys.exit(0 if res.ok else 1)
"""


def _cli(*args) -> list[str]:
    return [sys.executable, "-c", "from hvacsim.cli import main; main()", *map(str, args)]


def _same_trace(a: pd.DataFrame, b: pd.DataFrame) -> None:
    cols = [c for c in a.columns if c not in TIMING]
    pd.testing.assert_frame_equal(a[cols], b[cols], check_exact=True)


def _wait_for(path: Path, proc: subprocess.Popen, timeout_s: float = 120.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not path.exists():
        assert proc.poll() is None, f"the holder ended early: {proc.communicate()[1].decode()}"
        assert time.monotonic() < deadline, f"no {path.name} after {timeout_s} s"
        time.sleep(0.02)


class _Holder:
    """A child process stopped inside a run of ``out`` (see HOLDER)."""

    def __init__(self, tmp: Path, *args: str, script: str = HOLDER) -> None:
        self.gate = tmp / "gate"
        first = [str(self.gate), str(HOLD_AT)] if script == HOLDER else [str(self.gate)]
        self.proc = subprocess.Popen(
            [sys.executable, "-c", script, *first, *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
        )
        _wait_for(self.gate.with_name("gate.waiting"), self.proc)

    def release(self) -> tuple[int, str]:
        self.gate.write_text("")
        _, err = self.proc.communicate(timeout=300)
        return self.proc.returncode, err.decode()

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.communicate()


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The smoke scenario run undisturbed: its trace and KPIs."""
    out = tmp_path_factory.mktemp("ref") / "run"
    res = run_scenario(load_scenario(SMOKE), out, plots=False)
    return pd.read_csv(out / results.TRACE), res.kpis


def _interrupted_run(out: Path) -> None:
    """Leave in ``out`` a run interrupted after CHECKPOINT_AT steps.

    As tests/integration/test_resume.py does: a whole run, then its kpis.json removed
    and the checkpoint of a loop that made CHECKPOINT_AT steps; the trace rows after
    them are dropped on resume.
    """
    sc = load_scenario(SMOKE)
    run_scenario(sc, out, plots=False)
    (out / results.KPIS).unlink()
    loop = ClosedLoop(sc)
    for _ in range(CHECKPOINT_AT):
        loop.advance()
    results.write_checkpoint(out, loop.checkpoint())


def _assert_refused_naming(proc: subprocess.CompletedProcess, pid: int) -> None:
    err = proc.stderr.decode()
    assert proc.returncode == 2, err
    assert "Traceback" not in err
    assert err.startswith("error: ")
    assert f"PID {pid}" in err, err


def test_a_second_resume_of_a_run_in_progress_exits_2_and_the_first_finishes(tmp_path, reference):
    ref, ref_kpis = reference
    out = tmp_path / "run"
    _interrupted_run(out)
    holder = _Holder(tmp_path, "resume", "-", str(out))
    try:
        trace_before = (out / results.TRACE).read_bytes()
        second = subprocess.run(
            _cli("run", "--resume", out, "-q", "--no-plots"), capture_output=True
        )
        _assert_refused_naming(second, holder.proc.pid)
        assert (out / results.TRACE).read_bytes() == trace_before  # the second wrote nothing
        code, err = holder.release()
    finally:
        holder.kill()
    assert code == 0, err
    _same_trace(pd.read_csv(out / results.TRACE), ref)
    kpis = json.loads((out / results.KPIS).read_text())
    assert kpis["total_cost"] == ref_kpis["total_cost"]
    assert not (out / results.LOCK).exists()  # released with the run


def test_run_force_does_not_replace_a_folder_another_run_is_writing(tmp_path, reference):
    ref, _ = reference
    out = tmp_path / "run"
    holder = _Holder(tmp_path, "run", str(SMOKE), str(out))
    try:
        resolved = (out / results.RESOLVED).read_bytes()
        second = subprocess.run(
            _cli("run", SMOKE, "--out", out, "--force", "-q", "--no-plots"), capture_output=True
        )
        _assert_refused_naming(second, holder.proc.pid)
        assert (out / results.RESOLVED).read_bytes() == resolved
        rows = pd.read_csv(out / results.TRACE)
        assert len(rows) == HOLD_AT + 1  # the holder's rows, none replaced or added
        code, err = holder.release()
    finally:
        holder.kill()
    assert code == 0, err
    _same_trace(pd.read_csv(out / results.TRACE), ref)


def test_a_lock_left_by_a_sigkilled_run_does_not_block_a_resume(tmp_path, reference):
    ref, ref_kpis = reference
    out = tmp_path / "run"
    holder = _Holder(tmp_path, "run", str(SMOKE), str(out))
    pid = holder.proc.pid
    os.kill(pid, signal.SIGKILL)
    holder.proc.communicate()
    assert holder.proc.returncode == -signal.SIGKILL
    # the killed process could not remove its lock file: it is there, naming it
    assert (out / results.LOCK).read_text().split() == [str(pid)]
    assert not (out / results.KPIS).exists()
    done = subprocess.run(_cli("run", "--resume", out, "-q", "--no-plots"), capture_output=True)
    assert done.returncode == 0, done.stderr.decode()
    _same_trace(pd.read_csv(out / results.TRACE), ref)
    assert json.loads((out / results.KPIS).read_text())["total_cost"] == ref_kpis["total_cost"]
    assert not (out / results.LOCK).exists()


def test_a_folder_lock_is_exclusive_names_its_holder_and_is_released(tmp_path):
    folder = tmp_path / "new" / "run"
    with results.FolderLock(folder) as lock:
        assert folder.is_dir()  # made for the run
        assert (folder / results.LOCK).read_text() == f"{os.getpid()}\n"
        # a second lock of the same folder fails, also from this process (another
        # open file description), naming the holder
        with pytest.raises(OutputExistsError, match=f"PID {os.getpid()}"):
            results.FolderLock(folder).acquire()
        assert lock.held
    assert not (folder / results.LOCK).exists()
    with results.FolderLock(folder):  # free again
        pass
    with pytest.raises(OutputExistsError, match="no folder"):
        results.FolderLock(tmp_path / "missing", create=False).acquire()
    assert not (tmp_path / "missing").exists()
    (tmp_path / "file").write_text("")
    with pytest.raises(OutputExistsError, match="not a folder"):
        results.FolderLock(tmp_path / "file").acquire()


def test_a_run_that_fails_mid_way_releases_its_folder(tmp_path, reference):
    ref, _ = reference
    out = tmp_path / "run"

    def stop(row):
        if row["step"] == 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_scenario(load_scenario(SMOKE), out, plots=False, on_step=stop)
    assert not (out / results.LOCK).exists()
    resume_run(out, plots=False)  # not blocked by the interrupted run
    _same_trace(pd.read_csv(out / results.TRACE), ref)


def test_a_run_refused_before_its_folder_exists_makes_no_folder(tmp_path):
    """A scenario refused when the loop is built leaves no folder (nor lock) behind."""
    sc = load_scenario(SMOKE, [f"weather={{csv: {tmp_path / 'missing.csv'}}}"])
    with pytest.raises(DataError, match="file not found"):
        run_scenario(sc, tmp_path / "run", plots=False)
    assert not (tmp_path / "run").exists()


def test_a_second_sweep_of_a_folder_in_use_exits_2_and_the_first_finishes(tmp_path):
    n = 3
    spec = tmp_path / "sweep.yaml"
    spec.write_text(
        f"base: {SMOKE}\nset: {{time.duration: 30min, controller.horizon: 1h}}\n"
        f"zip:\n  forecast_error.seed: {{start: 1, step: 1, count: {n}}}\n",
        encoding="utf-8",
    )
    out = tmp_path / "out"
    holder = _Holder(tmp_path, str(spec), str(out), script=SWEEP_HOLDER)
    try:
        second = subprocess.run(
            _cli("sweep", spec, "--out", out, "--workers", "0", "--no-plots", "-q"),
            capture_output=True,
        )
        _assert_refused_naming(second, holder.proc.pid)
        assert not (out / "cases").exists()  # the second ran no case
        code, err = holder.release()
    finally:
        holder.kill()
    assert code == 0, err
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary["status"]) == ["ok"] * n
    # each case as a run of its own gives: the same cost, to the last bit
    for i, case in enumerate(summary["case_id"]):
        direct = run_scenario(
            load_scenario(
                SMOKE,
                ["time.duration=30min", "controller.horizon=1h", f"forecast_error.seed={i + 1}"],
            ),
            tmp_path / f"direct-{i}",
            plots=False,
        )
        swept = json.loads((out / "cases" / case / results.KPIS).read_text())
        assert np.float64(swept["total_cost"]) == np.float64(direct.kpis["total_cost"])
    assert not (out / results.LOCK).exists()
