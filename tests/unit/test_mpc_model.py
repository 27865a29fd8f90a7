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
    mpc_model.load_data(mdl, st, data)
    mpc_model.initialize(mdl, st, data, None)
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
    assert mdl.x0[0].lb == mdl.x0[0].ub == pytest.approx(data.x0[0], abs=0)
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
        mpc_model.load_data(mdl, st, changed)
        mpc_model.initialize(mdl, st, changed, None)
        assert solver.solve(mdl).status == "optimal"
        results.append(mpc_model.extract_plan(mdl, st).objective)
    assert results[0] == pytest.approx(results[1], rel=1e-6, abs=1e-9)
