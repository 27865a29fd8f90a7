"""Part 4 of the benchmark (`make bench-year`): a year as one `hvacsim run`.

Runs ``/usr/bin/time -v hvacsim run scenarios/year/chicago-heat-pump.yaml --out
results/bench-year/run --force -q`` (the paper's 7-node zone with a heat pump, battery and
PV on Chicago's typical year in America/Chicago, 35,040 steps of 15 minutes; results/ is
not tracked) and records in benchmarks/results/<date>-year.json and <date>-year.md: the
wall time, the peak memory (``/usr/bin/time -v``'s maximum resident set size; without
``/usr/bin/time`` the children's ``ru_maxrss``), the steps, the per-step medians of
kpis.json (``solve_time_s``: the controller's time per step; ``ipopt_time_s``, Ipopt's
own; ``iterations``), the solver failures and the year's bill. The target is a year in
under 30 minutes on the 2-core machine.

``--duration D`` runs the first D of the year only (``--set time.duration=D``; the result
says so and the target is not judged); ``--set KEY=VALUE`` (repeatable) passes a scenario
override on, e.g. ``--set 'controller.stages={fine: 4h, coarse: 1h}'``. ``--from-run DIR
--time-log FILE`` records a run made earlier with that command (its kpis.json and the
``/usr/bin/time -v`` output it wrote) instead of running one. ``--chain`` also runs the
former part 4, the paper's summer day chained 365 times through ``hvacsim sweep --workers
2`` (each day starts from the previous day's final state): it measures the sweep's cost per
case against one run's cost per day, which is all it still says, since a chain is no longer
how a year is run.
"""

from __future__ import annotations

import argparse
import datetime as dt
import importlib.util
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parents[1]
YEAR = ROOT / "scenarios" / "year" / "chicago-heat-pump.yaml"
PAPER = ROOT / "scenarios" / "paper-occupancy-2.yaml"
RESULTS = ROOT / "benchmarks" / "results"
TARGET_S = 1800.0
GNU_TIME = Path("/usr/bin/time")


def hvacsim_cmd() -> list[str]:
    """Return the command that starts this environment's hvacsim."""
    exe = Path(sys.executable).with_name("hvacsim")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "hvacsim.cli"]


def parse_time_log(text: str) -> dict[str, float]:
    """Return the wall time [s] and peak memory [MB] of a ``/usr/bin/time -v`` output.

    Parameters
    ----------
    text
        What ``/usr/bin/time -v`` wrote to stderr (other lines are ignored).

    Returns
    -------
    dict
        ``wall_time_s`` (its "Elapsed (wall clock) time", h:mm:ss or m:ss.ss) and
        ``peak_memory_mb`` (its "Maximum resident set size", kB / 1000); a key whose line
        is missing is left out.
    """
    out: dict[str, float] = {}
    m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([0-9:.]+)", text)
    if m:
        parts = [float(p) for p in m.group(1).split(":")]
        secs = 0.0
        for p in parts:
            secs = 60.0 * secs + p
        out["wall_time_s"] = secs
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
    if m:
        out["peak_memory_mb"] = int(m.group(1)) / 1000.0
    return out


def run_summary(run_dir: Path) -> dict[str, Any]:
    """Return what the benchmark records of a run's kpis.json.

    Parameters
    ----------
    run_dir
        The run's folder (``hvacsim run --out``).

    Returns
    -------
    dict
        ``steps``, the medians, 95th percentiles and totals of ``solve_time_s`` and
        ``ipopt_time_s`` [s], the median and max of ``iterations``, ``solver_failures``,
        ``total_bill``, ``adjusted_cost``, ``thermal_discomfort_kh``,
        ``heating_energy_kwh``, ``cooling_energy_kwh`` and ``hvac_energy_kwh``.
    """
    kpis = json.loads((run_dir / "kpis.json").read_text())
    solve, ipopt = kpis.get("solve_time_s", {}), kpis.get("ipopt_time_s", {})
    keys = (
        "steps",
        "solver_failures",
        "total_bill",
        "adjusted_cost",
        "thermal_discomfort_kh",
        "heating_energy_kwh",
        "cooling_energy_kwh",
        "hvac_energy_kwh",
    )
    return {
        **{k: kpis.get(k) for k in keys},
        "solve_time_median_s": solve.get("median"),
        "solve_time_p95_s": solve.get("p95"),
        "solve_time_total_s": solve.get("total"),
        "ipopt_time_median_s": ipopt.get("median"),
        "ipopt_time_total_s": ipopt.get("total"),
        "iterations_median": kpis.get("iterations", {}).get("median"),
        "iterations_max": kpis.get("iterations", {}).get("max"),
    }


