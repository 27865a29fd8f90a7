"""Every shipped scenario (and the baseline controllers on some) gives the trace.csv it
gave before the components, plant and controller seams were opened.

The reference traces in tests/golden/traces/ were recorded with tests/golden/record.py
at commit c7c09d2. Columns that measure wall time (``*time_s``) are left out; text
columns (times, statuses, occupancy) must match exactly.

The refactoring wrote each equipment formula once, in the order of the MPC model's
Pyomo expressions, which are unchanged; the numpy evaluations of the same formulas (the
plant's meters, the controllers' cold starts) moved by a few ulps. In 10 of the 14 cases
that is all that changes (≤ 1e-14). In the four NL-EMPC cases with a battery, the
cold start of step 0 moved by 1e-16 and the warm-started solves carry that round-off
forward: the battery's schedule is nearly degenerate (many plans cost the same to within
Ipopt's tolerance), so it grows to at most 4.1e-5 kW of battery power (paper pattern 1,
battery) and 1e-7 K or kW elsewhere. The window's objective, a by-product of a
non-convex NLP, can then land in another local optimum of the window's tail (at most
8.6e-4 relative, two-zone step 74, the applied controls agreeing to 2e-9 kg/s). That the
cold start is the only cause was checked: with the earlier numpy order put back in
``hvacsim.mpc.model.hvac_powers`` alone, paper pattern 1 with battery and two-zone give
the recorded states, controls, SOC, objectives and iterations bit for bit. Hence:
closed-loop numbers to 1e-4 (K, kg/s, kW, SOC, currency) absolute plus 1e-9 relative,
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
