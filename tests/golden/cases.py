"""The runs whose trace.csv is kept in tests/golden/traces/ as a regression reference.

Every shipped scenario (scenarios/*.yaml but the sweep paper-table.yaml), plus the
baseline controllers and the perfect forecast on a few of them, so that each controller,
both battery models, PV, the EPW/pvlib path and the demand charge are covered. The
traces were recorded by ``python tests/golden/record.py`` at commit c7c09d2, before the
components/plant/controller seams were opened; test_golden_traces.py runs the same cases
with the current code and compares.
"""

from __future__ import annotations

SHIPPED = (
    "paper-occupancy-1-loads",
    "paper-occupancy-1-battery",
    "paper-occupancy-1",
    "paper-occupancy-2-loads",
    "paper-occupancy-2-battery",
    "paper-occupancy-2",
    "two-zone",
    "smoke",
    "epw-pvwatts-demand",
)

# case name -> (scenario, --set overrides)
CASES: dict[str, tuple[str, tuple[str, ...]]] = {
    **{name: (name, ()) for name in SHIPPED},
    "paper-occupancy-1+thermostat": ("paper-occupancy-1", ("controller.kind=thermostat",)),
    "two-zone+thermostat": ("two-zone", ("controller.kind=thermostat",)),
    "paper-occupancy-2+linear-mpc": ("paper-occupancy-2", ("controller.kind=linear-mpc",)),
    "two-zone+linear-mpc": ("two-zone", ("controller.kind=linear-mpc",)),
    "smoke+perfect": ("smoke", ("controller.forecast=perfect",)),
}

# columns that measure wall time, not the simulation
TIMING_SUFFIX = "time_s"
