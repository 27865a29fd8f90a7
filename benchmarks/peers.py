"""hvacsim's NL-EMPC problem written in do-mpc and in plain CasADi, as closed-loop controllers.

Both peers are controllers (``step(data) -> Decision``) that replace hvacsim's
controller in :class:`hvacsim.simulate.ClosedLoop` (``loop.controller = peer``), so the
plant, the truth and the forecasts are hvacsim's own. Each builds, from the same
:class:`~hvacsim.system.Structure` and, every step, the same
:class:`~hvacsim.system.StepData`, the NLP of docs/model.md (the one that
hvacsim/mpc/model.py states):

    minimise   Σ_k price_k P_T,k τ_h + penalty τ_h Σ_{j=1..W} Σ_z s_{j,z}
    subject to x_{k+1} = A x_k + B (u_k ∘ (T_s − C x_k)) + E d_k,  x_0 measured
               P_H,k = (c_a/COP) Σ_z u_{k,z} [d_p y_{k,z} + (1−d_p) T_out,k − T_s,z]
                       + Σ_z P_rated,z (u_{k,z}/u_rated,z)³,   0 ≤ P_H,k ≤ P_H,max
               u_min ≤ u_k ≤ u_max;  battery (paper or split) with E⁻ ≤ SOC_j ≤ E⁺, j ≥ 1
               P_T,k = P_H,k + P_load,k + P_b,k − P_pv,k + P_curt,k ≥ 0,  0 ≤ P_curt,k ≤ P_pv,k
               s_{j,z} ≥ w_min (T_min,j − y_{j,z}),  s_{j,z} ≥ w_max (y_{j,z} − T_max,j),  s ≥ 0

where the band of StepData (row k: the band on the state at step k+1, the comfort margin
already applied, NaN = no limit) gives T_min/T_max and the weights w (1 where the band has
that limit, else 0), exactly as hvacsim.mpc.model.data_values does. The fan, chiller
and room-input formulas are the air handler's own (:class:`hvacsim.components.air_handler.
AirHandler`, given per-zone lists of CasADi symbols), the SOC update the battery's
(:class:`hvacsim.components.battery.Battery`), so they are written once. Like hvacsim's
controllers, each peer takes x_0 from an estimator (``estimator.estimate(data)``; the
default :class:`~hvacsim.estimators.FullStateEstimator` reads the RC plant's measured
node temperatures) and the SOC from ``data.measurement.soc``, and tells the estimator the
applied control at the end of the step.

- :class:`CasadiEMPC`: one ``nlpsol('ipopt')`` built once on SX expressions, the data as its
  parameter vector ``p``. Decision variables are grouped per step k (x_{k+1}, SOC_{k+1},
  u_k, battery power, P_curt,k, s_{k+1}), so shifting the last solution by one step is
  a slice; P_T is an expression (its ≥ 0 is a constraint), and P_curt ≤ P_pv a bound
  set each step. Warm start: ``warm="duals"`` (default) starts from the last solution
  shifted by one step, primal and multipliers, with hvacsim's WARM_OPTIONS and
  ``warm_start_init_point``; ``warm="primal"`` starts from the shifted primal point
  with Ipopt's default options.

  With a multi-rate window (``st.stages``, :mod:`hvacsim.mpc.stages`) it solves
  hvacsim's staged problem instead: one nlpsol per alignment of the stages (built at its
  first use, as hvacsim builds one model per alignment), a block per stage of n steps
  with that stage's exact matrices (:func:`hvacsim.mpc.stages.stage_model`), its forcing
  and mean data as parameters (the arrays of
  :func:`hvacsim.mpc.model.staged_data_values`), the energy bought over n τ and the SOC
  over n steps as :meth:`hvacsim.components.battery.Battery.add_to_model` writes it.
  Each solve starts from hvacsim's starting point (:func:`hvacsim.mpc.model.
  start_values`: the last plan shifted one step, as stage means) and, with ``warm=
  "duals"``, from the last solve's multipliers mapped by time onto the new alignment's
  stages (hvacsim's rule, :meth:`hvacsim.mpc.solver.NlpSession.shift_from`); the plan
  comes back to the plant's steps through :func:`hvacsim.mpc.model.expanded_plan`. Heat
  pumps, a chiller COP model, a demand charge, a move penalty and a battery terminal rule
  that adds to the model are refused there (the single-rate formulation does not write
  them either, nor refuses them).
- :class:`DoMPCEMPC`: do-mpc's discrete-time model (states: node temperatures and SOC;
  inputs: flows, battery power, curtailment) with time-varying parameters for the
  forecast, prices and bands; the HVAC power limits, P_T ≥ 0, P_curt ≤ P_pv and the two
  comfort inequalities as ``set_nl_cons``; the SOC bounds on all predicted states
  (``use_terminal_bounds`` so that SOC_W is bounded too). The comfort slack s_{k+1} is an
  input of step k with s ≥ 0, penalised in the stage cost, and the band constrains the
  predicted next room temperature (an expression of x_k, u_k, d_k). do-mpc's own soft
  constraints (``soft_constraint=True``) would give one slack per side, the same optimum
  mathematically, but Ipopt's bound relaxation (``bound_relax_factor`` 1e-8) lets each
  slack sit at about −9e-9, and twice as many slacks moved the step-0 objective by 3e-6
  relative: hence hvacsim's single two-sided slack. Solver options: do-mpc's
  defaults; only the Ipopt printout is turned off (``supress_ipopt_output``) and CasADi
  records the time of its callbacks (``record_time``). do-mpc warm-starts by itself
  from its last (unshifted) solution.

Both start their first solve from hvacsim's cold start (hvacsim.mpc.model.start_values):
the measured state held over the window, flows at a tenth of their range, battery idle.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from hvacsim.estimators import Estimator, FullStateEstimator
from hvacsim.mpc.model import expanded_plan, hvac_powers, staged_data_values, start_values
from hvacsim.mpc.solver import WARM_OPTIONS
from hvacsim.mpc.stages import StageGrid, stage_model
from hvacsim.system import Control, Decision, Plan, StepData, Structure

try:  # do-mpc calls numpy functions on casadi values; keep casadi's legacy result types quietly
    ca.GlobalOptions.setNumpyMode(-1)
except AttributeError:  # casadi before 3.8
    pass

BASE_OPTIONS = {"tol": 1e-8}  # the paper scenario's controller.solver.options


def band_arrays(data: StepData) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """T_min, T_max (0 where no limit) and their weights (1 where limited), W × zones."""
    lo, hi = data.temp_min_c, data.temp_max_c
    return (
        np.nan_to_num(lo, nan=0.0),
        np.nan_to_num(hi, nan=0.0),
        (~np.isnan(lo)).astype(float),
        (~np.isnan(hi)).astype(float),
    )


def cold_flows(st: Structure) -> np.ndarray:
    """hvacsim's cold-start flow: a tenth of the range above the minimum."""
    ahu = st.air_handler
    return ahu.flow_min_kg_s + 0.1 * (ahu.flow_max_kg_s - ahu.flow_min_kg_s)


