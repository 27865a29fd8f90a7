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

import numpy as np
from scipy.optimize import brentq

from hvacsim.controllers.base import Decision
from hvacsim.mpc import model as mpc_model
from hvacsim.mpc.problem import PLAN_FIELDS, Plan, StepData, Structure
from hvacsim.mpc.solver import IpoptSolver, SolveResult
from hvacsim.physics import hvac
from hvacsim.plant import Control, PlantState

log = logging.getLogger(__name__)


def safe_rule(st: Structure, state: PlantState, data: StepData) -> Control:
    """The rule used when no plan is at hand: battery idle; in each zone whose room is
    above the next step's upper comfort limit, full flow, otherwise minimum flow; flows
    scaled down together if the forecast HVAC power would exceed its maximum."""
    rooms = state.temps_c[st.thermal.zone_index]
    hot = ~np.isnan(data.temp_max_c[0]) & (rooms > np.nan_to_num(data.temp_max_c[0], nan=np.inf))
    flow = np.where(hot, st.flow_max_kg_s, st.flow_min_kg_s)
    t_out = data.disturbances[0, 0]

    def power(scale: float) -> float:
        f = st.flow_min_kg_s + scale * (flow - st.flow_min_kg_s)
        fan = np.sum(hvac.fan_power_kw(f, st.fan_rated_power_w, st.fan_rated_flow_kg_s))
        chil = hvac.chiller_power_kw(
            f, rooms, t_out, st.supply_air_temp_c, st.cp_air_j_per_kg_k, st.cop, st.return_ratio
        )
        return fan + chil - st.hvac_power_max_kw

    if hot.any() and power(1.0) > 0 and power(0.0) < 0:
        s = brentq(power, 0.0, 1.0, xtol=1e-9)
        flow = st.flow_min_kg_s + s * (flow - st.flow_min_kg_s)
        log.info("safe rule: flows scaled to %.3f of full to respect hvac_power_max_kw", s)
    return Control(flow_kg_s=flow, battery_power_kw=0.0)


class RecedingHorizonMPC:
    """What the NL-EMPC and the linear MPC share: the plan followed, its warm-start
    guess, its checkpoint and a step's decision with its fallbacks."""

    def __init__(self, structure: Structure, solver: IpoptSolver, warm_start: bool = True) -> None:
        self.base = structure
        self.solver = solver
        self.warm_start = warm_start
        self._models: dict[int, tuple[Structure, object]] = {}
        self._previous: Plan | None = None  # last plan actually followed

    def _guess(self, horizon: int) -> Plan | None:
        """The previous plan shifted by one step and fitted to ``horizon`` (warm start)."""
        if self.warm_start and self._previous is not None:
            return _fit(self._previous.shifted(1), horizon)
        return None

    def _checkpoint_plan(self) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {}
        if self._previous is not None:
            for name in PLAN_FIELDS:
                out[f"plan.{name}"] = np.asarray(getattr(self._previous, name))
            out["plan.objective"] = np.asarray(self._previous.objective)
        return out

    def _restore_plan(self, saved: dict[str, np.ndarray]) -> None:
        if "plan.objective" in saved:
            self._previous = Plan(
                **{name: np.array(saved[f"plan.{name}"]) for name in PLAN_FIELDS},
                objective=float(saved["plan.objective"]),
            )

    def _decide(
        self,
        t0: float,
        st: Structure,
        result: SolveResult,
        state: PlantState,
        data: StepData,
        powers: mpc_model.PlanPowers = mpc_model.nl_plan_powers,
    ) -> Decision:
        """The step's decision from a solve begun at ``t0``: the plan's first control if
        the solve is usable, otherwise the shifted previous plan or the safe rule.
        ``powers``: the model's fan, chiller and HVAC power of a solution."""
        if result.usable:
            plan = mpc_model.plan_from_values(st, result.values, result.objective, powers)
            self._previous = plan
            control = Control(plan.flow_kg_s[0].copy(), float(plan.battery_power_kw[0]))
            status, objective = result.status, plan.objective
        else:
            plan, objective = None, float("nan")
            if self._previous is not None and len(self._previous.battery_power_kw) > 1:
                self._previous = self._previous.shifted(1)
                p = self._previous
                control = Control(p.flow_kg_s[0].copy(), float(p.battery_power_kw[0]))
                status = f"fallback-shifted-plan: {result.status}"
            else:
                self._previous = None
                control = safe_rule(st, state, data)
                status = f"fallback-safe-rule: {result.status}"
            log.warning("solve ended %s (%s); %s", result.status, result.message, status)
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

    def _model_for(self, horizon: int):
        if horizon not in self._models:
            st = self.base.with_horizon(horizon)
            self._models.clear()  # shrinking horizons never come back to a length
            self._models[horizon] = (st, mpc_model.build_model(st))
        return self._models[horizon]

    def checkpoint(self) -> dict[str, np.ndarray]:
        """What the controller carries to the next step: the plan it follows and, for
        the warm start, the last solve's multipliers (arrays; see :meth:`restore`)."""
        out = self._checkpoint_plan()
        if self._models:
            ((horizon, (_, mdl)),) = self._models.items()
            out["horizon"] = np.asarray(horizon)
            duals = self.solver.warm_state(mdl)
            if duals is not None:
                for i, d in enumerate(duals):
                    out[f"duals.{i}"] = d
        return out

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint` (a resumed run)."""
        self._restore_plan(saved)
        if "horizon" in saved:
            _, mdl = self._model_for(int(saved["horizon"]))
            if "duals.0" in saved:
                self.solver.set_warm_state(mdl, tuple(saved[f"duals.{i}"] for i in range(3)))

    def step(self, state: PlantState, data: StepData) -> Decision:
        t0 = time.perf_counter()
        st, mdl = self._model_for(data.horizon_steps)
        guess = self._guess(data.horizon_steps)
        # multipliers shift along with the primal point only while the window keeps its
        # length (a shrinking horizon builds a new model, whose solver starts cold)
        self.solver.warm_duals = guess is not None
        start = mpc_model.start_values(st, data, guess)
        result = self.solver.solve(mdl, mpc_model.data_values(st, data), start)
        return self._decide(t0, st, result, state, data)


def _fit(plan: Plan, horizon: int) -> Plan:
    """Trim (shrinking horizon) a plan to ``horizon`` steps."""
    w = len(plan.battery_power_kw)
    if w == horizon:
        return plan
    if w < horizon:
        raise ValueError("a plan cannot be lengthened")
    return Plan(
        temps_c=plan.temps_c[: horizon + 1],
        soc=plan.soc[: horizon + 1],
        flow_kg_s=plan.flow_kg_s[:horizon],
        battery_power_kw=plan.battery_power_kw[:horizon],
        fan_power_kw=plan.fan_power_kw[:horizon],
        chiller_power_kw=plan.chiller_power_kw[:horizon],
        hvac_power_kw=plan.hvac_power_kw[:horizon],
        grid_power_kw=plan.grid_power_kw[:horizon],
        pv_curtailed_kw=plan.pv_curtailed_kw[:horizon],
        slack_k=plan.slack_k[: horizon + 1],
        objective=plan.objective,
    )
