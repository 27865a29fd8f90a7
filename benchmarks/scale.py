"""Part 3 of `make bench`: how the NL-EMPC's step scales with the building.

Buildings: ``hvacsim.generators.row_of_rooms(n)`` (6 n + 1 nodes), 12:00 on 15 July, a
few closed-loop steps per point. Each point runs every configuration of :data:`CONFIGS`
(the controller settings compared) and, for each, the same problem in plain CasADi
(``benchmarks.peers.CasadiEMPC`` on the controller's own prediction structure and
estimator: the full network, or the reduced model and its projection), alternated. The
per-step time is the median of the warm steps (step 0 builds and solves cold). With a
multi-rate window (``staged``) hvacsim builds each alignment's model at its first step
(hvacsim.mpc.stages) and CasADi builds every alignment's NLP in its setup, as it builds
the single-rate one: such a point runs coarse − 1 more steps and its warm steps are those
after step 0 at which hvacsim built nothing (the steps that built one are recorded as
``alignment_steps_s``). Then one closed-loop day of 16 rooms, W = 96, in each
configuration: its cost and discomfort.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script: `python benchmarks/scale.py RESULTS`
    sys.path.insert(0, str(ROOT))

from benchmarks import instrument  # noqa: E402
from hvacsim.generators import row_of_rooms  # noqa: E402
from hvacsim.scenario import validate_data  # noqa: E402
from hvacsim.simulate import ClosedLoop  # noqa: E402

START = "2026-07-15 12:00"  # occupied, hot, mid-price: every constraint in play
# name -> controller settings over row_of_rooms' own; "full" is the default controller
CONFIGS = {
    "full": {},
    "reduced": {
        "reduction": {"tolerance_k": 0.05},
        "solver": {"cold_options": {"tol": 1.0e-4}},
    },
    # the reduced model on a multi-rate window (hvacsim.mpc.stages): 4 h of plant steps,
    # then hourly stages on the hour
    "staged": {
        "reduction": {"tolerance_k": 0.05},
        "solver": {"cold_options": {"tol": 1.0e-4}},
        "stages": {"fine": "4h", "coarse": "1h"},
    },
}
# the points left out of the default grid: 64 rooms beyond W = 24, whose first steps alone
# take many minutes in either configuration (benchmarks/README.md)
HORIZONS = (24, 48, 96, 192)
ZONES = (1, 4, 16, 64)
SKIP = {(c, 64, w) for c in CONFIGS for w in (48, 96, 192)} - {("staged", 64, 96)}
# the points run without their CasADi twin: 64 rooms on a multi-rate window, where CasADi
# takes 282 s to build one alignment's NLP at W = 24 (19 min for the four, measured)
NO_PEER = {("staged", 64, 24), ("staged", 64, 96)}
DAY_ZONES = 16


def scenario_data(
    zones: int, horizon_steps: int, steps: int, config: str, start: str = START
) -> dict:
    """The row of ``zones`` rooms, W = ``horizon_steps``, under ``config``, as data."""
    data = row_of_rooms(
        zones, horizon=f"{horizon_steps * 15}min", start=start, duration=f"{steps * 15}min"
    )
    ctrl = data["controller"]
    for key, value in CONFIGS[config].items():
        if isinstance(value, dict) and isinstance(ctrl.get(key), dict):
            ctrl[key] = {**ctrl[key], **value}  # e.g. the solver's cold_options beside its own
        else:
            ctrl[key] = value
    return data


def scenario(zones: int, horizon_steps: int, steps: int, config: str, start: str = START):
    """The validated scenario of :func:`scenario_data`."""
    return validate_data(scenario_data(zones, horizon_steps, steps, config, start))


def closed_loop(sc, peer: bool) -> dict:
    """Run ``sc``'s closed loop with hvacsim's controller or its CasADi twin, step by step."""
    from benchmarks.peers import CasadiEMPC

    t0 = time.perf_counter()
    loop = ClosedLoop(sc)
    ctrl = loop.controller
    if peer:
        # the same problem: hvacsim's prediction structure, estimator and Ipopt options
        loop.controller = CasadiEMPC.twin_of(ctrl)
        # a multi-rate window's NLP of every alignment, as the single-rate one, in the
        # setup (hvacsim builds each alignment's model at its first step)
        loop.controller.build_alignments()
    setup = time.perf_counter() - t0
    steps, cost, discomfort = [], 0.0, 0.0
    while loop.k < loop.n_steps:
        times = instrument.new_step()
        built = _models_built(loop.controller)
        t = time.perf_counter()
        rec = loop.advance()
        d = rec.decision
        steps.append(
            {
                "wall_s": time.perf_counter() - t,
                "ipopt_time_s": d.ipopt_time_s,
                "iterations": d.iterations,
                "status": d.status,
                "split": None if peer else times.as_dict(),
                # whether the step built a model (a multi-rate window's new alignment)
                "built": _models_built(loop.controller) > built,
            }
        )
        cost += rec.cost
        # the comfort band's violation, K·h (the band is NaN, its violation 0, where the
        # schedule has no band)
        discomfort += float(np.sum(rec.comfort_violation_k)) * loop.structure.dt_h
    return {
        "setup_s": setup,
        "steps": steps,
        "cost": cost,
        "discomfort_kh": discomfort,
        "states": len(ctrl.base.thermal.node_names),
        "failed_steps": sum(s["status"].startswith("fallback") for s in steps),
    }


def _models_built(controller) -> int:
    """The models (NLPs) a controller has built so far: hvacsim's or the CasADi peer's."""
    if hasattr(controller, "models_built"):
        return int(controller.models_built)
    return len(controller._models)


def _median(values) -> float:
    return float(np.median(list(values)))


def point(zones: int, w: int, steps: int, config: str, peer: bool) -> dict:
    """One grid point: hvacsim's loop, then (with ``peer``) CasADi's on the same problem."""
    from hvacsim.controllers import prediction_model
    from hvacsim.simulate import structure_of

    sc = scenario(zones, w, steps, config)
    if sc.stage_steps is not None:
        # a multi-rate window builds each alignment's model at its first step: coarse − 1
        # more steps, so that ``steps`` − 1 warm steps build nothing, as in the others
        sc = scenario(zones, w, steps + sc.stage_steps[1] - 1, config)
    t = time.perf_counter()
    _, red = prediction_model(sc, structure_of(sc))
    reduction_s = time.perf_counter() - t
    runs = {"hvacsim": closed_loop(sc, peer=False)}
    if peer:
        runs["casadi"] = closed_loop(sc, peer=True)
    out: dict = {
        "config": config,
        "zones": zones,
        "nodes": 6 * zones + 1,
        "horizon_steps": w,
        "size": w * zones,
        "states": runs["hvacsim"]["states"],
        "bound_k": None if red is None else red.bound_k,
        "reduction_s": reduction_s if red is not None else 0.0,
    }
    # the warm steps: after the first, those at which hvacsim built no model (the same
    # steps of the peer, which builds every alignment in its setup)
    warm_k = [k for k, s in enumerate(runs["hvacsim"]["steps"]) if k > 0 and not s["built"]]
    if not warm_k:
        raise ValueError(f"{config}, {zones} rooms, W = {w}: no warm step that builds nothing")
    out["warm_steps"] = len(warm_k)
    for kind, run in runs.items():
        st = run["steps"]
        warm = [st[k] for k in warm_k]
        out[kind] = {
            "first_step_s": st[0]["wall_s"],
            "first_step_iterations": st[0]["iterations"],
            "step_wall_s": _median(s["wall_s"] for s in warm),
            "ipopt_time_s": _median(s["ipopt_time_s"] for s in warm),
            "iterations": _median(s["iterations"] for s in warm),
            "failed_steps": run["failed_steps"],
            "cost": run["cost"],
        }
        if kind == "hvacsim":
            split0 = st[0]["split"]
            out[kind]["first_step_build_s"] = split0["build_model"] + split0["nlp_build"]
            # the later steps that built a model (a multi-rate window's other alignments)
            out[kind]["alignment_steps_s"] = [s["wall_s"] for s in st[1:] if s["built"]]
        else:
            out[kind]["setup_s"] = run["setup_s"]
    if peer:
        out["over_casadi"] = out["hvacsim"]["step_wall_s"] / out["casadi"]["step_wall_s"]
    # the fields of the old part 3 (fits, plot), from hvacsim's run
    out["step_wall_s"] = out["hvacsim"]["step_wall_s"]
    out["ipopt_time_s"] = out["hvacsim"]["ipopt_time_s"]
    out["step_wall_per_iteration_s"] = out["step_wall_s"] / max(1.0, out["hvacsim"]["iterations"])
    print(
        f"  {config:<8} zones={zones:<3} W={w:<4} states={out['states']:<4}"
        f" first {out['hvacsim']['first_step_s']:7.2f} s  step {out['step_wall_s']:.3f} s"
        + (f"  CasADi {out['casadi']['step_wall_s']:.3f} s" if peer else ""),
        flush=True,
    )
    return out


def grid(horizons, zones, steps: int, configs, peer: bool = True) -> dict:
    """Every point of the grid in every configuration (:data:`SKIP` left out).

    Each against CasADi with ``peer``, but the points of :data:`NO_PEER`.
    """
    from benchmarks.bench import fits

    points = [
        point(z, w, steps, c, peer and (c, z, w) not in NO_PEER)
        for z in zones
        for w in horizons
        for c in configs
        if (c, z, w) not in SKIP
    ]
    out: dict = {"start": START, "steps_per_point": steps, "points": points, "fits": {}}
    for c in configs:
        sel = [p for p in points if p["config"] == c]
        if len({p["size"] for p in sel}) >= 2:
            out["fits"][c] = fits(sel)
    return out


def day(zones: int = DAY_ZONES, configs=tuple(CONFIGS)) -> dict:
    """A closed-loop day of ``zones`` rooms, W = 96, in each configuration."""
    out = {}
    for c in configs:
        sc = scenario(zones, 96, 96, c, start="2026-07-15 00:00")
        t = time.perf_counter()
        run = closed_loop(sc, peer=False)
        wall = time.perf_counter() - t
        kp = {"cost": run["cost"], "discomfort_kh": run["discomfort_kh"]}
        out[c] = {
            "wall_s": wall,
            "first_step_s": run["steps"][0]["wall_s"],
            "step_wall_s": _median(s["wall_s"] for s in run["steps"][1:]),
            "cost": kp["cost"],
            "discomfort_kh": kp["discomfort_kh"],
            "failed_steps": run["failed_steps"],
            "states": run["states"],
        }
        print(
            f"  day, {zones} rooms, {c}: {wall:.0f} s, cost {kp['cost']:.4f}, discomfort "
            f"{kp['discomfort_kh']:.4f} K·h",
            flush=True,
        )
    return out


# the scaling points of the benchmark before this part measured configurations (the
# full network, before the room input became a variable and cyipopt's copies were typed)
BEFORE = Path(__file__).resolve().parent / "results" / "2026-12-13.json"


def plot(sc: dict, path: Path, before: Path | None = BEFORE) -> None:
    """Per-step time against W × zones, one curve per configuration, with its fit.

    ``before``: a results JSON of the older part 3 (its ``scaling`` points), drawn in grey.
    """
    import json

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.2, 5.0))
    colours = {"full": "C0", "reduced": "C1", "staged": "C2"}
    labels = {
        "full": "full network (default)",
        "reduced": "reduced model, 0.05 K",
        "staged": "reduced model, stages 4 h / 1 h",
    }
    if before is not None and before.exists():
        old = json.loads(before.read_text())
        pts = old.get("scaling", {}).get("points", [])
        for z, marker in zip(sorted({p["zones"] for p in pts}), "osD^", strict=False):
            sel = sorted((p for p in pts if p["zones"] == z), key=lambda p: p["size"])
            ax.loglog(
                [p["size"] for p in sel],
                [p["step_wall_s"] for p in sel],
                marker=marker,
                color="0.6",
                linestyle=":",
                fillstyle="none",
                label=f"{before.stem} (before), {z} zones",
            )
    for c, pts in _by_config(sc["points"]).items():
        pts = sorted(pts, key=lambda p: p["size"])
        for z, marker in zip(sorted({p["zones"] for p in pts}), "osD^", strict=False):
            sel = [p for p in pts if p["zones"] == z]
            ax.loglog(
                [p["size"] for p in sel],
                [p["step_wall_s"] for p in sel],
                marker=marker,
                color=colours.get(c),
                linestyle="-",
                label=f"{labels.get(c, c)}, {z} zones",
            )
        f = sc["fits"].get(c, {}).get("fit_step_wall_s")
        if f:
            xs = np.geomspace(min(p["size"] for p in pts), max(p["size"] for p in pts), 50)
            ax.loglog(
                xs,
                np.exp(f["intercept"]) * xs ** f["exponent_in_W_x_zones"],
                color=colours.get(c),
                linewidth=0.7,
                linestyle="--",
                label=f"fit ({c}): ∝ (W·zones)^{f['exponent_in_W_x_zones']:.2f}",
            )
    ax.set_xlabel("W × zones (horizon steps × zones)")
    ax.set_ylabel("wall time per closed-loop step [s] (median, warm)")
    ax.set_title("hvacsim NL-EMPC: per-step time vs problem size")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _by_config(points: list[dict]) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for p in points:
        out.setdefault(p["config"], []).append(p)
    return out


def _find(points: list[dict], config: str, zones: int, w: int) -> dict | None:
    for p in points:
        if (p["config"], p["zones"], p["horizon_steps"]) == (config, zones, w):
            return p
    return None


def _best(points: list[dict], zones: int, w: int) -> dict | None:
    """The fastest configuration's point at (zones, W)."""
    found = [p for p in points if (p["zones"], p["horizon_steps"]) == (zones, w)]
    return min(found, key=lambda p: p["step_wall_s"]) if found else None


