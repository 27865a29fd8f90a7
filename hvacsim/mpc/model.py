"""The NL-EMPC as a Pyomo model: built once per run, data loaded each step.

Decision variables over the window k = 0…W−1 (states j = 0…W):
node temperatures x[j, i], supply-air flows u[k, z], each zone's room input
v[k, z] = u (T_sa − y) (defined by a constraint, so that the dynamics are linear),
battery power (net ``pb`` for model "paper", ``pch``/``pdis`` for "split"), SOC soc[j],
curtailed PV, purchased
grid power, comfort slack s[j, z] ≥ 0 and, where some zone has a heat pump, its thermal
power qh[k, z] ∈ [0, Q_h,max,z] (0 for a zone without one). The dynamics keep the bilinear
term u∘(T_s − y) and the cubic fan power: the program is solved as an NLP.

Heating adds H qh[k] to the dynamics and Σ_z invcoph[k, z] qh[k, z] to the HVAC power,
1/COP_h at the forecast outdoor temperature being data (``invcoph``); a chiller whose COP
is a model of the outdoor temperature has its power per unit COP times the datum
``invcopc[k]``. Without either the model is the one it always was, term for term.

Objective: Σ_k price_k · P_T,k · τ_h + penalty · τ_h · Σ_{j ≥ 1, z} s[j, z]
(+ with a demand charge c_D: c_D · (peak − peak_so_far), where the variable peak is
≥ every billed P_T,k of the window and ≥ peak_so_far, the highest grid power already
metered in the billing window, a datum of each step: what was reached before is
not paid for again; − with the battery's terminal rule ``value``: value_per_kwh · Q ·
SOC at the terminal state, the run's end or the window's end before it). The rule
``soc_min`` is the constraint SOC ≥ its bound at that state instead
(:meth:`hvacsim.components.battery.Battery.add_to_model`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
import pyomo.environ as pyo
from pyomo.core.expr.numeric_expr import LinearExpression

from hvacsim.kpis import band_violation_k
from hvacsim.mpc.stages import StageGrid, stage_model
from hvacsim.physics import rc_network
from hvacsim.system import Plan, StepData, Structure

T_OUT, SOLAR, GAIN = 0, 1, 2


def build_model(st: Structure) -> pyo.ConcreteModel:
    """Build the model's structure; data enter through variables held by equal bounds."""
    th = st.thermal
    m = len(th.zone_names)
    room = th.zone_index
    A, B, H = th.a, th.b, th.h
    ahu = st.air_handler.smoothed()  # the coil's max(0, ·) made differentiable
    if st.chiller_cop is not None:  # the chiller's power per unit COP, times invcopc[k]
        ahu = replace(ahu, cop=1.0)
    mdl = pyo.ConcreteModel(name="nl_empc")
    declare_sets(mdl, st)
    declare_data(mdl, st)
    add_states(mdl, st)
    hp = st.heat_pumps
    if hp is not None:
        add_heating(mdl, st)

    def flows(b, k):
        return [b.u[k, z] for z in range(m)]

    def rooms(b, k):
        return [b.x[k, room[z]] for z in range(m)]

    # The room input v = u ∘ (T_sa − y), the bilinear term, is a variable of its own, defined
    # by one constraint per zone and step: the dynamics are then linear. Written inline in
    # every row of B that it enters instead, its nonlinear terms (and their derivatives) are
    # repeated in each such row. Measured with 16 rooms, W = 96, 4 warm steps: 1.91 -> 1.05 s
    # per step (median), the same closed-loop cost to 1e-15; with a reduced model whose B is
    # dense, 1.21 -> 0.33 s (benchmarks/results).
    mdl.v = pyo.Var(mdl.K, mdl.Z, initialize=0.0)
    room_inputs: dict[int, list] = {}

    @mdl.Constraint(mdl.K, mdl.Z)
    def room_input(b, k, z):
        if k not in room_inputs:  # once per step: the zones of step k share the terms
            room_inputs[k] = ahu.room_input(flows(b, k), rooms(b, k), b.d[k, T_OUT])
        return b.v[k, z] == room_inputs[k][z]

    # each row's nonzero coefficients as Python floats: a numpy float times a Pyomo variable
    # goes through numpy's ufunc dispatch, 3.6 of the 5.6 s that built the dynamics of 16
    # rooms on a reduced model of 48 states (W = 96)
    a_rows, b_rows = _nonzero_rows(A), _nonzero_rows(B)
    h_rows = None if H is None else _nonzero_rows(H)
    # a multi-rate window: the rows of each stage length's model (hvacsim.mpc.stages)
    grid = st.stage_grid
    lengths = (1,) * st.horizon_steps if grid is None else grid.lengths
    rows = {1: (a_rows, b_rows, h_rows)}
    for n in sorted(set(lengths) - {1}):
        sm = stage_model(th, n, st.stages.prune_below if st.stages is not None else 0.0)
        rows[n] = (
            _nonzero_rows(sm.a),
            _nonzero_rows(sm.b),
            None if sm.h is None else _nonzero_rows(sm.h),
        )

    # each row as one LinearExpression of its terms, in the order a sum of them would
    # have: summed term by term, Pyomo appends to the growing sum at every term (16 rooms,
    # a reduced model of 48 states, W = 96, alternated runs: build_model 1.22-1.66 ->
    # 1.02-1.13 s; the same NL file, the paper cases' traces unchanged to the bit)
    @mdl.Constraint(mdl.K, mdl.N)
    def dynamics(b, k, i):
        ar, br, hr = rows[lengths[k]]
        coefs = [a for _, a in ar[i]] + [c for _, c in br[i]] + [1.0]
        terms = [b.x[k, j] for j, _ in ar[i]] + [b.v[k, z] for z, _ in br[i]]
        terms.append(b.w[k, i])
        if hr is not None:
            coefs += [c for _, c in hr[i]]
            terms += [b.qh[k, z] for z, _ in hr[i]]
        return b.x[k + 1, i] == LinearExpression(linear_coefs=coefs, linear_vars=terms)

    @mdl.Expression(mdl.K)
    def chiller(b, k):
        power = ahu.chiller_power_kw(flows(b, k), rooms(b, k), b.d[k, T_OUT])
        return power if st.chiller_cop is None else b.invcopc[k] * power

    @mdl.Expression(mdl.K)
    def fan(b, k):
        return ahu.fan_power_kw(flows(b, k))

    if hp is None:

        @mdl.Expression(mdl.K)
        def hvac(b, k):
            return b.chiller[k] + b.fan[k]

        @mdl.Constraint(mdl.K)
        def hvac_limits(b, k):
            return pyo.inequality(0.0, b.hvac[k], ahu.power_max_kw)

    else:

        @mdl.Expression(mdl.K)
        def hvac(b, k):  # fans, chiller and heat pumps
            return b.chiller[k] + b.fan[k] + b.heating[k]

        @mdl.Constraint(mdl.K)
        def hvac_limits(b, k):  # P_H,max limits the fans and the chiller
            return pyo.inequality(0.0, b.chiller[k] + b.fan[k], ahu.power_max_kw)

    add_battery(mdl, st)
    add_grid_comfort_and_objective(mdl, st, lambda k: mdl.hvac[k])
    mdl.time_first_index = set(TIME_FIRST_INDEX)
    # where each stage starts, for the solver's shifted warm start; the models of one
    # multi-rate window (its alignments) warm-start from one another
    if grid is not None and st.stages is not None:
        mdl.stage_boundaries = grid.boundaries
        mdl.shift_group = (st.horizon_steps, st.stages.fine_steps, st.stages.coarse_steps)
        mdl.per_step_components = PER_STEP
    return mdl


