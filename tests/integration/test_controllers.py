"""The comparison controllers on the smoke scenario: thermostat and linear MPC.

References are written out here from the documented laws and equations
(docs/controllers.md), not by calling the code under test.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from hvacsim.errors import ScenarioError
from hvacsim.io.results import read_trace
from hvacsim.mpc import linear_model as lin
from hvacsim.mpc.solver import IpoptSolver, SolveResult
from hvacsim.physics import rc_network
from hvacsim.runner import run_scenario
from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop, thermal_model

KINDS = ("nl-empc", "linear-mpc", "thermostat")
# smoke.yaml: 15:00-18:00; occupied until 16:30, cheapest price until 16:00, dearest from 17:00
RULES = [
    "controller.kind=thermostat",
    "occupancy.occupied=[['06:00','16:30']]",
    "tariff.tou=[['00:00','16:00',0.10],['16:00','17:00',0.14],['17:00','24:00',0.22]]",
]


def step_with_flow(th, x, u, ts, d):
    """One RC step with supply air: v = u∘(T_s − C x) (written here, apart from the code)."""
    return rc_network.step_state(th, x, u * (ts - th.c @ x), d)


def _loop(scenarios_dir, overrides, solver=None):
    sc = load_scenario(scenarios_dir / "smoke.yaml", overrides)
    loop = ClosedLoop(sc, solver=solver)
    recs = [loop.advance() for _ in range(sc.time.n_steps)]
    return sc, loop, recs


def _hvac_kw(sc, flow, room_c, t_out_c):
    """P_H from the model's formulas [kW] (single zone 'room')."""
    b, z = sc.building, sc.building.zones["room"]
    fan = z.fan_rated_power_w * (flow / z.fan_rated_flow_kg_s) ** 3 / 1000
    mixed = b.return_ratio * room_c + (1 - b.return_ratio) * t_out_c
    return fan + b.cp_air_j_per_kg_k * flow * (mixed - z.supply_air_temp_c) / b.cop / 1000


# ------------------------------------------------------------ every controller on smoke
@pytest.fixture(scope="module", params=KINDS)
def smoke_by_kind(request, scenarios_dir, tmp_path_factory):
    sc = load_scenario(scenarios_dir / "smoke.yaml", [f"controller.kind={request.param}"])
    res = run_scenario(sc, tmp_path_factory.mktemp(request.param) / "run", plots=False)
    trace = read_trace(res.out_dir / "trace.csv")
    return request.param, sc, res, trace


def test_each_controller_drives_the_same_nonlinear_plant(smoke_by_kind):
    kind, sc, res, t = smoke_by_kind
    assert len(t) == sc.time.n_steps == 12
    # energy balance, no export, cost identity
    balance = t.hvac_power_kw + t.load_kw + t.battery_power_kw - t.pv_kw + t.pv_curtailed_kw
    np.testing.assert_allclose(t.grid_power_kw, balance, atol=1e-9)
    assert (t.grid_power_kw >= 0).all() and (t.pv_curtailed_kw >= 0).all()
    dt_h = sc.time.dt_s / 3600
    np.testing.assert_allclose(t.cost, t.price_per_kwh * t.grid_power_kw * dt_h, atol=1e-12)
    assert res.kpis["total_cost"] == pytest.approx(t.cost.sum(), abs=1e-12)
    # the plant's states follow the *nonlinear* model from the recorded controls and truth
    model = thermal_model(sc)
    nodes = list(sc.building.nodes)
    x = t[[f"temp_{n}_c" for n in nodes]].to_numpy()
    final = np.array([res.kpis["final_state"][f"temp_{n}_c"] for n in nodes])
    ts = sc.building.zones["room"].supply_air_temp_c
    v = t.flow_room_kg_s.to_numpy() * (ts - x[:, nodes.index("room")])
    d = t[["outdoor_temp_c", "solar_w_m2", "internal_gain_w"]].to_numpy()
    predicted = x @ model.a.T + np.outer(v, model.b[:, 0]) + d @ model.e.T
    np.testing.assert_allclose(np.vstack([x[1:], final]), predicted, atol=1e-9)
    # bounds
    bat, zone = sc.battery, sc.building.zones["room"]
    assert t.soc.between(bat.soc_min - 1e-6, bat.soc_max + 1e-6).all()
    assert t.battery_power_kw.between(-bat.discharge_max_kw - 1e-7, bat.charge_max_kw + 1e-7).all()
    assert t.flow_room_kg_s.between(0.0, zone.flow_max_kg_s + 1e-9).all()
    assert res.kpis["solver_failures"] == 0
    if kind == "thermostat":
        assert (t.solver_status == "rule").all()
        assert t.iterations.isna().all() and t.objective.isna().all()
        assert not (res.out_dir / "plan.csv").exists()
    else:
        assert (t.solver_status == "optimal").all()
        assert (res.out_dir / "plan.csv").exists()
    resolved = load_scenario(res.out_dir / "scenario.resolved.yaml")
    assert resolved.controller.kind == kind


