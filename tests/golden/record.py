"""Record the golden traces of tests/golden/cases.py (run from the repository root).

Only for a deliberate change of behaviour: the traces are the reference that a
refactoring must reproduce. ``python tests/golden/record.py [CASE ...]``.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import pandas as pd

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))

from cases import CASES, TIMING_SUFFIX  # noqa: E402

from hvacsim.runner import run_scenario  # noqa: E402
from hvacsim.scenario import load_scenario  # noqa: E402


def main(names: list[str]) -> None:
    out_dir = HERE / "traces"
    out_dir.mkdir(exist_ok=True)
    for name in names or list(CASES):
        scenario_name, overrides = CASES[name]
        sc = load_scenario(ROOT / "scenarios" / f"{scenario_name}.yaml", list(overrides))
        with tempfile.TemporaryDirectory() as tmp:
            run_scenario(sc, Path(tmp) / "run", plots=False)
            trace = pd.read_csv(Path(tmp) / "run" / "trace.csv", dtype=str, keep_default_na=False)
        trace = trace[[c for c in trace.columns if not c.endswith(TIMING_SUFFIX)]]
        trace.to_csv(out_dir / f"{name}.csv", index=False)
        print(f"{name}: {len(trace)} rows")


if __name__ == "__main__":
    main(sys.argv[1:])