def run_year(
    scenario: Path, out: Path, duration: str | None, sets: list[str] | None = None
) -> tuple[list[str], int, dict[str, float], str]:
    """Run the year under ``/usr/bin/time -v``; return the command, status, times, stderr.

    ``sets``: ``KEY=VALUE`` overrides passed on as ``--set``.
    """
    cmd = [*hvacsim_cmd(), "run", str(scenario), "--out", str(out), "--force", "-q"]
    if duration is not None:
        cmd += ["--set", f"time.duration={duration}"]
    for assignment in sets or []:
        cmd += ["--set", assignment]
    timed = [str(GNU_TIME), "-v", *cmd] if GNU_TIME.exists() else cmd
    t0 = time.perf_counter()
    run = subprocess.run(timed, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    measured = parse_time_log(run.stderr) if GNU_TIME.exists() else {}
    measured.setdefault("wall_time_s", wall)
    if "peak_memory_mb" not in measured:  # Linux: ru_maxrss in kB
        measured["peak_memory_mb"] = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1e3
    return timed, run.returncode, measured, run.stderr


def sweep_file(path: Path, days: int, year: int = 2026) -> None:
    """Write the chained sweep of the paper day: ``days`` consecutive starts from 1 January."""
    starts = [
        (dt.date(year, 1, 1) + dt.timedelta(days=i)).strftime("%Y-%m-%d 00:00") for i in range(days)
    ]
    base = os.path.relpath(PAPER, path.parent)
    lines = [
        "# hvacsim benchmark part 4 (--chain): the paper day chained over a year",
        "name: bench-year",
        f"base: {base}",
        "chain: true",
        "grid:",
        "  time.start:",
        *[f'    - "{s}"' for s in starts],
    ]
    path.write_text("\n".join(lines) + "\n")


def run_chain(work: Path, days: int, workers: int) -> dict[str, Any]:
    """Run the paper day chained ``days`` times through ``hvacsim sweep``; return its times."""
    if importlib.util.find_spec("hvacsim.sweep") is None:
        return {"skipped": "hvacsim has no module hvacsim.sweep"}
    spec = work / "chain.yaml"
    sweep_file(spec, days)
    cmd = [*hvacsim_cmd(), "sweep", str(spec), "--out", str(work / "sweep")]
    cmd += ["--workers", str(workers), "--no-plots", "-q"]
    t0 = time.perf_counter()
    run = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    return {
        "command": cmd,
        "returncode": run.returncode,
        "days": days,
        "workers": workers,
        "wall_time_s": wall,
        "wall_time_per_day_s": wall / days,
        "stderr_tail": run.stderr[-2000:],
    }


def _f(value: Any, digits: int = 3) -> str:
    return "–" if value is None else f"{value:.{digits}g}"


def markdown(res: dict[str, Any]) -> str:
    """Return the benchmark's markdown report of one result."""
    wall = res["wall_time_s"]
    target = res.get("met")
    verdict = "–" if target is None else ("met" if target else "missed")
    lines = [
        f"# A year as one run ({res['date'][:10]})",
        "",
        f"`{' '.join(res['command'])}`",
        "",
        "| measure | value |",
        "|---|---|",
        f"| steps | {res['steps']} ({res['duration']}) |",
        f"| wall time | {wall:.0f} s = {wall / 60:.1f} min (target < 30 min: {verdict}) |",
        f"| wall time per step | {1e3 * wall / res['steps']:.1f} ms |",
        f"| peak memory (max RSS) | {res['peak_memory_mb']:.1f} MB |",
        f"| controller time per step, median / p95 | {_f(res['solve_time_median_s'])} s / "
        f"{_f(res['solve_time_p95_s'])} s |",
        f"| Ipopt time per step, median | {_f(res['ipopt_time_median_s'])} s |",
        f"| Ipopt iterations, median / max | {_f(res['iterations_median'])} / "
        f"{res['iterations_max']} |",
        f"| controller time, total | {_f(res['solve_time_total_s'], 4)} s |",
        f"| solver failures | {res['solver_failures']} |",
        f"| bill / battery-adjusted [USD] | {_f(res['total_bill'], 5)} / "
        f"{_f(res['adjusted_cost'], 5)} |",
        f"| discomfort [K·h] | {_f(res['thermal_discomfort_kh'])} |",
    ]
    if res["command"][0] != "recorded:":
        lines.append(
            f"| load average at start / end | {res['load_average_start'][0]:.1f} / "
            f"{res['load_average_end'][0]:.1f} |"
        )
    chain = res.get("chain")
    if chain and "wall_time_s" in chain:
        lines += [
            "",
            f"The paper day chained {chain['days']} times through `hvacsim sweep --workers "
            f"{chain['workers']}`: {chain['wall_time_s']:.0f} s, "
            f"{chain['wall_time_per_day_s']:.2f} s per day, against "
            f"{96 * wall / res['steps']:.2f} s per day in the one run.",
        ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Run (or record) the year and write its results JSON and markdown."""
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--scenario", type=Path, default=YEAR)
    ap.add_argument("--duration", default=None, help="run only this much, e.g. 7d")
    ap.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a scenario override passed on to hvacsim run (repeatable)",
    )
    ap.add_argument("--from-run", type=Path, default=None, help="record this earlier run")
    ap.add_argument("--time-log", type=Path, default=None, help="its /usr/bin/time -v output")
    ap.add_argument("--chain", action="store_true", help="also the chained paper day")
    ap.add_argument("--days", type=int, default=365, help="days of the chain")
    ap.add_argument("--workers", type=int, default=2, help="workers of the chain")
    ap.add_argument("--out", type=Path, default=RESULTS)
    ap.add_argument("--tag", default=None, help="file name stem (default: today's date)")
    args = ap.parse_args(argv)
    stem = (args.tag or dt.date.today().isoformat()) + "-year"
    work = ROOT / "results" / "bench-year"  # results/ is not tracked
    args.out.mkdir(parents=True, exist_ok=True)
    load0 = list(os.getloadavg())
    if args.from_run is not None:
        if args.time_log is None:
            ap.error("--from-run needs --time-log, the /usr/bin/time -v output of that run")
        run_dir = args.from_run
        log_text = args.time_log.read_text()
        measured = parse_time_log(log_text)
        if set(measured) != {"wall_time_s", "peak_memory_mb"}:
            print(f"bench-year: {args.time_log} is no /usr/bin/time -v output")
            return 1
        cmd = ["recorded:", str(run_dir), "timed by", str(args.time_log)]
        status, stderr = 0, ""
        resolved = yaml.safe_load((run_dir / "scenario.resolved.yaml").read_text())
        args.duration = str(resolved["time"]["duration"])
        args.scenario = Path(f"{resolved['name']} (scenario.resolved.yaml of {run_dir})")
    else:
        if work.exists():
            shutil.rmtree(work)
        work.mkdir(parents=True)
        run_dir = work / "run"
        print(f"bench-year: {args.scenario} as one run ({args.duration or 'its duration'})")
        cmd, status, measured, stderr = run_year(args.scenario, run_dir, args.duration, args.sets)
    if status != 0 or not (run_dir / "kpis.json").exists():
        print(f"bench-year: the run failed (exit {status}):\n{stderr[-2000:]}")
        return 1
    summary = run_summary(run_dir)
    whole = summary["steps"] >= 365 * 96  # a year of 15-minute steps
    res: dict[str, Any] = {
        "date": dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "kind": "one run",
        "scenario": str(
            args.scenario.relative_to(ROOT) if args.scenario.is_relative_to(ROOT) else args.scenario
        ),
        "duration": args.duration or "1y",
        "sets": args.sets,
        "command": cmd,
        "returncode": status,
        **measured,
        "wall_time_per_step_s": measured["wall_time_s"] / summary["steps"],
        **summary,
        # benchmarks/bench.py reads days and workers of the newest *-year.json
        "days": round(summary["steps"] / 96) if whole else None,
        "workers": 1,
        "target_s": TARGET_S if whole else None,
        "met": (measured["wall_time_s"] < TARGET_S) if whole else None,
        # while this script ran (of a recorded run: when it was recorded, not while it ran)
        "load_average_start": load0,
        "load_average_end": list(os.getloadavg()),
    }
    if args.chain:
        work.mkdir(parents=True, exist_ok=True)
        res["chain"] = run_chain(work, args.days, args.workers)
    (args.out / f"{stem}.json").write_text(json.dumps(res, indent=1) + "\n")
    (args.out / f"{stem}.md").write_text(markdown(res))
    wall = measured["wall_time_s"]
    verdict = (
        ""
        if res["met"] is None
        else (" (target < 30 min: " + ("met" if res["met"] else "missed") + ")")
    )
    print(
        f"bench-year: {summary['steps']} steps in {wall:.0f} s = {wall / 60:.1f} min{verdict}, "
        f"median {_f(summary['solve_time_median_s'])} s per step, peak "
        f"{measured['peak_memory_mb']:.0f} MB, {summary['solver_failures']} solver failures; "
        f"wrote {args.out / (stem + '.json')} and .md"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
