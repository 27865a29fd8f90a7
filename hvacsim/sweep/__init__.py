"""Batch parameter sweeps: ``hvacsim sweep`` (docs/sweeps.md).

From Python::

    from hvacsim.sweep import run_sweep
    res = run_sweep("scenarios/paper-table.yaml", "results/paper-table", workers=2)
    res.summary()            # summary.csv as a DataFrame

``load_sweep`` and ``expand_cases`` read and validate a sweep file without running it.
The names this package exports are listed once, in ``hvacsim.sweep.engine.__all__``.
"""

from __future__ import annotations

from hvacsim.sweep.engine import *  # noqa: F403 - the API is engine.__all__
from hvacsim.sweep.engine import __all__ as __all__
