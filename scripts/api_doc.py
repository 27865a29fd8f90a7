"""Write docs/api.md, the public API of hvacsim, from the package's own docstrings.

``python scripts/api_doc.py`` rewrites docs/api.md; ``--check`` exits 1 if it is out of
date (tests/unit/test_api_doc.py runs the check). The modules and names are listed in
API below: a module's ``__all__`` where it has one, otherwise the names given.
"""

from __future__ import annotations

import importlib
import inspect
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "api.md"

# (module, names); None: the module's __all__
API: list[tuple[str, list[str] | None]] = [
    ("hvacsim.scenario", ["load_scenario", "validate_data", "dump_scenario", "Scenario"]),
    ("hvacsim.runner", ["run_scenario", "resume_run"]),
    ("hvacsim.simulate", None),
    ("hvacsim.system", None),
    ("hvacsim.plants", None),
    ("hvacsim.plants.rc", None),
    ("hvacsim.plants.energyplus", None),
    ("hvacsim.controllers", None),
    ("hvacsim.controllers.nl_empc", ["RecedingHorizonMPC", "NLEMPC", "safe_rule"]),
    ("hvacsim.controllers.linear_mpc", ["LinearMPC"]),
    ("hvacsim.controllers.thermostat", ["Thermostat", "ThermostatLaw"]),
    ("hvacsim.estimators", None),
    (
        "hvacsim.physics.reduction",
        ["InputRanges", "Reduction", "reduce_model", "balanced_truncation"],
    ),
    ("hvacsim.forecasts", ["WhiteForecastError", "AR1ForecastError"]),
    ("hvacsim.components", None),
    ("hvacsim.mpc.solver", ["IpoptSolver", "SolveResult"]),
    ("hvacsim.kpis", ["compute_kpis", "bill_kpis", "billing_periods"]),
    ("hvacsim.compare", ["run_comparison"]),
    ("hvacsim.sweep", ["load_sweep", "expand_cases", "run_sweep"]),
    ("hvacsim.identify", ["read_data", "parse_template", "named_template", "identify"]),
    ("hvacsim.identify.metrics", None),
    ("hvacsim.errors", ["HvacsimError", "ScenarioError", "DataError", "KeyedError"]),
]

HEADER = """# The Python API

Everything the command line does can be done from Python; these are the entry points
and the types and protocols to build on (docs/architecture.md shows how they fit).
Generated from the docstrings by `python scripts/api_doc.py`; each name's full
documentation is its docstring (`help(hvacsim.simulate.ClosedLoop)`).

```python
from hvacsim.scenario import load_scenario
from hvacsim.runner import run_scenario
from hvacsim.simulate import ClosedLoop

sc = load_scenario("scenarios/smoke.yaml", ["controller.horizon=2h"])
result = run_scenario(sc, "results/smoke")      # every output file, as `hvacsim run`
loop = ClosedLoop(sc)                           # or step by step, any plant and controller
record = loop.advance()
```
"""


def summary(obj: object) -> str:
    """Return the first paragraph of an object's docstring, on one line."""
    doc = inspect.getdoc(obj) or ""
    return " ".join(doc.split("\n\n")[0].split())


def signature(name: str, obj: object) -> str:
    """Return how the object is called or declared."""
    if inspect.isclass(obj):
        if inspect.isabstract(obj) or getattr(obj, "_is_protocol", False):
            return f"class {name} (protocol)"
        return f"class {name}"
    if callable(obj):
        try:
            return f"{name}{inspect.signature(obj)}"
        except (TypeError, ValueError):
            return name
    return f"{name} = {obj!r}" if isinstance(obj, str | int | float) else name


def methods(cls: type) -> list[str]:
    """Return the public methods a class defines itself, with their summaries."""
    out = []
    for name, member in vars(cls).items():
        if name.startswith("_") or not callable(member) or isinstance(member, type):
            continue
        fn = member.__func__ if isinstance(member, classmethod | staticmethod) else member
        out.append(f"  - `{signature(name, fn)}`: {summary(fn)}")
    return out


def render() -> str:
    """Return the text of docs/api.md."""
    lines = [HEADER]
    for module_name, names in API:
        module = importlib.import_module(module_name)
        lines += [f"## `{module_name}`", "", summary(module), ""]
        for name in names if names is not None else module.__all__:
            obj = getattr(module, name)
            if inspect.isclass(obj) or inspect.isfunction(obj):
                lines.append(f"- `{signature(name, obj)}`: {summary(obj)}")
            else:  # a constant or a type alias: its comment in the source says more
                lines.append(f"- `{name}`: {type(obj).__name__.removeprefix('_')}")
            if inspect.isclass(obj) and obj.__module__.startswith("hvacsim"):
                lines += methods(obj)
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def main(argv: list[str]) -> int:
    """Write docs/api.md, or with ``--check`` say whether it is up to date."""
    text = render()
    if "--check" in argv:
        if OUT.read_text(encoding="utf-8") != text:
            print("docs/api.md is out of date: run python scripts/api_doc.py")
            return 1
        return 0
    OUT.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
