"""Batch parameter sweeps: ``hvacsim sweep`` (docs/sweeps.md).

From Python::

    from hvacsim.sweep import run_sweep
    res = run_sweep("scenarios/paper-table.yaml", "results/paper-table", workers=2)
    res.summary()            # summary.csv as a DataFrame

``load_sweep`` and ``expand_cases`` read and validate a sweep file without running it.
"""

from __future__ import annotations

from hvacsim.sweep.engine import CaseResult, Progress, SweepResult, carry_over, run_sweep
from hvacsim.sweep.spec import (
    Case,
    Param,
    PivotSpec,
    PlotSpec,
    SweepError,
    SweepSpec,
    expand_cases,
    load_sweep,
    scenario_hash,
)

__all__ = [
    "Case",
    "CaseResult",
    "Param",
    "PivotSpec",
    "PlotSpec",
    "Progress",
    "SweepError",
    "SweepResult",
    "SweepSpec",
    "carry_over",
    "expand_cases",
    "load_sweep",
    "run_sweep",
    "scenario_hash",
]