# a stage's quantities whose multipliers grow with the stage's length (their cost is paid
# over its steps), scaled when the warm start maps them onto a stage of another length; the
# dynamics' and the SOC's multipliers are costates of a state, which no length scales.
# Measured, row-of-five-rooms, stages 4 h / 1 h, two days from 15 April (core 1): 1,612 ->
# 1,443 iterations; from 15 January 1,323 -> 1,305.
PER_STEP = frozenset(
    {
        "u",
        "pgrid",
        "pcurt",
        "pb",
        "pch",
        "pdis",
        "qh",
        "v",
        "hvac_limits",
        "grid_balance",
        "curtail_limit",
        "room_input",
    }
)


def model_steps(st: Structure) -> int:
    """Return the number of stages of the model's window: W, or S with a multi-rate one."""
    grid = st.stage_grid
    return st.horizon_steps if grid is None else grid.count


# components indexed by the time step first (for shifting a solution forward)
TIME_FIRST_INDEX = frozenset(
    {
        "x",
        "u",
        "s",
        "pgrid",
        "pcurt",
        "soc",
        "pb",
        "pch",
        "pdis",
        "d",
        "w",
        "price",
        "pload",
        "pv",
        "tmin",
        "tmax",
        "wmin",
        "wmax",
        "dynamics",
        "hvac_limits",
        "soc_dynamics",
        "grid_balance",
        "curtail_limit",
        "comfort_low",
        "comfort_high",
        "billed",
        "demand_peak",
        "qh",
        "v",
        "room_input",
        "invcoph",
        "invcopc",
    }
)


def _nonzero_rows(matrix: np.ndarray) -> list[list[tuple[int, float]]]:
    """Each row's nonzero entries as (column, Python float) pairs, in column order."""
    return [[(j, float(v)) for j, v in enumerate(row) if v != 0.0] for row in matrix]


def add_heating(mdl: pyo.ConcreteModel, st: Structure) -> None:
    """Add the heat pumps' heat qh[k, z] ∈ [0, Q_h,max,z] and their electric power.

    The expression ``heating[k]`` = Σ_z invcoph[k, z] qh[k, z] [kW], with 1/COP_h at the
    forecast outdoor temperature as data (:func:`declare_data`). Shared by the nonlinear
    and the linear model.
    """
    hp = st.heat_pumps
    if hp is None:
        raise ValueError("the structure has no heat pumps")
    cap = hp.capacity_kw
    mdl.qh = pyo.Var(mdl.K, mdl.Z, bounds=lambda _, k, z: (0.0, float(cap[z])), initialize=0.0)

    @mdl.Expression(mdl.K)
    def heating(b, k):
        return hp.electric_power_kw([b.qh[k, z] for z in b.Z], [b.invcoph[k, z] for z in b.Z])


