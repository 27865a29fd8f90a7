"""The NL-EMPC as a Pyomo model: built once per run, data loaded each step.

Decision variables over the window k = 0…W−1 (states j = 0…W):
node temperatures x[j, i], supply-air flows u[k, z], battery power (net ``pb`` for
model "paper", ``pch``/``pdis`` for "split"), SOC soc[j], curtailed PV, purchased
grid power, comfort slack s[j, z] ≥ 0. The dynamics keep the bilinear term
u∘(T_s − y) and the cubic fan power: the program is solved as an NLP.

Objective: Σ_k price_k · P_T,k · τ_h + penalty · τ_h · Σ_{j ≥ 1, z} s[j, z]
(+ with a demand charge c_D: c_D · (peak − peak_so_far), where the variable peak is
≥ every billed P_T,k of the window and ≥ peak_so_far, the highest grid power already
metered in the billing window, a datum of each step: what was reached before is
not paid for again).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pyomo.environ as pyo

from hvacsim.mpc.problem import Plan, StepData, Structure

T_OUT, SOLAR, GAIN = 0, 1, 2


def build_model(st: Structure) -> pyo.ConcreteModel:
    """Build the model's structure; data enter through variables held by equal bounds."""
    th = st.thermal
    n, m = len(th.node_names), len(th.zone_names)
    room = th.zone_index
    A, B, E = th.a, th.b, th.e
    mdl = pyo.ConcreteModel(name="nl_empc")
    declare_sets(mdl, st)
    declare_data(mdl, st)
    add_states(mdl, st)

    def v(b, k, z):  # u ∘ (T_s − y): the bilinear term
        return b.u[k, z] * (st.supply_air_temp_c[z] - b.x[k, room[z]])

    @mdl.Constraint(mdl.K, mdl.N)
    def dynamics(b, k, i):
        return b.x[k + 1, i] == (
            sum(A[i, j] * b.x[k, j] for j in range(n) if A[i, j] != 0.0)
            + sum(B[i, z] * v(b, k, z) for z in range(m) if B[i, z] != 0.0)
            + sum(E[i, e] * b.d[k, e] for e in range(3) if E[i, e] != 0.0)
        )

    ca_cop_kw = st.cp_air_j_per_kg_k / st.cop / 1000.0
    dp = st.return_ratio

    @mdl.Expression(mdl.K)
    def chiller(b, k):
        return ca_cop_kw * sum(
            b.u[k, z]
            * (dp * b.x[k, room[z]] + (1.0 - dp) * b.d[k, T_OUT] - st.supply_air_temp_c[z])
            for z in range(m)
        )

    @mdl.Expression(mdl.K)
    def fan(b, k):
        return sum(
            st.fan_rated_power_w[z] / 1000.0 * (b.u[k, z] / st.fan_rated_flow_kg_s[z]) ** 3
            for z in range(m)
        )

    @mdl.Expression(mdl.K)
    def hvac(b, k):
        return b.chiller[k] + b.fan[k]

    @mdl.Constraint(mdl.K)
    def hvac_limits(b, k):
        return pyo.inequality(0.0, b.hvac[k], st.hvac_power_max_kw)

    add_battery(mdl, st)
    add_grid_comfort_and_objective(mdl, st, lambda k: mdl.hvac[k])
    mdl.time_first_index = set(TIME_FIRST_INDEX)
    return mdl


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
    }
)


def declare_sets(mdl: pyo.ConcreteModel, st: Structure) -> None:
    """The index sets: steps K = 0…W−1, states J = 0…W and J1 = 1…W, nodes N, zones Z,
    disturbances D."""
    th = st.thermal
    n, m, W = len(th.node_names), len(th.zone_names), st.horizon_steps
    mdl.K = pyo.RangeSet(0, W - 1)
    mdl.J = pyo.RangeSet(0, W)
    mdl.J1 = pyo.RangeSet(1, W)
    mdl.N = pyo.RangeSet(0, n - 1)
    mdl.Z = pyo.RangeSet(0, m - 1)
    mdl.D = pyo.RangeSet(0, 2)


