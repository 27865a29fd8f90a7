"""The NL-EMPC model as the solver sees it: derivatives and data updates."""

from __future__ import annotations

import numpy as np
import pytest
from pyomo.contrib.pynumero.interfaces.pyomo_nlp import PyomoNLP

from hvacsim.mpc import model as mpc_model
from hvacsim.mpc.solver import NL_OPTIONS, IpoptSolver, ensure_pynumero
from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop


@pytest.fixture(scope="module")
def problem(scenarios_dir):
    ensure_pynumero()
    sc = load_scenario(scenarios_dir / "smoke.yaml", ["controller.horizon=1h"])
    loop = ClosedLoop(sc)
    st, data = loop.structure, loop.forecast()
    mdl = mpc_model.build_model(st)
    mpc_model.load_data(mdl, st, data, data.measurement.node_temps_c)
    mpc_model.initialize(mdl, st, data, data.measurement.node_temps_c, None)
    return st, data, mdl


def test_jacobian_matches_finite_differences(problem):
    _, _, mdl = problem
    nlp = PyomoNLP(mdl, nl_file_options=NL_OPTIONS)
    rng = np.random.default_rng(3)
    x0 = nlp.init_primals() + rng.normal(0, 0.05, nlp.n_primals())
    nlp.set_primals(x0)
    jac = nlp.evaluate_jacobian().toarray()
    g0 = nlp.evaluate_constraints()
    h = 1e-6
    fd = np.empty_like(jac)
    for j in range(len(x0)):
        xp = x0.copy()
        xp[j] += h
        nlp.set_primals(xp)
        fd[:, j] = (nlp.evaluate_constraints() - g0) / h
    np.testing.assert_allclose(jac, fd, atol=1e-4)


def test_data_enter_as_bound_fixed_variables(problem):
    st, data, mdl = problem
    assert mdl.x0[0].lb == mdl.x0[0].ub == pytest.approx(data.measurement.node_temps_c[0], abs=0)
    assert mdl.price[2].value == pytest.approx(data.price_per_kwh[2], abs=0)
    lo = data.temp_min_c[0, 0]
    assert mdl.wmin[1, 0].value == (0.0 if np.isnan(lo) else 1.0)


def test_reused_nlp_sees_new_data(problem, scenarios_dir):
    """Solving the same model twice with a changed price must change the optimum the
    way a freshly built NLP does."""
    st, data, mdl = problem
    reuse, fresh = IpoptSolver(reuse_nlp=True), IpoptSolver(reuse_nlp=False)
    assert reuse.solve(mdl).status == "optimal"
    hot = data.price_per_kwh * 10
    changed = type(data)(**{**data.__dict__, "price_per_kwh": hot})
    results = []
    for solver in (reuse, fresh):
        mpc_model.load_data(mdl, st, changed, changed.measurement.node_temps_c)
        mpc_model.initialize(mdl, st, changed, changed.measurement.node_temps_c, None)
        res = solver.solve(mdl)
        assert res.status == "optimal"
        results.append(res.objective)
    assert results[0] == pytest.approx(results[1], rel=1e-6, abs=1e-9)


def _solved(st, data, mdl):
    """Solve ``mdl`` from the Pyomo model's values (the solution is loaded into it)."""
    mpc_model.load_data(mdl, st, data, data.measurement.node_temps_c)
    mpc_model.initialize(mdl, st, data, data.measurement.node_temps_c, None)
    res = IpoptSolver(reuse_nlp=False).solve(mdl)
    assert res.status == "optimal"
    return res


def _pyomo_powers(mdl, W):
    import pyomo.environ as pyo

    return tuple(
        np.array([pyo.value(getattr(mdl, name)[k]) for k in range(W)])
        for name in ("fan", "chiller", "hvac")
    )


