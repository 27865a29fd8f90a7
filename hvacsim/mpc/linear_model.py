"""The economic MPC on a Jacobian-linearised model: a linear program in Pyomo.

The nonlinear model (:mod:`hvacsim.mpc.model`) has two nonlinearities: the bilinear
cooling term v = u∘(T_s − y) of the dynamics and the cubic fan power (with a return-air
share d_p > 0 also the product u·y in the chiller power). Here both are replaced by their
first-order Taylor expansion around a fixed operating point (u0, y0, T_out0)
(:class:`OperatingPoint`):

    v ≈ (T_s − y0)∘u − u0∘(y − y0)
    x⁺ = (A − B diag(u0) C) x + B diag(T_s − y0) u + B (u0∘y0) + E d
    P_f ≈ Σ_z P_rated,z [(u0,z/u_rated,z)³ + 3 u0,z² (u_z − u0,z) / u_rated,z³]
    P_c ≈ (c_a/COP) Σ_z [m_z u_z + d_p u0,z (y_z − y0,z) + (1 − d_p) u0,z (T_out − T_out0)],
          m_z = d_p y0,z + (1 − d_p) T_out0 − T_s,z

The tangent of P_H = P_f + P_c is negative at low flow (at u = 0 it is −2 P_rated (u0/u_rated)³
plus the chiller's T_out term), where the true power is zero. The nonlinear model's
0 ≤ P_H would turn that into a spurious minimum flow, and a negative P_H would offset the
load. So the modelled HVAC power is max(0, P_f + P_c), written as a variable p_H with
p_H ≥ P_f + P_c and 0 ≤ p_H ≤ P_H,max; the objective (price ≥ 0) pushes it down onto the max.
Objective, battery, grid, curtailment and comfort slack are those of the nonlinear model,
so the problem is a linear program. Variable and parameter names follow
:mod:`hvacsim.mpc.model`, plus ``ph``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyomo.environ as pyo

from hvacsim.mpc.problem import Plan, StepData, Structure

T_OUT = 0


@dataclass(frozen=True)
class OperatingPoint:
    """Where the model is linearised.

    flow_kg_s: u0 of each zone [kg/s]; room_temp_c: y0 of each zone [°C];
    outdoor_temp_c: T_out0 [°C].
    """

    flow_kg_s: np.ndarray
    room_temp_c: np.ndarray
    outdoor_temp_c: float


@dataclass(frozen=True)
class LinearisedModel:
    """The affine model: x⁺ = a x + b u + offset_c + e d and the tangent powers.

    fan (kW) = Σ_z fan_kw[z] + fan_kw_per_kg_s[z] u_z;
    chiller (kW) = chiller_kw + Σ_z (chiller_kw_per_kg_s[z] u_z
    + chiller_kw_per_k_room[z] y_z) + chiller_kw_per_k_out T_out.
    """

    point: OperatingPoint
    a: np.ndarray  # n × n [-]
    b: np.ndarray  # n × m [K per kg/s]
    offset_c: np.ndarray  # n [K]
    e: np.ndarray  # n × 3, per disturbance unit
    c: np.ndarray  # m × n: room temperatures
    fan_kw: np.ndarray  # m [kW]
    fan_kw_per_kg_s: np.ndarray  # m [kW per kg/s]
    chiller_kw: float  # [kW]
    chiller_kw_per_kg_s: np.ndarray  # m [kW per kg/s]
    chiller_kw_per_k_room: np.ndarray  # m [kW/K]
    chiller_kw_per_k_out: float  # [kW/K]

    def predict(self, x: np.ndarray, flow_kg_s: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Predicted node temperatures after one step [°C] from node temperatures x [°C],
        flows [kg/s] and disturbances d = [T_out °C, I_sol W/m², Q_int W]."""
        return self.a @ x + self.b @ flow_kg_s + self.offset_c + self.e @ d

    def fan_power_kw(self, flow_kg_s: np.ndarray) -> float:
        """Tangent fan power [kW] (negative at low flow)."""
        return float(np.sum(self.fan_kw + self.fan_kw_per_kg_s * flow_kg_s))

    def chiller_power_kw(self, flow_kg_s: np.ndarray, rooms_c: np.ndarray, t_out_c: float) -> float:
        """Tangent chiller power [kW]."""
        return float(
            self.chiller_kw
            + np.sum(self.chiller_kw_per_kg_s * flow_kg_s + self.chiller_kw_per_k_room * rooms_c)
            + self.chiller_kw_per_k_out * t_out_c
        )

    def hvac_power_kw(self, flow_kg_s: np.ndarray, rooms_c: np.ndarray, t_out_c: float) -> float:
        """The controller's HVAC power max(0, tangent fan + chiller) [kW]."""
        return max(
            0.0, self.fan_power_kw(flow_kg_s) + self.chiller_power_kw(flow_kg_s, rooms_c, t_out_c)
        )