def declare_sets(mdl: pyo.ConcreteModel, st: Structure) -> None:
    """Declare the index sets of the window.

    Steps K = 0…W−1, states J = 0…W and J1 = 1…W, nodes N, zones Z and disturbances D;
    with a multi-rate window W is its number of stages.
    """
    th = st.thermal
    n, m, W = len(th.node_names), len(th.zone_names), model_steps(st)
    mdl.K = pyo.RangeSet(0, W - 1)
    mdl.J = pyo.RangeSet(0, W)
    mdl.J1 = pyo.RangeSet(1, W)
    mdl.N = pyo.RangeSet(0, n - 1)
    mdl.Z = pyo.RangeSet(0, m - 1)
    mdl.D = pyo.RangeSet(0, 2)


def declare_data(mdl: pyo.ConcreteModel, st: Structure) -> None:
    """Declare the step data as variables held by equal bounds.

    The solver keeps these variables out of Ipopt's, so that a solver interface that
    keeps the model's NLP from step to step sees new data. The battery's and the demand
    charge's data are declared with their parts. Their names are listed in
    ``mdl.data_names``; :func:`load_data` writes them.
    """
    mdl.data_names = []
    declare_datum(mdl, "x0", mdl.N)
    declare_datum(mdl, "d", mdl.K, mdl.D)
    # the disturbances' forcing of each node, w[k] = E d[k] (one datum per dynamics row
    # instead of three products; d itself enters the chiller power through T_out)
    declare_datum(mdl, "w", mdl.K, mdl.N)
    declare_datum(mdl, "price", mdl.K)
    declare_datum(mdl, "pload", mdl.K)
    declare_datum(mdl, "pv", mdl.K)
    declare_datum(mdl, "tmin", mdl.J1, mdl.Z)
    declare_datum(mdl, "tmax", mdl.J1, mdl.Z)
    declare_datum(mdl, "wmin", mdl.J1, mdl.Z)  # 1 = the band has this limit at that step
    declare_datum(mdl, "wmax", mdl.J1, mdl.Z)
    if st.heat_pumps is not None:  # 1/COP_h of each zone at the forecast T_out
        declare_datum(mdl, "invcoph", mdl.K, mdl.Z)
    if st.chiller_cop is not None:  # 1/COP of the chiller at the forecast T_out
        declare_datum(mdl, "invcopc", mdl.K)


def add_states(mdl: pyo.ConcreteModel, st: Structure) -> None:
    """Declare the states and the initial state x[0] = x0.

    These are the node temperatures x, flows u, comfort slack s, grid power and
    curtailed PV.
    """
    umin, umax = st.air_handler.flow_min_kg_s, st.air_handler.flow_max_kg_s
    mdl.x = pyo.Var(mdl.J, mdl.N, initialize=20.0)
    mdl.u = pyo.Var(mdl.K, mdl.Z, bounds=lambda _, k, z: (umin[z], umax[z]))
    mdl.s = pyo.Var(mdl.J1, mdl.Z, bounds=(0.0, None), initialize=0.0)
    mdl.pgrid = pyo.Var(mdl.K, bounds=(0.0, None), initialize=0.0)
    mdl.pcurt = pyo.Var(mdl.K, bounds=(0.0, None), initialize=0.0)

    @mdl.Constraint(mdl.N)
    def initial_state(b, i):
        return b.x[0, i] == b.x0[i]


def add_battery(mdl: pyo.ConcreteModel, st: Structure) -> None:
    """Add the battery, if any: its SOC, power (expression ``pbat``) and dynamics.

    See :meth:`hvacsim.components.battery.Battery.add_to_model`.
    """
    if st.battery is not None:
        grid = st.stage_grid
        st.battery.add_to_model(mdl, st.dt_h, None if grid is None else grid.lengths)


def add_grid_comfort_and_objective(
    mdl: pyo.ConcreteModel, st: Structure, hvac_power_kw: Callable[[int], object]
) -> None:
    """Add the power balance, curtailment, comfort slack, demand charge and objective.

    The demand charge is added only where the scenario has one.

    Parameters
    ----------
    mdl : pyo.ConcreteModel
        The model, with its sets, data, states and battery declared.
    st : Structure
        The prediction structure.
    hvac_power_kw : Callable[[int], object]
        The HVAC power of step k as an expression [kW].
    """
    room = st.thermal.zone_index
    dt_h = st.dt_h
    bat = st.battery

    @mdl.Constraint(mdl.K)
    def grid_balance(b, k):
        pb = b.pbat[k] if bat is not None else 0.0
        return b.pgrid[k] == hvac_power_kw(k) + b.pload[k] + pb - (b.pv[k] - b.pcurt[k])

    @mdl.Constraint(mdl.K)
    def curtail_limit(b, k):
        return b.pcurt[k] <= b.pv[k]

    @mdl.Constraint(mdl.J1, mdl.Z)
    def comfort_low(b, j, z):
        return b.s[j, z] >= b.wmin[j, z] * (b.tmin[j, z] - b.x[j, room[z]])

    @mdl.Constraint(mdl.J1, mdl.Z)
    def comfort_high(b, j, z):
        return b.s[j, z] >= b.wmax[j, z] * (b.x[j, room[z]] - b.tmax[j, z])

    grid = st.stage_grid
    if grid is not None and st.demand_charge_per_kw > 0:
        raise ValueError("a multi-rate window cannot bill a demand charge (stage means)")

    @mdl.Expression()
    def energy_cost(b):
        if grid is None:
            return sum(b.price[k] * b.pgrid[k] for k in b.K) * dt_h
        n = grid.lengths  # a stage of n steps buys its power for n τ
        return sum(b.price[k] * b.pgrid[k] * n[k] for k in b.K) * dt_h

    # with stages, wmin and wmax count the steps of a stage that have the limit, so that
    # the slack of a stage's end weighs as many steps (staged_data_values)
    @mdl.Expression()
    def comfort_cost(b):
        return st.comfort_penalty_per_kh * dt_h * sum(b.s[j, z] for j in b.J1 for z in b.Z)

    total = mdl.energy_cost + mdl.comfort_cost
    if hasattr(mdl, "terminal_value"):  # the battery's terminal rule 'value'
        total = total - mdl.terminal_value
    if st.demand_charge_per_kw > 0:
        total = total + add_demand_charge(mdl, st)
    if st.move_penalty_per_kg2_s2 > 0:
        total = total + add_move_penalty(mdl, st)
    mdl.objective = pyo.Objective(expr=total, sense=pyo.minimize)


