"""Nonlinear economic MPC in a receding (or shrinking) horizon.

Each step: load the measured state and forecast into the model built once, warm
start from the previous plan shifted by one step, solve with Ipopt, apply the
first control. A solve that does not end optimal (or at Ipopt's acceptable level)
is never used: the step falls back to the previous plan shifted by one step, or,
without one, to the safe rule of :func:`safe_rule`; the status says which.
"""

from __future__ import annotations

import logging
import time
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from hvacsim.estimators import Estimator, FullStateEstimator
from hvacsim.mpc import model as mpc_model
from hvacsim.mpc.solver import IpoptSolver, SolveResult
from hvacsim.system import (
    PLAN_FIELDS,
    PLAN_HEAT_FIELDS,
    Control,
    Decision,
    Plan,
    StepData,
    Structure,
)

if TYPE_CHECKING:
    from hvacsim.scenario import Scenario

log = logging.getLogger(__name__)


def safe_rule(st: Structure, data: StepData) -> Control:
    """Return the control of the rule used when no plan is at hand.

    Battery idle; in each zone whose measured room is above the next step's upper comfort
    limit, full flow, otherwise minimum flow; flows scaled down together if the forecast
    HVAC power would exceed its maximum. In each zone with a heat pump whose measured room
    is below the next step's lower limit, full heat, otherwise none.
    """
    t_out = data.disturbances[0, 0]
    ahu = st.air_handler_at(t_out)
    rooms = data.measurement.room_temps_c
    hot = ~np.isnan(data.temp_max_c[0]) & (rooms > np.nan_to_num(data.temp_max_c[0], nan=np.inf))
    flow = np.where(hot, ahu.flow_max_kg_s, ahu.flow_min_kg_s)
    heat = None
    if st.heat_pumps is not None:
        lo = np.nan_to_num(data.temp_min_c[0], nan=-np.inf)
        cold = ~np.isnan(data.temp_min_c[0]) & (rooms < lo)
        heat = np.where(cold, st.heat_pumps.capacity_kw, 0.0)

    # where even the minimum flows exceed the limit, the flows stay as they are (the plant
    # limits them); without a hot zone they are the minimum flows
    flow, s = ahu.flows_within_limit(flow, lambda f: ahu.power_kw(f, rooms, t_out), xtol=1e-9)
    if s is not None and s < 1.0:
        log.info("safe rule: flows scaled to %.3f of full to respect hvac_power_max_kw", s)
    return Control(flow_kg_s=flow, battery_power_kw=0.0, heat_kw=heat)


class RecedingHorizonMPC:
    """What the NL-EMPC and the linear MPC share.

    The plan followed, its warm-start guess, the estimator, the checkpoint and a step's
    decision with its fallbacks.
    """

    def __init__(
        self,
        structure: Structure,
        solver: IpoptSolver,
        warm_start: bool = True,
        estimator: Estimator | None = None,
    ) -> None:
        self.base = structure
        self.solver = solver
        self.warm_start = warm_start
        self.estimator: Estimator = estimator if estimator is not None else FullStateEstimator()
        self._models: dict[Any, tuple[Structure, object]] = {}
        self._previous: Plan | None = None  # last plan actually followed

    @property
    def model_node_names(self) -> tuple[str, ...]:
        """The states of the model the controller predicts with, its plans' temperatures.

        The plant's nodes, another network's (``controller.model``) or a reduced model's
        rooms and modes (``controller.reduction``).
        """
        return self.base.thermal.node_names

    def _guess(self, horizon: int) -> Plan | None:
        """Return the previous plan shifted by one step and fitted to ``horizon``."""
        if self.warm_start and self._previous is not None:
            return self._previous.shifted(1).trimmed(horizon)
        return None

    def _checkpoint_plan(self) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {}
        if self._previous is not None:
            for name in self._previous.fields_present():
                out[f"plan.{name}"] = np.asarray(getattr(self._previous, name))
            out["plan.objective"] = np.asarray(self._previous.objective)
        out.update({f"estimator.{k}": v for k, v in self.estimator.checkpoint().items()})
        return out

    def _restore_plan(self, saved: dict[str, np.ndarray]) -> None:
        if "plan.objective" in saved:
            names = [*PLAN_FIELDS, *(f for f in PLAN_HEAT_FIELDS if f"plan.{f}" in saved)]
            self._previous = Plan(
                **{name: np.array(saved[f"plan.{name}"]) for name in names},
                objective=float(saved["plan.objective"]),
            )
        self.estimator.restore(
            {
                k.removeprefix("estimator."): v
                for k, v in saved.items()
                if k.startswith("estimator.")
            }
        )

    def _decide(
        self,
        t0: float,
        st: Structure,
        result: SolveResult,
        data: StepData,
        powers: mpc_model.PlanPowers = mpc_model.nl_plan_powers,
    ) -> Decision:
        """Decide the step from a solve begun at ``t0``.

        The plan's first control if the solve is usable, otherwise the shifted previous
        plan or the safe rule. ``powers``: the model's fan, chiller and HVAC power of a
        solution.
        """
        if result.usable:
            if result.values is None or result.objective is None:
                raise RuntimeError(f"a solve ended {result.status} without a solution")
            plan = mpc_model.plan_from_values(st, result.values, result.objective, powers, data)
            self._previous = plan
            control = plan.first_control()
            status, objective = result.status, plan.objective
        else:
            plan, objective = None, float("nan")
            if self._previous is not None and len(self._previous.battery_power_kw) > 1:
                self._previous = self._previous.shifted(1)
                control = self._previous.first_control()
                status = f"fallback-shifted-plan: {result.status}"
            else:
                self._previous = None
                control = safe_rule(st, data)
                status = f"fallback-safe-rule: {result.status}"
            log.warning("solve ended %s (%s); %s", result.status, result.message, status)
        self.estimator.applied(control, data)
        return Decision(
            control=control,
            plan=plan,
            status=status,
            iterations=result.iterations,
            objective=objective,
            solve_time_s=time.perf_counter() - t0,
            solver_time_s=result.wall_time_s,
            ipopt_time_s=result.ipopt_time_s,
            retried_cold=result.retried_cold,
        )


