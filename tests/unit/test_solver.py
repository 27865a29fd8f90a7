"""Ipopt's callbacks evaluated through the AMPL solver library directly give what
PyNumero's own cyipopt interface gives for the same NLP."""

from __future__ import annotations

import numpy as np
import pytest
from pyomo.contrib.pynumero.interfaces.cyipopt_interface import CyIpoptNLP
from pyomo.contrib.pynumero.interfaces.pyomo_nlp import PyomoNLP
from scipy.sparse import coo_matrix

from hvacsim.mpc import model as mpc_model
from hvacsim.mpc.solver import NL_OPTIONS, _Callbacks, ensure_pynumero
from hvacsim.scenario import load_scenario
from hvacsim.simulate import ClosedLoop


def _small_model():
    """Equalities with a right-hand side other than 0, ranged and one-sided inequalities."""
    import pyomo.environ as pyo

    m = pyo.ConcreteModel()
    m.x = pyo.Var(range(3), initialize=lambda _, i: 0.5 + i, bounds=(-5, 5))
    m.e1 = pyo.Constraint(expr=m.x[0] + 2 * m.x[1] == 1.5)
    m.e2 = pyo.Constraint(expr=m.x[0] * m.x[2] == -0.7)
    m.r = pyo.Constraint(expr=pyo.inequality(-1.0, m.x[1] ** 2 - m.x[2], 4.0))
    m.i = pyo.Constraint(expr=m.x[0] ** 3 >= 0.2)
    m.o = pyo.Objective(expr=(m.x[0] - 2) ** 2 + m.x[1] * m.x[2] + pyo.exp(0.3 * m.x[2]))
    return m


@pytest.fixture(scope="module", params=["small", "smoke.yaml", "paper-occupancy-2.yaml"])
def nlp(request, scenarios_dir):
    ensure_pynumero()
    if request.param == "small":
        return PyomoNLP(_small_model(), nl_file_options=NL_OPTIONS)
    sc = load_scenario(scenarios_dir / request.param, ["controller.horizon=2h"])
    loop = ClosedLoop(sc)
    st, data = loop.structure, loop.forecast()
    mdl = mpc_model.build_model(st)
    mpc_model.load_data(mdl, st, data, data.measurement.node_temps_c)
    mpc_model.initialize(mdl, st, data, data.measurement.node_temps_c, None)
    return PyomoNLP(mdl, nl_file_options=NL_OPTIONS)


def _dense(structure, values, shape):
    rows, cols = structure
    return coo_matrix((values, (rows, cols)), shape=shape).toarray()


