"""Shared fixtures: scenario paths and one smoke run reused by several tests."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


@pytest.fixture(scope="session")
def scenarios_dir() -> Path:
    return SCENARIOS


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory):
    """The smoke scenario run once, with its outputs on disk."""
    from hvacsim.runner import run_scenario
    from hvacsim.scenario import load_scenario

    sc = load_scenario(SCENARIOS / "smoke.yaml")
    out = tmp_path_factory.mktemp("smoke") / "run"
    result = run_scenario(sc, out, plots=True)
    return sc, result
