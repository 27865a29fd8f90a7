"""An identification experiment: independent pseudo-random inputs in every zone.

Under a thermostat every zone's input moves with the others (one weather, one occupancy,
one law), so data recorded under it cannot tell which zone's air cools which room: an
RC fit then lumps the zones (docs/identify.md, "Identified on an excitation experiment").
This controller excites each zone on its own. Each step:

- **HVAC**: each zone's supply-air flow follows a sequence of levels of its own, each
  drawn uniformly in [u_min, u_max] of the zone and held for a number of steps drawn
  uniformly between ``controller.excitation.hold_min`` and ``hold_max`` (inclusive). A
  zone with a heat pump draws its heat, uniformly in [0, Q_h,max], with each level of its
  flow (the two independent). The level is kept as a share of the range, so a range
  that changes with the outdoor temperature keeps the share. Segment j of zone i is drawn
  from ``numpy.random.default_rng([seed, i, j])``: the zones' sequences are independent
  of each other, of the weather and of the run's length, and a resumed run continues
  them (the checkpoint holds each zone's segment and steps left). Occupancy plays no
  part: the sequences run day and night.
- **Guard**: a room above ``guard_c``'s upper limit gets full flow and no heat, one below
  its lower limit the minimum flow and full heat (no heat without a heat pump), for as
  long as it stays outside; its sequence runs on meanwhile. Such a step's solver_status
  in trace.csv is ``excitation-guard: <zones>``; the log says when a zone enters and
  leaves the guard.
- **Fans**: flows whose fans alone would exceed P_H,max are scaled down together towards
  u_min until they fit (the chiller's share beyond P_H,max is the plant's: the supply air
  comes out warmer, as it does for every controller), and the log says so.
- **Battery** idle, **PV** as it comes.

See docs/controllers.md.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from hvacsim.components.air_handler import AirHandler
from hvacsim.scenario import Scenario, parse_duration
from hvacsim.system import Control, Decision, StepData, Structure

log = logging.getLogger(__name__)

__all__ = ["Excitation", "make_excitation", "STATUS", "GUARD_STATUS"]

STATUS = "excitation"
GUARD_STATUS = "excitation-guard"


class Excitation:
    """Independent pseudo-random flows (and heat) per zone, with a guard on the rooms.

    Parameters
    ----------
    structure
        The building's equipment (air handlers, heat pumps) and step.
    seed
        Seed of the sequences.
    hold_min_steps, hold_max_steps
        Shortest and longest hold of a level [steps], 1 ≤ hold_min_steps ≤ hold_max_steps.
    guard_c
        (T_low, T_high): the rooms' guard band [°C].
    """

    def __init__(
        self,
        structure: Structure,
        seed: int,
        hold_min_steps: int,
        hold_max_steps: int,
        guard_c: tuple[float, float],
    ) -> None:
        if not 1 <= hold_min_steps <= hold_max_steps:
            raise ValueError(
                f"expected 1 <= hold_min_steps <= hold_max_steps, found {hold_min_steps}, "
                f"{hold_max_steps}"
            )
        if not guard_c[0] < guard_c[1]:
            raise ValueError(f"expected a guard band (T_low, T_high), found {guard_c}")
        self.st = structure
        self.seed = int(seed)
        self.hold_min_steps = int(hold_min_steps)
        self.hold_max_steps = int(hold_max_steps)
        self.guard_c = (float(guard_c[0]), float(guard_c[1]))
        n = structure.n_zones
        self.segment = np.full(n, -1, dtype=np.int64)  # each zone's segment (-1: none yet)
        self.steps_left = np.zeros(n, dtype=np.int64)  # steps left of its level
        self.flow_share = np.zeros(n)  # the level, as a share of [u_min, u_max]
        self.heat_share = np.zeros(n)  # the heat, as a share of [0, Q_h,max]
        self.guarded = np.zeros(n, dtype=np.int64)  # -1 below, +1 above the band, 0 inside
        self.guard_steps = np.zeros(n, dtype=np.int64)  # steps each zone was guarded

    def draw(self, zone: int, segment: int) -> tuple[float, float, int]:
        """Return the flow share, heat share and hold [steps] of a zone's segment."""
        rng = np.random.default_rng([self.seed, zone, segment])
        flow_share, heat_share = rng.uniform(0.0, 1.0, size=2)
        hold = int(rng.integers(self.hold_min_steps, self.hold_max_steps + 1))
        return float(flow_share), float(heat_share), hold

    def advance(self) -> None:
        """Move every zone one step along its sequence (a new level where one ends)."""
        for i in range(self.st.n_zones):
            if self.steps_left[i] == 0:
                self.segment[i] += 1
                self.flow_share[i], self.heat_share[i], hold = self.draw(i, int(self.segment[i]))
                self.steps_left[i] = hold
            self.steps_left[i] -= 1

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return where each zone is in its sequence, and the guard's state."""
        return {
            "segment": self.segment.copy(),
            "steps_left": self.steps_left.copy(),
            "flow_share": self.flow_share.copy(),
            "heat_share": self.heat_share.copy(),
            "guarded": self.guarded.copy(),
            "guard_steps": self.guard_steps.copy(),
        }

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint` (a resumed run)."""
        self.segment = np.array(saved["segment"], dtype=np.int64)
        self.steps_left = np.array(saved["steps_left"], dtype=np.int64)
        self.flow_share = np.array(saved["flow_share"], dtype=float)
        self.heat_share = np.array(saved["heat_share"], dtype=float)
        self.guarded = np.array(saved["guarded"], dtype=np.int64)
        self.guard_steps = np.array(saved["guard_steps"], dtype=np.int64)

    def step(self, data: StepData) -> Decision:
        """Decide the step: each zone's level of its sequence, or the guard's."""
        t0 = time.perf_counter()
        st = self.st
        rooms = np.asarray(data.measurement.room_temps_c, dtype=float)
        t_out = float(data.disturbances[0, 0])
        ahu = st.air_handler_at(t_out)
        self.advance()
        lo, hi = ahu.flow_min_kg_s, ahu.flow_max_kg_s
        flow = lo + self.flow_share * (hi - lo)
        hp = st.heat_pumps
        heat = None if hp is None else self.heat_share * hp.capacity_kw
        guard = np.where(rooms > self.guard_c[1], 1, np.where(rooms < self.guard_c[0], -1, 0))
        flow = np.where(guard > 0, hi, np.where(guard < 0, lo, flow))
        if heat is not None and hp is not None:
            heat = np.where(guard > 0, 0.0, np.where(guard < 0, hp.capacity_kw, heat))
        self._log_guard(guard, rooms)
        flow = self._fit_fans(ahu, flow)
        names = [z for z, g in zip(st.thermal.zone_names, guard, strict=True) if g != 0]
        status = f"{GUARD_STATUS}: {','.join(names)}" if names else STATUS
        return Decision(
            control=Control(
                flow_kg_s=flow,
                battery_power_kw=0.0,
                heat_kw=None if heat is None else np.asarray(heat, dtype=float),
            ),
            plan=None,
            status=status,
            iterations=None,
            objective=float("nan"),
            solve_time_s=time.perf_counter() - t0,
            solver_time_s=0.0,
        )

    def _log_guard(self, guard: np.ndarray, rooms: np.ndarray) -> None:
        """Count the guarded steps and log each zone's entering and leaving the guard."""
        zones = self.st.thermal.zone_names
        self.guard_steps += guard != 0
        for i in np.flatnonzero(guard != self.guarded):
            if guard[i] != 0:
                log.info(
                    "excitation guard: %s room at %.2f °C, outside [%g, %g] °C: %s until it is "
                    "back inside",
                    zones[i],
                    rooms[i],
                    *self.guard_c,
                    "full flow, no heat" if guard[i] > 0 else "minimum flow, full heat",
                )
            else:
                log.info(
                    "excitation guard: %s room back inside at %.2f °C (%d guarded steps so far)",
                    zones[i],
                    rooms[i],
                    self.guard_steps[i],
                )
        self.guarded = guard.astype(np.int64)

    @staticmethod
    def _fit_fans(ahu: AirHandler, flow: np.ndarray) -> np.ndarray:
        """Scale the flows down together towards u_min until the fans fit in P_H,max."""
        fitted, scale = ahu.flows_within_limit(flow, ahu.fan_power_kw)
        if scale is None:
            raise ValueError(
                "the fans at the zones' minimum flows exceed hvac_power_max_kw: the "
                "excitation cannot run this building"
            )
        if scale < 1.0:
            log.info(
                "excitation: flows scaled to %.3f of their levels for the fans' power limit",
                scale,
            )
        return fitted


def make_excitation(scenario: Scenario, structure: Structure, solver: object = None) -> Excitation:
    """Build the excitation experiment of a scenario (``controller.excitation``).

    ``solver`` is not used: the experiment solves nothing. The hold durations are whole
    numbers of steps (the scenario's validation checks it).
    """
    cfg = scenario.controller.excitation
    step_s = scenario.time.step_td.total_seconds()
    hold_min = parse_duration(cfg.hold_min).total_seconds() / step_s
    hold_max = parse_duration(cfg.hold_max).total_seconds() / step_s
    n_min, n_max = math.floor(hold_min + 0.5), math.floor(hold_max + 0.5)
    lo, hi = cfg.guard_c
    log.info(
        "excitation: seed %d, each level held %d-%d steps (%s-%s), guard [%g, %g] °C, battery idle",
        cfg.seed,
        n_min,
        n_max,
        cfg.hold_min,
        cfg.hold_max,
        lo,
        hi,
    )
    return Excitation(structure, cfg.seed, n_min, n_max, (lo, hi))