def add_move_penalty(mdl: pyo.ConcreteModel, st: Structure) -> pyo.Expression:
    """Add the price of changing the flows from one step to the next.

    penalty · [w_prev Σ_z (u_0,z − u_prev,z)² + Σ_{k ≥ 1} Σ_z (u_k,z − u_{k−1,z})²], with
    ``uprev`` the flows the plant applied over the last step and ``wprev`` 1 where it
    reported them (data of each step).

    Returns
    -------
    pyomo.Expression
        The move cost (expression ``move_cost``).
    """
    declare_datum(mdl, "uprev", mdl.Z)
    declare_datum(mdl, "wprev")
    penalty = st.move_penalty_per_kg2_s2

    @mdl.Expression()
    def move_cost(b):
        first = b.wprev * sum((b.u[0, z] - b.uprev[z]) ** 2 for z in b.Z)
        rest = sum((b.u[k, z] - b.u[k - 1, z]) ** 2 for k in b.K if k > 0 for z in b.Z)
        return penalty * (first + rest)

    return mdl.move_cost


def add_demand_charge(mdl: pyo.ConcreteModel, st: Structure) -> pyo.Expression:
    """Add the peak variable over the billed grid power and the peak already metered.

    Parameters
    ----------
    mdl : pyo.ConcreteModel
        The model, with its grid power declared.
    st : Structure
        The prediction structure (its demand charge [per kW]).

    Returns
    -------
    pyo.Expression
        The demand cost, c_D · (peak − peak0).
    """
    declare_datum(mdl, "peak0")  # peak already metered in the billing window [kW]
    declare_datum(mdl, "billed", mdl.K)  # 1: step k is billed in the current window
    mdl.peak = pyo.Var(bounds=(0.0, None), initialize=0.0)

    @mdl.Constraint(mdl.K)
    def demand_peak(b, k):
        return b.peak >= b.billed[k] * b.pgrid[k]

    @mdl.Constraint()
    def demand_floor(b):
        return b.peak >= b.peak0

    @mdl.Expression()
    def demand_cost(b):
        return st.demand_charge_per_kw * (b.peak - b.peak0)

    return mdl.demand_cost


def data_values(st: Structure, data: StepData, x0: np.ndarray) -> dict[str, np.ndarray]:
    """Give one step's data as the values of the model's data variables.

    Parameters
    ----------
    st : Structure
        The prediction structure.
    data : StepData
        The step's measurement (its SOC) and forecast.
    x0 : np.ndarray
        The initial state, node temperatures from the controller's estimator [°C].

    Returns
    -------
    dict[str, np.ndarray]
        The values by data variable (``mdl.data_names``), each shaped like its
        component's index.
    """
    W = st.horizon_steps
    if data.horizon_steps != W:
        raise ValueError(f"step data has {data.horizon_steps} steps, the model {W}")
    grid = st.stage_grid
    if grid is not None:
        return staged_data_values(st, grid, data, x0)
    lo, hi = np.asarray(data.temp_min_c, dtype=float), np.asarray(data.temp_max_c, dtype=float)
    out = {
        "x0": np.asarray(x0, dtype=float),
        "d": np.asarray(data.disturbances, dtype=float),
        "w": np.asarray(data.disturbances, dtype=float) @ st.thermal.e.T,
        "price": np.asarray(data.price_per_kwh, dtype=float),
        "pload": np.asarray(data.load_kw, dtype=float),
        "pv": np.asarray(data.pv_kw, dtype=float),
        # row k is the band on the state at step k + 1 (the index set J1 = 1…W)
        "wmin": (~np.isnan(lo)).astype(float),
        "tmin": np.nan_to_num(lo, nan=0.0),
        "wmax": (~np.isnan(hi)).astype(float),
        "tmax": np.nan_to_num(hi, nan=0.0),
    }
    t_out = np.asarray(data.disturbances, dtype=float)[:, T_OUT]
    if st.heat_pumps is not None:
        out["invcoph"] = st.heat_pumps.inverse_cop(t_out)
    if st.chiller_cop is not None:
        out["invcopc"] = np.asarray(st.chiller_inverse_cop(t_out), dtype=float)
    if st.battery is not None:
        soc0 = data.measurement.soc
        if soc0 is None:
            raise ValueError("the model has a battery but the measurement no SOC")
        out["soc0"] = np.asarray(float(soc0))
        if st.battery.terminal_in_model():
            out["wend"] = st.battery.terminal_weights(W, data.steps_to_end)
    if st.demand_charge_per_kw > 0:
        billed = np.ones(W) if data.demand_billed is None else np.asarray(data.demand_billed)
        if billed.shape != (W,):
            raise ValueError(f"demand_billed has shape {billed.shape}, the model ({W},)")
        out["peak0"] = np.asarray(float(data.peak_so_far_kw))
        out["billed"] = billed.astype(float)
    if st.move_penalty_per_kg2_s2 > 0:
        applied = data.measurement.applied
        out["uprev"] = (
            np.zeros(st.n_zones) if applied is None else np.asarray(applied.flow_kg_s, float)
        )
        out["wprev"] = np.asarray(0.0 if applied is None else 1.0)
    return out


