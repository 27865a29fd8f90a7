"""A user-written plant and controller in hvacsim's closed loop.

The plant is the scenario's own RC building seen through a building-management system:
room sensors with Gaussian noise and a 0.1 K resolution, and no wall or slab temperatures.
The controller is a pre-cooling rule. Both implement hvacsim's protocols
(``hvacsim.plants.Plant``, ``hvacsim.controllers.Controller``) and nothing else; neither
is registered in the package. The script runs the rule, and then hvacsim's NL-EMPC with a
Kalman filter (it cannot see the walls either), on the same plant, and prints both bills::

    python examples/custom_plant_and_controller.py [SCENARIO.yaml] [--set KEY=VALUE ...]
"""

from __future__ import annotations

import sys
import time

import numpy as np

from hvacsim.plants.rc import rc_plant
from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop, structure_of
from hvacsim.system import Control, Decision, Disturbance, Measurement, StepData


class BmsView:
    """The RC plant behind noisy, rounded room sensors (a Plant).

    Parameters
    ----------
    inner
        The plant whose rooms are sensed (anything with the Plant protocol).
    noise_std_k
        Standard deviation of a sensor's error [K].
    resolution_k
        The sensors' resolution [K].
    seed
        Seed of the sensor noise; step k draws from ``default_rng([seed, k])``, so a
        resumed run senses what an uninterrupted one would.
    """

    def __init__(self, inner, noise_std_k=0.1, resolution_k=0.1, seed=0) -> None:
        self.inner = inner
        self.node_names = tuple(inner.st.thermal.zone_names)  # rooms only
        self.noise_std_k, self.resolution_k, self.seed = noise_std_k, resolution_k, seed
        self.k = 0

    def _sensed(self, m: Measurement) -> Measurement:
        rng = np.random.default_rng([self.seed, self.k])
        noisy = m.room_temps_c + rng.normal(0.0, self.noise_std_k, len(m.room_temps_c))
        rounded = np.round(noisy / self.resolution_k) * self.resolution_k
        return Measurement(room_temps_c=rounded, soc=m.soc, meter=m.meter)  # no nodes

    def reset(self) -> Measurement:
        """Reset the building; sense its rooms."""
        self.k = 0
        return self._sensed(self.inner.reset())

    def step(self, control: Control, truth: Disturbance) -> Measurement:
        """Advance the building one step; sense its rooms at the end."""
        m = self.inner.step(control, truth)
        self.k += 1
        return self._sensed(m)

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return the step count and the building's state."""
        return {"k": np.asarray(self.k), **self.inner.checkpoint()}

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a checkpoint."""
        self.k = int(saved["k"])
        self.inner.restore({k: v for k, v in saved.items() if k != "k"})


class Precool:
    """Pre-cool on cheap energy before people come (a Controller).

    Whenever someone is due within ``lookahead`` steps, a proportional law cools towards
    the lower comfort limit while energy is cheaper than it will be, otherwise to 1 K below
    the upper limit; nobody due, no cooling.

    Parameters
    ----------
    flow_max_kg_s
        The most supply-air flow of each zone [kg/s].
    gain_kg_s_per_k
        Flow per K of room temperature above the target [kg/s per K].
    lookahead
        Steps ahead in which a higher price triggers pre-cooling.
    """

    def __init__(self, flow_max_kg_s, gain_kg_s_per_k=1.0, lookahead=8) -> None:
        self.flow_max_kg_s = np.asarray(flow_max_kg_s, dtype=float)
        self.gain, self.lookahead = gain_kg_s_per_k, lookahead

    def step(self, data: StepData) -> Decision:
        """Decide the step from the measured rooms, the occupancy and the prices ahead."""
        t0 = time.perf_counter()
        rooms = data.measurement.room_temps_c
        ahead = slice(0, self.lookahead + 1)
        occupied = np.flatnonzero(data.occupied[ahead] > 0)
        if len(occupied) == 0:  # nobody comes within the look-ahead: no cooling
            target = np.full_like(rooms, np.inf)
        else:
            # the band of the first occupied step ahead (row k bands step t+k+1)
            row = max(int(occupied[0]) - 1, 0)
            lo, hi = data.temp_min_c[row], data.temp_max_c[row]
            dearer_soon = (
                data.price_per_kwh[1 : self.lookahead + 1].max(initial=0.0)
                > (data.price_per_kwh[0])
            )
            target = lo + 0.5 if dearer_soon else hi - 1.0
        flow = np.clip(self.gain * (rooms - target), 0.0, self.flow_max_kg_s)
        return Decision(
            control=Control(flow_kg_s=flow, battery_power_kw=0.0),
            plan=None,
            status="rule",
            iterations=None,
            objective=float("nan"),
            solve_time_s=time.perf_counter() - t0,
            solver_time_s=0.0,
        )

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return nothing: the rule carries nothing from step to step."""
        return {}

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a checkpoint (nothing to restore)."""


def bill(loop: ClosedLoop) -> dict[str, float]:
    """Run the loop to the end; return its energy cost and discomfort."""
    cost = discomfort = 0.0
    dt_h = loop.structure.dt_h
    while loop.k < loop.n_steps:
        rec = loop.advance()
        cost += rec.cost
        discomfort += float(np.sum(rec.comfort_violation_k)) * dt_h
    return {"energy_cost": cost, "discomfort_kh": discomfort}


def main(argv: list[str]) -> dict[str, dict[str, float]]:
    """Run the rule and the NL-EMPC on the BMS view of a scenario's building."""
    path = (
        argv[0]
        if argv and not argv[0].startswith("--")
        else "scenarios/paper-occupancy-2-loads.yaml"
    )
    overrides = [a for i, a in enumerate(argv) if i > 0 and argv[i - 1] == "--set"]
    # rooms-only plant: the MPC needs a Kalman filter instead of the full state
    sc = load_scenario(path, [*overrides, "controller.estimator.kind=kalman"])
    results = {}
    plant = BmsView(rc_plant(sc, structure_of(sc)))
    rule = Precool(structure_of(sc).air_handler.flow_max_kg_s)
    results["precool rule"] = bill(ClosedLoop(sc, plant=plant, controller=rule))
    plant = BmsView(rc_plant(sc, structure_of(sc)))
    results["nl-empc + kalman"] = bill(ClosedLoop(sc, plant=plant))
    for name, r in results.items():
        print(
            f"{name:18s} cost {r['energy_cost']:.4f} {sc.tariff.currency}, "
            f"discomfort {r['discomfort_kh']:.3f} K·h"
        )
    return results


if __name__ == "__main__":
    main(sys.argv[1:])