def declare_data(mdl: pyo.ConcreteModel, st: Structure) -> None:
    """Declare the step data (the battery's and the demand charge's are declared with
    their parts): variables held by equal bounds (Ipopt treats them as parameters), so
    that a solver interface that keeps the model's NLP from step to step sees new data.
    Their names are listed in ``mdl.data_names``; :func:`load_data` writes them."""
    mdl.data_names = []
    _data(mdl, "x0", mdl.N)
    _data(mdl, "d", mdl.K, mdl.D)
    _data(mdl, "price", mdl.K)
    _data(mdl, "pload", mdl.K)
    _data(mdl, "pv", mdl.K)
    _data(mdl, "tmin", mdl.J1, mdl.Z)
    _data(mdl, "tmax", mdl.J1, mdl.Z)
    _data(mdl, "wmin", mdl.J1, mdl.Z)  # 1 = the band has this limit at that step
    _data(mdl, "wmax", mdl.J1, mdl.Z)


def add_states(mdl: pyo.ConcreteModel, st: Structure) -> None:
    """Node temperatures x, flows u, comfort slack s, grid power, curtailed PV and the
    initial state x[0] = x0."""
    umin, umax = st.flow_min_kg_s, st.flow_max_kg_s
    mdl.x = pyo.Var(mdl.J, mdl.N, initialize=20.0)
    mdl.u = pyo.Var(mdl.K, mdl.Z, bounds=lambda _, k, z: (umin[z], umax[z]))
    mdl.s = pyo.Var(mdl.J1, mdl.Z, bounds=(0.0, None), initialize=0.0)
    mdl.pgrid = pyo.Var(mdl.K, bounds=(0.0, None), initialize=0.0)
    mdl.pcurt = pyo.Var(mdl.K, bounds=(0.0, None), initialize=0.0)

    @mdl.Constraint(mdl.N)
    def initial_state(b, i):
        return b.x[0, i] == b.x0[i]


def add_battery(mdl: pyo.ConcreteModel, st: Structure) -> None:
    """The battery (if any): SOC, its power (expression ``pbat``) and dynamics."""
    bat = st.battery
    if bat is None:
        return
    dt_h = st.dt_h
    _data(mdl, "soc0")
    # SOC bounds on the predicted states only: the measured SOC is what it is
    mdl.soc = pyo.Var(
        mdl.J,
        bounds=lambda _, j: (bat.soc_min, bat.soc_max) if j > 0 else (None, None),
        initialize=bat.soc_min,
    )
    keep = 1.0 - bat.decay_per_step
    if bat.model == "paper":
        mdl.pb = pyo.Var(mdl.K, bounds=(-bat.discharge_max_kw, bat.charge_max_kw), initialize=0.0)

        @mdl.Expression(mdl.K)
        def pbat(b, k):
            return b.pb[k]

        @mdl.Constraint(mdl.K)
        def soc_dynamics(b, k):
            return (
                b.soc[k + 1] == keep * b.soc[k] + bat.efficiency * b.pb[k] * dt_h / bat.capacity_kwh
            )

    else:
        mdl.pch = pyo.Var(mdl.K, bounds=(0.0, bat.charge_max_kw), initialize=0.0)
        mdl.pdis = pyo.Var(mdl.K, bounds=(0.0, bat.discharge_max_kw), initialize=0.0)

        @mdl.Expression(mdl.K)
        def pbat(b, k):
            return b.pch[k] - b.pdis[k]

        @mdl.Constraint(mdl.K)
        def soc_dynamics(b, k):
            stored = bat.charge_efficiency * b.pch[k] - b.pdis[k] / bat.discharge_efficiency
            return b.soc[k + 1] == keep * b.soc[k] + stored * dt_h / bat.capacity_kwh

    @mdl.Constraint()
    def initial_soc(b):
        return b.soc[0] == b.soc0