@pytest.mark.parametrize("every", [0, 5], ids=["all-free", "every-5th-held"])
def test_callbacks_equal_pynumeros(nlp, every):
    """Our callbacks over the free variables equal PyNumero's over all of them, restricted
    to the free ones, with the held variables at their values."""
    n, m = nlp.n_primals(), nlp.n_constraints()
    # held in an order of their own, as the data are
    held = np.arange(0, n, every)[::-1] if every else np.zeros(0, dtype=int)
    ours, ref = _Callbacks(nlp, held), CyIpoptNLP(nlp)
    free = np.setdiff1d(np.arange(n), held)
    np.testing.assert_array_equal(ours.free, free)
    np.testing.assert_array_equal(ours.cl, ref.g_lb())
    np.testing.assert_array_equal(ours.cu, ref.g_ub())
    rng = np.random.default_rng(11)
    x0 = nlp.init_primals().copy()
    for _ in range(4):
        x = x0 + rng.normal(0.0, 0.3, n)
        y = rng.normal(0.0, 2.0, m)
        of = float(rng.uniform(0.5, 2.0))
        ours.hold(x[held])
        xf = x[free]
        # the Hessian first at a new point: it must evaluate f and g there itself
        h_ours = _dense(ours.hess_structure, ours.hessian(xf, y, of), (len(free),) * 2)
        h_ref = _dense(ref.hessianstructure(), ref.hessian(x, y, of), (n, n))[np.ix_(free, free)]
        np.testing.assert_allclose(h_ours, h_ref, rtol=1e-13, atol=1e-13)
        assert np.all(np.tril(h_ours) == h_ours), "Ipopt takes the lower triangle"
        assert ours.objective(xf) == pytest.approx(ref.objective(x), rel=1e-14, abs=1e-14)
        np.testing.assert_allclose(ours.gradient(xf), ref.gradient(x)[free], rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(ours.constraints(xf), ref.constraints(x), rtol=1e-13, atol=1e-12)
        j_ours = _dense(ours.jac_structure, ours.jacobian(xf), (m, len(free)))
        j_ref = _dense(ref.jacobianstructure(), ref.jacobian(x), (m, n))[:, free]
        np.testing.assert_allclose(j_ours, j_ref, rtol=1e-14, atol=1e-14)
        np.testing.assert_array_equal(ours.full_point(xf), x)


def test_holding_new_values_invalidates_the_cache(nlp):
    n = nlp.n_primals()
    held = np.arange(0, n, 3)[::-1]
    cb = _Callbacks(nlp, held)
    x = nlp.init_primals().copy() + 0.1
    cb.hold(x[held])
    g1 = cb.constraints(x[cb.free])
    cb.hold(x[held] + 1.0)
    g2 = cb.constraints(x[cb.free])
    ref = CyIpoptNLP(nlp)
    x2 = x.copy()
    x2[held] += 1.0
    np.testing.assert_allclose(g2, ref.constraints(x2), rtol=1e-13, atol=1e-12)
    assert not np.allclose(g1, g2) or n < 3


def test_callbacks_do_not_hand_out_their_buffers(nlp):
    """Ipopt may keep what a callback returned; a later evaluation must not change it."""
    cb = _Callbacks(nlp)
    x = nlp.init_primals().copy()
    g1 = cb.constraints(x)
    before = g1.copy()
    cb.constraints(x + 0.1)
    np.testing.assert_array_equal(g1, before)


# ------------------------------------------------------------ options Ipopt refuses
@pytest.mark.parametrize(
    ("options", "name", "fragment"),
    [
        ({"tol": -1.0}, "tol", "0 < (1e-08) <= +inf"),  # out of range, Ipopt's own words
        ({"tol": "abc"}, "tol", "not of type String"),
        ({"max_iter": 2.5}, "max_iter", "of type  Integer"),
        ({"no_such_option": 1}, "no_such_option", "It is not a valid option"),
        ({"mu_strategy": "sideways"}, "mu_strategy", "not a valid setting"),
        ({"linear_solver": "ma57"}, "linear_solver", "part of this Ipopt build"),
    ],
)
def test_ipopt_options_are_checked_before_any_solve(options, name, fragment):
    from hvacsim.mpc.solver import SolverOptionError, check_ipopt_options

    with pytest.raises(SolverOptionError) as err:
        check_ipopt_options({"mumps_pivot_order": 0, **options})
    assert err.value.name == name
    assert fragment in str(err.value)


def test_whole_numbers_for_real_options_are_passed_as_floats():
    from hvacsim.mpc.solver import check_ipopt_options

    got = check_ipopt_options({"tol": 1, "max_iter": 50, "max_cpu_time": 60})
    assert got == {"tol": 1.0, "max_iter": 50, "max_cpu_time": 60.0}
    assert isinstance(got["tol"], float) and isinstance(got["max_iter"], int)


def test_a_refused_option_is_a_scenario_error_naming_its_key(scenarios_dir):
    from hvacsim.controllers import make_controller
    from hvacsim.errors import ScenarioError
    from hvacsim.simulate import structure_of

    for override, key in [
        ("controller.solver.options={tol: -1}", "controller.solver.options.tol"),
        ("controller.solver.warm_options={mu_init: 0}", "controller.solver.warm_options.mu_init"),
        ("controller.solver.cold_options={tol: -1}", "controller.solver.cold_options.tol"),
    ]:
        sc = load_scenario(scenarios_dir / "smoke.yaml", [override])
        with pytest.raises(ScenarioError) as err:
            make_controller(sc, structure_of(sc))
        assert err.value.key == key


def test_cold_options_apply_to_a_solve_without_multipliers_only(scenarios_dir):
    """The first step's solve stops at the cold tolerance, the warm-started ones do not.

    With tol 1e-2 for the cold solve, Ipopt's first (cold) solve stops in fewer iterations
    than the same solve at the configured 1e-8; the second step, warm-started, runs with
    the configured options in both runs.
    """
    from hvacsim.simulate import ClosedLoop

    its = {}
    for cold in ("{}", "{tol: 1.0e-2}"):
        sc = load_scenario(scenarios_dir / "smoke.yaml", [f"controller.solver.cold_options={cold}"])
        loop = ClosedLoop(sc)
        first = loop.advance().decision
        second = loop.advance().decision
        assert second.status == "optimal"
        its[cold] = (first.iterations, first.objective)
    assert its["{tol: 1.0e-2}"][0] < its["{}"][0]


@pytest.mark.parametrize(("name", "overrides"), [("smoke", []), ("two-zone", ["time.duration=6h"])])
def test_cold_options_leave_the_closed_loop_within_their_stated_tolerance(
    scenarios_dir, name, overrides
):
    """A coarser first solve (cold_options tol 1e-4) changes only the first step's control:
    the closed loop's cost stays within 1e-3 of itself and the rooms within 0.01 K of the
    run without cold options (docs/model.md states both)."""
    from hvacsim.simulate import ClosedLoop

    runs = {}
    for cold in ("{}", "{tol: 1.0e-4}"):
        sc = load_scenario(
            scenarios_dir / f"{name}.yaml", [*overrides, f"controller.solver.cold_options={cold}"]
        )
        loop = ClosedLoop(sc)
        cost, rooms, first = 0.0, [], None
        while loop.k < loop.n_steps:
            rec = loop.advance()
            first = first or rec.decision.iterations
            cost += rec.cost
            rooms.append(loop.measurement.room_temps_c.copy())
        runs[cold] = (cost, np.array(rooms), first)
    (cost, rooms, first), (cost_c, rooms_c, first_c) = runs["{}"], runs["{tol: 1.0e-4}"]
    assert first_c < first  # the option did apply to the first solve
    assert cost_c == pytest.approx(cost, rel=1e-3)
    np.testing.assert_allclose(rooms_c, rooms, rtol=0, atol=0.01)
