"""Calibrate the paper building to the source paper's Table I; writes scenarios/paper-calibrated/.

    .venv/bin/python scripts/calibrate_paper.py [--out scenarios/paper-calibrated] [--no-figures]

The source paper does not publish its RC values, tariff levels, PV multiplier α(t),
inflexible-load profile or battery limits. This script fits the unpublished amounts to the
six daily costs of Table I, closed loop (NL-EMPC, 24-hour receding window, the paper's
forecast error N(0, variance 2), seed 7), in stages that each have few parameters:

1. thermal (no fit): the 7-node zone is the BluSTL/Maasoumy room (walls and room from its
   identified model, floor and ceiling assumed like wall 2), every capacitance,
   conductance and solar aperture scaled by one room factor ``ROOM_SCALE`` (the
   identified time constants are kept). Two closed-loop runs of the loads-only cases
   without inflexible load give the HVAC's own daily cost of each pattern, H1 and H2.
   The HVAC's decisions do not depend on the inflexible load (loads only, no export
   limit can bind), so the load stage is then exact arithmetic.
2. PV: α(t) = α_max · sin(π (h − 6) / 12) on 06:00–18:00 (the built-in irradiance's sun
   shape, peak at noon). Absorbed by the loads, PV saves Σ price · 4 kW · α · τ, so
   α_max = 1.41 USD / (4 kW · Σ price · sin · τ).
3. loads: inflexible load = base (``load_day_kw`` 06:00–18:00, ``load_night_kw``
   otherwise) + ``load_occupied_extra_kw`` while occupied. The day base is the lowest
   that absorbs the PV in pattern 1's unoccupied day (PV peak × ``PV_ABSORB_MARGIN``);
   the occupied extra gives pattern 2's extra 0.44 USD, the night base pattern 1's 3.54.
4. battery: its charge and discharge power limit (one inverter) is fitted by the secant
   method on the closed-loop pattern 1 loads + battery case to the paper's 0.16 saving.
5. confirmation: the six shipped scenario files are run closed loop; the loads and the
   PV are corrected once from the residuals (linear in them) if any is above 1 %.

Everything is deterministic (seeded noise, Ipopt from the same start), so a rerun from
scratch writes the same files. It runs the closed loops one at a time: 11 paper days,
38-50 s on one core (2026-12-16). scenarios/paper-calibrated/README.md states every value,
its source and bounds; fit.json holds the fitted values, bounds and residuals.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import math
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from hvacsim.runner import run_scenario
from hvacsim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "scenarios" / "paper-calibrated"

# ---------------------------------------------------------------- the paper's numbers
PATTERNS = {1: [["00:00", "06:00"], ["18:00", "24:00"]], 2: [["06:00", "18:00"]]}
SYSTEMS = ("loads", "battery", "pv")  # loads; loads + battery; loads + battery + PV
TABLE_I = {
    (1, "loads"): 3.54,
    (1, "battery"): 3.38,
    (1, "pv"): 1.97,
    (2, "loads"): 3.98,
    (2, "battery"): 3.82,
    (2, "pv"): 2.41,
}
PV_RATED_KW = 4.0
BATTERY_KWH = 6.0
SOC_MIN = 0.25  # the paper: the battery starts at its minimum, 0.25
STEP_H = 0.25
START = "2026-07-15 00:00"
TZ = "America/Los_Angeles"

# ------------------------------------------------------------ the BluSTL/Maasoumy room
BTU_PER_F_J_PER_K = 1899.1
# heat capacities [J/K] (paper-building-facts.md)
MAASOUMY_C = {
    "wall_1": 46200 * BTU_PER_F_J_PER_K,
    "wall_2": 66528 * BTU_PER_F_J_PER_K,
    "wall_3": 46200 * BTU_PER_F_J_PER_K,
    "wall_4": 66528 * BTU_PER_F_J_PER_K,
    "room": 22839 * BTU_PER_F_J_PER_K,
}
# the linearised A of hvac_room_data.mat [1/min]: wall->room coupling and diagonal
MAASOUMY_A_TO_ROOM = {"wall_1": 0.00155, "wall_2": 0.00077, "wall_3": 0.00077, "wall_4": 0.00155}
MAASOUMY_A_DIAG = {"wall_1": 0.00273, "wall_2": 0.00136, "wall_3": 0.00136, "wall_4": 0.00273}
FT2_M2 = 0.09290304
# glazing of walls 2 (36 ft) and 3 (25 ft), 14 ft high, half glazed, transmittance 0.5
MAASOUMY_ROOM_APERTURE_M2 = 0.5 * 0.5 * 14 * (36 + 25) * FT2_M2
# absorptivity 0.2 of wall 2's opaque half
MAASOUMY_WALL2_APERTURE_M2 = 0.2 * 0.5 * 14 * 36 * FT2_M2
# floor and ceiling (not in BluSTL): wall 2's capacitance and room-side conductance, a
# quarter of its outer conductance (ground / plenum, not outdoor air)
FLOOR_CEILING_OUTER_FRACTION = 0.25

# ------------------------------------------------------------ chosen, not fitted
ROOM_SCALE = 0.05  # s: every C, G and aperture × s
TARIFF_PER_KWH = {"low": 0.08, "mid": 0.20, "peak": 0.22}  # 00-07 & 21-24, 07-17, 17-21
PV_ABSORB_MARGIN = 1.02

# The bounds of every fitted or chosen value (tests/integration/test_paper_calibrated.py
# reads them); see scenarios/paper-calibrated/README.md for the reasons.
BOUNDS: dict[str, tuple[float, float]] = {
    "room_scale": (0.02, 0.2),  # room-outdoor UA 82-821 W/K (205 at 0.05): an 84 m2 room
    "price_low_per_kwh": (0.05, 0.15),
    "price_mid_per_kwh": (0.08, 0.30),
    "price_peak_per_kwh": (0.10, 0.40),
    "pv_alpha_max": (0.1, 1.0),  # α = P_pv / P_rated
    "load_day_kw": (0.0, 3.0),
    "load_night_kw": (0.0, 3.0),
    "load_occupied_extra_kw": (0.05, 3.0),  # > 0: higher when occupied
    "battery_power_kw": (0.2, 3.0),  # C/30 to C/2 of the 6 kWh battery
}


def hour_of_step(n: int) -> np.ndarray:
    """Return the start hour of each of ``n`` 15-minute steps from midnight [h]."""
    return np.arange(n) * STEP_H


def price_of_hour(h: np.ndarray) -> np.ndarray:
    """Return the TOU price of each local hour of the day [USD/kWh]."""
    h = np.mod(h, 24.0)
    p = TARIFF_PER_KWH
    return np.where(
        (h >= 7) & (h < 17), p["mid"], np.where((h >= 17) & (h < 21), p["peak"], p["low"])
    )


def sun_step_means(h: np.ndarray) -> np.ndarray:
    """Return the step mean of max(0, sin(π (h − 6) / 12)) over each step [h, h + τ) [-]."""
    hd = np.mod(h, 24.0)

    def prim(x: np.ndarray) -> np.ndarray:  # ∫ sin over [6, x], x clipped to [6, 18]
        x = np.clip(x, 6.0, 18.0)
        return 12.0 / math.pi * (1.0 - np.cos(math.pi * (x - 6.0) / 12.0))

    return (prim(hd + STEP_H) - prim(hd)) / STEP_H


def occupied_of_hour(h: np.ndarray, pattern: int) -> np.ndarray:
    """Return 1 where pattern ``pattern`` is occupied at local hour ``h``, else 0."""
    hd = np.mod(h, 24.0)
    if pattern == 1:
        return ((hd < 6) | (hd >= 18)).astype(float)
    return ((hd >= 6) & (hd < 18)).astype(float)


def day_of_hour(h: np.ndarray) -> np.ndarray:
    """Return 1 for the day base hours 06:00-18:00, else 0."""
    hd = np.mod(h, 24.0)
    return ((hd >= 6) & (hd < 18)).astype(float)


def tou() -> list[list[Any]]:
    """Return the TOU tariff as scenario ``tariff.tou`` periods."""
    p = TARIFF_PER_KWH
    return [
        ["00:00", "07:00", p["low"]],
        ["07:00", "17:00", p["mid"]],
        ["17:00", "21:00", p["peak"]],
        ["21:00", "24:00", p["low"]],
    ]


def building() -> dict[str, Any]:
    """Return the scenario's ``building`` section: the scaled Maasoumy room, 7 nodes."""
    s = ROOM_SCALE
    nodes: dict[str, Any] = {}
    res: list[list[Any]] = []
    for w in ("wall_1", "wall_2", "wall_3", "wall_4"):
        c = MAASOUMY_C[w]
        g_room = c * MAASOUMY_A_TO_ROOM[w] / 60.0
        g_out = c * (MAASOUMY_A_DIAG[w] - MAASOUMY_A_TO_ROOM[w]) / 60.0
        nodes[w] = {"capacitance_j_per_k": _r(s * c)}
        res += [[w, "outdoor", _r(1.0 / (s * g_out))], [w, "room", _r(1.0 / (s * g_room))]]
    nodes["wall_2"]["solar_aperture_m2"] = _r(s * MAASOUMY_WALL2_APERTURE_M2)
    c2 = MAASOUMY_C["wall_2"]
    g_room2 = c2 * MAASOUMY_A_TO_ROOM["wall_2"] / 60.0
    g_out2 = c2 * (MAASOUMY_A_DIAG["wall_2"] - MAASOUMY_A_TO_ROOM["wall_2"]) / 60.0
    for n in ("floor", "ceiling"):
        nodes[n] = {"capacitance_j_per_k": _r(s * c2)}
        res += [
            [n, "outdoor", _r(1.0 / (s * FLOOR_CEILING_OUTER_FRACTION * g_out2))],
            [n, "room", _r(1.0 / (s * g_room2))],
        ]
    nodes["room"] = {
        "capacitance_j_per_k": _r(s * MAASOUMY_C["room"]),
        "solar_aperture_m2": _r(s * MAASOUMY_ROOM_APERTURE_M2),
        "internal_gain_fraction": 1.0,
    }
    return {
        "cp_air_j_per_kg_k": 1005,
        "cop": 3.5,
        "return_ratio": 0.0,
        "hvac_power_max_kw": 8.0,
        "initial_temp_c": 23.5,
        "nodes": nodes,
        "resistances_k_per_w": res,
        "zones": {
            "room": {
                "supply_air_temp_c": 13.0,
                "flow_min_kg_s": 0.0,
                "flow_max_kg_s": 1.0,
                "fan_rated_power_w": 600,
                "fan_rated_flow_kg_s": 1.0,
            }
        },
    }