def test_plan_from_values_matches_the_models_own_expressions(problem):
    """The plan's powers computed with numpy equal Pyomo's evaluation of the model's
    ``fan``, ``chiller`` and ``hvac`` expressions at the solution, and the objective
    Ipopt reports equals the model's objective there."""
    import pyomo.environ as pyo

    st, data, _ = problem
    mdl = mpc_model.build_model(st)
    res = _solved(st, data, mdl)
    plan = mpc_model.plan_from_values(st, mpc_model.read_values(mdl), res.objective)
    fan, chiller, hvac = _pyomo_powers(mdl, st.horizon_steps)
    np.testing.assert_allclose(plan.fan_power_kw, fan, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(plan.chiller_power_kw, chiller, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(plan.hvac_power_kw, hvac, rtol=1e-12, atol=1e-14)
    assert res.objective == pytest.approx(pyo.value(mdl.objective), rel=1e-12)
    grid = np.array([pyo.value(mdl.pgrid[k]) for k in range(st.horizon_steps)])
    np.testing.assert_array_equal(plan.grid_power_kw, grid)


def test_linear_plan_powers_match_the_linear_models_expressions(problem):
    from hvacsim.mpc import linear_model as lin

    st, data, _ = problem
    m = len(st.air_handler.supply_air_temp_c)
    point = lin.OperatingPoint(
        0.5 * (st.air_handler.flow_min_kg_s + st.air_handler.flow_max_kg_s), np.full(m, 23.0), 30.0
    )
    lm = lin.linearise(st, point)
    mdl = lin.build_model(st, lm)
    mpc_model.load_data(mdl, st, data, data.measurement.node_temps_c)
    lin.initialize(mdl, st, lm, data, data.measurement.node_temps_c, None)
    res = IpoptSolver(reuse_nlp=False).solve(mdl)
    assert res.status == "optimal"
    plan = mpc_model.plan_from_values(
        st, mpc_model.read_values(mdl), res.objective, lin.plan_powers(lm)
    )
    for got, want in zip(
        (plan.fan_power_kw, plan.chiller_power_kw, plan.hvac_power_kw),
        _pyomo_powers(mdl, st.horizon_steps),
        strict=True,
    ):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)


def test_start_values_respect_bounds_and_balance_the_grid(problem):
    """A cold start lies within every variable's bounds, and its grid power is the
    power balance of its flows (clipped at 0), as the grid_balance constraint reads it."""
    import pyomo.environ as pyo

    st, data, _ = problem
    mdl = mpc_model.build_model(st)
    mpc_model.load_data(mdl, st, data, data.measurement.node_temps_c)
    mpc_model.initialize(mdl, st, data, data.measurement.node_temps_c, None)
    for v in mdl.component_data_objects(pyo.Var):
        if v.lb is not None:
            assert v.value >= v.lb - 1e-12, v.name
        if v.ub is not None:
            assert v.value <= v.ub + 1e-12, v.name
    for k in range(st.horizon_steps):
        body = pyo.value(mdl.grid_balance[k].body)  # pgrid − (hvac + load + pbat − pv + pcurt)
        net = pyo.value(mdl.pgrid[k]) - body
        assert pyo.value(mdl.pgrid[k]) == pytest.approx(max(0.0, net), abs=1e-12)


def test_array_path_equals_the_pyomo_path(problem):
    """Data and start given as arrays to a reused NLP give the same solution as the
    same values written into the Pyomo model and solved from a freshly built NLP."""
    st, data, _ = problem
    arrays = IpoptSolver(reuse_nlp=True).solve(
        mpc_model.build_model(st),
        mpc_model.data_values(st, data, data.measurement.node_temps_c),
        mpc_model.start_values(st, data, data.measurement.node_temps_c, None),
    )
    mdl = mpc_model.build_model(st)
    pyomo = _solved(st, data, mdl)
    assert arrays.status == pyomo.status == "optimal"
    assert arrays.objective == pyomo.objective
    for name, want in mpc_model.read_values(mdl).items():
        np.testing.assert_array_equal(arrays.values[name], want, err_msg=name)
