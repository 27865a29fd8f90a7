"""Every shipped scenario (and the baseline controllers on some) gives the trace.csv it
gave before the components, plant and controller seams were opened.

The reference traces in tests/golden/traces/ were recorded with tests/golden/record.py
at commit c7c09d2. Columns that measure wall time (``*time_s``) are left out. Text
columns (times, statuses) must match exactly; numbers to 1e-9 absolute plus 1e-9
relative: the refactoring moved formulas into components, which may reorder a
floating-point sum (a few ulps in a power), but must not change any result.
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

TOL = 1e-9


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
        np.testing.assert_allclose(gn, wn.to_numpy(float), rtol=TOL, atol=TOL, err_msg=col)