def stage_structure(st: Structure, grid: StageGrid) -> Structure:
    """Return the structure whose one-step formulas write a multi-rate window's stages.

    Its window is the S stages; what differs from stage to stage (the stage's length, its
    dynamics, the exact forcing) :func:`build_model` and :func:`staged_data_values` add.
    """
    return replace(st, stages=None, horizon_steps=grid.count)


def stage_data(grid: StageGrid, data: StepData) -> StepData:
    """Return the step data of a window's stages.

    Each stage's mean disturbances, prices, loads, PV and occupancy, and the strictest
    comfort limit of its steps (NaN where none of them has one). It has neither billed
    steps nor an end of the run (:func:`staged_data_values` weighs the terminal state).
    """
    return replace(
        data,
        disturbances=grid.mean(data.disturbances),
        price_per_kwh=grid.mean(data.price_per_kwh),
        load_kw=grid.mean(data.load_kw),
        pv_kw=grid.mean(data.pv_kw),
        temp_min_c=_strictest(grid, data.temp_min_c, np.nanmax),
        temp_max_c=_strictest(grid, data.temp_max_c, np.nanmin),
        occupied=grid.mean(data.occupied),
        demand_billed=None,
        steps_to_end=None,
    )


def _strictest(grid: StageGrid, limits: np.ndarray, pick: Callable) -> np.ndarray:
    """Each stage's ``pick`` (np.nanmax of lower, np.nanmin of upper limits) of its steps."""
    limits = np.asarray(limits, dtype=float)
    out = np.full((grid.count, limits.shape[1]), np.nan)
    for s, (start, n) in enumerate(zip(grid.starts, grid.lengths, strict=True)):
        block = limits[start : start + n]
        has = ~np.isnan(block).all(axis=0)
        if has.any():
            out[s, has] = pick(block[:, has], axis=0)
    return out


def staged_data_values(
    st: Structure, grid: StageGrid, data: StepData, x0: np.ndarray
) -> dict[str, np.ndarray]:
    """Give one step's data as the values of a multi-rate model's data variables.

    Those of :func:`stage_data`, except: the forcing w of each stage is the exact
    Σ_{j<n} A^{n−1−j} E d_{t+j} of its steps; ``wmin``/``wmax`` count the steps of the
    stage with the limit (the slack of the stage's end weighs that many steps); 1/COP is
    the stage's mean of the steps' values; the battery's terminal weight goes to the
    stage that holds the terminal state.
    """
    out = data_values(stage_structure(st, grid), stage_data(grid, data), x0)
    d = np.asarray(data.disturbances, dtype=float)
    out["w"] = grid.forcing(st.thermal.a, d @ st.thermal.e.T)
    out["wmin"] = grid.total((~np.isnan(np.asarray(data.temp_min_c, dtype=float))).astype(float))
    out["wmax"] = grid.total((~np.isnan(np.asarray(data.temp_max_c, dtype=float))).astype(float))
    t_out = d[:, T_OUT]
    if st.heat_pumps is not None:
        out["invcoph"] = grid.mean(st.heat_pumps.inverse_cop(t_out))
    if st.chiller_cop is not None:
        out["invcopc"] = grid.mean(np.asarray(st.chiller_inverse_cop(t_out), dtype=float))
    if st.battery is not None and st.battery.terminal_in_model():
        out["wend"] = grid.total(st.battery.terminal_weights(st.horizon_steps, data.steps_to_end))
    return out


def load_data(mdl: pyo.ConcreteModel, st: Structure, data: StepData, x0: np.ndarray) -> None:
    """Write one step's initial state and forecast into the model's data variables."""
    write_values(mdl, data_values(st, data, x0), hold=True)


def declare_datum(mdl: pyo.ConcreteModel, name: str, *index: object) -> None:
    """Declare a data item: a variable whose bounds hold it at its value."""
    mdl.add_component(name, pyo.Var(*index, bounds=(0.0, 0.0), initialize=0.0))
    mdl.data_names.append(name)


def component_shape(comp: pyo.Component) -> tuple[int, ...]:
    """Return the shape of a component's values as an array.

    That is () for a scalar and one axis per set of its index (e.g. (W + 1, n) for x
    over J × N).
    """
    if not comp.is_indexed():
        return ()
    index = comp.index_set()
    if index.dimen > 1:
        return tuple(len(s) for s in index.subsets())
    return (len(index),)


