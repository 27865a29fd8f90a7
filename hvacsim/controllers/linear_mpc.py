"""Economic MPC on the Jacobian-linearised model (:mod:`hvacsim.mpc.linear_model`).

The same receding-horizon loop as :class:`~hvacsim.controllers.nl_empc.NLEMPC`: load the
measured state and forecast, warm start from the previous plan shifted by one step, solve
(a linear program, by Ipopt through Pyomo like the NL-EMPC), apply the first control to the
nonlinear plant. A solve that does not end optimal (or at Ipopt's acceptable level) is
never used: the step falls back to the previous plan shifted by one step or, without one,
to :func:`~hvacsim.controllers.nl_empc.safe_rule`, with the same status strings.

The operating point is fixed for the run. Its outdoor temperature, unless configured, is
the mean forecast outdoor temperature of the first step's prediction window, so it is
resolved (and logged) at the first step.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from hvacsim.controllers.nl_empc import RecedingHorizonMPC
from hvacsim.errors import ScenarioError
from hvacsim.estimators import Estimator
from hvacsim.mpc import linear_model as lin
from hvacsim.mpc import model as mpc_model
from hvacsim.mpc.solver import IpoptSolver
from hvacsim.scenario import Scenario
from hvacsim.system import Decision, StepData, Structure

log = logging.getLogger(__name__)

# Ipopt options that tell it the derivatives of a linear program are constant; options
# configured in controller.solver.options take precedence.
LP_OPTIONS: dict[str, str] = {
    "jac_c_constant": "yes",
    "jac_d_constant": "yes",
    "hessian_constant": "yes",
}


class LinearMPC(RecedingHorizonMPC):
    """The economic MPC with the model linearised around a fixed operating point.

    flow_kg_s, room_temp_c: u0 and y0 of each zone [kg/s, °C]; outdoor_temp_c: T_out0
    [°C], or None for the mean forecast outdoor temperature of the first window.
    """

    def __init__(
        self,
        structure: Structure,
        solver: IpoptSolver,
        flow_kg_s: np.ndarray,
        room_temp_c: np.ndarray,
        outdoor_temp_c: float | None,
        warm_start: bool = True,
        estimator: Estimator | None = None,
    ) -> None:
        super().__init__(structure, solver, warm_start, estimator)
        self._flow_kg_s = np.asarray(flow_kg_s, dtype=float)
        self._room_temp_c = np.asarray(room_temp_c, dtype=float)
        self._outdoor_temp_c = outdoor_temp_c
        self.linearised: lin.LinearisedModel | None = None

    def _linearised_for(self, data: StepData) -> lin.LinearisedModel:
        if self.linearised is None:
            t_out0 = self._outdoor_temp_c
            if t_out0 is None:
                t_out0 = float(np.mean(data.disturbances[:, lin.T_OUT]))
            point = lin.OperatingPoint(self._flow_kg_s, self._room_temp_c, t_out0)
            self.linearised = lin.linearise(self.base, point)
            log.info(
                "linear MPC: linearised around flow %s kg/s, room %s °C, outdoor %.2f °C",
                np.round(point.flow_kg_s, 4).tolist(),
                np.round(point.room_temp_c, 3).tolist(),
                t_out0,
            )
        return self.linearised

    def _model_for(self, horizon: int, lm: lin.LinearisedModel):
        if horizon not in self._models:
            st = self.base.with_horizon(horizon)
            self._models.clear()  # shrinking horizons never come back to a length
            self._models[horizon] = (st, lin.build_model(st, lm))
        return self._models[horizon]

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return what the controller carries to the next step.

        That is the plan it follows and the operating point's outdoor temperature, once
        resolved (see :meth:`restore`).
        """
        out = self._checkpoint_plan()
        if self.linearised is not None:
            out["outdoor_temp_c"] = np.asarray(self.linearised.point.outdoor_temp_c)
        return out

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint` (a resumed run).

        The plan to warm-start from and the operating point are the interrupted run's.
        """
        self._restore_plan(saved)
        if "outdoor_temp_c" in saved:
            self._outdoor_temp_c = float(saved["outdoor_temp_c"])
            self.linearised = None
            self._models.clear()

    def step(self, data: StepData) -> Decision:
        """Estimate the initial state, solve the window's LP, apply its first control."""
        t0 = time.perf_counter()
        x0 = self.estimator.estimate(data)
        lm = self._linearised_for(data)
        st, mdl = self._model_for(data.horizon_steps, lm)
        start = lin.start_values(st, lm, data, x0, self._guess(data.horizon_steps))
        result = self.solver.solve(mdl, mpc_model.data_values(st, data, x0), start)
        return self._decide(t0, st, result, data, lin.plan_powers(lm))


def operating_flow_kg_s(scenario: Scenario, structure: Structure) -> np.ndarray:
    """Return u0 of each zone [kg/s]: the configured flow, or the middle of the range.

    A configured flow outside a zone's range is a :class:`~hvacsim.errors.ScenarioError`.
    """
    u0 = scenario.controller.linearisation.flow_kg_s
    lo, hi = structure.air_handler.flow_min_kg_s, structure.air_handler.flow_max_kg_s
    if u0 is None:
        return 0.5 * (lo + hi)
    names = structure.thermal.zone_names
    bad = [names[z] for z in range(len(lo)) if not lo[z] <= u0 <= hi[z]]
    if bad:
        raise ScenarioError(
            f"the linearisation flow {u0} kg/s lies outside the flow range of zone(s) "
            f"{', '.join(bad)} (building.zones.<zone>.flow_min_kg_s … flow_max_kg_s)",
            key="controller.linearisation.flow_kg_s",
        )
    return np.full(len(lo), float(u0))


def operating_room_temp_c(scenario: Scenario, structure: Structure) -> np.ndarray:
    """y0 of each zone [°C]: the configured temperature or the occupied band's centre."""
    y0 = scenario.controller.linearisation.room_temp_c
    if y0 is None:
        lo, hi = scenario.occupancy.comfort_occupied_c
        y0 = 0.5 * (lo + hi)
    return np.full(structure.n_zones, float(y0))


def make_linear_mpc(
    scenario: Scenario, structure: Structure, solver: IpoptSolver | None = None
) -> LinearMPC:
    """Build the linear MPC of a scenario (:func:`hvacsim.controllers.predictive_parts`).

    ``solver`` replaces the configured one (tests).
    """
    from hvacsim.controllers import configured_solver, predictive_parts

    cfg = scenario.controller
    st, estimator = predictive_parts(scenario, structure)
    if solver is None:
        solver = configured_solver(scenario, LP_OPTIONS)
    return LinearMPC(
        st,
        solver,
        flow_kg_s=operating_flow_kg_s(scenario, st),
        room_temp_c=operating_room_temp_c(scenario, st),
        outdoor_temp_c=cfg.linearisation.outdoor_temp_c,
        warm_start=cfg.warm_start,
        estimator=estimator,
    )
