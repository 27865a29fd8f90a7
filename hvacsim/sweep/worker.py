"""What a worker does with one case: run it in a temporary folder, return the files.

:func:`execute_case` is the only function that crosses a process or machine boundary.
Its argument and result are plain data (text, bytes, numbers), so it works the same in a
local process pool and on a Dask worker that has nothing but ``pip install hvacsim``:
no shared disk, the owner of the sweep folder writes the files.
"""

from __future__ import annotations

import contextlib
import copy
import ctypes
import os
import shutil
import signal
import socket
import sys
import tempfile
import threading
import time
import traceback
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import hvacsim

# One case at a time per process: run_scenario attaches its run.log handler to the
# process-wide "hvacsim" logger, and Pyomo's model building is not documented as
# thread-safe. A Dask worker with several threads therefore runs its cases one after
# the other; start workers with `--nthreads 1` and use more worker processes instead.
_LOCK = threading.Lock()

# The temporary folder of the case this process is running, removed when the process is
# told to end (SIGTERM, or its parent died) so that a killed sweep leaves nothing in /tmp.
_CASE_TMP: str | None = None

PR_SET_PDEATHSIG = 1  # linux/prctl.h
PARENT_POLL_S = 0.5  # how often a worker checks that its parent is alive
EXIT_GRACE_S = 5.0  # after that, a worker that did not end on SIGTERM ends at once


def _end_now(signum: int, frame: object) -> None:
    """SIGTERM in a local worker: remove the running case's folder, exit at once."""
    tmp = _CASE_TMP
    if tmp is not None:
        shutil.rmtree(tmp, ignore_errors=True)
    os._exit(128 + signum)