# ------------------------------------------------------------------------ thermostat
def test_thermostat_pi_law_and_hvac_off_when_unoccupied(scenarios_dir):
    # a minimum flow, so that "off" (zero) and "at the minimum" differ
    sc, loop, recs = _loop(scenarios_dir, [*RULES, "building.zones.room.flow_min_kg_s=0.05"])
    occupied = loop.profiles.occupied[: sc.time.n_steps]
    assert occupied.any() and (~occupied).any()
    flows = np.array([r.decision.control.flow_kg_s[0] for r in recs])
    # HVAC off: exactly zero flow in every unoccupied step, and no HVAC power
    assert (flows[~occupied] == 0.0).all()
    assert all(r.meter.hvac_power_kw == 0.0 for r, o in zip(recs, occupied, strict=True) if not o)
    # the PI law, written out: u = clip(u_min + K_p (e + I/T_i)), I = Σ τ e, anti-windup
    cfg, zone = sc.controller.thermostat, sc.building.zones["room"]
    assert cfg.setpoint_c is None  # default: three quarters up [21, 25]
    sp, kp, ti = 24.0, cfg.proportional_gain_kg_s_per_k, cfg.integral_time_s
    integral, expected = 0.0, []
    for r, occ in zip(recs, occupied, strict=True):
        if not occ:
            integral = 0.0
            expected.append(0.0)
            continue
        e = r.measurement.node_temps_c[-1] - sp
        raw = zone.flow_min_kg_s + kp * (e + integral / ti)
        u = min(max(raw, zone.flow_min_kg_s), zone.flow_max_kg_s)
        if not ((e > 0 and u < raw) or (e < 0 and u > raw)):
            integral += e * sc.time.dt_s
        expected.append(u)
    np.testing.assert_allclose(flows, expected, atol=1e-12)
    assert flows.max() > 0.1  # the law did cool
    assert all(r.decision.status == "rule" and r.decision.iterations is None for r in recs)


def test_thermostat_proportional_only(scenarios_dir):
    sets = [*RULES, "controller.thermostat.integral_time_s=null"]
    sets += ["controller.thermostat.setpoint_c=23.5"]
    sc, loop, recs = _loop(scenarios_dir, sets)
    occupied = loop.profiles.occupied[: sc.time.n_steps]
    kp = sc.controller.thermostat.proportional_gain_kg_s_per_k
    for r, occ in zip(recs, occupied, strict=True):
        y = r.measurement.node_temps_c[-1]
        want = float(np.clip(kp * (y - 23.5), 0.0, 1.0)) if occ else 0.0
        assert r.decision.control.flow_kg_s[0] == pytest.approx(want, abs=1e-12)


