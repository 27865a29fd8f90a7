"""examples/custom_plant_and_controller.py runs as documented."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def _example():
    path = ROOT / "examples" / "custom_plant_and_controller.py"
    spec = importlib.util.spec_from_file_location("custom_plant_and_controller", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_example_runs_both_controllers_on_its_plant(capsys):
    ex = _example()
    results = ex.main([str(ROOT / "scenarios" / "smoke.yaml")])
    assert set(results) == {"precool rule", "nl-empc + kalman"}
    for r in results.values():
        assert math.isfinite(r["energy_cost"]) and r["energy_cost"] >= 0
        assert math.isfinite(r["discomfort_kh"]) and r["discomfort_kh"] >= 0
    assert "nl-empc + kalman" in capsys.readouterr().out


def test_the_example_plant_reports_rounded_rooms_only(scenarios_dir):
    from hvacsim.plants.rc import rc_plant
    from hvacsim.scenario import load_scenario
    from hvacsim.simulate import structure_of

    ex = _example()
    sc = load_scenario(scenarios_dir / "smoke.yaml")
    plant = ex.BmsView(rc_plant(sc, structure_of(sc)), noise_std_k=0.3)
    m = plant.reset()
    assert m.node_temps_c is None
    tenths = m.room_temps_c * 10
    np.testing.assert_allclose(tenths, np.round(tenths), atol=1e-9)
    assert abs(m.room_temps_c[0] - 23.5) < 5 * 0.3  # the true room starts at 23.5 °C
