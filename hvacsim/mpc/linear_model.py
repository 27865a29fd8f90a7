"""The economic MPC on a Jacobian-linearised model: a linear program in Pyomo.

The nonlinear model (:mod:`hvacsim.mpc.model`) has two nonlinearities: the bilinear
cooling term v = u∘(T_sa − y) of the dynamics and the cubic fan power (with a return-air
share d_p > 0 also the product u·y in the chiller power). Here both are replaced by their
first-order Taylor expansion around a fixed operating point (u0, y0, T_out0)
(:class:`OperatingPoint`), on the branch each zone's coil is on there
(:class:`hvacsim.components.air_handler.AirHandler`). Where the coil cools (mixed air
warmer than T_s):

    v ≈ (T_s − y0)∘u − u0∘(y − y0)
    x⁺ = (A − B diag(u0) C) x + B diag(T_s − y0) u + B (u0∘y0) + E d
    P_f ≈ Σ_z P_rated,z [(u0,z/u_rated,z)³ + 3 u0,z² (u_z − u0,z) / u_rated,z³]
    P_c ≈ (c_a/COP) Σ_z [m_z u_z + d_p u0,z (y_z − y0,z) + (1 − d_p) u0,z (T_out − T_out0)],
          m_z = d_p y0,z + (1 − d_p) T_out0 − T_s,z

Where it does nothing, the air is supplied at the mixed-air temperature, so v gains a
term in T_out (``b_out``) and the zone adds no chiller power.

The tangent of P_H = P_f + P_c is negative at low flow (at u = 0 it is −2 P_rated (u0/u_rated)³
plus the chiller's T_out term), where the true power is zero. The nonlinear model's
0 ≤ P_H would turn that into a spurious minimum flow, and a negative P_H would offset the
load. So the modelled HVAC power is max(0, P_f + P_c), written as a variable p_H with
p_H ≥ P_f + P_c and 0 ≤ p_H ≤ P_H,max; the objective (price ≥ 0) pushes it down onto the max.
Objective, battery, grid, curtailment, comfort slack and demand charge are those of the
nonlinear model (built by its functions), so the problem is a linear program. Variable and
data names follow :mod:`hvacsim.mpc.model`, plus ``ph``.

Heating is linear already: the heat pumps' heat qh enters the dynamics through H and their
power Σ_z qh[k, z]/COP_h,z(T̂_out,k) is added to the grid balance, 1/COP_h at the
forecast outdoor temperature being data (:func:`hvacsim.mpc.model.add_heating`); p_H,
bounded by P_H,max, stays the fans' and the chiller's. A chiller whose COP is a model of
the outdoor temperature is linearised per unit COP and its tangent power multiplied by
the datum 1/COP(T̂_out,k).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pyomo.environ as pyo

from hvacsim.mpc import model as mpc_model
from hvacsim.system import Plan, StepData, Structure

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
    """The affine model: x⁺ = a x + b u + offset_c + e d + b_out T_out and the tangent powers.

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
    b_out: np.ndarray  # n [K/K]: T_out's effect through supply air the coil leaves alone
    fan_kw: np.ndarray  # m [kW]
    fan_kw_per_kg_s: np.ndarray  # m [kW per kg/s]
    chiller_kw: float  # [kW]
    chiller_kw_per_kg_s: np.ndarray  # m [kW per kg/s]
    chiller_kw_per_k_room: np.ndarray  # m [kW/K]
    chiller_kw_per_k_out: float  # [kW/K]

    def predict(self, x: np.ndarray, flow_kg_s: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Predict the node temperatures after one step.

        Parameters
        ----------
        x : np.ndarray
            Node temperatures [°C].
        flow_kg_s : np.ndarray
            Supply-air flow of each zone [kg/s].
        d : np.ndarray
            Disturbances [T_out °C, I_sol W/m², Q_int W].

        Returns
        -------
        np.ndarray
            Node temperatures one step later [°C].
        """
        return self.a @ x + self.b @ flow_kg_s + self.offset_c + self.e @ d + self.b_out * d[0]

    # The powers below sum over the last axis (the zones): one step's flows and room
    # temperatures give a float, several steps' (steps × zones, with one outdoor
    # temperature per step) an array of one power per step.

    def fan_power_kw(self, flow_kg_s: np.ndarray) -> float | np.ndarray:
        """Tangent fan power [kW] (negative at low flow)."""
        return _per_step(np.sum(self.fan_kw + self.fan_kw_per_kg_s * flow_kg_s, axis=-1))

    def chiller_power_kw(
        self, flow_kg_s: np.ndarray, rooms_c: np.ndarray, t_out_c: float | np.ndarray
    ) -> float | np.ndarray:
        """Tangent chiller power [kW]."""
        return _per_step(
            self.chiller_kw
            + np.sum(
                self.chiller_kw_per_kg_s * flow_kg_s + self.chiller_kw_per_k_room * rooms_c,
                axis=-1,
            )
            + self.chiller_kw_per_k_out * np.asarray(t_out_c)
        )

    def hvac_power_kw(
        self, flow_kg_s: np.ndarray, rooms_c: np.ndarray, t_out_c: float | np.ndarray
    ) -> float | np.ndarray:
        """Return the controller's HVAC power max(0, tangent fan + chiller) [kW]."""
        tangent = self.fan_power_kw(flow_kg_s) + self.chiller_power_kw(flow_kg_s, rooms_c, t_out_c)
        return _per_step(np.maximum(0.0, tangent))


def _per_step(power) -> float | np.ndarray:
    return float(power) if np.ndim(power) == 0 else power


def linearise(st: Structure, point: OperatingPoint) -> LinearisedModel:
    """Linearise the building and HVAC model around ``point`` (its Jacobian).

    Parameters
    ----------
    st : Structure
        The prediction structure.
    point : OperatingPoint
        Where to linearise: one flow [kg/s] and room temperature [°C] per zone and the
        outdoor temperature [°C].

    Returns
    -------
    LinearisedModel
        The affine dynamics and tangent powers.

    Raises
    ------
    ValueError
        The operating point does not have one flow and one room temperature per zone.
    """
    th = st.thermal
    u0 = np.asarray(point.flow_kg_s, dtype=float)
    y0 = np.asarray(point.room_temp_c, dtype=float)
    m = st.n_zones
    if u0.shape != (m,) or y0.shape != (m,):
        raise ValueError(
            f"the operating point needs one flow and one room temperature per zone ({m})"
        )
    t0 = float(point.outdoor_temp_c)
    ahu = st.air_handler
    if st.chiller_cop is not None:  # per unit COP: the model multiplies by 1/COP(T_out,k)
        ahu = replace(ahu, cop=1.0)
    dv_du, dv_dy, dv_dout, v_offset = ahu.room_input_tangent(u0, y0, t0)
    fan_kw, fan_kw_per_kg_s = ahu.fan_tangent(u0)
    chiller_kw, per_kg_s, per_k_room, per_k_out = ahu.chiller_tangent(u0, y0, t0)
    return LinearisedModel(
        point=OperatingPoint(u0.copy(), y0.copy(), t0),
        a=th.a + th.b @ np.diag(dv_dy) @ th.c,
        b=th.b @ np.diag(dv_du),
        offset_c=th.b @ v_offset,
        e=th.e.copy(),
        c=th.c.copy(),
        b_out=th.b @ dv_dout,
        fan_kw=fan_kw,
        fan_kw_per_kg_s=fan_kw_per_kg_s,
        chiller_kw=chiller_kw,
        chiller_kw_per_kg_s=per_kg_s,
        chiller_kw_per_k_room=per_k_room,
        chiller_kw_per_k_out=per_k_out,
    )


def build_model(st: Structure, lm: LinearisedModel) -> pyo.ConcreteModel:
    """Build the linear program's structure.

    Sets, data (variables held by equal bounds, loaded by :func:`hvacsim.mpc.model.load_data`),
    states, battery, grid, comfort, demand charge and objective are those of
    :mod:`hvacsim.mpc.model`; the dynamics and HVAC power are the linearised ones. The
    expression ``hvac`` is p_H. In the plan that :func:`hvacsim.mpc.model.plan_from_values`
    reads with :func:`plan_powers`, ``fan_power_kw`` and ``chiller_power_kw`` are the
    tangent powers (the fan's can be negative), ``hvac_power_kw`` the modelled
    p_H ≥ max(0, their sum).
    """
    if st.stages is not None:  # the schema gives controller.stages to nl-empc only
        raise ValueError("the linear MPC plans every step: it has no multi-rate window")
    th = st.thermal
    n, m = len(th.node_names), len(th.zone_names)
    room = th.zone_index
    A, B, off, b_out = lm.a, lm.b, lm.offset_c, lm.b_out
    H = th.h
    mdl = pyo.ConcreteModel(name="linear_empc")
    mpc_model.declare_sets(mdl, st)
    mpc_model.declare_data(mdl, st)
    mpc_model.add_states(mdl, st)
    mdl.ph = pyo.Var(mdl.K, bounds=(0.0, st.air_handler.power_max_kw), initialize=0.0)
    if st.heat_pumps is not None:
        mpc_model.add_heating(mdl, st)

    @mdl.Constraint(mdl.K, mdl.N)
    def dynamics(b, k, i):
        rhs = (
            sum(A[i, j] * b.x[k, j] for j in range(n) if A[i, j] != 0.0)
            + sum(B[i, z] * b.u[k, z] for z in range(m) if B[i, z] != 0.0)
            + float(off[i])
            + b.w[k, i]  # E d_k, with E = lm.e, the model's own (data_values)
            + (float(b_out[i]) * b.d[k, T_OUT] if b_out[i] != 0.0 else 0.0)
        )
        if H is not None:
            rhs = rhs + sum(float(H[i, z]) * b.qh[k, z] for z in range(m) if H[i, z] != 0.0)
        return b.x[k + 1, i] == rhs

    @mdl.Expression(mdl.K)
    def fan(b, k):
        return sum(float(lm.fan_kw[z]) + float(lm.fan_kw_per_kg_s[z]) * b.u[k, z] for z in range(m))

    @mdl.Expression(mdl.K)
    def chiller(b, k):
        power = (
            lm.chiller_kw
            + sum(
                float(lm.chiller_kw_per_kg_s[z]) * b.u[k, z]
                + float(lm.chiller_kw_per_k_room[z]) * b.x[k, room[z]]
                for z in range(m)
            )
            + lm.chiller_kw_per_k_out * b.d[k, T_OUT]
        )
        return power if st.chiller_cop is None else b.invcopc[k] * power

    @mdl.Constraint(mdl.K)
    def hvac_tangent(b, k):  # p_H ≥ P_f + P_c (and p_H ≥ 0 by its bound)
        return b.ph[k] >= b.fan[k] + b.chiller[k]

    heats = st.heat_pumps is not None

    @mdl.Expression(mdl.K)
    def hvac(b, k):  # the modelled HVAC power, named as in the nonlinear model
        return b.ph[k] + b.heating[k] if heats else b.ph[k]

    mpc_model.add_battery(mdl, st)
    mpc_model.add_grid_comfort_and_objective(
        mdl, st, (lambda k: mdl.ph[k] + mdl.heating[k]) if heats else (lambda k: mdl.ph[k])
    )
    mdl.time_first_index = set(mpc_model.TIME_FIRST_INDEX | {"ph", "hvac_tangent"})
    return mdl


def initialize(
    mdl: pyo.ConcreteModel,
    st: Structure,
    lm: LinearisedModel,
    data: StepData,
    x0: np.ndarray,
    guess: Plan | None,
) -> None:
    """Set the model's variables to :func:`start_values`."""
    mpc_model.write_values(mdl, start_values(st, lm, data, x0, guess))


def start_values(
    st: Structure, lm: LinearisedModel, data: StepData, x0: np.ndarray, guess: Plan | None
) -> dict[str, np.ndarray]:
    """Return Ipopt's starting point: a shifted previous plan, or a cold start.

    See :func:`hvacsim.mpc.model.start_values`. The cold start rolls the linear model
    forward from the measured state with the flows at a tenth of their range above the
    minimum and the battery idle, so that the starting point satisfies the dynamics.
    p_H starts at the linear model's power, the curtailment within the forecast PV and
    the grid power at the power balance.

    Parameters
    ----------
    st : Structure
        The prediction structure.
    lm : LinearisedModel
        The linearised model of the program.
    data : StepData
        The step's measurement and forecast.
    x0 : np.ndarray
        The initial state, node temperatures [°C].
    guess : Plan or None
        The previous plan, shifted by one step; None for a cold start.

    Returns
    -------
    dict[str, np.ndarray]
        The starting values by variable.
    """
    W = st.horizon_steps

    def rollout(flows: np.ndarray) -> np.ndarray:
        temps = np.empty((W + 1, len(x0)))
        temps[0] = x0
        for k in range(W):
            temps[k + 1] = lm.predict(temps[k], flows[k], data.disturbances[k])
        return temps

    out = mpc_model.start_values(st, data, x0, guess, cold_temps=rollout)
    del out["v"]  # the linear program has no room-input variable
    out["pcurt"] = np.minimum(out["pcurt"], data.pv_kw)
    fan, chiller = mpc_model.hvac_powers(st, out["u"], out["x"], data.disturbances, lm)
    out["ph"] = np.minimum(np.maximum(0.0, fan + chiller), st.air_handler.power_max_kw)
    hvac = out["ph"] + mpc_model.heating_power_kw(st, out, data)
    mpc_model.start_grid(st, data, out, mpc_model.net_power_kw(st, data, out, hvac))
    return out


def plan_powers(lm: LinearisedModel) -> mpc_model.PlanPowers:
    """Return the plan's powers of a solution of the linear program.

    Parameters
    ----------
    lm : LinearisedModel
        The linearised model of the program.

    Returns
    -------
    PlanPowers
        Gives the tangent fan and chiller power and the modelled HVAC power p_H of each
        step [kW], for :func:`hvacsim.mpc.model.plan_from_values` (which adds the heat
        pumps' power).
    """

    def powers(st: Structure, values: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        fan, chiller = mpc_model.hvac_powers(st, values["u"], values["x"], values["d"], lm)
        return fan, chiller, np.array(values["ph"], dtype=float)

    return powers
