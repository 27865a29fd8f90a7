"""hvacsim's speed benchmark (`make bench`): parts 1-3 of benchmarks/README.md.

1. The paper day (scenarios/paper-occupancy-2.yaml, battery and PV, 96 closed-loop
   steps, W = 96) in hvacsim: total and per-step wall time, Ipopt's own time,
   iterations and the split model update / solver call / result extraction
   (benchmarks/instrument.py).
2. The same closed loop with the problem written in do-mpc and in plain CasADi
   (benchmarks/peers.py) as controllers of hvacsim's ClosedLoop, alternating runs; the
   peers' step-0 objectives against hvacsim's; the ratios hvacsim / peer (median over
   the repetitions of each repetition's ratio).
3. Scaling: W ∈ {24, 48, 96, 192} × zones ∈ {1, 4, 16} (hvacsim.generators.row_of_rooms),
   a few closed-loop steps per point, the fitted exponent of the per-step time in W × zones
   and a log-log plot.
5. The EnergyPlus plant's step against the controller's on the small office
   (benchmarks/energyplus.py; ``--skip energyplus`` without EnergyPlus).

Writes benchmarks/results/<date>.json, <date>.md (also printed) and <date>-scaling.png.
Part 4 (the chained year through `hvacsim sweep`) is benchmarks/year.py (`make bench-year`).
"""

from __future__ import annotations

import argparse
import cProfile
import datetime as dt
import gc
import io
import json
import logging
import os
import platform
import pstats
import sys
import time
import warnings
from importlib import metadata
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import instrument  # noqa: E402
from hvacsim.scenario import load_scenario  # noqa: E402
from hvacsim.simulate import ClosedLoop  # noqa: E402

PAPER = ROOT / "scenarios" / "paper-occupancy-2.yaml"
RESULTS = ROOT / "benchmarks" / "results"
KINDS = ("hvacsim", "do-mpc", "casadi", "casadi-primal")
HORIZONS = (24, 48, 96, 192)
ZONES = (1, 4, 16, 64)
SCALING_START = "2026-07-15 12:00"  # occupied, hot, mid-price: every constraint in play
TARGETS = {
    "hvacsim_over_do_mpc": 1.0,
    "hvacsim_over_casadi": 1.5,
    "step_over_ipopt": 1.2,
    "scaling_exponent": 1.1,
    # 16 to 64 rooms (part 3)
    "rooms16_step_s": 0.15,
    "rooms16_first_step_s": 3.0,
    "rooms16_day_cost_rel": 0.005,
    "rooms64_step_s": 1.0,
    "scale_exponent": 1.2,
    "scale_over_casadi": 1.2,
    "year_wall_s": 1800.0,
    "energyplus_plant_over_controller": 0.10,
}
log = logging.getLogger("bench")


# ---------------------------------------------------------------------- helpers
def stats(values) -> dict[str, float]:
    a = np.asarray([v for v in values if v is not None], dtype=float)
    if a.size == 0:
        return {}
    return {
        "median": float(np.median(a)),
        "p95": float(np.percentile(a, 95)),
        "max": float(a.max()),
        "mean": float(a.mean()),
        "total": float(a.sum()),
        "n": int(a.size),
    }