def linearise(st: Structure, point: OperatingPoint) -> LinearisedModel:
    """The Jacobian linearisation of the building and HVAC model around ``point``."""
    th = st.thermal
    u0 = np.asarray(point.flow_kg_s, dtype=float)
    y0 = np.asarray(point.room_temp_c, dtype=float)
    m = len(st.supply_air_temp_c)
    if u0.shape != (m,) or y0.shape != (m,):
        raise ValueError(
            f"the operating point needs one flow and one room temperature per zone ({m})"
        )
    ts, t0 = st.supply_air_temp_c, float(point.outdoor_temp_c)
    k = st.cp_air_j_per_kg_k / st.cop / 1000.0  # kW per (kg/s · K)
    dp = st.return_ratio
    pr_kw, ur = st.fan_rated_power_w / 1000.0, st.fan_rated_flow_kg_s
    mixed_minus_supply = dp * y0 + (1.0 - dp) * t0 - ts
    return LinearisedModel(
        point=OperatingPoint(u0.copy(), y0.copy(), t0),
        a=th.a - th.b @ np.diag(u0) @ th.c,
        b=th.b @ np.diag(ts - y0),
        offset_c=th.b @ (u0 * y0),
        e=th.e.copy(),
        c=th.c.copy(),
        fan_kw=-2.0 * pr_kw * (u0 / ur) ** 3,
        fan_kw_per_kg_s=3.0 * pr_kw * u0**2 / ur**3,
        chiller_kw=float(-k * np.sum(dp * u0 * y0) - k * (1.0 - dp) * np.sum(u0) * t0),
        chiller_kw_per_kg_s=k * mixed_minus_supply,
        chiller_kw_per_k_room=k * dp * u0,
        chiller_kw_per_k_out=float(k * (1.0 - dp) * np.sum(u0)),
    )