def _powers(st: Structure, temps: np.ndarray, flows: np.ndarray, disturbances: np.ndarray):
    """Fan, chiller and HVAC power of a plan [kW] (numpy, for the Plan record)."""
    fan, chiller = hvac_powers(st, flows, temps, disturbances)
    return fan, chiller, fan + chiller


def _symbolic_step(st: Structure, x, u, d):
    """x_{k+1} and P_H,k of one step, symbolically (x: n, u: m, d: 3), with the air
    handler's formulas applied to per-zone lists of symbols."""
    th, ahu = st.thermal, st.air_handler.smoothed()
    room = [int(i) for i in th.zone_index]
    flows = [u[z] for z in range(len(room))]
    rooms = [x[i] for i in room]
    v = ca.vertcat(*ahu.room_input(flows, rooms, d[0]))  # u ∘ (T_sa − y)
    x_next = ca.mtimes(ca.DM(th.a), x) + ca.mtimes(ca.DM(th.b), v) + ca.mtimes(ca.DM(th.e), d)
    p_hvac = ahu.chiller_power_kw(flows, rooms, d[0]) + ahu.fan_power_kw(flows)
    return x_next, p_hvac


def _symbolic_battery(st: Structure, soc, power, steps: int = 1):
    """SOC_{k+1} and the net battery power P_b,k (> 0 charging) of one step (or of a
    stage of ``steps`` steps), symbolically; ``power``: [P_b] (paper) or [P_ch, P_dis]
    (split)."""
    bat = st.battery
    if bat.model == "paper":
        net, stored = power[0], bat.stored_kw(power[0])
    else:
        net, stored = power[0] - power[1], bat.stored_kw(power[0], power[1])
    return bat.soc_after(soc, stored, st.dt_h, steps), net


def _fallback(st: Structure, previous: Plan | None):
    """Control when a solve fails: the previous plan shifted, or minimum flow."""
    if previous is not None and len(previous.battery_power_kw) > 1:
        p = previous.shifted(1)
        return p, p.first_control()
    return None, Control(st.air_handler.flow_min_kg_s.copy(), 0.0)


def _solve(solver, kwargs: dict):
    """Call an nlpsol; return its result, success, status, stats, wall and Ipopt's own time."""
    t_solve = time.perf_counter()
    r = solver(**kwargs)
    solver_wall = time.perf_counter() - t_solve
    stats = solver.stats()
    _, ipopt_own = _ipopt_own_time(stats)
    ok = bool(stats.get("success"))
    status = "optimal" if ok else str(stats.get("return_status"))
    return r, ok, status, stats, solver_wall, ipopt_own


class _NoResume:
    """The peers run whole days in the benchmark: no checkpoint, no resumed run."""

    name: str

    def checkpoint(self) -> dict[str, np.ndarray]:
        raise NotImplementedError(f"the {self.name} peer cannot be checkpointed")

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        raise NotImplementedError(f"the {self.name} peer cannot resume a run")


def _measured_soc(st: Structure, data: StepData) -> float:
    """The measured SOC (0.0 without a battery, where nothing reads it)."""
    if st.battery is None:
        return 0.0
    soc = data.measurement.soc
    if soc is None:
        raise ValueError("the structure has a battery but the measurement no SOC")
    return float(soc)


def _ipopt_own_time(stats: dict) -> tuple[float | None, float | None]:
    """(solver wall time, of which inside Ipopt without the NLP callbacks) from stats."""
    total = stats.get("t_wall_total")
    if total is None:
        return None, None
    callbacks = sum(v for k, v in stats.items() if k.startswith("t_wall_nlp_"))
    callbacks += stats.get("t_wall_callback_fun", 0.0)
    return float(total), max(0.0, float(total) - float(callbacks))