def test_thermostat_respects_the_hvac_power_limit(scenarios_dir):
    sc, loop, recs = _loop(scenarios_dir, [*RULES, "building.hvac_power_max_kw=0.8"])
    limited = 0
    for r in recs:
        u = r.decision.control.flow_kg_s[0]
        p = _hvac_kw(sc, u, r.measurement.node_temps_c[-1], r.forecast.outdoor_temp_c)
        assert p <= 0.8 + 1e-9
        limited += p > 0.8 - 1e-9
    assert limited >= 2  # the limit was active


@pytest.mark.parametrize(
    ("extra", "limits"),
    [
        # charge cut by E+ in the first step; discharge at the full rate d_r
        (
            ["battery.soc_initial=0.9", "loads.inflexible_kw={occupied: 1.0, unoccupied: 2.5}"],
            {"charge_soc", "discharge_rate"},
        ),
        # charge at the full rate c_r; discharge cut by E- on the way
        (
            [
                "battery.soc_min=0.45",
                "battery.soc_initial=0.45",
                "battery.charge_max_kw=1.0",
                "loads.inflexible_kw={occupied: 1.0, unoccupied: 2.5}",
            ],
            {"charge_rate", "discharge_soc"},
        ),
        # discharge cut to the demand (PV covers most of the small unoccupied load)
        ([], {"discharge_demand"}),
    ],
)
def test_thermostat_battery_rule(scenarios_dir, extra, limits):
    sc, loop, recs = _loop(scenarios_dir, [*RULES, *extra])
    bat, dt_h = sc.battery, sc.time.dt_s / 3600
    cheap, dear = 0.10, 0.22
    seen = set()
    for r in recs:
        soc, price = r.measurement.soc, r.price_per_kwh
        pb = r.decision.control.battery_power_kw
        kept = (1 - bat.decay_per_step) * soc
        if price == cheap:
            to_full = (bat.soc_max - kept) * bat.capacity_kwh / (bat.efficiency * dt_h)
            want = min(bat.charge_max_kw, max(0.0, to_full))
            seen.add("charge_rate" if want == bat.charge_max_kw else "charge_soc")
        elif price == dear:
            to_empty = (kept - bat.soc_min) * bat.capacity_kwh / (bat.efficiency * dt_h)
            f = r.forecast
            demand = _hvac_kw(
                sc,
                r.decision.control.flow_kg_s[0],
                r.measurement.node_temps_c[-1],
                f.outdoor_temp_c,
            )
            demand += f.load_kw - f.pv_kw
            options = {
                "discharge_rate": bat.discharge_max_kw,
                "discharge_soc": max(0.0, to_empty),
                "discharge_demand": max(0.0, demand),
            }
            binding = min(options, key=options.get)
            want = -options[binding]
            if want < 0:
                seen.add(binding)
        else:
            want = 0.0
        assert pb == pytest.approx(want, abs=1e-9), (r.step, price)
        # charging only at the cheapest price, discharging only at the dearest
        assert pb <= 1e-12 or price == cheap
        assert pb >= -1e-12 or price == dear
    assert limits <= seen, seen
    socs = [r.measurement.soc for r in recs] + [loop.measurement.soc]
    assert min(socs) >= bat.soc_min * (1 - bat.decay_per_step) ** len(recs) - 1e-12
    assert max(socs) <= bat.soc_max + 1e-12
    assert any(r.decision.control.battery_power_kw > 0 for r in recs)


def test_thermostat_flat_tariff_leaves_the_battery_idle(scenarios_dir):
    sets = [*RULES[:2], "tariff.tou=[['00:00','24:00',0.15]]"]
    _, _, recs = _loop(scenarios_dir, sets)
    assert all(r.decision.control.battery_power_kw == 0.0 for r in recs)


def test_thermostat_setpoint_must_lie_in_the_band(scenarios_dir):
    sc = load_scenario(
        scenarios_dir / "smoke.yaml", [*RULES, "controller.thermostat.setpoint_c=26"]
    )
    with pytest.raises(ScenarioError, match="outside the occupied comfort band") as err:
        ClosedLoop(sc)
    assert err.value.key == "controller.thermostat.setpoint_c"


# ------------------------------------------------------------------------ linear MPC
LIN = ["controller.kind=linear-mpc"]


