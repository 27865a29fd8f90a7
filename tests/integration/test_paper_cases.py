"""The source paper's six cases over a whole day: what the paper reports, where robust.

Two occupancy patterns × {loads, loads + battery, loads + battery + PV}. Each run
takes well under a minute; the six together are the slowest part of the suite.
"""

from __future__ import annotations

import numpy as np
import pytest

from hvacsim.io.results import read_trace

PATTERNS = (1, 2)
CONFIGS = ("loads", "battery", "full")


def _file(pattern: int, config: str) -> str:
    return f"paper-occupancy-{pattern}" + ("" if config == "full" else f"-{config}") + ".yaml"


@pytest.fixture(scope="module")
def paper_runs(scenarios_dir, tmp_path_factory):
    from hvacsim.runner import run_scenario
    from hvacsim.scenario import load_scenario

    out = {}
    for p in PATTERNS:
        for c in CONFIGS:
            sc = load_scenario(scenarios_dir / _file(p, c))
            res = run_scenario(sc, tmp_path_factory.mktemp(f"p{p}{c}"), plots=False)
            out[p, c] = (sc, res.kpis, read_trace(res.out_dir / "trace.csv"))
    return out


@pytest.mark.parametrize("pattern", PATTERNS)
def test_cost_ordering(paper_runs, pattern):
    cost = {c: paper_runs[pattern, c][1]["total_cost"] for c in CONFIGS}
    assert cost["loads"] > cost["battery"] > cost["full"]


@pytest.mark.parametrize("pattern", PATTERNS)
@pytest.mark.parametrize("config", CONFIGS)
def test_no_discomfort_and_no_failures(paper_runs, pattern, config):
    _, kpis, _ = paper_runs[pattern, config]
    assert kpis["thermal_discomfort_kh"] == pytest.approx(0.0, abs=1e-9)
    assert kpis["solver_failures"] == 0


def _hours_to_next_occupancy(trace) -> np.ndarray:
    occ = trace.occupied.to_numpy().astype(bool)
    n = len(occ)
    out = np.full(n, np.inf)
    nxt = np.inf
    for k in range(n - 1, -1, -1):
        nxt = 0 if occ[k] else nxt + 0.25
        out[k] = nxt
    return out


@pytest.mark.parametrize("pattern", PATTERNS)
@pytest.mark.parametrize("config", ("loads", "battery"))
def test_hvac_off_while_unoccupied_except_before_occupancy(paper_runs, pattern, config):
    _, _, t = paper_runs[pattern, config]
    ahead = _hours_to_next_occupancy(t)
    idle = (~t.occupied.astype(bool).to_numpy()) & (ahead > 1.0)
    assert idle.sum() > 20
    assert t.hvac_power_kw[idle].max() < 1e-3


@pytest.mark.parametrize("config", CONFIGS)
def test_hvac_off_in_pattern_1_cool_night(paper_runs, config):
    _, _, t = paper_runs[1, config]
    night = t.occupied.astype(bool) & (t.time.dt.tz_convert("America/Los_Angeles").dt.hour < 6)
    assert night.sum() == 24
    in_band = t.temp_room_c[night].between(21.0, 25.0).all()
    assert in_band
    assert t.hvac_power_kw[night].max() < 1e-3


@pytest.mark.parametrize("pattern", PATTERNS)
@pytest.mark.parametrize("config", ("battery", "full"))
def test_battery_charges_cheap_and_discharges_in_the_peak(paper_runs, pattern, config):
    """The battery charges on cheap energy (the lowest price, or PV surplus when nothing is
    bought) and discharges in the 17:00-21:00 peak."""
    _, _, t = paper_runs[pattern, config]
    hour = t.time.dt.tz_convert("America/Los_Angeles").dt.hour
    free = (t.grid_power_kw < 1e-6) & (t.pv_kw > 0)
    cheapest = t.price_per_kwh == t.price_per_kwh.min()
    peak = (hour >= 17) & (hour < 21)
    charged = t.battery_power_kw.clip(lower=0)
    assert charged[cheapest | free].sum() * 0.25 > 1.0  # kWh
    # energy-weighted price of what was charged (PV surplus counts as free) is below the
    # day's mean price (0.138 $/kWh for this tariff), far below the peak price
    paid = t.price_per_kwh.where(~free, 0.0)
    assert (charged * paid).sum() / charged.sum() < t.price_per_kwh.mean()
    assert t.battery_power_kw[peak].sum() * 0.25 < -0.5  # net kWh discharged in the peak