def component_datas(comp: pyo.Component) -> list:
    """Return a component's data objects in the order of its index set (row-major)."""
    return [comp[i] for i in comp.index_set()] if comp.is_indexed() else [comp]


def write_values(mdl: pyo.ConcreteModel, values: dict[str, np.ndarray], hold: bool = False) -> None:
    """Set the model's variables from arrays.

    Parameters
    ----------
    mdl : pyo.ConcreteModel
        The model.
    values : dict[str, np.ndarray]
        Values by variable name, each shaped as :func:`component_shape`.
    hold : bool
        Also hold the variables there by equal bounds (data).
    """
    for name, arr in values.items():
        flat = np.asarray(arr, dtype=float).ravel()
        for var, val in zip(component_datas(getattr(mdl, name)), flat, strict=True):
            val = float(val)
            if hold:
                var.setlb(val)
                var.setub(val)
            var.set_value(val, skip_validation=True)


def read_values(mdl: pyo.ConcreteModel) -> dict[str, np.ndarray]:
    """Return the values of all the model's variables as arrays (NaN where unset)."""
    out = {}
    for comp in mdl.component_objects(pyo.Var, descend_into=False):
        vals = [np.nan if v.value is None else v.value for v in component_datas(comp)]
        out[comp.local_name] = np.array(vals, dtype=float).reshape(component_shape(comp))
    return out


def initialize(
    mdl: pyo.ConcreteModel,
    st: Structure,
    data: StepData,
    x0: np.ndarray,
    guess: Plan | None,
    cold_temps: Callable[[np.ndarray], np.ndarray] | None = None,
) -> None:
    """Set the model's variables to :func:`start_values`."""
    write_values(mdl, start_values(st, data, x0, guess, cold_temps))


def start_values(
    st: Structure,
    data: StepData,
    x0: np.ndarray,
    guess: Plan | None,
    cold_temps: Callable[[np.ndarray], np.ndarray] | None = None,
) -> dict[str, np.ndarray]:
    """Return the starting point: a shifted previous plan, or a cold start.

    The cold start holds the measured state over the window (or takes the node
    temperatures ``cold_temps(flows)``, W+1 × n, for its flows), flows at a tenth of
    their range above the minimum (the cubic fan power has zero slope at u = 0)
    and the battery idle. Each value is put inside its variable's bounds.

    Parameters
    ----------
    st : Structure
        The prediction structure.
    data : StepData
        The step's measurement and forecast.
    x0 : np.ndarray
        The initial state, node temperatures [°C].
    guess : Plan or None
        The previous plan, shifted by one step; None for a cold start.
    cold_temps : Callable[[np.ndarray], np.ndarray] or None
        The cold start's node temperatures [°C] for its flows [kg/s]; None holds ``x0``.

    Returns
    -------
    dict[str, np.ndarray]
        The starting values by variable.
    """
    stages = st.stage_grid
    if stages is not None:  # the stages' start: the plan's stage means, from the stage data
        coarse = None if guess is None else stage_plan(stages, guess)
        temps_of = None if cold_temps is None else _stage_temps(stages, cold_temps)
        return start_values(
            stage_structure(st, stages), stage_data(stages, data), x0, coarse, temps_of
        )
    W, m = st.horizon_steps, st.n_zones
    ahu = st.air_handler
    soc0 = data.measurement.soc
    if guess is not None:
        temps = np.vstack([x0, guess.temps_c[1:]])
        flows, soc, pb = guess.flow_kg_s, guess.soc, guess.battery_power_kw
        slack, grid, curt = guess.slack_k, guess.grid_power_kw, guess.pv_curtailed_kw
        heat = guess.heat_kw
    else:
        flows = np.tile(ahu.flow_min_kg_s + 0.1 * (ahu.flow_max_kg_s - ahu.flow_min_kg_s), (W, 1))
        temps = np.tile(x0, (W + 1, 1)) if cold_temps is None else cold_temps(flows)
        soc = np.full(W + 1, soc0 if soc0 is not None else np.nan)
        pb = np.zeros(W)
        slack = np.zeros((W + 1, m))
        grid = None
        curt = np.zeros(W)
        heat = None
    out = {
        "x": np.array(temps, dtype=float),
        "u": np.clip(flows, ahu.flow_min_kg_s, ahu.flow_max_kg_s),
        "pcurt": np.maximum(0.0, curt),
        "s": np.maximum(0.0, slack[1:]),
    }
    if st.heat_pumps is not None:
        cap = st.heat_pumps.capacity_kw
        out["qh"] = np.zeros((W, m)) if heat is None else np.clip(heat, 0.0, cap)
    if st.battery is not None:
        bat = st.battery
        # the measured SOC first (the constraint holds it there)
        out["soc"] = np.concatenate([[soc0], np.clip(soc[1:], bat.soc_min, bat.soc_max)])
        out.update(bat.start_values(np.asarray(pb, dtype=float)))
    rooms = out["x"][:W, st.thermal.zone_index]
    t_out = np.asarray(data.disturbances, dtype=float)[:, T_OUT]
    out["v"] = np.asarray(st.air_handler.smoothed().room_input(out["u"], rooms, t_out), float)
    if grid is None:
        fan, chiller = hvac_powers(st, out["u"], out["x"], data.disturbances)
        grid = net_power_kw(st, data, out, fan + chiller + heating_power_kw(st, out, data))
    start_grid(st, data, out, grid)
    return out