# ------------------------------------------------------------------------- CasADi
class CasadiEMPC(_NoResume):
    """The NL-EMPC in plain CasADi: nlpsol with Ipopt, built once, warm-started."""

    name = "casadi"

    def __init__(
        self,
        st: Structure,
        options: dict | None = None,
        warm: str = "duals",
        expand: bool = True,
        estimator: Estimator | None = None,
        cold_options: dict | None = None,
    ) -> None:
        if warm not in ("duals", "primal", "none"):
            raise ValueError(f"warm must be duals, primal or none, found {warm!r}")
        self.st, self.warm = st, warm
        self.estimator: Estimator = estimator if estimator is not None else FullStateEstimator()
        th = st.thermal
        n, m, W = len(th.node_names), len(th.zone_names), st.horizon_steps
        bat = st.battery
        self.n, self.m, self.W = n, m, W
        self.nbat = 0 if bat is None else (1 if bat.model == "paper" else 2)
        nsoc = 0 if bat is None else 1
        # per-step block: x_{k+1} (n), soc_{k+1}, u_k (m), battery power, pcurt_k, s_{k+1} (m)
        self.sl_x = slice(0, n)
        self.sl_soc = slice(n, n + nsoc)
        self.sl_u = slice(n + nsoc, n + nsoc + m)
        o = n + nsoc + m
        self.sl_b = slice(o, o + self.nbat)
        self.i_curt = o + self.nbat
        self.sl_s = slice(self.i_curt + 1, self.i_curt + 1 + m)
        nb = self.i_curt + 1 + m
        self.nb = nb
        # per-step parameters: d (3), price, pload, pv, tmin, tmax, wmin, wmax (m each)
        npk = 6 + 4 * m
        self.npk = npk
        ahu = st.air_handler
        # bounds per block
        lbx = np.full(nb, -np.inf)
        ubx = np.full(nb, np.inf)
        if bat is not None:
            lbx[self.sl_soc], ubx[self.sl_soc] = bat.soc_min, bat.soc_max
            if bat.model == "paper":
                lbx[self.sl_b], ubx[self.sl_b] = -bat.discharge_max_kw, bat.charge_max_kw
            else:
                lbx[self.sl_b] = 0.0
                ubx[self.sl_b] = [bat.charge_max_kw, bat.discharge_max_kw]
        lbx[self.sl_u], ubx[self.sl_u] = ahu.flow_min_kg_s, ahu.flow_max_kg_s
        lbx[self.i_curt] = 0.0
        lbx[self.sl_s] = 0.0
        self.lbx_blk, self.ubx_blk = lbx, ubx
        self.last: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self.previous: Plan | None = None
        self.expand = expand
        self.base_options = dict(BASE_OPTIONS if options is None else options)
        self.cold_options = dict(cold_options or {})
        if st.stages is not None:  # a multi-rate window: one NLP per alignment, built at use
            _refuse_unmodelled(st)
            self._phases: dict[int, _Phase] = {}
            self._last_staged: tuple[np.ndarray, np.ndarray, np.ndarray, int] | None = None
            self._maps: dict[tuple[int, int], tuple[np.ndarray, ...]] = {}
            return
        w = ca.SX.sym("w", nb * W)
        p = ca.SX.sym("p", n + 1 + npk * W)
        dt_h = st.dt_h
        ahu = st.air_handler
        x_prev, soc_prev = p[0:n], p[n]
        obj, g, lbg, ubg = 0, [], [], []
        for k in range(W):
            blk = w[k * nb : (k + 1) * nb]
            pk = p[n + 1 + k * npk : n + 1 + (k + 1) * npk]
            d, price, pload, pv = pk[0:3], pk[3], pk[4], pk[5]
            tmin, tmax = pk[6 : 6 + m], pk[6 + m : 6 + 2 * m]
            wmin, wmax = pk[6 + 2 * m : 6 + 3 * m], pk[6 + 3 * m : 6 + 4 * m]
            x_next, u = blk[self.sl_x], blk[self.sl_u]
            pred, p_hvac = _symbolic_step(st, x_prev, u, d)
            g.append(x_next - pred)
            lbg += [0.0] * n
            ubg += [0.0] * n
            pbat = 0
            if bat is not None:
                soc_next = blk[n]
                power = [blk[i] for i in range(self.sl_b.start, self.sl_b.stop)]
                soc_pred, pbat = _symbolic_battery(st, soc_prev, power)
                g.append(soc_next - soc_pred)
                lbg.append(0.0)
                ubg.append(0.0)
                soc_prev = soc_next
            p_grid, s = self._stage_rows(
                blk, x_next, p_hvac, pbat, pload, pv, (tmin, tmax, wmin, wmax), g, lbg, ubg
            )
            obj += price * p_grid * dt_h + st.comfort_penalty_per_kh * dt_h * ca.sum1(s)
            x_prev = x_next
        self.ng_k = len(lbg) // W
        self.lbg, self.ubg = np.array(lbg), np.array(ubg)
        base = dict(BASE_OPTIONS if options is None else options)
        opts = {
            "print_time": False,
            "record_time": True,
            "expand": expand,
            "ipopt": {"print_level": 0, "sb": "yes", **base},
        }
        nlp = {"x": w, "p": p, "f": obj, "g": ca.vertcat(*g)}
        # a solve without multipliers to start from adds cold_options, as hvacsim's does
        copts = {**opts, "ipopt": {**opts["ipopt"], **(cold_options or {})}}
        self.solver = ca.nlpsol("empc", "ipopt", nlp, copts)
        self.solver_warm = None
        if warm == "duals":
            wopts = {**opts, "ipopt": {**opts["ipopt"], **WARM_OPTIONS}}
            wopts["ipopt"]["warm_start_init_point"] = "yes"
            self.solver_warm = ca.nlpsol("empc_warm", "ipopt", nlp, wopts)

    def _stage_rows(self, blk, x_next, p_hvac, pbat, pload, pv, band, g, lbg, ubg):
        """Append a stage's HVAC, grid and comfort rows to ``g``; return P_T and the slack.

        ``band``: the stage's (tmin, tmax, wmin, wmax) parameters; ``lbg``/``ubg`` get the
        rows' bounds.
        """
        m = self.m
        room = [int(i) for i in self.st.thermal.zone_index]
        g.append(p_hvac)
        lbg.append(0.0)
        ubg.append(float(self.st.air_handler.power_max_kw))
        p_grid = p_hvac + pload + pbat - pv + blk[self.i_curt]
        g.append(p_grid)
        lbg.append(0.0)
        ubg.append(np.inf)
        s = blk[self.sl_s]
        tmin, tmax, wmin, wmax = band
        y = ca.vertcat(*[x_next[room[z]] for z in range(m)])
        g.append(s - wmin * (tmin - y))
        g.append(s - wmax * (y - tmax))
        lbg += [0.0] * (2 * m)
        ubg += [np.inf] * (2 * m)
        return p_grid, s

    def _params(self, data: StepData, temps0: np.ndarray) -> np.ndarray:
        """The parameter vector p: x_0, SOC_0 and each step's data."""
        tmin, tmax, wmin, wmax = band_arrays(data)
        per = np.column_stack(
            [
                data.disturbances,
                data.price_per_kwh,
                data.load_kw,
                data.pv_kw,
                tmin,
                tmax,
                wmin,
                wmax,
            ]
        )
        return np.concatenate([temps0, [_measured_soc(self.st, data)], per.ravel()])

    def _cold(self, data: StepData, temps0: np.ndarray) -> np.ndarray:
        """hvacsim's cold start: x_0 = ``temps0`` held over the window, flows at a tenth,
        battery idle."""
        blk = np.zeros((self.W, self.nb))
        blk[:, self.sl_x] = temps0
        if self.st.battery is not None:
            blk[:, self.sl_soc] = _measured_soc(self.st, data)
        blk[:, self.sl_u] = cold_flows(self.st)
        return blk.ravel()

    def _shift(self, v: np.ndarray, width: int) -> np.ndarray:
        b = v.reshape(self.W, width)
        return np.vstack([b[1:], b[-1:]]).ravel()

    def step(self, data: StepData) -> Decision:
        """Estimate x_0, solve the window's NLP (warm after the first step), apply its
        first control."""
        if self.st.stages is not None:
            return self._step_staged(data)
        t0 = time.perf_counter()
        W, nb = self.W, self.nb
        temps0 = self.estimator.estimate(data)  # x_0, the node temperatures
        p = self._params(data, temps0)
        lbx = np.tile(self.lbx_blk, W)
        ubx = np.tile(self.ubx_blk, W)
        ubx[self.i_curt :: nb] = data.pv_kw
        kwargs = {"p": p, "lbx": lbx, "ubx": ubx, "lbg": self.lbg, "ubg": self.ubg}
        solver = self.solver
        if self.last is not None and self.warm != "none":
            x, lam_x, lam_g = self.last
            kwargs["x0"] = np.clip(self._shift(x, nb), lbx, ubx)
            if self.warm == "duals":
                solver = self.solver_warm
                kwargs["lam_x0"] = self._shift(lam_x, nb)
                kwargs["lam_g0"] = self._shift(lam_g, self.ng_k)
        else:
            kwargs["x0"] = self._cold(data, temps0)
        r, ok, status, stats, solver_wall, ipopt_own = _solve(solver, kwargs)
        if ok:
            x = np.asarray(r["x"]).ravel()
            self.last = (x, np.asarray(r["lam_x"]).ravel(), np.asarray(r["lam_g"]).ravel())
            plan = self._plan(data, temps0, x, float(r["f"]))
        return self._decide(t0, data, plan if ok else None, status, stats, solver_wall, ipopt_own)

    def _decide(
        self,
        t0: float,
        data: StepData,
        plan: Plan | None,
        status: str,
        stats: dict,
        solver_wall: float,
        ipopt_own: float | None,
    ) -> Decision:
        """The step's decision: the plan's first control, or (no plan) the shifted last one."""
        if plan is not None:
            self.previous = plan
            control, objective = plan.first_control(), plan.objective
        else:
            self.previous, control = _fallback(self.st, self.previous)
            objective = float("nan")
            status = f"fallback-shifted-plan: {status}"
        self.estimator.applied(control, data)
        return Decision(
            control=control,
            plan=plan,
            status=status,
            iterations=int(stats.get("iter_count", 0)),
            objective=objective,
            solve_time_s=time.perf_counter() - t0,
            solver_time_s=solver_wall,
            ipopt_time_s=ipopt_own,
        )

    def _blocks(self, x: np.ndarray, count: int, data: StepData, temps0: np.ndarray):
        """A solution's ``count`` blocks and its temperatures, flows, SOC and battery power."""
        blk = x.reshape(count, self.nb)
        temps = np.vstack([temps0, blk[:, self.sl_x]])
        flows = blk[:, self.sl_u]
        if self.st.battery is None:
            return blk, temps, flows, np.full(count + 1, np.nan), np.zeros(count)
        soc = np.concatenate([[_measured_soc(self.st, data)], blk[:, self.sl_soc].ravel()])
        b = blk[:, self.sl_b]
        pb = b[:, 0] if self.nbat == 1 else b[:, 0] - b[:, 1]
        return blk, temps, flows, soc, pb

    def _plan(self, data: StepData, temps0: np.ndarray, x: np.ndarray, objective: float) -> Plan:
        """The plan of a solution ``x`` from the node temperatures ``temps0``."""
        st, W, m = self.st, self.W, self.m
        blk, temps, flows, soc, pb = self._blocks(x, W, data, temps0)
        fan, chiller, p_hvac = _powers(st, temps, flows, data.disturbances)
        curt = blk[:, self.i_curt]
        grid = p_hvac + data.load_kw + pb - data.pv_kw + curt
        return Plan(
            temps_c=temps,
            soc=soc,
            flow_kg_s=flows.copy(),
            battery_power_kw=pb,
            fan_power_kw=fan,
            chiller_power_kw=chiller,
            hvac_power_kw=p_hvac,
            grid_power_kw=grid,
            pv_curtailed_kw=curt.copy(),
            slack_k=np.vstack([np.zeros((1, m)), blk[:, self.sl_s]]),
            objective=objective,
        )

    # -------------------------------------------------------- multi-rate window
    @property
    def models_built(self) -> int:
        """Return the number of NLPs built so far (1, or one per alignment built)."""
        return 1 if self.st.stages is None else len(self._phases)

    @classmethod
    def twin_of(cls, ctrl) -> CasadiEMPC:
        """The same problem as hvacsim's NL-EMPC ``ctrl``: its prediction structure,
        estimator and Ipopt options (cold ones too), warm-started with shifted
        multipliers."""
        return cls(
            ctrl.base,
            options=dict(ctrl.solver.options),
            warm="duals",
            estimator=ctrl.estimator,
            cold_options=dict(ctrl.solver.cold_options),
        )

    def build_alignments(self) -> None:
        """Build the NLP of every alignment of a multi-rate window now, not at first use.

        The single-rate NLP is built in the constructor; this puts the multi-rate window's
        builds there too (the benchmark's setup), out of the steps' times.
        """
        stages = self.st.stages
        if stages is None:
            return
        for phase in range(stages.coarse_steps):
            if phase not in self._phases:
                self._phases[phase] = self._build_phase(
                    replace(self.st, stages=stages.at(phase)), phase
                )

    def _phase(self, data: StepData) -> _Phase:
        """The NLP of the alignment of a window that starts at ``data.step_of_day``."""
        stages = self.st.stages
        assert stages is not None
        st = replace(self.st, stages=stages.at(data.step_of_day))
        key = st.stages.phase if st.stages is not None else 0
        ph = self._phases.get(key)
        if ph is None:
            ph = self._phases[key] = self._build_phase(st, key)
        return ph

    def _build_phase(self, st: Structure, key: int) -> _Phase:
        """Build the NLP over the stages of one alignment (hvacsim.mpc.model.build_model's).

        Per stage k of n steps: x_{k+1} = Aⁿ x_k + (Σ_{j<n} Aʲ B) v_k + w_k with the room
        input v_k = u_k (T_sa − y_k) at the stage's start temperature and mean outdoor
        temperature and w_k the exact forcing (a parameter); the powers at the same
        point; SOC_{k+1} = (1 − ν)ⁿ SOC_k + Σ_{j<n} (1 − ν)ʲ stored τ / Q; the energy
        bought over n τ; the comfort weights count the stage's steps with a limit.
        """
        grid = st.stage_grid
        assert grid is not None and st.stages is not None
        th, bat = st.thermal, st.battery
        n, m, nb, S = self.n, self.m, self.nb, grid.count
        ahu = st.air_handler.smoothed()
        room = [int(i) for i in th.zone_index]
        models = {
            length: stage_model(th, length, st.stages.prune_below)
            for length in sorted(set(grid.lengths))
        }
        npk = _staged_npk(n, m)
        w = ca.SX.sym("w", nb * S)
        p = ca.SX.sym("p", n + 1 + npk * S)
        dt_h, penalty = st.dt_h, st.comfort_penalty_per_kh
        x_prev, soc_prev = p[0:n], p[n]
        obj, g, lbg, ubg = 0, [], [], []
        for k, length in enumerate(grid.lengths):
            blk = w[k * nb : (k + 1) * nb]
            pk = p[n + 1 + k * npk : n + 1 + (k + 1) * npk]
            t_out, forcing = pk[0], pk[1 : 1 + n]
            price, pload, pv = pk[1 + n], pk[2 + n], pk[3 + n]
            o = 4 + n
            tmin, tmax = pk[o : o + m], pk[o + m : o + 2 * m]
            wmin, wmax = pk[o + 2 * m : o + 3 * m], pk[o + 3 * m : o + 4 * m]
            x_next, u = blk[self.sl_x], blk[self.sl_u]
            flows = [u[z] for z in range(m)]
            rooms = [x_prev[i] for i in room]
            v = ca.vertcat(*ahu.room_input(flows, rooms, t_out))
            sm = models[length]
            pred = ca.mtimes(ca.DM(sm.a), x_prev) + ca.mtimes(ca.DM(sm.b), v) + forcing
            p_hvac = ahu.chiller_power_kw(flows, rooms, t_out) + ahu.fan_power_kw(flows)
            g.append(x_next - pred)
            lbg += [0.0] * n
            ubg += [0.0] * n
            pbat = 0
            if bat is not None:
                soc_next = blk[n]
                power = [blk[i] for i in range(self.sl_b.start, self.sl_b.stop)]
                soc_pred, pbat = _symbolic_battery(st, soc_prev, power, int(length))
                g.append(soc_next - soc_pred)
                lbg.append(0.0)
                ubg.append(0.0)
                soc_prev = soc_next
            p_grid, s = self._stage_rows(
                blk, x_next, p_hvac, pbat, pload, pv, (tmin, tmax, wmin, wmax), g, lbg, ubg
            )
            obj += price * p_grid * length * dt_h + penalty * dt_h * ca.sum1(s)
            x_prev = x_next
        opts = {
            "print_time": False,
            "record_time": True,
            "expand": self.expand,
            "ipopt": {"print_level": 0, "sb": "yes", **self.base_options},
        }
        nlp = {"x": w, "p": p, "f": obj, "g": ca.vertcat(*g)}
        copts = {**opts, "ipopt": {**opts["ipopt"], **self.cold_options}}
        solver = ca.nlpsol(f"empc_phase{key}", "ipopt", nlp, copts)
        solver_warm = None
        if self.warm == "duals":
            wopts = {**opts, "ipopt": {**opts["ipopt"], **WARM_OPTIONS}}
            wopts["ipopt"]["warm_start_init_point"] = "yes"
            solver_warm = ca.nlpsol(f"empc_phase{key}_warm", "ipopt", nlp, wopts)
        return _Phase(st, grid, solver, solver_warm, np.array(lbg), np.array(ubg), len(lbg) // S)

    def _time_maps(self, new: _Phase, old_key: int) -> tuple[np.ndarray, ...]:
        """Where in the last solution (of alignment ``old_key``) each new multiplier starts.

        hvacsim's rule (:meth:`hvacsim.mpc.solver.NlpSession.shift_from`): a component of
        stage (or state) i takes the value of the old window's stage (state) that starts
        one plant step later than i's start, or holds that time, clamped to the old
        window's range. Each block k holds stage k (u, battery power, curtailment; the
        dynamics, HVAC, grid rows) and state k + 1 (x, SOC, slack; the comfort rows).
        Returns the maps of lam_x and of lam_g, and the factors on their values (the
        ratio of the stages' lengths for hvacsim's ``per_step_components``, 1 elsewhere).
        """
        key = (old_key, new.st.stages.phase if new.st.stages is not None else 0)
        maps = self._maps.get(key)
        if maps is None:
            old = self._phases[old_key]
            stage_src, state_src = _shifted_blocks(new.grid, old.grid)
            nsoc = self.sl_soc.stop - self.sl_soc.start
            var_state = np.zeros(self.nb, dtype=bool)
            var_state[self.sl_x] = var_state[self.sl_soc] = var_state[self.sl_s] = True
            con_state = np.zeros(new.ng_k, dtype=bool)
            con_state[self.n + nsoc + 2 :] = True  # the comfort rows, after dynamics, HVAC, grid
            # hvacsim's per_step_components: a stage's flows, battery power, curtailment
            # and its HVAC and grid rows, whose multipliers scale with the stage's length
            ratio = (
                np.asarray(new.grid.lengths, float) / np.asarray(old.grid.lengths, float)[stage_src]
            )
            var_scaled = np.zeros(self.nb, dtype=bool)
            var_scaled[self.sl_u] = var_scaled[self.sl_b] = True
            var_scaled[self.i_curt] = True
            con_scaled = np.zeros(new.ng_k, dtype=bool)
            con_scaled[self.n + nsoc : self.n + nsoc + 2] = True  # the HVAC and grid rows
            maps = (
                _element_map(stage_src, state_src, var_state),
                _element_map(stage_src, state_src, con_state),
                np.where(var_scaled[None, :], ratio[:, None], 1.0).ravel(),
                np.where(con_scaled[None, :], ratio[:, None], 1.0).ravel(),
            )
            self._maps[key] = maps
        return maps

    def _staged_params(self, values: dict[str, np.ndarray], temps0: np.ndarray, soc0: float):
        """The parameter vector p of a staged NLP from hvacsim's staged data values."""
        per = np.column_stack(
            [
                values["d"][:, 0],
                values["w"],
                values["price"],
                values["pload"],
                values["pv"],
                values["tmin"],
                values["tmax"],
                values["wmin"],
                values["wmax"],
            ]
        )
        return np.concatenate([temps0, [soc0], per.ravel()])

    def _staged_start(self, start: dict[str, np.ndarray], S: int) -> np.ndarray:
        """hvacsim's starting point (hvacsim.mpc.model.start_values) as the NLP's blocks."""
        blk = np.zeros((S, self.nb))
        blk[:, self.sl_x] = start["x"][1:]
        blk[:, self.sl_u] = start["u"]
        blk[:, self.i_curt] = start["pcurt"]
        blk[:, self.sl_s] = start["s"]
        bat = self.st.battery
        if bat is not None:
            blk[:, self.sl_soc] = np.asarray(start["soc"])[1:, None]
            blk[:, self.sl_b] = np.column_stack([start[v] for v in bat.POWER_VARIABLES])
        return blk.ravel()

    def _step_staged(self, data: StepData) -> Decision:
        """One step on a multi-rate window: hvacsim's problem over the alignment's stages."""
        t0 = time.perf_counter()
        st, nb = self.st, self.nb
        temps0 = self.estimator.estimate(data)
        ph = self._phase(data)
        grid, S = ph.grid, ph.grid.count
        values = staged_data_values(ph.st, grid, data, temps0)
        soc0 = _measured_soc(st, data)
        p = self._staged_params(values, temps0, soc0)
        lbx = np.tile(self.lbx_blk, S)
        ubx = np.tile(self.ubx_blk, S)
        ubx[self.i_curt :: nb] = values["pv"]
        kwargs = {"p": p, "lbx": lbx, "ubx": ubx, "lbg": ph.lbg, "ubg": ph.ubg}
        warm = self.warm != "none" and self.previous is not None
        guess = self.previous.shifted(1).trimmed(self.W) if warm and self.previous else None
        start = start_values(ph.st, data, temps0, guess)
        kwargs["x0"] = np.clip(self._staged_start(start, S), lbx, ubx)
        solver = ph.solver
        if warm and self.warm == "duals" and self._last_staged is not None:
            _, lam_x, lam_g, old_key = self._last_staged
            var_map, con_map, var_scale, con_scale = self._time_maps(ph, old_key)
            solver = ph.solver_warm
            kwargs["lam_x0"] = lam_x[var_map] * var_scale
            kwargs["lam_g0"] = lam_g[con_map] * con_scale
        r, ok, status, stats, solver_wall, ipopt_own = _solve(solver, kwargs)
        if ok:
            x = np.asarray(r["x"]).ravel()
            phase = ph.st.stages.phase if ph.st.stages is not None else 0
            self._last_staged = (
                x,
                np.asarray(r["lam_x"]).ravel(),
                np.asarray(r["lam_g"]).ravel(),
                phase,
            )
            plan = self._staged_plan(ph, values, data, temps0, x, float(r["f"]))
        return self._decide(t0, data, plan if ok else None, status, stats, solver_wall, ipopt_own)

    def _staged_plan(
        self,
        ph: _Phase,
        values: dict[str, np.ndarray],
        data: StepData,
        temps0: np.ndarray,
        x: np.ndarray,
        objective: float,
    ) -> Plan:
        """The plan over the plant's steps of a staged solution (hvacsim's expanded_plan)."""
        st, grid, m = ph.st, ph.grid, self.m
        S = grid.count
        blk, temps, flows, soc, pb = self._blocks(x, S, data, temps0)
        d = np.asarray(values["d"], dtype=float)  # the stages' mean disturbances
        fan, chiller, p_hvac = _powers(st, temps, flows, d)
        curt = blk[:, self.i_curt]
        coarse = Plan(
            temps_c=temps,
            soc=soc,
            flow_kg_s=flows.copy(),
            battery_power_kw=pb,
            fan_power_kw=fan,
            chiller_power_kw=chiller,
            hvac_power_kw=p_hvac,
            grid_power_kw=p_hvac + values["pload"] + pb - values["pv"] + curt,
            pv_curtailed_kw=curt.copy(),
            slack_k=np.vstack([np.zeros((1, m)), blk[:, self.sl_s]]),
            objective=objective,
        )
        rooms = temps[:S, st.thermal.zone_index]
        v = np.asarray(st.air_handler.smoothed().room_input(flows, rooms, d[:, 0]), dtype=float)
        return expanded_plan(st, grid, coarse, {"v": v}, data)


@dataclass(frozen=True)
class _Phase:
    """One alignment's NLP of a multi-rate window: its structure, stages and solvers."""

    st: Structure
    grid: StageGrid
    solver: ca.Function
    solver_warm: ca.Function | None
    lbg: np.ndarray
    ubg: np.ndarray
    ng_k: int  # constraints per stage block


def _staged_npk(n: int, m: int) -> int:
    """Parameters per stage: T_out, the forcing (n), price, load, PV, the band (4 m)."""
    return 1 + n + 3 + 4 * m


def _refuse_unmodelled(st: Structure) -> None:
    """Refuse what the staged CasADi formulation does not write (hvacsim's model would)."""
    missing = []
    if st.heat_pumps is not None:
        missing.append("heat pumps")
    if st.chiller_cop is not None:
        missing.append("a chiller COP model")
    if st.demand_charge_per_kw > 0:
        missing.append("a demand charge")
    if st.move_penalty_per_kg2_s2 > 0:
        missing.append("a move penalty")
    if st.battery is not None and st.battery.terminal_in_model():
        missing.append("the battery's terminal rule")
    if missing:
        raise ValueError(f"the CasADi peer's multi-rate window has no {', '.join(missing)}")


def _shifted_blocks(new: StageGrid, old: StageGrid) -> tuple[np.ndarray, np.ndarray]:
    """For each new block k: the old block of stage k's time and that of state k+1's.

    The time is one plant step after the new stage's (state's) start; the old stage
    (state) is the one that starts there or holds it, clamped to the old window.
    """
    stage = np.searchsorted(old.starts, new.starts + 1, side="right") - 1
    stage = np.clip(stage, 0, old.count - 1)
    state = np.searchsorted(old.boundaries, new.boundaries[1:] + 1, side="right") - 1
    state = np.clip(state, 1, old.count)  # states 1…S are the blocks 0…S−1
    return stage, state - 1


def _element_map(stage_src: np.ndarray, state_src: np.ndarray, is_state: np.ndarray):
    """Flat source positions of each element of each block (``is_state``: per element)."""
    width = len(is_state)
    src = np.where(is_state[None, :], state_src[:, None], stage_src[:, None])
    return (src * width + np.arange(width)[None, :]).ravel()


# ------------------------------------------------------------------------- do-mpc
def _import_do_mpc():
    with warnings.catch_warnings():  # optional features (ONNX, OPC UA, PyTorch) warn
        warnings.simplefilter("ignore")
        import do_mpc
    return do_mpc


class DoMPCEMPC(_NoResume):
    """The NL-EMPC in do-mpc: discrete-time model, tvp forecasts, nl constraints."""

    name = "do-mpc"

    def __init__(self, st: Structure, estimator: Estimator | None = None) -> None:
        do_mpc = _import_do_mpc()
        self.st = st
        self.estimator: Estimator = estimator if estimator is not None else FullStateEstimator()
        th = st.thermal
        n, m, W = len(th.node_names), len(th.zone_names), st.horizon_steps
        self.n, self.m, self.W = n, m, W
        bat, ahu = st.battery, st.air_handler
        room = [int(i) for i in th.zone_index]
        dt_h = st.dt_h

        model = do_mpc.model.Model("discrete", "SX")
        T = model.set_variable("_x", "T", shape=(n, 1))
        u = model.set_variable("_u", "u", shape=(m, 1))
        pcurt = model.set_variable("_u", "pcurt")
        slack = model.set_variable("_u", "s", shape=(m, 1))  # s_{k+1}: comfort slack
        d = model.set_variable("_tvp", "d", shape=(3, 1))
        price = model.set_variable("_tvp", "price")
        pload = model.set_variable("_tvp", "pload")
        pv = model.set_variable("_tvp", "pv")
        tmin = model.set_variable("_tvp", "tmin", shape=(m, 1))
        tmax = model.set_variable("_tvp", "tmax", shape=(m, 1))
        wmin = model.set_variable("_tvp", "wmin", shape=(m, 1))
        wmax = model.set_variable("_tvp", "wmax", shape=(m, 1))
        T_next, p_hvac = _symbolic_step(st, T, u, d)
        model.set_rhs("T", T_next)
        pbat = 0
        if bat is not None:
            soc = model.set_variable("_x", "soc")
            names = ("pb",) if bat.model == "paper" else ("pch", "pdis")
            power = [model.set_variable("_u", name) for name in names]
            soc_next, pbat = _symbolic_battery(st, soc, power)
            model.set_rhs("soc", soc_next)
        model.set_expression("p_grid", p_hvac + pload + pbat - pv + pcurt)
        model.set_expression("p_hvac", p_hvac)
        model.set_expression("y_next", ca.vertcat(*[T_next[room[z]] for z in range(m)]))
        del tmin, tmax, wmin, wmax, price, p_hvac, pcurt, pv, slack  # setup() renews them
        model.setup()
        tvp, aux, inp = model.tvp, model.aux, model.u

        mpc = do_mpc.controller.MPC(model)
        mpc.settings.n_horizon = W
        mpc.settings.t_step = th.dt_s
        mpc.settings.use_terminal_bounds = True  # SOC bounds on SOC_W as on SOC_1…SOC_{W-1}
        mpc.settings.store_full_solution = False
        mpc.settings.supress_ipopt_output()
        mpc.settings.nlpsol_opts["record_time"] = True
        penalty = float(st.comfort_penalty_per_kh * dt_h)
        lterm = tvp["price"] * aux["p_grid"] * dt_h + penalty * ca.sum1(inp["s"])
        mpc.set_objective(lterm=lterm, mterm=ca.SX(0))
        rterm = {"u": 0.0, "pcurt": 0.0, "s": 0.0}
        if bat is not None:
            rterm |= {"pb": 0.0} if bat.model == "paper" else {"pch": 0.0, "pdis": 0.0}
        mpc.set_rterm(**rterm)
        mpc.bounds["lower", "_u", "u"] = ahu.flow_min_kg_s
        mpc.bounds["upper", "_u", "u"] = ahu.flow_max_kg_s
        mpc.bounds["lower", "_u", "pcurt"] = 0.0
        mpc.bounds["lower", "_u", "s"] = 0.0
        if bat is not None:
            mpc.bounds["lower", "_x", "soc"] = bat.soc_min
            mpc.bounds["upper", "_x", "soc"] = bat.soc_max
            if bat.model == "paper":
                mpc.bounds["lower", "_u", "pb"] = -bat.discharge_max_kw
                mpc.bounds["upper", "_u", "pb"] = bat.charge_max_kw
            else:
                mpc.bounds["lower", "_u", "pch"] = 0.0
                mpc.bounds["upper", "_u", "pch"] = bat.charge_max_kw
                mpc.bounds["lower", "_u", "pdis"] = 0.0
                mpc.bounds["upper", "_u", "pdis"] = bat.discharge_max_kw
        mpc.set_nl_cons("hvac_low", -aux["p_hvac"], ub=0.0)
        mpc.set_nl_cons("hvac_high", aux["p_hvac"], ub=float(ahu.power_max_kw))
        mpc.set_nl_cons("grid", -aux["p_grid"], ub=0.0)
        mpc.set_nl_cons("curtail", inp["pcurt"] - tvp["pv"], ub=0.0)
        y_next, s_next = aux["y_next"], inp["s"]
        mpc.set_nl_cons("comfort_low", tvp["wmin"] * (tvp["tmin"] - y_next) - s_next, ub=0.0)
        mpc.set_nl_cons("comfort_high", tvp["wmax"] * (y_next - tvp["tmax"]) - s_next, ub=0.0)
        self._tvp = mpc.get_tvp_template()
        mpc.set_tvp_fun(lambda t_now: self._tvp)
        mpc.setup()
        self.mpc = mpc
        self._objective = ca.Function("objective", [mpc._opt_x, mpc._opt_p], [mpc._nlp_obj])
        self._has_bat = bat is not None
        self._first = True
        self.previous: Plan | None = None

    def _load(self, data: StepData) -> None:
        tv = self._tvp
        tmin, tmax, wmin, wmax = band_arrays(data)
        for k in range(self.W + 1):
            j = min(k, self.W - 1)  # row W is not used by the problem (mterm = 0)
            tv["_tvp", k, "d"] = data.disturbances[j]
            tv["_tvp", k, "price"] = data.price_per_kwh[j]
            tv["_tvp", k, "pload"] = data.load_kw[j]
            tv["_tvp", k, "pv"] = data.pv_kw[j]
            tv["_tvp", k, "tmin"] = tmin[j]
            tv["_tvp", k, "tmax"] = tmax[j]
            tv["_tvp", k, "wmin"] = wmin[j]
            tv["_tvp", k, "wmax"] = wmax[j]

    def _x0(self, data: StepData, temps0: np.ndarray) -> np.ndarray:
        """do-mpc's initial state: the node temperatures ``temps0``, then the SOC."""
        x = list(temps0)
        if self._has_bat:
            x.append(_measured_soc(self.st, data))
        return np.array(x, dtype=float).reshape(-1, 1)

    def step(self, data: StepData) -> Decision:
        """Estimate x_0, solve the window's NLP (do-mpc's own warm start after the first
        step), apply its first control."""
        t0 = time.perf_counter()
        mpc, st = self.mpc, self.st
        self._load(data)
        x0 = self._x0(data, self.estimator.estimate(data))
        if self._first:  # hvacsim's cold start: the state held, flows at a tenth, idle
            mpc.x0 = x0
            u0 = mpc.u0
            u0["u"] = cold_flows(st)
            mpc.u0 = u0
            mpc.set_initial_guess()
            self._first = False
        t_solve = time.perf_counter()
        u0 = np.asarray(mpc.make_step(x0)).ravel()
        solver_wall = time.perf_counter() - t_solve
        stats = mpc.solver_stats
        total, ipopt_own = _ipopt_own_time(stats)
        ok = bool(stats.get("success"))
        status = "optimal" if ok else str(stats.get("return_status"))
        if ok:
            objective = float(self._objective(mpc.opt_x_num, mpc.opt_p_num))
            plan = self._plan(data, objective)
            self.previous = plan
            control = plan.first_control()
            del u0
        else:
            plan, control = _fallback(st, self.previous)
            self.previous, objective = plan, float("nan")
            status = f"fallback-shifted-plan: {status}"
        self.estimator.applied(control, data)
        return Decision(
            control=control,
            plan=plan if ok else None,
            status=status,
            iterations=int(stats.get("iter_count", 0)),
            objective=objective,
            solve_time_s=time.perf_counter() - t0,
            solver_time_s=solver_wall if total is None else total,
            ipopt_time_s=ipopt_own,
        )

    def _plan(self, data: StepData, objective: float) -> Plan:
        st, W, n, m = self.st, self.W, self.n, self.m
        sol = self.mpc.opt_x_num_unscaled
        xs = np.array(ca.horzcat(*sol["_x", :, 0, -1])).T  # (W+1) × states
        us = np.array(ca.horzcat(*sol["_u", :, 0])).T  # W × inputs
        temps = xs[:, :n]
        flows = us[:, :m]
        # do-mpc orders the inputs as declared: u (m), pcurt, s (m), then pb or pch, pdis
        curt, slack = us[:, m], us[:, m + 1 : 2 * m + 1]
        bat = st.battery
        if bat is None:
            soc, pb = np.full(W + 1, np.nan), np.zeros(W)
        else:
            soc = xs[:, n]
            o = 2 * m + 1
            pb = us[:, o] if bat.model == "paper" else us[:, o] - us[:, o + 1]
        fan, chiller, p_hvac = _powers(st, temps, flows, data.disturbances)
        grid = p_hvac + data.load_kw + pb - data.pv_kw + curt
        return Plan(
            temps_c=temps.copy(),
            soc=np.asarray(soc, dtype=float).copy(),
            flow_kg_s=flows.copy(),
            battery_power_kw=np.asarray(pb, dtype=float).copy(),
            fan_power_kw=fan,
            chiller_power_kw=chiller,
            hvac_power_kw=p_hvac,
            grid_power_kw=grid,
            pv_curtailed_kw=curt.copy(),
            slack_k=np.vstack([np.zeros((1, m)), slack]),
            objective=objective,
        )
