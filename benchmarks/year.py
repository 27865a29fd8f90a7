"""Part 4 of the benchmark (`make bench-year`): a chained year of the paper day via `hvacsim sweep`.

Writes a sweep file with ``base:`` scenarios/paper-occupancy-2.yaml, ``chain: true``
(each day starts from the previous day's final temperatures and SOC) and a ``grid`` of
365 values of ``time.start`` (2026-01-01 … 2026-12-31) into results/bench-year/ (not
tracked), runs ``hvacsim sweep FILE --workers 2 --no-plots -q`` there and records its wall
time in benchmarks/results/<date>-year.json (and prints it). If this hvacsim has no ``sweep``
command yet, it says so and exits 0. ``--days N`` runs the first N days only (the
result then says so and extrapolates nothing).
"""

from __future__ import annotations

import argparse
import datetime as dt
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenarios" / "paper-occupancy-2.yaml"
RESULTS = ROOT / "benchmarks" / "results"
TARGET_S = 1800.0


def hvacsim_cmd() -> list[str]:
    exe = Path(sys.executable).with_name("hvacsim")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "hvacsim.cli"]


def sweep_available() -> tuple[bool, str]:
    if importlib.util.find_spec("hvacsim.sweep") is None:
        return False, "hvacsim has no module hvacsim.sweep"
    r = subprocess.run([*hvacsim_cmd(), "sweep", "--help"], capture_output=True, text=True)
    if r.returncode != 0:
        return False, "`hvacsim sweep --help` failed: " + (r.stderr or r.stdout).strip()[-300:]
    return True, ""


def sweep_file(path: Path, days: int, year: int = 2026) -> None:
    starts = [
        (dt.date(year, 1, 1) + dt.timedelta(days=i)).strftime("%Y-%m-%d 00:00") for i in range(days)
    ]
    base = os.path.relpath(PAPER, path.parent)
    lines = [
        "# hvacsim benchmark part 4: the paper day chained over a year (benchmarks/year.py)",
        "name: bench-year",
        f"base: {base}",
        "chain: true",
        "grid:",
        "  time.start:",
        *[f'    - "{s}"' for s in starts],
    ]
    path.write_text("\n".join(lines) + "\n")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--days", type=int, default=365)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=RESULTS)
    ap.add_argument("--tag", default=None, help="file name stem (default: today's date)")
    args = ap.parse_args(argv)
    ok, why = sweep_available()
    if not ok:
        print(f"bench-year: skipped, `hvacsim sweep` is not available ({why})")
        return 0
    stem = (args.tag or dt.date.today().isoformat()) + "-year"
    work = ROOT / "results" / "bench-year"  # results/ is not tracked: 365 case folders
    if work.exists():
        shutil.rmtree(work)  # a sweep skips complete cases: start from nothing
    work.mkdir(parents=True)
    args.out.mkdir(parents=True, exist_ok=True)
    spec = work / "year.yaml"
    sweep_file(spec, args.days)
    cmd = [*hvacsim_cmd(), "sweep", str(spec), "--out", str(work / "sweep")]
    cmd += ["--workers", str(args.workers), "--no-plots", "-q"]
    check = subprocess.run([*cmd, "--dry-run"], capture_output=True, text=True)
    if check.returncode != 0:
        print("bench-year: the sweep file did not validate:\n" + check.stderr + check.stdout)
        return 1
    print(f"bench-year: {args.days} chained days, {args.workers} workers: {' '.join(cmd)}")
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    run = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    res = {
        "date": dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "days": args.days,
        "workers": args.workers,
        "command": cmd,
        "returncode": run.returncode,
        "wall_time_s": wall,
        "wall_time_per_day_s": wall / args.days,
        "target_s": TARGET_S if args.days == 365 else None,
        "met": (wall < TARGET_S) if args.days == 365 else None,
        "load_average_start": list(load0),
        "load_average_end": list(os.getloadavg()),
        "stderr_tail": run.stderr[-2000:],
    }
    summary = work / "sweep" / "summary.csv"
    if summary.exists():
        res["summary_csv"] = str(summary)
    (args.out / f"{stem}.json").write_text(json.dumps(res, indent=1) + "\n")
    status = "ok" if run.returncode == 0 else f"exit {run.returncode}"
    verdict = ""
    if args.days == 365:
        verdict = " (target < 30 min: " + ("met" if wall < TARGET_S else "missed") + ")"
    print(
        f"bench-year: {status}; {args.days} days in {wall:.0f} s = {wall / 60:.1f} min, "
        f"{wall / args.days:.2f} s per day{verdict}; wrote {args.out / (stem + '.json')}"
    )
    if run.returncode != 0:
        print(run.stderr[-2000:])
    return 0 if run.returncode == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