def test_linearisation_is_the_tangent_of_the_nonlinear_model(scenarios_dir):
    sc = load_scenario(scenarios_dir / "smoke.yaml", LIN)
    loop = ClosedLoop(sc)
    st, th = loop.structure, loop.structure.thermal
    point = lin.OperatingPoint(np.array([0.4]), np.array([24.0]), 30.0)
    lm = lin.linearise(st, point)
    rng = np.random.default_rng(1)
    x = 20 + 10 * rng.random(len(th.node_names))
    x[th.zone_index[0]] = 24.0
    d = np.array([31.0, 500.0, 300.0])
    u0 = point.flow_kg_s
    # exact at the operating point
    nonlinear = step_with_flow(th, x, u0, st.air_handler.supply_air_temp_c, d)
    np.testing.assert_allclose(lm.predict(x, u0, d), nonlinear, atol=1e-12)
    # and its derivatives are the Jacobian (central differences; the model is bilinear,
    # so these are exact up to rounding)
    h = 1e-4
    du = (
        step_with_flow(th, x, u0 + h, st.air_handler.supply_air_temp_c, d)
        - step_with_flow(th, x, u0 - h, st.air_handler.supply_air_temp_c, d)
    ) / (2 * h)
    np.testing.assert_allclose(lm.b[:, 0], du, atol=1e-9)
    for i in range(len(x)):
        e = np.zeros_like(x)
        e[i] = h
        dx = (
            step_with_flow(th, x + e, u0, st.air_handler.supply_air_temp_c, d)
            - step_with_flow(th, x - e, u0, st.air_handler.supply_air_temp_c, d)
        ) / (2 * h)
        np.testing.assert_allclose(lm.a[:, i], dx, atol=1e-9)
    # powers: equal at the point, tangent slope in u
    y0 = np.array([24.0])
    exact = _hvac_kw(sc, 0.4, 24.0, 30.0)
    assert lm.fan_power_kw(u0) + lm.chiller_power_kw(u0, y0, 30.0) == pytest.approx(exact)
    slope = (_hvac_kw(sc, 0.4 + h, 24.0, 30.0) - _hvac_kw(sc, 0.4 - h, 24.0, 30.0)) / (2 * h)
    lin_slope = lm.fan_kw_per_kg_s[0] + lm.chiller_kw_per_kg_s[0]
    assert lin_slope == pytest.approx(slope, rel=1e-7)
    # with the HVAC off the tangent fan power is negative; the modelled P_H is clipped at 0
    assert lm.fan_power_kw(np.zeros(1)) < 0
    assert lm.hvac_power_kw(np.zeros(1), y0, 20.0) == 0.0