def _r(x: float) -> float:
    """Round to 6 significant digits (what the scenario files hold)."""
    return float(f"{x:.6g}")


def battery(power_kw: float) -> dict[str, Any]:
    """Return the scenario's ``battery`` section with the fitted power limit [kW]."""
    return {
        "model": "paper",
        "capacity_kwh": BATTERY_KWH,
        "soc_initial": SOC_MIN,
        "soc_min": SOC_MIN,
        "soc_max": 0.95,
        "charge_max_kw": power_kw,
        "discharge_max_kw": power_kw,
        "efficiency": 0.95,
        "decay_per_step": 1.0e-4,
    }


def scenario(pattern: int, system: str, params: dict[str, float]) -> dict[str, Any]:
    """Return the scenario mapping of one case (``system`` in loads, battery, pv)."""
    name = f"paper-calibrated-{pattern}-{system}"
    what = {"loads": "loads only", "battery": "loads + battery", "pv": "loads + battery + PV"}
    return {
        "name": name,
        "description": (
            f"Paper case fitted to Table I: occupancy pattern {pattern}, {what[system]} "
            "(inputs fitted by scripts/calibrate_paper.py, not published)"
        ),
        "time": {"start": START, "timezone": TZ, "step": "15min", "duration": "24h"},
        "building": building(),
        "occupancy": {
            "occupied": PATTERNS[pattern],
            "comfort_occupied_c": [21.0, 25.0],
            "comfort_unoccupied_c": None,
            "internal_gain_w": {"occupied": 500, "unoccupied": 150},
        },
        "weather": {"builtin": "paper-summer-day"},
        "tariff": {"currency": "USD", "tou": tou()},
        "loads": {"csv": f"loads-pattern-{pattern}.csv"},
        "pv": {"rated_kw": PV_RATED_KW, "csv": "pv.csv"} if system == "pv" else None,
        "battery": battery(params["battery_power_kw"]) if system != "loads" else None,
        "forecast_error": {
            "seed": 7,
            "std": {"outdoor_temp_c": 1.4142, "solar_w_m2": 1.4142, "internal_gain_w": 1.4142},
        },
        "controller": {
            "kind": "nl-empc",
            "horizon": "24h",
            "horizon_mode": "receding",
            "comfort_penalty_per_kh": 10.0,
            "solver": {"name": "cyipopt", "options": {"tol": 1.0e-8}},
        },
    }