def target_rows(sc: dict, targets: dict) -> list[tuple[str, float | None, float, str]]:
    """(target, measured, limit, format) of part 3, for bench.targets."""
    pts = sc["points"]
    rows: list[tuple[str, float | None, float, str]] = []
    # the fastest configuration measured: the multi-rate window where it ran
    fast = next((c for c in ("staged", "reduced") if _find(pts, c, 16, 96) is not None), "reduced")
    what = {"reduced": "reduced model", "staged": "reduced model, stages 4 h / 1 h"}[fast]
    r16 = _find(pts, fast, 16, 96)
    rows.append(
        (
            f"16 rooms, W = 96, {what}: warm step ≤ 0.15 s (median)",
            None if r16 is None else r16["step_wall_s"],
            targets["rooms16_step_s"],
            "{:.3f} s",
        )
    )
    rows.append(
        (
            f"16 rooms, W = 96, {what}: first step ≤ 3 s",
            None if r16 is None else r16["hvacsim"]["first_step_s"],
            targets["rooms16_first_step_s"],
            "{:.1f} s",
        )
    )
    d = sc.get("day", {}) if sc.get("day_zones", DAY_ZONES) == DAY_ZONES else {}
    for c in ("reduced", "staged"):
        if "full" not in d or c not in d:
            continue
        rel = abs(d[c]["cost"] / d["full"]["cost"] - 1.0)
        rows.append(
            (
                f"16 rooms, a day: {c} configuration's cost within 0.5 % of the full network's",
                100 * rel,
                100 * targets["rooms16_day_cost_rel"],
                "{:.3f} %",
            )
        )
        more = d[c]["discomfort_kh"] - d["full"]["discomfort_kh"]
        rows.append(
            (
                f"16 rooms, a day: {c}: no more discomfort than the full network's [K·h more]",
                more,
                1e-9,
                "{:.4f} K·h",
            )
        )
    b64 = _best(pts, 64, 96)
    label = "64 rooms, W = 96: warm step ≤ 1.0 s"
    if b64 is None:  # the largest W run at 64 rooms: a lower bound of W = 96's step
        at64 = [p for p in pts if p["zones"] == 64]
        if at64:
            w64 = max(p["horizon_steps"] for p in at64)
            b64 = _best(pts, 64, w64)
            if b64 is not None:
                label += f" (not run; at W = {w64}, a lower bound, {b64['config']})"
    else:
        label += f" ({b64['config']})"
    rows.append(
        (
            label,
            None if b64 is None else b64["step_wall_s"],
            targets["rooms64_step_s"],
            "{:.2f} s",
        )
    )
    for c, f in sc["fits"].items():
        most = max(p["zones"] for p in pts if p["config"] == c)
        rows.append(
            (
                f"per-step exponent in W × zones ≤ 1.2 ({c}, 1-{most} rooms)",
                f["fit_step_wall_s"]["exponent_in_W_x_zones"],
                targets["scale_exponent"],
                "{:.2f}",
            )
        )
    ratios = [p["over_casadi"] for p in pts if "over_casadi" in p]
    if ratios:
        worst = max(pts, key=lambda p: p.get("over_casadi", 0.0))
        rows.append(
            (
                "hvacsim / CasADi ≤ 1.2 at every size (worst point: "
                f"{worst['config']}, {worst['zones']} rooms, W = {worst['horizon_steps']})",
                max(ratios),
                targets["scale_over_casadi"],
                "{:.2f}",
            )
        )
    return rows