def machine() -> dict:
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    versions = {}
    for pkg in ("hvacsim", "pyomo", "cyipopt-wheels", "numpy", "scipy", "casadi", "do-mpc"):
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    import cyipopt  # the build hvacsim imports (hvacsim/__init__.py)

    versions["ipopt (used by hvacsim)"] = ".".join(map(str, cyipopt.IPOPT_VERSION))
    versions["cyipopt (used by hvacsim)"] = str(Path(cyipopt.__file__).parent)
    return {
        "date": dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "host": platform.node(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "cpu": cpu,
        "cores": os.cpu_count(),
        "load_average": list(os.getloadavg()),
        "versions": versions,
        "blas_env": {
            k: os.environ.get(k)
            for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS")
        },
        # the cores this process may run on (taskset), where the platform says
        "cpu_affinity": sorted(os.sched_getaffinity(0))
        if hasattr(os, "sched_getaffinity")
        else None,
    }


def make_controller(kind: str, loop: ClosedLoop):
    """The controller of ``kind`` for a loop (hvacsim's own is already there)."""
    if kind == "hvacsim":
        return loop.controller
    from benchmarks.peers import CasadiEMPC, DoMPCEMPC

    options = dict(loop.scenario.controller.solver.options)
    if kind == "do-mpc":
        return DoMPCEMPC(loop.structure)
    if kind == "casadi":
        return CasadiEMPC(loop.structure, options=options, warm="duals")
    if kind == "casadi-primal":
        return CasadiEMPC(loop.structure, options=options, warm="primal")
    raise ValueError(kind)


def run_loop(kind: str, scenario, n_steps: int | None = None) -> dict:
    """One closed loop of ``scenario`` with the controller ``kind``, timed step by step."""
    gc.collect()
    t0 = time.perf_counter()
    loop = ClosedLoop(scenario)
    loop.controller = make_controller(kind, loop)
    setup = time.perf_counter() - t0
    n = loop.n_steps if n_steps is None else min(n_steps, loop.n_steps)
    steps, cost = [], 0.0
    while loop.k < n:
        times = instrument.new_step()
        t = time.perf_counter()
        rec = loop.advance()
        wall = time.perf_counter() - t
        d = rec.decision
        cost += rec.cost
        steps.append(
            {
                "wall_s": wall,  # the whole closed-loop step: forecast, controller, plant
                "solve_time_s": d.solve_time_s,  # the controller's step
                "solver_time_s": d.solver_time_s,
                "ipopt_time_s": d.ipopt_time_s,
                "iterations": d.iterations,
                "status": d.status,
                "objective": d.objective,
                "split": times.as_dict() if kind == "hvacsim" else None,
            }
        )
    total = time.perf_counter() - t0
    return {
        "kind": kind,
        "total_wall_s": total,
        "setup_s": setup,
        "steps": steps,
        "objective_step0": steps[0]["objective"],
        "day_cost": cost,
        "failed_steps": sum(s["status"].startswith("fallback") for s in steps),
    }


def summarise_run(run: dict) -> dict:
    st = run["steps"]
    out = {
        "total_wall_s": run["total_wall_s"],
        "setup_s": run["setup_s"],
        "step_wall_s": stats(s["wall_s"] for s in st),
        "controller_step_s": stats(s["solve_time_s"] for s in st),
        "solver_call_s": stats(s["solver_time_s"] for s in st),
        "ipopt_time_s": stats(s["ipopt_time_s"] for s in st),
        "iterations": stats(s["iterations"] for s in st),
        "objective_step0": run["objective_step0"],
        "day_cost": run["day_cost"],
        "failed_steps": run["failed_steps"],
    }
    return out


# ---------------------------------------------------------------- part 1 and 2
def paper_day(reps: int, kinds: tuple[str, ...]) -> dict:
    scenario = load_scenario(PAPER)
    runs: dict[str, list[dict]] = {k: [] for k in kinds}
    for r in range(reps):
        order = kinds[r % len(kinds) :] + kinds[: r % len(kinds)]
        for kind in order:
            run = run_loop(kind, scenario)
            runs[kind].append(run)
            print(
                f"  rep {r + 1}/{reps} {kind:<14} {run['total_wall_s']:7.2f} s  "
                f"step-0 objective {run['objective_step0']:.10f}  cost {run['day_cost']:.4f}",
                flush=True,
            )
    # step 0 of hvacsim.export, as a cross-check of the problem the loop solved
    from hvacsim.export import export_problem

    exported = export_problem(scenario, step=0)["objective_value"]
    ref = float(np.median([r["objective_step0"] for r in runs["hvacsim"]]))
    result: dict = {
        "scenario": str(PAPER.relative_to(ROOT)),
        "steps": len(runs["hvacsim"][0]["steps"]),
        "horizon_steps": scenario.horizon_steps,
        "reps": reps,
        "export_objective_step0": exported,
        "implementations": {},
        "ratios": {},
    }
    for kind in kinds:
        rs = runs[kind]
        summ = [summarise_run(r) for r in rs]
        obj0 = [r["objective_step0"] for r in rs]
        result["implementations"][kind] = {
            "total_wall_s": [s["total_wall_s"] for s in summ],
            "total_wall_s_median": float(np.median([s["total_wall_s"] for s in summ])),
            "setup_s_median": float(np.median([s["setup_s"] for s in summ])),
            "step_wall_s_median": float(np.median([s["step_wall_s"]["median"] for s in summ])),
            "controller_step_s_median": float(
                np.median([s["controller_step_s"]["median"] for s in summ])
            ),
            "ipopt_time_s_median": float(np.median([s["ipopt_time_s"]["median"] for s in summ]))
            if summ[0]["ipopt_time_s"]
            else None,
            "iterations_median": float(np.median([s["iterations"]["median"] for s in summ])),
            "iterations_total": [s["iterations"]["total"] for s in summ],
            "ipopt_time_s_total": [s["ipopt_time_s"].get("total") for s in summ],
            "step_wall_s_total": [s["step_wall_s"]["total"] for s in summ],
            "objective_step0": obj0,
            "objective_step0_rel_diff": [(o - ref) / abs(ref) for o in obj0],
            "day_cost": [s["day_cost"] for s in summ],
            "failed_steps": [s["failed_steps"] for s in summ],
            "runs": summ,
        }
    hv = runs["hvacsim"]

    def pairs(kind):
        return [(summarise_run(a), summarise_run(b)) for a, b in zip(hv, runs[kind], strict=True)]

    for kind in kinds:
        if kind == "hvacsim":
            continue
        per_rep = [
            a["total_wall_s"] / b["total_wall_s"] for a, b in zip(hv, runs[kind], strict=True)
        ]
        loop_only = [
            sum(s["wall_s"] for s in a["steps"]) / sum(s["wall_s"] for s in b["steps"])
            for a, b in zip(hv, runs[kind], strict=True)
        ]
        per_step = [
            np.median([s["wall_s"] for s in a["steps"]])
            / np.median([s["wall_s"] for s in b["steps"]])
            for a, b in zip(hv, runs[kind], strict=True)
        ]
        # where the difference comes from: iterations, Ipopt's time per iteration, the rest
        its = [a["iterations"]["total"] / b["iterations"]["total"] for a, b in pairs(kind)]
        per_it = [
            (a["ipopt_time_s"]["total"] / a["iterations"]["total"])
            / (b["ipopt_time_s"]["total"] / b["iterations"]["total"])
            for a, b in pairs(kind)
        ]
        rest = [
            (a["step_wall_s"]["total"] - a["ipopt_time_s"]["total"])
            / (b["step_wall_s"]["total"] - b["ipopt_time_s"]["total"])
            for a, b in pairs(kind)
        ]
        result["ratios"][f"hvacsim/{kind}"] = {
            "iterations": float(np.median(its)),
            "ipopt_time_per_iteration": float(np.median(per_it)),
            "outside_ipopt": float(np.median(rest)),
            "total_wall": float(np.median(per_rep)),
            "total_wall_per_rep": per_rep,
            "steps_only": float(np.median(loop_only)),
            "step_median": float(np.median(per_step)),
        }
    result["hvacsim_detail"] = hvacsim_detail(hv)
    return result


def hvacsim_detail(runs: list[dict]) -> dict:
    """Part 1: per-step statistics (median over repetitions of each step) and the split."""
    n = len(runs[0]["steps"])

    def per_step(key, sub=None):
        vals = []
        for k in range(n):
            xs = [
                (r["steps"][k]["split"][sub] if sub else r["steps"][k][key])
                for r in runs
                if (r["steps"][k]["split"][sub] if sub else r["steps"][k][key]) is not None
            ]
            vals.append(float(np.median(xs)) if xs else None)
        return vals

    wall = per_step("wall_s")
    ctrl = per_step("solve_time_s")
    solver = per_step("solver_time_s")
    ipopt = per_step("ipopt_time_s")
    iters = per_step("iterations")
    split = {f: per_step(None, f) for f in instrument.FIELDS}
    split["session_other"] = [
        s - nb - cs - ir
        for s, nb, cs, ir in zip(
            split["solver_call"],
            split["nlp_build"],
            split["cyipopt_setup"],
            split["ipopt_run"],
            strict=True,
        )
    ]
    split["ipopt_own"] = [
        ir - cb for ir, cb in zip(split["ipopt_run"], split["callbacks"], strict=True)
    ]
    split["controller_other"] = [
        c - (b + ld + ini + sc + ex)
        for c, b, ld, ini, sc, ex in zip(
            ctrl,
            split["build_model"],
            split["data_values"],
            split["start_values"],
            split["solver_call"],
            split["plan_from_values"],
            strict=True,
        )
    ]
    split["loop_other"] = [w - c for w, c in zip(wall, ctrl, strict=True)]
    warm = slice(1, None)
    ratio_ctrl = [c / i for c, i in zip(ctrl, ipopt, strict=True) if i]
    ratio_wall = [w / i for w, i in zip(wall, ipopt, strict=True) if i]
    return {
        "note": "each step's time is the median over the repetitions; step 0 includes the "
        "Pyomo model and PyNumero NLP builds and a cold solve",
        "step0": {
            "wall_s": wall[0],
            "build_model_s": split["build_model"][0],
            "nlp_build_s": split["nlp_build"][0],
            "ipopt_time_s": ipopt[0],
            "iterations": iters[0],
        },
        "step_wall_s": stats(wall),
        "step_wall_s_warm": stats(wall[warm]),
        "controller_step_s": stats(ctrl),
        "solver_call_s": stats(solver),
        "ipopt_time_s": stats(ipopt),
        "iterations": stats(iters),
        "split_total_s": {k: float(np.sum(v)) for k, v in split.items()},
        "split_median_s": {k: float(np.median(v[warm])) for k, v in split.items()},
        "controller_step_over_ipopt": {
            "median_of_ratios": float(np.median(ratio_ctrl)),
            "ratio_of_medians": float(np.median(ctrl) / np.median(ipopt)),
            "ratio_of_totals": float(np.sum(ctrl) / np.sum(ipopt)),
        },
        "loop_step_over_ipopt": {
            "median_of_ratios": float(np.median(ratio_wall)),
            "ratio_of_totals": float(np.sum(wall) / np.sum(ipopt)),
        },
    }


def profile_hvacsim(n_steps: int) -> dict:
    """cProfile of hvacsim's closed loop (not timed): where the time outside Ipopt goes."""
    scenario = load_scenario(PAPER)
    loop = ClosedLoop(scenario)
    loop.advance()  # the builds and the cold solve are not the question
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(n_steps):
        loop.advance()
    prof.disable()
    out = {}
    for key in ("tottime", "cumulative"):
        buf = io.StringIO()
        ps = pstats.Stats(prof, stream=buf).strip_dirs().sort_stats(key)
        ps.print_stats(18)
        text = buf.getvalue()
        start = text.find("   ncalls")
        out[key] = text[start:].rstrip() if start >= 0 else text
    out["steps"] = n_steps
    return out


# ---------------------------------------------------------------------- part 3
def fits(points: list[dict]) -> dict:
    size = np.array([p["size"] for p in points], dtype=float)
    w = np.array([p["horizon_steps"] for p in points], dtype=float)
    z = np.array([p["zones"] for p in points], dtype=float)
    out = {}
    for key in ("step_wall_s", "ipopt_time_s", "step_wall_per_iteration_s"):
        t = np.array([p[key] for p in points], dtype=float)
        slope, icpt = np.polyfit(np.log(size), np.log(t), 1)
        design = np.column_stack([np.ones_like(w), np.log(w), np.log(z)])
        coef, *_ = np.linalg.lstsq(design, np.log(t), rcond=None)
        out[f"fit_{key}"] = {
            "exponent_in_W_x_zones": float(slope),
            "intercept": float(icpt),
            "exponent_in_W": float(coef[1]),
            "exponent_in_zones": float(coef[2]),
        }
    # a fit over the horizon alone, per number of zones
    out["exponent_in_W_by_zones"] = {}
    for zz in sorted(set(z.tolist())):
        sel = z == zz
        if sel.sum() >= 2:
            t = np.array([p["step_wall_s"] for p in points], dtype=float)[sel]
            out["exponent_in_W_by_zones"][str(int(zz))] = float(
                np.polyfit(np.log(w[sel]), np.log(t), 1)[0]
            )
    return out


# ---------------------------------------------------------------------- report
def fmt_s(x) -> str:
    if x is None:
        return "–"
    return f"{x:.3f}" if x < 10 else f"{x:.1f}"


def report(res: dict) -> str:
    m = res["machine"]
    lines = [
        f"# hvacsim benchmark, {m['date'][:10]}",
        "",
        f"Machine: {m['cpu']}, {m['cores']} cores, {m['platform']}, Python {m['python']}; "
        f"load average at start {m['load_average'][0]:.2f}. Versions: "
        + ", ".join(f"{k} {v}" for k, v in m["versions"].items() if v),
        "",
    ]
    pinned = m.get("cpu_affinity")
    if pinned is not None and len(pinned) < (m.get("cores") or 0):
        threads = (m.get("blas_env") or {}).get("OPENBLAS_NUM_THREADS")
        lines += [
            f"Run on core(s) {pinned} only (taskset), OPENBLAS_NUM_THREADS={threads}: the "
            "other core ran other work, so each measurement had one core.",
            "",
        ]
    day = res.get("paper_day")
    if day:
        det = day["hvacsim_detail"]
        impl = day["implementations"]
        lines += [
            f"## 1. The paper day in hvacsim ({day['scenario']}, {day['steps']} steps, "
            f"W = {day['horizon_steps']}, {day['reps']} repetitions)",
            "",
            "Each step's time is the median over the repetitions.",
            "",
            "| quantity | median | p95 | max | total |",
            "|---|---|---|---|---|",
        ]
        for name, key in (
            ("closed-loop step (forecast, controller, plant) [s]", "step_wall_s"),
            ("controller step (Decision.solve_time_s) [s]", "controller_step_s"),
            ("solver call (IpoptSolver.solve) [s]", "solver_call_s"),
            ("Ipopt's own time (ipopt_time_s) [s]", "ipopt_time_s"),
            ("Ipopt iterations", "iterations"),
        ):
            s = det[key]
            lines.append(
                f"| {name} | {fmt_s(s['median'])} | {fmt_s(s['p95'])} | {fmt_s(s['max'])} "
                f"| {fmt_s(s['total'])} |"
            )
        hv_total = impl["hvacsim"]["total_wall_s_median"]
        s0 = det["step0"]
        lines += [
            "",
            f"Total wall time of the day: **{hv_total:.2f} s** (median of the repetitions; "
            f"ClosedLoop construction to the last step). Step 0: {s0['wall_s']:.2f} s, "
            f"of which the Pyomo model {s0['build_model_s']:.2f} s, PyNumero's NLP "
            f"{s0['nlp_build_s']:.2f} s, Ipopt {s0['ipopt_time_s']:.2f} s "
            f"({s0['iterations']:.0f} iterations, cold).",
            "",
            "Split of a warm step (median of steps 1-95) and of the whole day:",
            "",
            "| part | median per step [ms] | day total [s] | share of the day |",
            "|---|---|---|---|",
        ]
        parts = [
            ("model update: data_values", "data_values"),
            ("model update: start_values (warm start)", "start_values"),
            ("solver call: cyipopt problem object", "cyipopt_setup"),
            ("solver call: Ipopt's own time", "ipopt_own"),
            ("solver call: model callbacks (ASL evaluations)", "callbacks"),
            ("solver call: other (bounds, x0, values and duals copied)", "session_other"),
            ("solver call: PyNumero NLP build (step 0)", "nlp_build"),
            ("Pyomo model build (step 0)", "build_model"),
            ("result extraction: plan_from_values", "plan_from_values"),
            ("rest of the controller step", "controller_other"),
            ("rest of the closed-loop step (forecast, plant, record)", "loop_other"),
        ]
        day_total = sum(det["split_total_s"][k] for _, k in parts)
        for name, key in parts:
            lines.append(
                f"| {name} | {1000 * det['split_median_s'][key]:.2f} | "
                f"{det['split_total_s'][key]:.3f} | "
                f"{100 * det['split_total_s'][key] / day_total:.1f} % |"
            )
        r = det["controller_step_over_ipopt"]
        lines += [
            "",
            f"Controller step / Ipopt's own time: median over steps {r['median_of_ratios']:.2f}"
            f" (ratio of medians {r['ratio_of_medians']:.2f}, of totals "
            f"{r['ratio_of_totals']:.2f}); the closed-loop step / Ipopt's own time: "
            f"{det['loop_step_over_ipopt']['median_of_ratios']:.2f}.",
            "",
            "## 2. The same closed loop in do-mpc and plain CasADi",
            "",
            f"Alternated runs, {day['reps']} repetitions; step-0 objective of hvacsim.export: "
            f"{day['export_objective_step0']:.10f}.",
            "",
            "| implementation | day wall [s] (median) | setup [s] | step median [s] "
            "| Ipopt own / step [s] | iterations / step (median) | step-0 objective "
            "| rel. diff to hvacsim | day cost | failed steps |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for kind, d in impl.items():
            rel = max(abs(x) for x in d["objective_step0_rel_diff"])
            lines.append(
                f"| {kind} | {d['total_wall_s_median']:.2f} | {d['setup_s_median']:.2f} | "
                f"{d['step_wall_s_median']:.3f} | {fmt_s(d['ipopt_time_s_median'])} | "
                f"{d['iterations_median']:.0f} | {np.median(d['objective_step0']):.10f} | "
                f"{rel:.1e} | {np.median(d['day_cost']):.4f} | {max(d['failed_steps'])} |"
            )
        lines += [
            "",
            "| ratio | day wall (median of per-repetition ratios) | per repetition "
            "| steps only | median step |",
            "|---|---|---|---|---|",
        ]
        for name, q in day["ratios"].items():
            lines.append(
                f"| {name} | **{q['total_wall']:.2f}** | "
                + ", ".join(f"{x:.2f}" for x in q["total_wall_per_rep"])
                + f" | {q['steps_only']:.2f} | {q['step_median']:.2f} |"
            )
        lines += [
            "",
            "Where the difference comes from (hvacsim / peer, day totals, median over the "
            "repetitions): Ipopt iterations, Ipopt's own time per iteration, and the time of "
            "the closed-loop steps outside Ipopt's own time (model callbacks, data and "
            "solution transfer, forecast, plant).",
            "",
            "| ratio | iterations | Ipopt's own time per iteration | time outside Ipopt |",
            "|---|---|---|---|",
        ]
        for name, q in day["ratios"].items():
            lines.append(
                f"| {name} | {q['iterations']:.2f} | {q['ipopt_time_per_iteration']:.2f} | "
                f"{q['outside_ipopt']:.2f} |"
            )
        lines += [
            "",
            "casadi: warm start from the shifted primal-dual solution with hvacsim's "
            "WARM_OPTIONS; casadi-primal: shifted primal point, Ipopt's default options. "
            "do-mpc: its defaults (its own unshifted warm start).",
        ]
    sc = res.get("scaling")
    if sc:
        lines += [
            "",
            f"## 3. Scaling (hvacsim.generators.row_of_rooms, start {sc['start']}, "
            f"{sc['steps_per_point']} steps per point, step 0 left out)",
            "",
            "| W | zones | nodes | nonzeros of A (plant / prediction) | W×zones | step [s] "
            "| Ipopt own [s] | iterations | first step [s] | of which builds [s] |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for p in sc["points"]:
            lines.append(
                f"| {p['horizon_steps']} | {p['zones']} | {p['nodes']} | {p['a_nonzeros']} / "
                f"{p.get('a_prediction_nonzeros', p['a_entries_above_1e-12'])} | {p['size']} | "
                f"{p['step_wall_s']:.3f} | {p['ipopt_time_s']:.3f} | {p['iterations']:.0f} | "
                f"{p['first_step_s']:.2f} | {p['first_step_build_s']:.2f} |"
            )
        f, g = sc["fit_step_wall_s"], sc["fit_ipopt_time_s"]
        h = sc["fit_step_wall_per_iteration_s"]
        lines += [
            "",
            f"Fitted exponent of the per-step time in W × zones: "
            f"**{f['exponent_in_W_x_zones']:.2f}** (Ipopt's own time: "
            f"{g['exponent_in_W_x_zones']:.2f}; time per iteration: "
            f"{h['exponent_in_W_x_zones']:.2f}, in W {h['exponent_in_W']:.2f}, in zones "
            f"{h['exponent_in_zones']:.2f}). Two-variable fit t ∝ W^a · zones^b: "
            f"a = {f['exponent_in_W']:.2f}, b = {f['exponent_in_zones']:.2f}. "
            "Exponent in W alone: "
            + ", ".join(f"{k} zones {v:.2f}" for k, v in sc["exponent_in_W_by_zones"].items())
            + f". Plot: {sc.get('plot', '')}",
        ]
    if res.get("scale"):
        from benchmarks import scale

        lines += ["", *scale.report(res["scale"])]
    tg = res.get("targets")
    if tg:
        lines += ["", "## Targets", "", "| target | measured | met |", "|---|---|---|"]
        for t in tg:
            lines.append(f"| {t['target']} | {t['measured']} | {t['met']} |")
    if res.get("energyplus"):
        from benchmarks import energyplus

        lines += ["", energyplus.report(res["energyplus"])]
    reasons = why(res)
    if res.get("scale"):
        from benchmarks import scale

        reasons += scale.why(res["scale"])
    if reasons:
        lines += ["", "## Why the missed targets are missed", "", *reasons]
    prof = res.get("profile")
    if prof:
        lines += [
            "",
            f"## Profile of hvacsim ({prof['steps']} warm steps of the paper day, cProfile, "
            "top by own time)",
            "",
            "```",
            prof["tottime"],
            "```",
        ]
    return "\n".join(lines) + "\n"


def why(res: dict) -> list[str]:
    """The measured reasons for each missed target (bullets of the report)."""
    out = []
    missed = {t["target"].split(" ≤")[0].split(" <")[0] for t in res.get("targets", [])}
    missed = {
        t
        for t in missed
        if any(r["met"] == "no" and r["target"].startswith(t) for r in res["targets"])
    }
    day = res.get("paper_day")
    if day and "hvacsim / plain CasADi" in missed:
        q = day["ratios"].get("hvacsim/casadi")
        if q:
            ipopt = res.get("machine", {}).get("versions", {}).get("ipopt (used by hvacsim)")
            build = (
                f"Both run the same Ipopt {ipopt} build (hvacsim's cyipopt is built against "
                "CasADi's Ipopt by `make install`), so the time per iteration differs by what "
                "each hands Ipopt: hvacsim's NLP carries the data as fixed variables and keeps "
                "grid power and x_0 as variables, so it is larger before Ipopt removes the "
                "fixed ones. "
                if ipopt == "3.14.19"
                else f"hvacsim runs Ipopt {ipopt}, CasADi its own 3.14.19 build, which "
                "`benchmarks/ipopt_builds.py` measures 2-3× faster on the same NLP; "
                "`make install` builds cyipopt against CasADi's Ipopt to remove that gap. "
            )
            out.append(
                f"- **hvacsim / CasADi**: hvacsim needs {q['iterations']:.2f}× the Ipopt "
                f"iterations, {q['ipopt_time_per_iteration']:.2f}× Ipopt's own time per "
                f"iteration and {q['outside_ipopt']:.2f}× the time outside Ipopt. "
                + build
                + "Outside Ipopt, CasADi evaluates compiled SX functions while hvacsim's "
                "callbacks go through the AMPL solver library, which also differentiates "
                "with respect to the fixed data (next item)."
            )
    if day and "controller step" in missed:
        m = day["hvacsim_detail"]["split_median_s"]
        parts = [
            ("model callbacks", "callbacks"),
            ("plan_from_values", "plan_from_values"),
            ("start_values", "start_values"),
            ("data_values", "data_values"),
            ("cyipopt problem object", "cyipopt_setup"),
            ("bounds/x0/values/duals copies", "session_other"),
        ]
        total = sum(m[k] for _, k in parts) + m["controller_other"]
        out.append(
            f"- **controller step / Ipopt's own time**: a warm step spends "
            f"{1000 * total:.1f} ms outside Ipopt's own {1000 * m['ipopt_own']:.1f} ms: "
            + ", ".join(f"{name} {1000 * m[k]:.1f} ms" for name, k in parts)
            + ". The model callbacks are the AMPL solver library's own evaluations of f, "
            "∇f, g, its Jacobian and the Hessian (hvacsim's wrapper around them adds about "
            "14 µs per iteration). The library also differentiates with respect to the "
            "data, which are variables of the NLP so that it is built once (the callbacks "
            "drop those entries before Ipopt sees them). The profile below shows the rest."
        )
    sc = res.get("scaling")
    if sc and "per-step time exponent in W × zones" in missed:
        h = sc["fit_step_wall_per_iteration_s"]
        its = [p["iterations"] for p in sc["points"]]
        nnz = sorted(
            {
                (p["zones"], p["nodes"], p.get("a_prediction_nonzeros", p["a_nonzeros"]))
                for p in sc["points"]
            }
        )
        out.append(
            f"- **scaling**: the time per Ipopt iteration grows as W^{h['exponent_in_W']:.2f}"
            f" · zones^{h['exponent_in_zones']:.2f}. The prediction model keeps "
            + ", ".join(f"{z} zones: {n} nodes, {a} nonzeros of A" for z, n, a in nnz)
            + " (controller.prune_below; the plant's A is dense). Ipopt's own time per "
            "iteration and per unit of W × zones still grows with the zones: "
            + ", ".join(f"{z} zones {1e6 * t:.0f} µs" for z, t in _ipopt_per_iteration_and_unit(sc))
            + " at the largest common W. That is MUMPS factorising a KKT matrix coupled along "
            "the window and along the row at once, like a two-dimensional grid, whose fill "
            "and work grow faster than its size (for a grid graph at least as N log N and "
            "N^1.5 whatever the elimination order). The warm iterations also vary with "
            f"the point ({min(its):.0f} to {max(its):.0f} here), which the per-step fit "
            "includes."
        )
    year = res.get("year")
    if year and "chained year" in missed:
        out.append(
            f"- **chained year**: {year['wall_time_s'] / 60:.1f} min, "
            f"{year['wall_time_s'] / year['days']:.1f} s per day. A chain runs its cases in "
            "order (each day starts from the previous day's final state), so the "
            f"{year['workers']} workers cannot overlap; under 30 min needs ≤ 4.9 s per day, "
            f"{100 * 1800 / year['wall_time_s']:.0f} % of what a day takes in the sweep."
        )
    return out


def _ipopt_per_iteration_and_unit(sc: dict) -> list[tuple[int, float]]:
    """(zones, Ipopt's own time per iteration and per W × zones) at the largest W that
    every zone count has."""
    pts = sc["points"]
    zones = sorted({p["zones"] for p in pts})
    by_zone = [{p["horizon_steps"] for p in pts if p["zones"] == z} for z in zones]
    common = set.intersection(*by_zone)
    w = max(common)
    out = []
    for z in zones:
        (p,) = [p for p in pts if p["zones"] == z and p["horizon_steps"] == w]
        out.append((z, p["ipopt_time_s"] / max(1.0, p["iterations"]) / p["size"]))
    return out


def targets(res: dict) -> list[dict]:
    out = []
    day = res.get("paper_day")

    def row(name, value, limit, fmt="{:.2f}"):
        if value is None:
            out.append({"target": name, "measured": "not measured", "met": "–"})
            return
        met = value <= limit
        over = 100 * (value / limit - 1)
        close = abs(over) < 2  # near the limit: enough digits to tell
        shown = f"{value:.4f}" if close and fmt == "{:.2f}" else fmt.format(value)
        miss = "" if met else f" (missed by {over:.{1 if over < 10 else 0}f} %)"
        out.append({"target": name, "measured": shown + miss, "met": "yes" if met else "no"})

    if day:
        r = day["ratios"]
        row(
            "hvacsim / do-mpc ≤ 1.0 (paper day)",
            r.get("hvacsim/do-mpc", {}).get("total_wall"),
            TARGETS["hvacsim_over_do_mpc"],
        )
        cas = [r[k]["total_wall"] for k in ("hvacsim/casadi", "hvacsim/casadi-primal") if k in r]
        # against the faster CasADi variant: the larger ratio
        row("hvacsim / plain CasADi ≤ 1.5", max(cas) if cas else None, 1.5)
        row(
            "controller step ≤ 1.2 × Ipopt's own time (median)",
            day["hvacsim_detail"]["controller_step_over_ipopt"]["median_of_ratios"],
            TARGETS["step_over_ipopt"],
        )
    sc = res.get("scaling")
    if sc:
        row(
            "per-step time exponent in W × zones ≤ 1.1",
            sc["fit_step_wall_s"]["exponent_in_W_x_zones"],
            TARGETS["scaling_exponent"],
        )
    sc3 = res.get("scale")
    if sc3:
        from benchmarks import scale

        for name, value, limit, fmt in scale.target_rows(sc3, TARGETS):
            row(name, value, limit, fmt)
    ep = res.get("energyplus")
    if ep:
        row(
            "EnergyPlus plant step < 10 % of the controller step (small office)",
            100 * ep["plant_over_controller"],
            100 * TARGETS["energyplus_plant_over_controller"],
            fmt="{:.2f} %",
        )
    year = latest_year(res)
    if year is not None and year.get("kind") == "one run" and year.get("duration") == "1y":
        row(
            f"a year as one run < 30 min (`make bench-year`, {year['date'][:10]}, "
            f"{year['scenario']})",
            year["wall_time_s"] / 60.0,
            TARGETS["year_wall_s"] / 60.0,
            fmt="{:.1f} min",
        )
    elif year is not None and year.get("days") == 365:
        row(
            f"chained year < 30 min (`make bench-year --chain`, {year['date'][:10]})",
            year["wall_time_s"] / 60.0,
            TARGETS["year_wall_s"] / 60.0,
            fmt="{:.1f} min",
        )
    else:
        out.append({"target": "a year < 30 min", "measured": "see `make bench-year`", "met": "–"})
    return out


def latest_year(res: dict) -> dict | None:
    """The newest part-4 result (benchmarks/results/*-year.json), if any."""
    found = []
    for f in RESULTS.glob("*-year.json"):  # the newest by the time it records, not its name
        try:
            found.append(json.loads(f.read_text()))
        except (OSError, ValueError):
            continue
    if not found:
        return None
    year = max(found, key=lambda y: str(y.get("date", "")))
    keys = ("date", "kind", "scenario", "duration", "days", "workers", "wall_time_s")
    res["year"] = {k: year.get(k) for k in keys}
    return year


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=3, help="alternated repetitions (≥ 3)")
    ap.add_argument("--grid-steps", type=int, default=6, help="closed-loop steps per point")
    ap.add_argument("--horizons", type=int, nargs="+", default=list(HORIZONS))
    ap.add_argument("--zones", type=int, nargs="+", default=list(ZONES))
    ap.add_argument(
        "--configs",
        nargs="+",
        default=["full", "reduced"],
        choices=["full", "reduced", "staged"],
        help="part 3's configurations (benchmarks/scale.py's CONFIGS; staged: not by default)",
    )
    ap.add_argument("--day-zones", type=int, default=16, help="rooms of part 3's day")
    ap.add_argument("--profile-steps", type=int, default=24)
    ap.add_argument(
        "--skip",
        nargs="*",
        default=[],
        choices=["day", "scaling", "scale-day", "profile", "energyplus"],
    )
    ap.add_argument("--energyplus-steps", type=int, default=32, help="part 5's steps")
    ap.add_argument("--kinds", nargs="+", default=list(KINDS), choices=list(KINDS))
    ap.add_argument("--out", type=Path, default=RESULTS)
    ap.add_argument("--tag", default=None, help="file name stem (default: today's date)")
    ap.add_argument(
        "--report",
        type=Path,
        default=None,
        help="only rewrite the markdown of an earlier results JSON (with the newest year)",
    )
    args = ap.parse_args(argv)
    if args.report is not None:
        res = json.loads(args.report.read_text())
        res["targets"] = targets(res)
        args.report.write_text(json.dumps(res, indent=1, default=float) + "\n")
        md = report(res)
        args.report.with_suffix(".md").write_text(md)
        print(md)
        return 0
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    warnings.filterwarnings("ignore", module="do_mpc")
    kinds = tuple(args.kinds)
    if "hvacsim" not in kinds:
        kinds = ("hvacsim", *kinds)
    instrument.install()
    res: dict = {"machine": machine(), "args": {k: str(v) for k, v in vars(args).items()}}
    args.out.mkdir(parents=True, exist_ok=True)
    stem = args.tag or dt.date.today().isoformat()
    t0 = time.perf_counter()
    if "day" not in args.skip:
        print(f"[1-2] paper day: {', '.join(kinds)}, {args.reps} alternated repetitions")
        res["paper_day"] = paper_day(args.reps, kinds)
    if "profile" not in args.skip:
        print(f"[1] cProfile of {args.profile_steps} warm hvacsim steps")
        res["profile"] = profile_hvacsim(args.profile_steps)
    if "scaling" not in args.skip:
        from benchmarks import scale

        print(
            f"[3] scaling: W {args.horizons} × zones {args.zones}, {args.grid_steps} steps, "
            f"configurations {args.configs}, each against CasADi"
        )
        res["scale"] = scale.grid(args.horizons, args.zones, args.grid_steps, args.configs)
        png = args.out / f"{stem}-scaling.png"
        scale.plot(res["scale"], png)
        res["scale"]["plot"] = str(png.relative_to(ROOT)) if png.is_relative_to(ROOT) else str(png)
        if "scale-day" not in args.skip:
            print(f"[3] a day of {args.day_zones} rooms, W = 96: {args.configs}")
            res["scale"]["day"] = scale.day(args.day_zones, configs=args.configs)
            res["scale"]["day_zones"] = args.day_zones
    if "energyplus" not in args.skip:
        from benchmarks import energyplus

        print(f"[5] EnergyPlus plant against the controller: {args.energyplus_steps} steps")
        res["energyplus"] = energyplus.measure(args.energyplus_steps)
    res["targets"] = targets(res)
    res["machine"]["load_average_end"] = list(os.getloadavg())
    res["bench_wall_s"] = time.perf_counter() - t0
    (args.out / f"{stem}.json").write_text(json.dumps(res, indent=1, default=float) + "\n")
    md = report(res)
    (args.out / f"{stem}.md").write_text(md)
    print()
    print(md)
    print(f"wrote {args.out / (stem + '.json')} and {stem}.md ({res['bench_wall_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