def _times(n: int) -> list[str]:
    t0 = pd.Timestamp(START, tz=TZ)
    return [(t0 + dt.timedelta(hours=float(h))).isoformat() for h in hour_of_step(n)]


# three days of 15-minute samples: the run (24 h), its last window (24 h) and spare
N_CSV = 3 * 96


def load_profile_kw(pattern: int, params: dict[str, float]) -> np.ndarray:
    """Return the inflexible load of each CSV step for ``pattern`` [kW]."""
    h = hour_of_step(N_CSV)
    day = day_of_hour(h)
    base = params["load_day_kw"] * day + params["load_night_kw"] * (1.0 - day)
    return base + params["load_occupied_extra_kw"] * occupied_of_hour(h, pattern)


def pv_profile_kw(params: dict[str, float]) -> np.ndarray:
    """Return the PV power of each CSV step, 4 kW · α(t) [kW]."""
    return PV_RATED_KW * params["pv_alpha_max"] * sun_step_means(hour_of_step(N_CSV))


def write_cases(out: Path, params: dict[str, float]) -> dict[tuple[int, str], Path]:
    """Write the six scenarios and their CSV profiles into ``out``; return their paths."""
    out.mkdir(parents=True, exist_ok=True)
    times = _times(N_CSV)
    for pattern in PATTERNS:
        pd.DataFrame(
            {"time": times, "load_kw": np.round(load_profile_kw(pattern, params), 6)}
        ).to_csv(out / f"loads-pattern-{pattern}.csv", index=False)
    pd.DataFrame({"time": times, "pv_kw": np.round(pv_profile_kw(params), 6)}).to_csv(
        out / "pv.csv", index=False
    )
    paths = {}
    for pattern in PATTERNS:
        for system in SYSTEMS:
            sc = scenario(pattern, system, params)
            path = out / f"{sc['name']}.yaml"
            head = (
                f"# Paper case, occupancy pattern {pattern}, {system}: FITTED to the paper's "
                "Table I by\n# scripts/calibrate_paper.py (the paper does not publish these "
                "inputs); see README.md here.\n"
            )
            path.write_text(head + yaml.safe_dump(sc, sort_keys=False, width=100))
            paths[(pattern, system)] = path
    return paths