def _set_parent_death_signal(sig: int) -> bool:
    """Ask Linux to send ``sig`` to this process when its parent dies (``prctl``)."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return int(libc.prctl(PR_SET_PDEATHSIG, sig, 0, 0, 0)) == 0
    except (OSError, AttributeError):
        return False


def _watch_parent(parent_pid: int) -> None:
    """Poll the parent; when it is gone, end this process (SIGTERM, then ``os._exit``)."""
    while os.getppid() == parent_pid:
        time.sleep(PARENT_POLL_S)
    os.kill(os.getpid(), signal.SIGTERM)  # the handler runs between two bytecodes
    time.sleep(EXIT_GRACE_S)  # the main thread is stuck in native code: end anyway
    os._exit(128 + signal.SIGTERM)


def die_with_parent(parent_pid: int) -> None:
    """Make this worker process end when the process ``parent_pid`` that started it ends.

    The initializer of the local pool's workers (:class:`hvacsim.sweep.executors.
    LocalExecutor`), so that a sweep killed with SIGKILL or SIGTERM leaves no worker
    running. On Linux the kernel sends SIGTERM at the parent's death
    (``PR_SET_PDEATHSIG``); on every system a daemon thread also polls the parent's PID
    (the parent-death signal follows the thread that started the worker, and exists on
    Linux only). SIGTERM removes the running case's temporary folder and exits at once.

    Parameters
    ----------
    parent_pid:
        The PID of the sweep process (``os.getpid()`` there).
    """
    signal.signal(signal.SIGTERM, _end_now)
    _set_parent_death_signal(signal.SIGTERM)
    if os.getppid() != parent_pid:  # died before the signal was asked for
        os._exit(128 + signal.SIGTERM)
    threading.Thread(
        target=_watch_parent, args=(parent_pid,), name="hvacsim-parent-watch", daemon=True
    ).start()


@contextlib.contextmanager
def _temporary_files_in(folder: Path) -> Iterator[None]:
    """Send every temporary file the case's libraries make into ``folder``.

    Pyomo's NL files and the compiler that ``ctypes.util.find_library`` runs write to
    the system's temporary folder (``tempfile.gettempdir()``, ``TMPDIR`` for child
    processes). Inside the case's folder they go with it, also when the worker is told
    to end in the middle of a case.
    """
    folder.mkdir()
    saved_dir, saved_env = tempfile.tempdir, os.environ.get("TMPDIR")
    tempfile.tempdir = os.environ["TMPDIR"] = str(folder)
    try:
        yield
    finally:
        tempfile.tempdir = saved_dir
        if saved_env is None:
            os.environ.pop("TMPDIR", None)
        else:
            os.environ["TMPDIR"] = saved_env


def make_task(
    case_id: str,
    scenario_data: dict[str, Any],
    *,
    plots: bool,
    data_files: dict[str, str] | None = None,
) -> dict[str, Any]:
    """Build the payload of one case.

    Parameters
    ----------
    case_id:
        The case's id.
    scenario_data:
        Its raw scenario data (plain YAML data, validated on the owner and again on the
        worker).
    plots:
        Whether the worker draws the case's figures.
    data_files:
        Dotted key (``weather.epw``, :func:`hvacsim.sweep.spec.data_files`) -> path of
        each data file the case reads. Their contents are read here and sent along, for
        workers that do not see the owner's disk.

    Returns
    -------
    dict
        ``{case_id, scenario_data, plots, data_files}``, ``data_files`` mapping each key
        to ``{name, content}``.
    """
    files = {}
    for key, path in (data_files or {}).items():
        files[key] = {"name": Path(path).name, "content": Path(path).read_bytes()}
    return {
        "case_id": case_id,
        "scenario_data": scenario_data,
        "plots": plots,
        "data_files": files,
    }


def failure(task: dict[str, Any], message: str, tb: str = "") -> dict[str, Any]:
    """Return the result of a case that could not even be started or whose worker died."""
    return {
        "case_id": task["case_id"],
        "status": "failed",
        "error": message,
        "traceback": tb,
        "files": {},
        "wall_time_s": None,
        "worker": "",
        "hvacsim_version": "",
    }


def execute_case(task: dict[str, Any]) -> dict[str, Any]:
    """Run one case.

    Returns
    -------
    dict
        ``{case_id, status, error, traceback, files, wall_time_s, worker,
        hvacsim_version}``. ``files`` maps each output file's name to its bytes (for a
        failed case, whatever had been written, e.g. run.log). A failure of the case
        itself is returned, not raised.
    """
    global _CASE_TMP
    with _LOCK, tempfile.TemporaryDirectory(prefix="hvacsim-case-") as tmp:
        _CASE_TMP = tmp
        t0 = time.perf_counter()
        run_dir = Path(tmp) / "run"
        status, error, tb = "ok", "", ""
        try:
            with _temporary_files_in(Path(tmp) / "tmp"):
                _run_case(task, Path(tmp), run_dir)
        except Exception as exc:  # the case failed; the worker goes on
            status, error = "failed", f"{type(exc).__name__}: {exc}"
            tb = traceback.format_exc()
        wall = time.perf_counter() - t0
        files = {}
        if run_dir.is_dir():
            files = {
                p.name: p.read_bytes()
                for p in sorted(run_dir.iterdir())
                if p.is_file() and not p.name.startswith(".")  # no half-written temp files
            }
    _CASE_TMP = None
    return {
        "case_id": task["case_id"],
        "status": status,
        "error": error,
        "traceback": tb,
        "files": files,
        "wall_time_s": wall,
        "worker": f"{socket.gethostname()}:{os.getpid()}",
        "hvacsim_version": hvacsim.__version__,
    }


def _run_case(task: dict[str, Any], folder: Path, run_dir: Path) -> None:
    """Write the task's data files into ``folder``, then run its scenario into ``run_dir``."""
    from hvacsim.runner import run_scenario
    from hvacsim.scenario import assign, validate_data

    data = copy.deepcopy(task["scenario_data"])
    if task.get("data_files"):
        inputs = folder / "inputs"
        inputs.mkdir()
        for key, f in task["data_files"].items():
            p = inputs / f"{key}-{Path(f['name']).name}"
            p.write_bytes(f["content"])
            assign(data, key, str(p))
    scenario = validate_data(data, file=f"case {task['case_id']}")
    run_scenario(scenario, run_dir, force=True, plots=task["plots"])