def build_model(st: Structure, lm: LinearisedModel) -> pyo.ConcreteModel:
    """Build the linear program's structure; data enter through mutable parameters."""
    th = st.thermal
    n, m, W = len(th.node_names), len(th.zone_names), st.horizon_steps
    room = th.zone_index
    A, B, E, off = lm.a, lm.b, lm.e, lm.offset_c
    dt_h = st.dt_h
    mdl = pyo.ConcreteModel(name="linear_empc")
    mdl.K = pyo.RangeSet(0, W - 1)
    mdl.J = pyo.RangeSet(0, W)
    mdl.J1 = pyo.RangeSet(1, W)
    mdl.N = pyo.RangeSet(0, n - 1)
    mdl.Z = pyo.RangeSet(0, m - 1)
    mdl.D = pyo.RangeSet(0, 2)

    # ---- data (mutable parameters)
    mdl.x0 = pyo.Param(mdl.N, mutable=True, initialize=20.0)
    mdl.d = pyo.Param(mdl.K, mdl.D, mutable=True, initialize=0.0)
    mdl.price = pyo.Param(mdl.K, mutable=True, initialize=0.0)
    mdl.pload = pyo.Param(mdl.K, mutable=True, initialize=0.0)
    mdl.pv = pyo.Param(mdl.K, mutable=True, initialize=0.0)
    mdl.tmin = pyo.Param(mdl.J1, mdl.Z, mutable=True, initialize=0.0)
    mdl.tmax = pyo.Param(mdl.J1, mdl.Z, mutable=True, initialize=0.0)
    mdl.wmin = pyo.Param(mdl.J1, mdl.Z, mutable=True, initialize=0.0)  # 1 = band active
    mdl.wmax = pyo.Param(mdl.J1, mdl.Z, mutable=True, initialize=0.0)

    # ---- variables
    umin, umax = st.flow_min_kg_s, st.flow_max_kg_s
    mdl.x = pyo.Var(mdl.J, mdl.N, initialize=20.0)
    mdl.u = pyo.Var(mdl.K, mdl.Z, bounds=lambda _, k, z: (umin[z], umax[z]))
    mdl.s = pyo.Var(mdl.J1, mdl.Z, bounds=(0.0, None), initialize=0.0)
    mdl.pgrid = pyo.Var(mdl.K, bounds=(0.0, None), initialize=0.0)
    mdl.pcurt = pyo.Var(mdl.K, bounds=(0.0, None), initialize=0.0)
    mdl.ph = pyo.Var(mdl.K, bounds=(0.0, st.hvac_power_max_kw), initialize=0.0)

    @mdl.Constraint(mdl.N)
    def initial_state(b, i):
        return b.x[0, i] == b.x0[i]

    @mdl.Constraint(mdl.K, mdl.N)
    def dynamics(b, k, i):
        return b.x[k + 1, i] == (
            sum(A[i, j] * b.x[k, j] for j in range(n) if A[i, j] != 0.0)
            + sum(B[i, z] * b.u[k, z] for z in range(m) if B[i, z] != 0.0)
            + float(off[i])
            + sum(E[i, e] * b.d[k, e] for e in range(3) if E[i, e] != 0.0)
        )

    @mdl.Expression(mdl.K)
    def fan(b, k):
        return sum(float(lm.fan_kw[z]) + float(lm.fan_kw_per_kg_s[z]) * b.u[k, z] for z in range(m))

    @mdl.Expression(mdl.K)
    def chiller(b, k):
        return (
            lm.chiller_kw
            + sum(
                float(lm.chiller_kw_per_kg_s[z]) * b.u[k, z]
                + float(lm.chiller_kw_per_k_room[z]) * b.x[k, room[z]]
                for z in range(m)
            )
            + lm.chiller_kw_per_k_out * b.d[k, T_OUT]
        )

    @mdl.Constraint(mdl.K)
    def hvac_tangent(b, k):  # p_H ≥ P_f + P_c (and p_H ≥ 0 by its bound)
        return b.ph[k] >= b.fan[k] + b.chiller[k]

    # ---- battery
    bat = st.battery
    if bat is not None:
        mdl.soc0 = pyo.Param(mutable=True, initialize=bat.soc_min)
        mdl.soc = pyo.Var(
            mdl.J,
            bounds=lambda _, j: (bat.soc_min, bat.soc_max) if j > 0 else (None, None),
            initialize=bat.soc_min,
        )
        keep = 1.0 - bat.decay_per_step
        if bat.model == "paper":
            mdl.pb = pyo.Var(
                mdl.K, bounds=(-bat.discharge_max_kw, bat.charge_max_kw), initialize=0.0
            )

            @mdl.Expression(mdl.K)
            def pbat(b, k):
                return b.pb[k]

            @mdl.Constraint(mdl.K)
            def soc_dynamics(b, k):
                return (
                    b.soc[k + 1]
                    == keep * b.soc[k] + bat.efficiency * b.pb[k] * dt_h / bat.capacity_kwh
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

    # ---- power balance and comfort
    @mdl.Constraint(mdl.K)
    def grid_balance(b, k):
        pb = b.pbat[k] if bat is not None else 0.0
        return b.pgrid[k] == b.ph[k] + b.pload[k] + pb - (b.pv[k] - b.pcurt[k])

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

    mdl.objective = pyo.Objective(expr=mdl.energy_cost + mdl.comfort_cost, sense=pyo.minimize)
    return mdl


def load_data(mdl: pyo.ConcreteModel, st: Structure, data: StepData) -> None:
    """Write one step's measured state and forecast into the model's parameters."""
    W = st.horizon_steps
    if data.horizon_steps != W:
        raise ValueError(f"step data has {data.horizon_steps} steps, the model {W}")
    for i, val in enumerate(data.x0):
        mdl.x0[i] = float(val)
    for k in range(W):
        mdl.price[k] = float(data.price_per_kwh[k])
        mdl.pload[k] = float(data.load_kw[k])
        mdl.pv[k] = float(data.pv_kw[k])
        for e in range(3):
            mdl.d[k, e] = float(data.disturbances[k, e])
        for z in range(data.temp_min_c.shape[1]):
            lo, hi = data.temp_min_c[k, z], data.temp_max_c[k, z]
            mdl.wmin[k + 1, z] = 0.0 if np.isnan(lo) else 1.0
            mdl.tmin[k + 1, z] = 0.0 if np.isnan(lo) else float(lo)
            mdl.wmax[k + 1, z] = 0.0 if np.isnan(hi) else 1.0
            mdl.tmax[k + 1, z] = 0.0 if np.isnan(hi) else float(hi)
    if st.battery is not None:
        if data.soc0 is None:
            raise ValueError("the model has a battery but the step data no SOC")
        mdl.soc0 = float(data.soc0)


def initialize(
    mdl: pyo.ConcreteModel,
    st: Structure,
    lm: LinearisedModel,
    data: StepData,
    guess: Plan | None,
) -> None:
    """Set Ipopt's starting point: a shifted previous plan, or a cold start.

    The cold start rolls the linear model forward from the measured state with the
    flows at a tenth of their range above the minimum and the battery idle, so that the
    starting point satisfies the dynamics.
    """
    W, n, m = st.horizon_steps, len(data.x0), len(st.supply_air_temp_c)
    room = st.thermal.zone_index
    if guess is not None:
        temps = np.vstack([data.x0, guess.temps_c[1:]])
        flows = np.clip(guess.flow_kg_s, st.flow_min_kg_s, st.flow_max_kg_s)
        soc, pb, slack = guess.soc, guess.battery_power_kw, guess.slack_k
        curt = guess.pv_curtailed_kw
    else:
        flows = np.tile(st.flow_min_kg_s + 0.1 * (st.flow_max_kg_s - st.flow_min_kg_s), (W, 1))
        temps = np.empty((W + 1, n))
        temps[0] = data.x0
        for k in range(W):
            temps[k + 1] = lm.predict(temps[k], flows[k], data.disturbances[k])
        soc = np.full(W + 1, data.soc0 if data.soc0 is not None else np.nan)
        pb = np.zeros(W)
        slack = np.zeros((W + 1, m))
        curt = np.zeros(W)
    for j in range(W + 1):
        for i in range(n):
            mdl.x[j, i] = float(temps[j, i])
    for k in range(W):
        for z in range(m):
            mdl.u[k, z] = float(flows[k, z])
        mdl.pcurt[k] = float(np.clip(curt[k], 0.0, data.pv_kw[k]))
        ph = lm.hvac_power_kw(flows[k], temps[k, room], float(data.disturbances[k, T_OUT]))
        mdl.ph[k] = min(ph, st.hvac_power_max_kw)
    for j in range(1, W + 1):
        for z in range(m):
            mdl.s[j, z] = max(0.0, float(slack[j, z]))
    if st.battery is not None:
        bat = st.battery
        mdl.soc[0] = float(data.soc0)
        for j in range(1, W + 1):
            mdl.soc[j] = float(np.clip(soc[j], bat.soc_min, bat.soc_max))
        for k in range(W):
            if bat.model == "paper":
                mdl.pb[k] = float(np.clip(pb[k], -bat.discharge_max_kw, bat.charge_max_kw))
            else:
                mdl.pch[k] = float(np.clip(max(pb[k], 0.0), 0.0, bat.charge_max_kw))
                mdl.pdis[k] = float(np.clip(max(-pb[k], 0.0), 0.0, bat.discharge_max_kw))
    for k in range(W):
        pbk = pyo.value(mdl.pbat[k]) if st.battery is not None else 0.0
        net = pyo.value(mdl.ph[k]) + data.load_kw[k] + pbk - data.pv_kw[k] + pyo.value(mdl.pcurt[k])
        mdl.pgrid[k] = max(0.0, float(net))


def extract_plan(mdl: pyo.ConcreteModel, st: Structure) -> Plan:
    """Read the solution out of the model as arrays.

    ``fan_power_kw`` and ``chiller_power_kw`` are the tangent powers (the fan's can be
    negative), ``hvac_power_kw`` the modelled p_H ≥ max(0, their sum).
    """
    W = st.horizon_steps
    n, m = len(st.thermal.node_names), len(st.supply_air_temp_c)

    def arr(comp, shape):
        return np.array([pyo.value(comp[idx]) for idx in comp.index_set()], dtype=float).reshape(
            shape
        )

    slack = np.vstack([np.zeros((1, m)), arr(mdl.s, (W, m))])
    if st.battery is not None:
        soc = arr(mdl.soc, (W + 1,))
        pb = np.array([pyo.value(mdl.pbat[k]) for k in range(W)])
    else:
        soc = np.full(W + 1, np.nan)
        pb = np.zeros(W)
    return Plan(
        temps_c=arr(mdl.x, (W + 1, n)),
        soc=soc,
        flow_kg_s=arr(mdl.u, (W, m)),
        battery_power_kw=pb,
        fan_power_kw=np.array([pyo.value(mdl.fan[k]) for k in range(W)]),
        chiller_power_kw=np.array([pyo.value(mdl.chiller[k]) for k in range(W)]),
        hvac_power_kw=arr(mdl.ph, (W,)),
        grid_power_kw=arr(mdl.pgrid, (W,)),
        pv_curtailed_kw=arr(mdl.pcurt, (W,)),
        slack_k=slack,
        objective=float(pyo.value(mdl.objective)),
    )