def run_case(path: Path, work: Path) -> tuple[float, Path]:
    """Run one scenario file closed loop into ``work``; return its total cost and run dir."""
    run_dir = work / path.stem
    run_scenario(load_scenario(path), run_dir, force=True, plots=False)
    kpis = json.loads((run_dir / "kpis.json").read_text())
    return float(kpis["total_cost"]), run_dir


def price_sums(pattern: int) -> tuple[float, float, float]:
    """Return Σ price · τ over the day base, the night base and the occupied steps [USD/kW]."""
    h = hour_of_step(96)
    p = price_of_hour(h) * STEP_H
    day = day_of_hour(h)
    return (
        float((p * day).sum()),
        float((p * (1 - day)).sum()),
        float((p * occupied_of_hour(h, pattern)).sum()),
    )


def fit_loads(h1: float, h2: float, params: dict[str, float], t1: float, t2: float) -> None:
    """Set the night base and the occupied extra so that the loads cases cost t1, t2."""
    s_day, s_night, s_occ1 = price_sums(1)
    _, _, s_occ2 = price_sums(2)
    extra = (t2 - t1 - (h2 - h1)) / (s_occ2 - s_occ1)
    night = (t1 - h1 - params["load_day_kw"] * s_day - extra * s_occ1) / s_night
    params["load_occupied_extra_kw"] = _r(extra)
    params["load_night_kw"] = _r(night)