def add_grid_comfort_and_objective(
    mdl: pyo.ConcreteModel, st: Structure, hvac_power_kw: Callable[[int], object]
) -> None:
    """Power balance, curtailment, comfort slack, the demand charge (if any) and the
    objective; ``hvac_power_kw`` gives the HVAC power of step k as an expression."""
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

    @mdl.Expression()
    def energy_cost(b):
        return sum(b.price[k] * b.pgrid[k] for k in b.K) * dt_h

    @mdl.Expression()
    def comfort_cost(b):
        return st.comfort_penalty_per_kh * dt_h * sum(b.s[j, z] for j in b.J1 for z in b.Z)

    total = mdl.energy_cost + mdl.comfort_cost
    if st.demand_charge_per_kw > 0:
        total = total + add_demand_charge(mdl, st)
    mdl.objective = pyo.Objective(expr=total, sense=pyo.minimize)


def add_demand_charge(mdl: pyo.ConcreteModel, st: Structure):
    """The peak variable over the billed grid power and the peak already metered; returns
    the demand cost (expression)."""
    _data(mdl, "peak0")  # peak already metered in the billing window [kW]
    _data(mdl, "billed", mdl.K)  # 1: step k is billed in the current window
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


def load_data(mdl: pyo.ConcreteModel, st: Structure, data: StepData) -> None:
    """Write one step's measured state and forecast into the model's parameters."""
    W = st.horizon_steps
    if data.horizon_steps != W:
        raise ValueError(f"step data has {data.horizon_steps} steps, the model {W}")
    for i, val in enumerate(data.x0):
        _put(mdl.x0[i], val)
    for k in range(W):
        _put(mdl.price[k], data.price_per_kwh[k])
        _put(mdl.pload[k], data.load_kw[k])
        _put(mdl.pv[k], data.pv_kw[k])
        for e in range(3):
            _put(mdl.d[k, e], data.disturbances[k, e])
        for z in range(data.temp_min_c.shape[1]):
            lo, hi = data.temp_min_c[k, z], data.temp_max_c[k, z]
            _put(mdl.wmin[k + 1, z], 0.0 if np.isnan(lo) else 1.0)
            _put(mdl.tmin[k + 1, z], 0.0 if np.isnan(lo) else lo)
            _put(mdl.wmax[k + 1, z], 0.0 if np.isnan(hi) else 1.0)
            _put(mdl.tmax[k + 1, z], 0.0 if np.isnan(hi) else hi)
    if st.battery is not None:
        if data.soc0 is None:
            raise ValueError("the model has a battery but the step data no SOC")
        _put(mdl.soc0, data.soc0)
    if st.demand_charge_per_kw > 0:
        billed = np.ones(W) if data.demand_billed is None else np.asarray(data.demand_billed)
        if billed.shape != (W,):
            raise ValueError(f"demand_billed has shape {billed.shape}, the model ({W},)")
        _put(mdl.peak0, data.peak_so_far_kw)
        for k in range(W):
            _put(mdl.billed[k], billed[k])


def _data(mdl: pyo.ConcreteModel, name: str, *index) -> None:
    """Declare a data item: a variable whose bounds hold it at its value."""
    mdl.add_component(name, pyo.Var(*index, bounds=(0.0, 0.0), initialize=0.0))
    mdl.data_names.append(name)


def _put(var, value: float) -> None:
    value = float(value)
    var.setlb(value)
    var.setub(value)
    var.set_value(value, skip_validation=True)


