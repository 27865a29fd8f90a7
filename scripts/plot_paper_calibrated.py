"""Draw the paper's Fig. 9/10-style figures of the calibrated cases (scenarios/paper-calibrated/).

    .venv/bin/python scripts/plot_paper_calibrated.py [--out scenarios/paper-calibrated]

Runs the six calibrated scenarios closed loop (about 20 s) and writes, per occupancy
pattern P: ``fig-P-temperature.png`` (room temperature, closed loop against the first
plan, with the comfort band; loads + battery + PV case), ``fig-P-hvac.png`` (supply-air
flow and HVAC power; same case) and ``fig-P-purchased.png`` (purchased grid power of the
three resource cases). scripts/calibrate_paper.py calls :func:`draw_figures` with the runs
of its confirmation.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import pandas as pd

from hvacsim import plotting
from hvacsim.io.results import read_trace
from hvacsim.runner import run_scenario
from hvacsim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "scenarios" / "paper-calibrated"
TZ = "America/Los_Angeles"
LABELS = {"loads": "Loads", "battery": "Loads + Battery", "pv": "Loads + Battery + PV"}


def draw_figures(run_dirs: dict[tuple[int, str], Path], out: Path) -> list[Path]:
    """Write the figures of the runs ``run_dirs[(pattern, system)]`` into ``out``.

    Parameters
    ----------
    run_dirs
        The run folder (trace.csv, plan.csv) of each (pattern, system) case.
    out
        The folder for the PNG files.

    Returns
    -------
    list of Path
        The files written.
    """
    written = []
    for pattern in (1, 2):
        full = run_dirs[(pattern, "pv")]
        trace = read_trace(full / "trace.csv")
        plan = pd.read_csv(full / "plan.csv")
        fig = plotting.temperature_figure(trace, plan, tz=TZ)
        fig.suptitle(f"Pattern {pattern}, loads + battery + PV: room temperature")
        written.append(plotting.save_figure(fig, out / f"fig-{pattern}-temperature.png"))
        fig = plotting.hvac_figure(trace, tz=TZ)
        fig.suptitle(f"Pattern {pattern}, loads + battery + PV: flow and HVAC power")
        written.append(plotting.save_figure(fig, out / f"fig-{pattern}-hvac.png"))
        fig, (ax,) = plotting._new_figure()
        for system, label in LABELS.items():
            tr = read_trace(run_dirs[(pattern, system)] / "trace.csv")
            plotting._steps(ax, plotting._times(tr, TZ), tr["grid_power_kw"], label=label)
        ax.set_ylabel("purchased power [kW]")
        ax.set_title(f"Pattern {pattern}: purchased power P_T of the three resource cases")
        ax.legend()
        plotting._format_time(ax, TZ)
        written.append(plotting.save_figure(fig, out / f"fig-{pattern}-purchased.png"))
    return written


def main() -> None:
    """Run the six calibrated cases and draw their figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=OUT, help="folder of the calibrated cases")
    args = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="paper-calibrated-"))
    run_dirs = {}
    for pattern in (1, 2):
        for system in LABELS:
            path = args.out / f"paper-calibrated-{pattern}-{system}.yaml"
            run_dirs[(pattern, system)] = work / path.stem
            run_scenario(load_scenario(path), run_dirs[(pattern, system)], plots=False)
    for p in draw_figures(run_dirs, args.out):
        print(p)


if __name__ == "__main__":
    main()