def heating_power_kw(st: Structure, values: dict, data: StepData) -> np.ndarray | float:
    """Return the heat pumps' electric power of each step of a point [kW] (0 without).

    Σ_z qh[k, z] / COP_h,z at the forecast outdoor temperature of step k.
    """
    hp = st.heat_pumps
    if hp is None or "qh" not in values:
        return 0.0
    inv = hp.inverse_cop(np.asarray(data.disturbances, dtype=float)[:, T_OUT])
    return np.asarray(hp.electric_power_kw(np.asarray(values["qh"], dtype=float), inv), float)


def start_grid(st: Structure, data: StepData, values: dict, grid: np.ndarray) -> None:
    """Start the grid power at ``grid`` [kW], clipped at 0.

    With a demand charge, the peak starts at the highest billed grid power of the start
    or at the peak already metered, whichever is higher. Both go into ``values``.
    """
    values["pgrid"] = np.maximum(0.0, np.asarray(grid, dtype=float))
    if st.demand_charge_per_kw > 0:
        billed = np.ones(st.horizon_steps) if data.demand_billed is None else data.demand_billed
        values["peak"] = np.asarray(
            max(float(data.peak_so_far_kw), *(np.asarray(billed) * values["pgrid"]))
        )


def net_power_kw(st: Structure, data: StepData, values: dict, hvac_kw: np.ndarray) -> np.ndarray:
    """Return the grid balance of a point: HVAC + load + battery − (PV − curtailed) [kW]."""
    return hvac_kw + data.load_kw + battery_power_kw(st, values) - data.pv_kw + values["pcurt"]


def battery_power_kw(st: Structure, values: dict) -> np.ndarray:
    """Net battery power of a point (> 0 charging) [kW]; zeros without a battery."""
    if st.battery is None:
        return np.zeros(st.horizon_steps)
    return st.battery.net_power_kw(values)