def initialize(
    mdl: pyo.ConcreteModel,
    st: Structure,
    data: StepData,
    guess: Plan | None,
    cold_temps: Callable[[np.ndarray], np.ndarray] | None = None,
) -> None:
    """Set the initial point: a shifted previous plan, or a cold start.

    The cold start holds the measured state over the window (or takes the node
    temperatures ``cold_temps(flows)``, W+1 × n, for its flows), flows at a tenth of
    their range above the minimum (the cubic fan power has zero slope at u = 0)
    and the battery idle.
    """
    W, n, m = st.horizon_steps, len(data.x0), len(st.supply_air_temp_c)
    if guess is not None:
        temps, flows = guess.temps_c, guess.flow_kg_s
        temps = np.vstack([data.x0, temps[1:]])
        soc = guess.soc
        pb = guess.battery_power_kw
        slack = guess.slack_k
        grid = guess.grid_power_kw
        curt = guess.pv_curtailed_kw
    else:
        flows = np.tile(st.flow_min_kg_s + 0.1 * (st.flow_max_kg_s - st.flow_min_kg_s), (W, 1))
        temps = np.tile(data.x0, (W + 1, 1)) if cold_temps is None else cold_temps(flows)
        soc = np.full(W + 1, data.soc0 if data.soc0 is not None else np.nan)
        pb = np.zeros(W)
        slack = np.zeros((W + 1, m))
        grid = None
        curt = np.zeros(W)
    for j in range(W + 1):
        for i in range(n):
            mdl.x[j, i] = float(temps[j, i])
    for k in range(W):
        for z in range(m):
            mdl.u[k, z] = float(np.clip(flows[k, z], st.flow_min_kg_s[z], st.flow_max_kg_s[z]))
        mdl.pcurt[k] = max(0.0, float(curt[k]))
    for j in range(1, W + 1):
        for z in range(m):
            mdl.s[j, z] = max(0.0, float(slack[j, z]))
    if st.battery is not None:
        bat = st.battery
        mdl.soc[0] = float(data.soc0)  # the measured SOC (the constraint holds it there)
        for j in range(1, W + 1):
            mdl.soc[j] = float(np.clip(soc[j], bat.soc_min, bat.soc_max))
        for k in range(W):
            if bat.model == "paper":
                mdl.pb[k] = float(np.clip(pb[k], -bat.discharge_max_kw, bat.charge_max_kw))
            else:
                mdl.pch[k] = float(np.clip(max(pb[k], 0.0), 0.0, bat.charge_max_kw))
                mdl.pdis[k] = float(np.clip(max(-pb[k], 0.0), 0.0, bat.discharge_max_kw))
    start_grid(mdl, st, data, grid)


def start_grid(
    mdl: pyo.ConcreteModel, st: Structure, data: StepData, grid: np.ndarray | None = None
) -> None:
    """Start the grid power at ``grid`` or, without it, at the power balance of the
    starting point (through the model's ``hvac`` expression); the peak from it."""
    W = st.horizon_steps
    for k in range(W):
        mdl.pgrid[k] = (
            max(0.0, float(grid[k])) if grid is not None else max(0.0, pyo.value(_net(mdl, k)))
        )
    if st.demand_charge_per_kw > 0:
        billed = [pyo.value(mdl.billed[k]) * pyo.value(mdl.pgrid[k]) for k in range(W)]
        mdl.peak = max([float(data.peak_so_far_kw), *billed])


def _net(mdl: pyo.ConcreteModel, k: int):
    pb = mdl.pbat[k] if hasattr(mdl, "pbat") else 0.0
    return mdl.hvac[k] + mdl.pload[k] + pb - mdl.pv[k] + mdl.pcurt[k]


def extract_plan(mdl: pyo.ConcreteModel, st: Structure) -> Plan:
    """Read the solution out of the model as arrays."""
    W = st.horizon_steps
    n, m = len(st.thermal.node_names), len(st.supply_air_temp_c)

    def arr(comp, shape):
        return np.array([pyo.value(comp[idx]) for idx in comp.index_set()], dtype=float).reshape(
            shape
        )

    temps = arr(mdl.x, (W + 1, n))
    flows = arr(mdl.u, (W, m))
    slack = np.vstack([np.zeros((1, m)), arr(mdl.s, (W, m))])
    if st.battery is not None:
        soc = arr(mdl.soc, (W + 1,))
        pb = np.array([pyo.value(mdl.pbat[k]) for k in range(W)])
    else:
        soc = np.full(W + 1, np.nan)
        pb = np.zeros(W)
    return Plan(
        temps_c=temps,
        soc=soc,
        flow_kg_s=flows,
        battery_power_kw=pb,
        fan_power_kw=np.array([pyo.value(mdl.fan[k]) for k in range(W)]),
        chiller_power_kw=np.array([pyo.value(mdl.chiller[k]) for k in range(W)]),
        hvac_power_kw=np.array([pyo.value(mdl.hvac[k]) for k in range(W)]),
        grid_power_kw=arr(mdl.pgrid, (W,)),
        pv_curtailed_kw=arr(mdl.pcurt, (W,)),
        slack_k=slack,
        objective=float(pyo.value(mdl.objective)),
    )
