"""Every shipped scenario (and the baseline controllers on some) gives the trace.csv it
gave when the traces were recorded.

The reference traces in tests/golden/traces/ were recorded with tests/golden/record.py
at commit 1440316. Columns that measure wall time (``*time_s``) are left out; text
columns (times, statuses, occupancy) must match exactly.

They were first recorded at c7c09d2, before the components, plant and controller seams
were opened; that refactoring reproduced them to the tolerances below (the numpy
evaluations of the formulas moved by a few ulps, and in the four NL-EMPC cases with a
battery the warm-started solves carried that round-off to at most 4.1e-5 kW of battery
power: its schedule is nearly degenerate; the window's objective, a by-product of a
non-convex NLP, can land in another local optimum of its tail, at most 8.6e-4 relative).

Recorded again at 1440316 for changes that are meant to change results, each measured
against the c7c09d2 traces with the others left out:
- trace.csv gained supply_temp_<zone>_c, heat_<zone>_kw, heating_power_kw,
  cooling_thermal_kw and battery_power_kw_commanded (no scenario here heats: the heat
  columns are 0);
- the coil's max(0, ·), smoothed with ε = 0.01 K in the NL-EMPC: cases without battery
  limiting moved by at most 3e-7 K or kW (the outdoor air stays above T_s), 3.3e-6 with
  the heating refactoring's reordered arithmetic;
- the plant refuses a battery discharge beyond the building's demand (it was booked as
  curtailed PV): the MPCs planned to dump stored energy into curtailment, which cost them
  nothing at the window's end. 2–25 steps per battery case moved, up to 2.0 kW (linear
  MPC) and 0.69 kW (NL-EMPC) of battery power; the thermostat cases by 0.002 and 0.1 kW;
- the battery's terminal rule (default: end at soc_initial): smoke and smoke+perfect no
  longer run the battery down at the 17:00 peak (cost 0.025 → 0.254 USD), two-zone ends at
  SOC 0.30 instead of 0.20; the cases whose battery starts at its floor are unchanged by it.
Three recorded again at the commit that made the NL-EMPC's room input v = u ∘ (T_sa − y) a
variable defined by its own constraint (the same NLP, with the bilinear term no longer
repeated in every dynamics row): Ipopt's path through the non-convex program changed.
two-zone: the same trace to 3e-5 kW, 1,472 → 1,131 iterations; smoke: 2.9e-4 kW of
chiller heat at two steps; paper-occupancy-1: another local optimum from 09:15 on
(battery power up to 2.3 kW apart at a step, the day 1.3883 → 1.3853 USD).
Six recorded again when the warm-started solves pushed their starting point 1e-6 off its
bounds instead of 1e-9 (fewer iterations, the same optima): battery power at most 1.0e-3 kW
apart (epw-pvwatts-demand), 3e-5 K and 1.1e-4 kW of cooling (smoke), 3e-6 kW elsewhere;
iterations paper-occupancy-1-battery 910 → 535, paper-occupancy-2-battery 713 → 483,
paper-occupancy-2 746 → 497, two-zone 1,131 → 796, smoke 77 → 75, epw-pvwatts-demand
660 → 553.
Hence: closed-loop numbers to 1e-4 (K, kg/s, kW, SOC, currency) absolute plus 1e-9 relative,
the objective to 2e-3 relative, and the run's total Ipopt iterations to 15 %.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hvacsim.runner import run_scenario
from hvacsim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden"
sys.path.insert(0, str(GOLDEN))

from cases import CASES, TIMING_SUFFIX  # noqa: E402

ATOL = 1e-4
RTOL = 1e-9
OBJECTIVE_RTOL = 2e-3
ITERATIONS_RTOL = 0.15


@pytest.mark.parametrize("name", list(CASES))
def test_trace_matches_the_recorded_one(name, tmp_path):
    scenario_name, overrides = CASES[name]
    sc = load_scenario(ROOT / "scenarios" / f"{scenario_name}.yaml", list(overrides))
    run_scenario(sc, tmp_path / "run", plots=False)
    got = pd.read_csv(tmp_path / "run" / "trace.csv", dtype=str, keep_default_na=False)
    want = pd.read_csv(GOLDEN / "traces" / f"{name}.csv", dtype=str, keep_default_na=False)
    got = got[[c for c in got.columns if not c.endswith(TIMING_SUFFIX)]]
    assert list(got.columns) == list(want.columns)
    assert len(got) == len(want)
    for col in want.columns:
        w, g = want[col], got[col]
        wn = pd.to_numeric(w.replace("", "nan"), errors="coerce")
        if wn.isna().all() and not (w == "").all():  # a text column
            assert (g == w).all(), f"{col}: first difference at row {int((g != w).idxmax())}"
            continue
        gn = pd.to_numeric(g.replace("", "nan"), errors="coerce").to_numpy(float)
        wn = wn.to_numpy(float)
        assert np.array_equal(np.isnan(gn), np.isnan(wn)), f"{col}: blanks differ"
        if col == "iterations":
            assert np.nansum(gn) == pytest.approx(np.nansum(wn), rel=ITERATIONS_RTOL)
        elif col == "objective":
            np.testing.assert_allclose(gn, wn, rtol=OBJECTIVE_RTOL, atol=0, err_msg=col)
        else:
            np.testing.assert_allclose(gn, wn, rtol=RTOL, atol=ATOL, err_msg=col)