def hvac_powers(
    st: Structure,
    flows: np.ndarray,
    temps: np.ndarray,
    disturbances: np.ndarray,
    equipment: Any = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Return the model's fan and chiller power of each step.

    These are the expressions ``fan`` and ``chiller`` of :func:`build_model` (or of
    :func:`hvacsim.mpc.linear_model.build_model` with a linearised model as ``equipment``).

    Parameters
    ----------
    st : Structure
        The prediction structure.
    flows : np.ndarray
        Supply-air flows, W × zones [kg/s].
    temps : np.ndarray
        Node temperatures, (W+1) × nodes; step k uses row k [°C].
    disturbances : np.ndarray
        Disturbances, W × 3 (outdoor temperature [°C], irradiance [W/m²], gains [W]).
    equipment
        What gives the powers, with ``fan_power_kw(flows)`` and
        ``chiller_power_kw(flows, rooms, outdoor_temps)``: ``st.air_handler`` as the
        nonlinear model has it, smoothed (None, the default), or a
        :class:`~hvacsim.mpc.linear_model.LinearisedModel` (its tangents).

    Returns
    -------
    tuple[np.ndarray, np.ndarray]
        Fan and chiller power of each step [kW].
    """
    flows = np.asarray(flows, dtype=float)
    if flows.ndim != 2:
        raise ValueError(f"flows must be steps × zones, found shape {flows.shape}")
    rooms = np.asarray(temps, dtype=float)[: len(flows), st.thermal.zone_index]
    eq = st.air_handler.smoothed() if equipment is None else equipment
    t_out = np.asarray(disturbances)[:, T_OUT]
    fan = eq.fan_power_kw(flows)
    if st.chiller_cop is None:
        chiller = eq.chiller_power_kw(flows, rooms, t_out)
    else:  # per unit COP (the linear model is linearised so), times 1/COP(T_out)
        per_cop = replace(eq, cop=1.0) if equipment is None else eq
        chiller = per_cop.chiller_power_kw(flows, rooms, t_out) * st.chiller_inverse_cop(t_out)
    return np.asarray(fan, dtype=float), np.asarray(chiller, dtype=float)


def nl_plan_powers(st: Structure, values: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fan, chiller and their HVAC power of a solution of :func:`build_model`.

    The heat pumps' power is added by :func:`plan_from_values`.
    """
    fan, chiller = hvac_powers(st, values["u"], values["x"], values["d"])
    return fan, chiller, fan + chiller


PlanPowers = Callable[[Structure, dict], tuple[np.ndarray, np.ndarray, np.ndarray]]


def plan_from_values(
    st: Structure,
    values: dict[str, np.ndarray],
    objective: float,
    powers: PlanPowers = nl_plan_powers,
    data: StepData | None = None,
) -> Plan:
    """Build the plan of a solution.

    Parameters
    ----------
    st : Structure
        The prediction structure.
    values : dict[str, np.ndarray]
        The solution (and data) as arrays by variable.
    objective : float
        The solution's objective value.
    powers : PlanPowers
        Gives the model's fan, chiller and HVAC power of each step [kW].
    data : StepData or None
        The step's data; a multi-rate window needs them to bring its plan back to the
        plant's steps (:func:`expanded_plan`).

    Returns
    -------
    Plan
        The planned trajectories over the window, one row per plant step.
    """
    grid = st.stage_grid
    if grid is not None:
        if data is None:
            raise ValueError("a multi-rate window's plan needs its step data to be expanded")
        coarse = plan_from_values(stage_structure(st, grid), values, objective, powers)
        return expanded_plan(st, grid, coarse, values, data)
    W, m = st.horizon_steps, st.n_zones
    fan, chiller, hvac = powers(st, values)  # hvac: the fans' and the chiller's
    heat = heating = None
    if st.heat_pumps is not None:
        heat = np.array(values["qh"], dtype=float)
        heating = np.asarray(
            st.heat_pumps.electric_power_kw(heat, np.asarray(values["invcoph"], dtype=float)),
            dtype=float,
        ) * np.ones(W)
        hvac = hvac + heating
    if st.battery is not None:
        soc = np.array(values["soc"], dtype=float)
    else:
        soc = np.full(W + 1, np.nan)
    return Plan(
        temps_c=np.array(values["x"], dtype=float),
        soc=soc,
        flow_kg_s=np.array(values["u"], dtype=float),
        battery_power_kw=battery_power_kw(st, values).copy(),
        fan_power_kw=fan,
        chiller_power_kw=chiller,
        hvac_power_kw=hvac,
        grid_power_kw=np.array(values["pgrid"], dtype=float),
        pv_curtailed_kw=np.array(values["pcurt"], dtype=float),
        slack_k=np.vstack([np.zeros((1, m)), values["s"]]),
        objective=float(objective),
        heat_kw=heat,
        heating_power_kw=heating,
    )


def _stage_temps(
    grid: StageGrid, temps: Callable[[np.ndarray], np.ndarray]
) -> Callable[[np.ndarray], np.ndarray]:
    """Give the stage states of ``temps`` (step flows -> step temperatures) for stage flows."""

    def of(flows: np.ndarray) -> np.ndarray:
        return np.asarray(grid.states(temps(grid.held(flows))), dtype=float)

    return of


def stage_plan(grid: StageGrid, plan: Plan) -> Plan:
    """Return a plan over the plant's steps as one over the stages (a warm start).

    States at the stages' boundaries, controls and powers as each stage's mean. (Keeping
    each later stage's own last values instead, as the multipliers are kept, measured
    worse: 16 rooms, a reduced model, W = 96, stages 2 h / 1 h, 6 steps: 0.43 s against
    0.35 s per warm step, median.)
    """
    states = {"temps_c", "soc", "slack_k"}
    fields: dict[str, Any] = {
        f: grid.states(getattr(plan, f)) if f in states else grid.mean(getattr(plan, f))
        for f in plan.fields_present()
    }
    return replace(plan, **fields)


def expanded_plan(
    st: Structure, grid: StageGrid, coarse: Plan, values: dict[str, np.ndarray], data: StepData
) -> Plan:
    """Bring a multi-rate window's plan back to the plant's steps.

    The controls and powers of each stage are held over its steps; the temperatures are
    the network stepped at the plant's step with the stage's room input v and heat held
    (:func:`hvacsim.physics.rc_network.step_state`), which meets the model's state at
    each stage's end; the SOC follows the stage's stored power within the stage; the
    slack is each step's violation of its own band [K].
    """
    th = st.thermal
    W = grid.horizon_steps
    v = grid.held(np.asarray(values["v"], dtype=float))
    heat = None if coarse.heat_kw is None else grid.held(coarse.heat_kw)
    d = np.asarray(data.disturbances, dtype=float)
    temps = np.empty((W + 1, len(th.node_names)))
    temps[0] = coarse.temps_c[0]
    for j in range(W):
        temps[j + 1] = rc_network.step_state(
            th, temps[j], v[j], d[j], None if heat is None else heat[j]
        )
    violation = band_violation_k(
        temps[1:, th.zone_index],
        np.asarray(data.temp_min_c, dtype=float),
        np.asarray(data.temp_max_c, dtype=float),
    )
    held: dict[str, Any] = {
        f: grid.held(getattr(coarse, f))
        for f in coarse.fields_present()
        if f not in ("temps_c", "soc", "slack_k")
    }
    return replace(
        coarse,
        **held,
        temps_c=temps,
        soc=_soc_within_stages(st, grid, coarse.soc),
        slack_k=np.vstack([np.zeros((1, st.n_zones)), violation]),
    )


def _soc_within_stages(st: Structure, grid: StageGrid, soc: np.ndarray) -> np.ndarray:
    """Return the SOC at each plant step of a window whose stages hold the battery's power.

    Within a stage the battery's own update over j of its steps
    (:meth:`hvacsim.components.battery.Battery.soc_after`), with the stored power that
    takes the stage's start SOC to its end SOC.
    """
    bat = st.battery
    if bat is None:
        return np.full(grid.horizon_steps + 1, np.nan)
    dt_h = st.dt_h
    out = np.empty(grid.horizon_steps + 1)
    out[0] = soc[0]
    for k, (start, n) in enumerate(zip(grid.starts, grid.lengths, strict=True)):
        stored_kw = (soc[k + 1] - bat.soc_after(soc[k], 0.0, dt_h, n)) / bat.soc_after(
            0.0, 1.0, dt_h, n
        )
        out[start + 1 : start + n + 1] = bat.soc_after(soc[k], stored_kw, dt_h, np.arange(1, n + 1))
    return out