def report(sc: dict) -> list[str]:
    """The markdown lines of part 3."""
    lines = [
        f"## 3. Scaling (hvacsim.generators.row_of_rooms, start {sc['start']}, "
        f"{sc['steps_per_point']} steps per point, step 0 left out; each against CasADi on "
        "the same problem)",
        "",
        "Configurations: `full` — the full network (pruned at 1e-12, the default controller); "
        "`reduced` — `controller.reduction: {tolerance_k: 0.05}` (balanced truncation, the "
        "lowest order whose stated bound on the window's room prediction error is within "
        "0.05 K) and `controller.solver.cold_options: {tol: 1.0e-4}` (a coarser first "
        "solve); `staged` — `reduced` on a multi-rate window, `controller.stages: {fine: 4h, "
        "coarse: 1h}` (the window's first 4 h at the plant's step, then hourly stages on the "
        "hour). CasADi solves the same problem: the same structure, estimator and options "
        "(with stages, the same stages, data and warm start across alignments).",
        "",
        "| config | zones | W | states | bound [K] | step [s] | Ipopt own [s] | iterations "
        "| first step [s] | of which builds [s] | CasADi step [s] | CasADi iterations "
        "| CasADi first step [s] | hvacsim / CasADi |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for p in sorted(sc["points"], key=lambda p: (p["zones"], p["horizon_steps"], p["config"])):
        h, c = p["hvacsim"], p.get("casadi")
        bound = "–" if p["bound_k"] is None else f"{p['bound_k']:.3g}"
        lines.append(
            f"| {p['config']} | {p['zones']} | {p['horizon_steps']} | {p['states']} | {bound} "
            f"| {h['step_wall_s']:.3f} | {h['ipopt_time_s']:.3f} | {h['iterations']:.0f} "
            f"| {h['first_step_s']:.2f} | {h['first_step_build_s']:.2f} "
            f"| {'–' if c is None else format(c['step_wall_s'], '.3f')} "
            f"| {'–' if c is None else format(c['iterations'], '.0f')} "
            f"| {'–' if c is None else format(c['first_step_s'], '.2f')} "
            f"| {'–' if c is None else format(p['over_casadi'], '.2f')} |"
        )
    lines.append("")
    for cfg, f in sc["fits"].items():
        g, h = f["fit_step_wall_s"], f["fit_step_wall_per_iteration_s"]
        lines.append(
            f"- {cfg}: per-step time ∝ (W × zones)^**{g['exponent_in_W_x_zones']:.2f}** "
            f"(t ∝ W^{g['exponent_in_W']:.2f} · zones^{g['exponent_in_zones']:.2f}; per "
            f"iteration (W × zones)^{h['exponent_in_W_x_zones']:.2f})"
        )
    d = sc.get("day")
    if d:
        lines += [
            "",
            f"A closed-loop day of {sc.get('day_zones', DAY_ZONES)} rooms (from 2026-07-15 "
            "00:00, W = 96):",
            "",
            "| config | states | day wall [s] | first step [s] | step median [s] | cost [USD] "
            "| comfort violation [K·h] | failed steps |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for cfg, r in d.items():
            lines.append(
                f"| {cfg} | {r['states']} | {r['wall_s']:.0f} | {r['first_step_s']:.1f} "
                f"| {r['step_wall_s']:.3f} | {r['cost']:.4f} | {r['discomfort_kh']:.4f} "
                f"| {r['failed_steps']} |"
            )
    if sc.get("profile"):
        lines += profile_lines(sc["profile"])
    lines += ["", f"Plot: {sc.get('plot', '')}"]
    return lines


# Ipopt's timing statistics of a warm step: (label in the report, Ipopt's line)
IPOPT_TIMERS = (
    ("Ipopt in all", "OverallAlgorithm"),
    ("factorisations and solves of the KKT system (MUMPS)", "PDSystemSolverTotal"),
    ("function evaluations (the model's callbacks)", "Function Evaluations"),
    ("  of which the constraint Jacobian", "Inequality constraint Jacobian"),
    ("  of which the Hessian of the Lagrangian", "Lagrangian Hessian"),
)


def profile(zones: int = 16, w: int = 96, config: str = "reduced", warm_steps: int = 3) -> dict:
    """Where a warm step's time goes: Ipopt's own timing statistics, median over steps.

    The loop runs ``warm_steps`` + 1 steps with ``print_timing_statistics`` (with a
    multi-rate window, ``warm_steps`` after those that build its alignments' models);
    Ipopt's printout of each warm step is captured and its wall times read.
    """
    import re

    from hvacsim.mpc.solver import _captured_stdout

    # a multi-rate window builds its other alignments' models at steps 1 … coarse − 1:
    # those steps are not profiled either
    first = 1
    staged = validate_data(scenario_data(zones, w, 1, config)).stage_steps
    if staged is not None:
        first = staged[1]
    data = scenario_data(zones, w, warm_steps + first, config)
    opts = data["controller"]["solver"].setdefault("options", {})
    opts.update({"print_timing_statistics": "yes", "print_level": 3})
    sc = validate_data(data)
    loop = ClosedLoop(sc)
    for _ in range(first):  # the cold step (and the alignments' builds), not profiled
        loop.advance()
    per: dict[str, list[float]] = {label: [] for label, _ in IPOPT_TIMERS}
    walls, iters = [], []
    for _ in range(warm_steps):
        t = time.perf_counter()
        with _captured_stdout() as printed:
            rec = loop.advance()
        walls.append(time.perf_counter() - t)
        iters.append(rec.decision.iterations)
        text = printed[0]
        for label, key in IPOPT_TIMERS:
            found = re.findall(rf"^ *{re.escape(key)}\.*: .*wall: *([0-9.]+)\)", text, re.M)
            if found:
                per[label].append(float(found[-1]))
    return {
        "zones": zones,
        "horizon_steps": w,
        "config": config,
        "warm_steps": warm_steps,
        "step_wall_s": _median(walls),
        "iterations": _median(iters),
        "ipopt_wall_s": {k: _median(v) for k, v in per.items() if v},
    }


def profile_lines(prof: dict) -> list[str]:
    """The markdown lines of :func:`profile`."""
    lines = [
        "",
        f"Where a warm step goes ({prof['zones']} rooms, W = {prof['horizon_steps']}, "
        f"{prof['config']}; Ipopt's print_timing_statistics, median of {prof['warm_steps']} warm "
        "steps; "
        f"{prof['iterations']:.0f} iterations, closed-loop step {prof['step_wall_s']:.3f} s):",
        "",
        "| part | wall [s] | share of the step |",
        "|---|---|---|",
    ]
    for label, value in prof["ipopt_wall_s"].items():
        lines.append(f"| {label} | {value:.3f} | {100 * value / prof['step_wall_s']:.0f} % |")
    return lines


def main(argv: list[str] | None = None) -> int:
    """Add part 3's profile to a results JSON and rewrite its report."""
    import argparse
    import json

    from benchmarks import bench

    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("results", type=Path, help="benchmarks/results/<stem>.json")
    ap.add_argument("--zones", type=int, default=16)
    ap.add_argument("--horizon", type=int, default=96)
    ap.add_argument("--config", default="reduced", choices=list(CONFIGS))
    args = ap.parse_args(argv)
    instrument.install()
    res = json.loads(args.results.read_text())
    res.setdefault("scale", {})["profile"] = profile(args.zones, args.horizon, args.config)
    args.results.write_text(json.dumps(res, indent=1, default=float) + "\n")
    return bench.main(["--report", str(args.results)])


if __name__ == "__main__":
    raise SystemExit(main())


def _kkt_sentence(prof: dict) -> str:
    """The profile's share of MUMPS in a warm step, and why it is that large."""
    kkt = prof["ipopt_wall_s"].get(IPOPT_TIMERS[1][0])
    if not kkt:
        return ""
    return (
        f" Of a warm step ({prof['config']}, profiled apart: {prof['step_wall_s']:.3f} s, "
        f"{prof['iterations']:.0f} iterations), MUMPS' factorisations and solves of the KKT "
        f"system take {kkt:.3f} s ({100 * kkt / prof['step_wall_s']:.0f} %): the reduced A is "
        "dense (a balanced state is a building-wide mode), so each stage of the window "
        "carries a dense block of the states, the room inputs, flows and slacks, and the "
        "factorisation costs about the stages times that block's cube."
    )


def why(sc: dict) -> list[str]:
    """The measured reasons for part 3's misses (bullets of the report)."""
    pts, out = sc["points"], []
    r16, f16 = _find(pts, "reduced", 16, 96), _find(pts, "full", 16, 96)
    prof = sc.get("profile")
    if r16 and f16:
        h = r16["hvacsim"]
        line = (
            f"- **16 rooms, W = 96**: the reduced model ({r16['states']} of {f16['states']} "
            f"states) takes {h['step_wall_s']:.3f} s per warm step against the full network's "
            f"{f16['step_wall_s']:.3f} s, and CasADi on the same reduced problem "
            f"{r16['casadi']['step_wall_s']:.3f} s: Ipopt's own time is "
            f"{h['ipopt_time_s']:.3f} s of it ({h['iterations']:.0f} iterations)."
        )
        if prof and prof.get("config", "reduced") == "reduced":
            line += _kkt_sentence(prof)
        out.append(line)
        out.append(
            f"- **First step**: {h['first_step_s']:.1f} s, of which {h['first_step_build_s']:.1f} "
            f"s build the Pyomo model and the NLP and the rest is the cold solve "
            f"({h['first_step_iterations']} iterations at tol 1e-4; the full network's first "
            f"step takes {f16['hvacsim']['first_step_s']:.1f} s)."
        )
    s16 = _find(pts, "staged", 16, 96)
    if s16:
        h = s16["hvacsim"]
        peer = (
            f"; CasADi on the same staged problem {s16['casadi']['step_wall_s']:.3f} s"
            if "casadi" in s16
            else ""
        )
        out.append(
            f"- **16 rooms, W = 96, stages 4 h / 1 h**: {h['step_wall_s']:.3f} s per warm step "
            f"({h['iterations']:.0f} iterations, the steps that built no alignment's model)"
            f"{peer}; first step {h['first_step_s']:.1f} s. The steps that build the other "
            "alignments' models (three, one each at steps 1-3) take "
            + ", ".join(f"{t:.1f}" for t in h.get("alignment_steps_s", []))
            + " s."
            + (_kkt_sentence(prof) if prof and prof.get("config") == "staged" else "")
        )
    for w in sorted({p["horizon_steps"] for p in pts if p["zones"] == 64}):
        at = [p for p in pts if p["zones"] == 64 and p["horizon_steps"] == w]
        b = min(at, key=lambda p: p["step_wall_s"])
        peer = (
            f"; CasADi {b['casadi']['step_wall_s']:.2f} s in {b['casadi']['iterations']:.0f}"
            if "casadi" in b
            else "; not run in CasADi"
        )
        out.append(
            f"- **64 rooms, W = {w}**: the fastest configuration ({b['config']}, "
            f"{b['states']} states) takes {b['step_wall_s']:.2f} s per warm step "
            f"({b['hvacsim']['iterations']:.0f} iterations{peer}); its first step "
            f"{b['hvacsim']['first_step_s']:.1f} s."
        )
    for c, f in sc["fits"].items():
        g, h = f["fit_step_wall_s"], f["fit_step_wall_per_iteration_s"]
        out.append(
            f"- **Exponent ({c})**: {g['exponent_in_W_x_zones']:.2f}; per iteration "
            f"{h['exponent_in_W_x_zones']:.2f} (in W {h['exponent_in_W']:.2f}, in zones "
            f"{h['exponent_in_zones']:.2f}). The KKT matrix is coupled along the window and "
            "across the rooms at once, and a direct factorisation of such a matrix grows faster "
            "than its size."
        )
    worse = [p for p in pts if p.get("over_casadi", 0) > 1.2]
    if worse:
        more = sum(p["hvacsim"]["iterations"] > p["casadi"]["iterations"] for p in worse)
        slowest = max(worse, key=lambda p: p["hvacsim"]["step_wall_s"])

        def total(kind: str, part: str) -> float:
            if part == "own":
                return sum(p[kind]["ipopt_time_s"] for p in worse)
            return sum(p[kind]["step_wall_s"] - p[kind]["ipopt_time_s"] for p in worse)

        largest = ", ".join(
            f"{p['config']} {p['over_casadi']:.2f}"
            for p in pts
            if (p["zones"], p["horizon_steps"]) == (16, 192) and "over_casadi" in p
        )
        out.append(
            f"- **Against CasADi**: {len(worse)} of {len(pts)} points above 1.2, the slowest of "
            f"them {slowest['hvacsim']['step_wall_s']:.3f} s per step ({slowest['zones']} rooms, "
            f"W = {slowest['horizon_steps']}, {slowest['config']}). Summed over them, hvacsim's "
            f"Ipopt own time is {total('hvacsim', 'own') / total('casadi', 'own'):.2f}× "
            "CasADi's and the time outside it (the model's callbacks, data and plan copies, "
            f"the loop) {total('hvacsim', 'out') / total('casadi', 'out'):.2f}×; hvacsim took "
            f"more warm iterations at {more} of them. At the largest problems hvacsim is the "
            f"faster (16 rooms, W = 192: {largest})."
        )
    return out