def calibrate(out: Path, *, figures: bool = True) -> dict[str, Any]:
    """Run the staged fit, write the scenarios into ``out`` and return the fit record."""
    t_start = time.perf_counter()
    log: list[str] = []
    work = Path(tempfile.mkdtemp(prefix="calibrate-paper-"))
    params: dict[str, float] = {
        "load_day_kw": 0.0,
        "load_night_kw": 0.0,
        "load_occupied_extra_kw": 0.0,
        "pv_alpha_max": 0.0,
        "battery_power_kw": 1.0,
    }
    runs = 0

    # stage 1: the HVAC's own cost of each pattern (no inflexible load)
    paths = write_cases(work / "stage1", params)
    h = {}
    for pattern in PATTERNS:
        h[pattern], _ = run_case(paths[(pattern, "loads")], work)
        runs += 1
    log.append(f"stage 1: HVAC cost H1 = {h[1]:.4f}, H2 = {h[2]:.4f} USD")

    # stage 2: PV, absorbed by the loads
    hh = hour_of_step(96)
    pv_value_per_alpha = float(
        (price_of_hour(hh) * PV_RATED_KW * sun_step_means(hh) * STEP_H).sum()
    )
    pv_saving = TABLE_I[(1, "battery")] - TABLE_I[(1, "pv")]
    params["pv_alpha_max"] = _r(pv_saving / pv_value_per_alpha)
    pv_peak_kw = float(pv_profile_kw(params).max())
    params["load_day_kw"] = _r(PV_ABSORB_MARGIN * pv_peak_kw)
    log.append(
        f"stage 2: alpha_max = {params['pv_alpha_max']} (PV peak {pv_peak_kw:.3f} kW), "
        f"day base load = {params['load_day_kw']} kW"
    )

    # stage 3: loads
    fit_loads(h[1], h[2], params, TABLE_I[(1, "loads")], TABLE_I[(2, "loads")])
    log.append(
        f"stage 3: night base {params['load_night_kw']} kW, occupied extra "
        f"{params['load_occupied_extra_kw']} kW"
    )

    # stage 4: battery power limit, secant on pattern 1's loads + battery case
    target = TABLE_I[(1, "battery")]
    base_cost = TABLE_I[(1, "loads")]

    def battery_cost(power_kw: float) -> float:
        nonlocal runs
        params["battery_power_kw"] = _r(power_kw)
        p = write_cases(work / f"battery-{power_kw:.6g}", params)
        runs += 1
        return run_case(p[(1, "battery")], work / f"battery-{power_kw:.6g}")[0]

    spread = TARIFF_PER_KWH["peak"] - TARIFF_PER_KWH["low"]
    x0 = (base_cost - target) / (4.0 * spread)
    x1 = 1.5 * x0
    f0, f1 = battery_cost(x0) - target, battery_cost(x1) - target
    for _ in range(6):
        if abs(f1) < 1e-3 or f1 == f0:
            break
        x0, x1 = x1, x1 - f1 * (x1 - x0) / (f1 - f0)
        f0, f1 = f1, battery_cost(x1) - target
    params["battery_power_kw"] = _r(x1)
    log.append(f"stage 4: battery power limit {params['battery_power_kw']} kW")

    # stage 5: confirmation on the shipped files; one linear correction if needed
    costs: dict[tuple[int, str], float] = {}
    run_dirs: dict[tuple[int, str], Path] = {}
    for attempt in range(2):
        paths = write_cases(out, params)
        for key, path in paths.items():
            costs[key], run_dirs[key] = run_case(path, work / f"confirm-{attempt}")
            runs += 1
        rel = {k: costs[k] / TABLE_I[k] - 1.0 for k in TABLE_I}
        log.append(
            f"confirmation {attempt}: "
            + ", ".join(f"{k[0]}/{k[1]} {costs[k]:.4f} ({100 * rel[k]:+.2f} %)" for k in TABLE_I)
        )
        if attempt == 1 or max(abs(r) for r in rel.values()) < 0.01:
            break
        # loads: the HVAC cost as measured now; PV: scale α by the mean PV saving's error
        h1 = costs[(1, "loads")] - _inflexible_cost(1, params)
        h2 = costs[(2, "loads")] - _inflexible_cost(2, params)
        saving = float(np.mean([costs[(p, "battery")] - costs[(p, "pv")] for p in PATTERNS]))
        params["pv_alpha_max"] = _r(params["pv_alpha_max"] * pv_saving / saving)
        fit_loads(h1, h2, params, TABLE_I[(1, "loads")], TABLE_I[(2, "loads")])

    runtime_s = time.perf_counter() - t_start
    for name, value in params.items():
        lo, hi = BOUNDS[name]
        if not lo <= value <= hi:
            log.append(f"OUT OF BOUNDS: {name} = {value} not in [{lo}, {hi}]")
    record = {
        "command": "python scripts/calibrate_paper.py",
        "fitted": params,
        "chosen": {
            "room_scale": ROOM_SCALE,
            "price_low_per_kwh": TARIFF_PER_KWH["low"],
            "price_mid_per_kwh": TARIFF_PER_KWH["mid"],
            "price_peak_per_kwh": TARIFF_PER_KWH["peak"],
            "pv_absorb_margin": PV_ABSORB_MARGIN,
        },
        "bounds": {k: list(v) for k, v in BOUNDS.items()},
        "table_i": {f"{p}/{s}": TABLE_I[(p, s)] for p, s in TABLE_I},
        "cost": {f"{p}/{s}": round(costs[(p, s)], 4) for p, s in TABLE_I},
        "residual_percent": {
            f"{p}/{s}": round(100 * (costs[(p, s)] / TABLE_I[(p, s)] - 1), 2) for p, s in TABLE_I
        },
        "closed_loop_runs": runs,
        "log": log,
    }
    (out / "fit.json").write_text(json.dumps(record, indent=2) + "\n")
    if figures:
        from plot_paper_calibrated import draw_figures

        draw_figures(run_dirs, out)
    print("\n".join(log))
    print(f"runtime {runtime_s:.0f} s, {runs} closed-loop paper days")
    return record


def _inflexible_cost(pattern: int, params: dict[str, float]) -> float:
    """Return the inflexible load's cost of one day of ``pattern`` [USD]."""
    h = hour_of_step(96)
    load = load_profile_kw(pattern, params)[:96]
    return float((price_of_hour(h) * load * STEP_H).sum())


def main() -> None:
    """Parse the command line and run the calibration."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=OUT, help="folder for the calibrated cases")
    ap.add_argument("--no-figures", action="store_true", help="do not draw the figures")
    args = ap.parse_args()
    calibrate(args.out, figures=not args.no_figures)


if __name__ == "__main__":
    main()
