"""How often Ipopt ends optimal over many random valid scenarios; writes docs/reliability.md.

    .venv/bin/python scripts/reliability.py [--scenarios 200] [--steps 24] [--seed 2026]

Not a test: it takes minutes. Each scenario comes from hvacsim.random_scenarios (1-5
zones, random RC values, tariffs, loads, PV, batteries, forecast errors) and runs
--steps closed-loop steps of 15 minutes with a 1-2 hour window.
"""

from __future__ import annotations

import argparse
import collections
import datetime as dt
import platform
import time
from pathlib import Path

import numpy as np
import yaml

from hvacsim.random_scenarios import RngDraw, random_scenario_data
from hvacsim.scenario import validate_data
from hvacsim.simulate import ClosedLoop

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", type=int, default=200)
    ap.add_argument("--steps", type=int, default=24)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "reliability.md")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    status = collections.Counter()
    retries = 0
    bad_cases = []
    t0 = time.perf_counter()
    for i in range(args.scenarios):
        data = random_scenario_data(RngDraw(rng))
        data["time"]["duration"] = f"{args.steps * 15}min"
        sc = validate_data(data)
        loop = ClosedLoop(sc)
        case = collections.Counter()
        while loop.k < loop.n_steps:
            d = loop.advance().decision
            case[d.status.split(":")[0]] += 1
            retries += d.retried_cold
        status.update(case)
        if case["optimal"] != loop.n_steps:
            bad_cases.append((i, dict(case)))
        print(f"scenario {i + 1}/{args.scenarios}: {dict(case)}", flush=True)
    wall = time.perf_counter() - t0
    total = sum(status.values())
    corpus = yaml.safe_load((ROOT / "tests" / "bad_inputs" / "cases.yaml").read_text())
    share = status["optimal"] / total
    lines = [
        "# Reliability",
        "",
        f"Measured {dt.date.today().isoformat()} on {platform.machine()} "
        f"({platform.system()}, Python {platform.python_version()}) with "
        f"`.venv/bin/python scripts/reliability.py --scenarios {args.scenarios} "
        f"--steps {args.steps} --seed {args.seed}` ({wall / 60:.1f} min).",
        "",
        "## Ipopt over random valid scenarios",
        "",
        f"{args.scenarios} random scenarios (hvacsim.random_scenarios: 1-5 zones, random RC "
        "values, tariffs, occupancy, loads, PV, batteries and forecast errors) × "
        f"{args.steps} closed-loop steps = {total} solves.",
        "",
        "| outcome of the step | steps | share |",
        "|---|---|---|",
    ]
    for key, n in status.most_common():
        lines.append(f"| {key} | {n} | {n / total:.2%} |")
    lines += [
        "",
        f"**Optimal: {share:.2%}** of steps (goal ≥ 99.5 %). Warm-started solves that "
        f"failed and were solved again cold: {retries}.",
        "",
    ]
    if bad_cases:
        lines.append("Scenarios with a step that did not end optimal (index: outcomes):")
        lines += [f"- {i}: {c}" for i, c in bad_cases]
        lines.append("")
    lines += [
        "## Bad input",
        "",
        f"tests/bad_inputs holds {len(corpus)} malformed inputs (scenario files and the CSV "
        "files they name); tests/cli/test_bad_inputs.py checks that each exits with status 2, "
        "names the file and key path, shows the expected message, and prints no traceback.",
        "",
        "## Faults covered by tests",
        "",
        "- a solve that ends at the iteration limit, an Ipopt that raises, a NaN-poisoned"
        " initial point, and tiny `max_iter`"
        " for a whole run: the step falls back to the shifted previous plan, else to the safe"
        " rule; solver_status and the `solver_failures` KPI say so, and the run finishes"
        " (tests/integration/test_fallback_and_modes.py);",
        "- a warm-started solve that fails is solved again cold (`solver_retried_cold`);",
        "- a run killed with SIGKILL mid-way and resumed with `--resume` ends with the same"
        " floats as an uninterrupted run; a partial last trace line and a row written after"
        " the last checkpoint are dropped (tests/integration/test_resume.py);",
        "- property tests on random scenarios check energy balance, cost identity, bounds and"
        " plant consistency on every trace (tests/integration/test_properties.py);",
        "- a comfort band the plant cannot reach (too little cooling power): every solve"
        " optimal, the discomfort reported.",
        "",
    ]
    args.out.write_text("\n".join(lines))
    print(f"{share:.4%} optimal of {total} steps; wrote {args.out}")


if __name__ == "__main__":
    main()