def test_linear_mpc_plan_is_exactly_the_linear_model(scenarios_dir):
    # without PV the grid buys in every step, so p_H is pinned to max(0, tangent)
    sc = load_scenario(scenarios_dir / "smoke.yaml", [*LIN, "pv=null"])
    loop = ClosedLoop(sc)
    rec = loop.advance()
    plan, data = rec.decision.plan, loop.first_data
    assert rec.decision.status == "optimal"
    th = thermal_model(sc)
    b, z = sc.building, sc.building.zones["room"]
    room = list(sc.building.nodes).index("room")
    u0, y0 = 0.5, 23.0  # defaults: middle of [0, 1] kg/s, centre of [21, 25] °C
    t0 = float(np.mean(data.disturbances[:, 0]))  # default: mean of the first window
    assert loop.controller.linearised.point.outdoor_temp_c == pytest.approx(t0)
    ts, x, u = z.supply_air_temp_c, plan.temps_c, plan.flow_kg_s[:, 0]
    y, d = x[:-1, room], data.disturbances
    # x⁺ = A x + B [(T_s − y0) u − u0 (y − y0)] + E d, written out
    v_lin = (ts - y0) * u - u0 * (y - y0)
    want = x[:-1] @ th.a.T + np.outer(v_lin, th.b[:, 0]) + d @ th.e.T
    np.testing.assert_allclose(x[1:], want, atol=1e-6)
    # tangent powers
    pr, ur, k = (
        z.fan_rated_power_w / 1000,
        z.fan_rated_flow_kg_s,
        b.cp_air_j_per_kg_k / b.cop / 1000,
    )
    fan = pr * ((u0 / ur) ** 3 + 3 * u0**2 * (u - u0) / ur**3)
    dp = b.return_ratio
    chiller = k * (
        (dp * y0 + (1 - dp) * t0 - ts) * u + dp * u0 * (y - y0) + (1 - dp) * u0 * (d[:, 0] - t0)
    )
    np.testing.assert_allclose(plan.fan_power_kw, fan, atol=1e-9)
    np.testing.assert_allclose(plan.chiller_power_kw, chiller, atol=1e-9)
    tangent = np.maximum(0.0, fan + chiller)
    assert (plan.hvac_power_kw >= tangent - 1e-6).all()
    bought = plan.grid_power_kw > 1e-4  # there P_H costs money: it sits on its lower bound
    assert bought.any()
    np.testing.assert_allclose(plan.hvac_power_kw[bought], tangent[bought], atol=1e-6)
    balance = plan.hvac_power_kw + data.load_kw + plan.battery_power_kw - data.pv_kw
    np.testing.assert_allclose(plan.grid_power_kw, balance + plan.pv_curtailed_kw, atol=1e-6)
    # the prediction differs from the nonlinear plant by exactly −B (u − u0)(y − y0)
    nonlinear = step_with_flow(th, x[0], u[:1], np.array([ts]), d[0])
    gap = nonlinear - x[1]
    np.testing.assert_allclose(gap, -th.b[:, 0] * (u[0] - u0) * (y[0] - y0), atol=1e-6)
    assert np.abs(gap).max() > 1e-3


def test_linear_mpc_uses_the_configured_operating_point(scenarios_dir):
    sets = [
        *LIN,
        "controller.linearisation.flow_kg_s=0.3",
        "controller.linearisation.room_temp_c=24.5",
        "controller.linearisation.outdoor_temp_c=30",
        "time.duration=30min",
    ]
    sc, loop, recs = _loop(scenarios_dir, sets)
    p = loop.controller.linearised.point
    assert p.flow_kg_s.tolist() == [0.3] and p.room_temp_c.tolist() == [24.5]
    assert p.outdoor_temp_c == 30.0
    assert all(r.decision.status == "optimal" for r in recs)


def test_linear_mpc_operating_flow_must_be_in_range(scenarios_dir):
    sc = load_scenario(scenarios_dir / "smoke.yaml", [*LIN, "controller.linearisation.flow_kg_s=2"])
    with pytest.raises(ScenarioError, match="outside the flow range") as err:
        ClosedLoop(sc)
    assert err.value.key == "controller.linearisation.flow_kg_s"


class FailingAt(IpoptSolver):
    """Ipopt that reports failure at chosen solve numbers."""

    def __init__(self, fail_at: set[int]) -> None:
        super().__init__("cyipopt", {"tol": 1e-8})
        self.fail_at, self.calls = fail_at, 0

    def solve(self, mdl, data=None, start=None):
        n = self.calls
        self.calls += 1
        if n in self.fail_at:
            return SolveResult("maxIterations", "injected", 3, 0.0)
        return super().solve(mdl, data, start)


def test_linear_mpc_falls_back_like_the_nl_empc(scenarios_dir):
    sets = [*LIN, "time.duration=1h", "controller.horizon=1h"]
    _, _, recs = _loop(scenarios_dir, sets, solver=FailingAt({0, 2}))
    status = [r.decision.status for r in recs]
    assert status == [
        "fallback-safe-rule: maxIterations",
        "optimal",
        "fallback-shifted-plan: maxIterations",
        "optimal",
    ]
    plan1 = recs[1].decision.plan
    np.testing.assert_allclose(recs[2].decision.control.flow_kg_s, plan1.flow_kg_s[1], atol=0)
    assert recs[2].decision.control.battery_power_kw == plan1.battery_power_kw[1]
    assert recs[0].decision.control.battery_power_kw == 0.0
    assert recs[0].decision.plan is None and np.isnan(recs[0].decision.objective)