class NLEMPC(RecedingHorizonMPC):
    """The nonlinear economic MPC controller."""

    def _model_for(self, horizon: int, step_of_day: int | None = None):
        """Return the structure and model of a window of ``horizon`` steps.

        With a multi-rate window, the one whose coarse stages start on the hour for a
        window that starts ``step_of_day`` steps into the day: one model per alignment,
        each built once (:mod:`hvacsim.mpc.stages`).
        """
        st = self.base.with_horizon(horizon)
        if st.stages is not None:
            st = replace(st, stages=st.stages.at(step_of_day))
        key = (horizon, None if st.stages is None else st.stages.phase)
        if key not in self._models:
            if any(h != horizon for h, _ in self._models):
                self._models.clear()  # shrinking horizons never come back to a length
            self._models[key] = (st, mpc_model.build_model(st))
        return self._models[key]

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return what the controller carries to the next step.

        That is the plan it follows, the estimator's state and, for the warm start, the
        multipliers of the last usable solve and which model they are of (arrays; see
        :meth:`restore`).
        """
        out = self._checkpoint_plan()
        last = self.solver.last_solved_model()
        for (horizon, phase), (_, mdl) in self._models.items():
            if mdl is last or (last is None and len(self._models) == 1):
                out["horizon"] = np.asarray(horizon)
                if phase is not None:
                    out["phase"] = np.asarray(phase)
                duals = self.solver.warm_state(mdl)
                if duals is not None:
                    for i, d in enumerate(duals):
                        out[f"duals.{i}"] = d
        return out

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint` (a resumed run)."""
        self._restore_plan(saved)
        if "horizon" in saved:
            phase = int(saved["phase"]) if "phase" in saved else None
            _, mdl = self._model_for(int(saved["horizon"]), phase)
            if "duals.0" in saved:
                self.solver.set_warm_state(mdl, tuple(saved[f"duals.{i}"] for i in range(3)))

    def step(self, data: StepData) -> Decision:
        """Estimate the initial state, solve the window's NLP, apply its first control."""
        t0 = time.perf_counter()
        x0 = self.estimator.estimate(data)
        st, mdl = self._model_for(data.horizon_steps, data.step_of_day)
        guess = self._guess(data.horizon_steps)
        # multipliers shift along with the primal point while the window keeps its length
        # (a shrinking horizon builds a new model, whose solver starts cold); a multi-rate
        # window's models start from one another's (IpoptSolver)
        self.solver.warm_duals = guess is not None
        start = mpc_model.start_values(st, data, x0, guess)
        result = self.solver.solve(mdl, mpc_model.data_values(st, data, x0), start)
        return self._decide(t0, st, result, data)


def make_nl_empc(
    scenario: Scenario, structure: Structure, solver: IpoptSolver | None = None
) -> NLEMPC:
    """Build the NL-EMPC of a scenario (:func:`hvacsim.controllers.predictive_parts`).

    ``solver`` replaces the configured one (tests).
    """
    from hvacsim.controllers import configured_solver, predictive_parts

    st, estimator = predictive_parts(scenario, structure)
    if solver is None:
        solver = configured_solver(scenario)
    return NLEMPC(st, solver, scenario.controller.warm_start, estimator)