def test_kpis_of_a_thermostat_run(scenarios_dir, tmp_path):
    sc = load_scenario(scenarios_dir / "smoke.yaml", [*RULES, "time.duration=1h"])
    res = run_scenario(sc, tmp_path / "r", plots=False)
    kpis = json.loads((res.out_dir / "kpis.json").read_text())
    assert kpis["solver_failures"] == 0 and kpis["first_solve_objective"] is None
    assert kpis["iterations"]["max"] == 0


@pytest.mark.parametrize("sets", [RULES, [*LIN, "time.duration=2h"]], ids=["thermostat", "linear"])
def test_a_resumed_loop_continues_exactly(scenarios_dir, sets):
    """checkpoint()/restore(): the thermostat's step count and integral, the linear MPC's
    plan and operating point survive an interruption."""
    sc, _, reference = _loop(scenarios_dir, sets)
    first = ClosedLoop(sc)
    for _ in range(4):
        first.advance()
    saved = first.checkpoint()
    assert any(k.startswith("controller.") for k in saved)
    resumed = ClosedLoop(sc)
    resumed.restore(saved)
    rest = [resumed.advance() for _ in range(sc.time.n_steps - 4)]
    for a, b in zip(reference[4:], rest, strict=True):
        np.testing.assert_array_equal(a.decision.control.flow_kg_s, b.decision.control.flow_kg_s)
        assert a.decision.control.battery_power_kw == b.decision.control.battery_power_kw
        np.testing.assert_array_equal(a.measurement.node_temps_c, b.measurement.node_temps_c)


def test_thermostat_under_real_time_prices_and_csv_occupancy(scenarios_dir, tmp_path):
    """With tariff.csv the battery charges in the steps at the lowest price of the prices
    known for the step's window and discharges at the highest; with occupancy.csv the
    PI law runs in the steps the file says are occupied (checked against the CSV files
    written here, not against hvacsim's profiles)."""
    import pandas as pd

    times = pd.date_range("2026-07-15 15:00", periods=24, freq="15min", tz="America/Los_Angeles")
    prices = np.round(0.10 + 0.05 * np.sin(np.arange(24) / 2.0), 4)
    occupied = (np.arange(24) >= 4).astype(int)  # nobody until 16:00
    iso = [t.isoformat() for t in times]
    pd.DataFrame({"time": iso, "price_per_kwh": prices}).to_csv(tmp_path / "p.csv", index=False)
    pd.DataFrame({"time": iso, "occupied": occupied}).to_csv(tmp_path / "o.csv", index=False)
    sc = load_scenario(
        scenarios_dir / "smoke.yaml",
        [
            "controller.kind=thermostat",
            f"tariff={{csv: {tmp_path / 'p.csv'}}}",
            "occupancy.occupied=null",
            f"occupancy.csv={tmp_path / 'o.csv'}",
            "battery.soc_initial=0.6",
            "pv=null",  # so that there is demand for a discharge to cover
        ],
    )
    loop = ClosedLoop(sc)
    w = sc.horizon_steps
    charged = discharged = 0
    for k in range(sc.time.n_steps):
        rec = loop.advance()
        window = prices[k : k + w]
        p_bat = rec.decision.control.battery_power_kw
        if prices[k] == window.min():
            assert p_bat > 0 or rec.measurement.soc >= sc.battery.soc_max - 1e-9, k
            charged += p_bat > 0
        elif prices[k] == window.max():
            assert p_bat <= 0, k
            discharged += p_bat < 0
        else:
            assert p_bat == 0.0, k
        flow = rec.decision.control.flow_kg_s[0]
        if not occupied[k]:
            assert flow == 0.0, k
    assert charged > 0 and discharged > 0
