"""Solving a Pyomo model with Ipopt, and checking the outcome.

Two interfaces:

- ``cyipopt`` (default): Ipopt in process. PyNumero turns the Pyomo model into an NLP
  (an NL file read by the AMPL solver library) and cyipopt calls Ipopt on it. When the
  model declares its data as variables held by equal bounds (``mdl.data_names``, as
  :func:`hvacsim.mpc.model.build_model` does) and ``reuse_nlp`` is on, the NLP is
  built once per model and each solve only copies the new data bounds and the initial
  point into it. Otherwise it is built anew for every solve.
- ``ipopt``: Pyomo's interface to an ``ipopt`` executable, for users who have one.

In both, named Pyomo expressions are written inline rather than as AMPL "defined
variables": with defined variables that depend on bound-fixed data variables,
PyNumero's Jacobian came out wrong (entries of 0 where finite differences give −7.6),
and Ipopt converged to a worse point. tests/unit/test_mpc_model.py checks the
Jacobian against finite differences.
"""

from __future__ import annotations

import logging
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyomo.environ as pyo
from pyomo.common.collections import ComponentSet
from pyomo.contrib.pynumero.interfaces.cyipopt_interface import CyIpoptNLP
from pyomo.opt import TerminationCondition

from hvacsim.errors import SolverUnavailableError

log = logging.getLogger(__name__)
logging.getLogger("cyipopt").setLevel(logging.WARNING)  # it logs a line per problem at INFO

PYNUMERO_LIBRARY = "libpynumero_ASL.so"
# Ipopt outcomes whose point can be used: optimal, or the acceptable-level stop.
USABLE = {"optimal", "acceptable"}
NL_OPTIONS = {"export_defined_variables": False}
# A warm start from the last solution shifted by one step is close to optimal with
# complementarity near the last solve's final barrier parameter, so the barrier starts
# there and the point is barely pushed off its bounds. Measured on paper-occupancy-2
# (12 h, W = 96): 40 -> 6 iterations per step (median), same optima (controls within
# 1e-6 when both start from the same problem).
WARM_OPTIONS = {"mu_init": 1e-8, "warm_start_bound_push": 1e-9, "warm_start_mult_bound_push": 1e-9}

# Ipopt's ApplicationReturnStatus codes, named as Pyomo's termination conditions
_IPOPT_STATUS = {
    0: "optimal",
    1: "acceptable",
    2: str(TerminationCondition.infeasible),
    3: str(TerminationCondition.minStepLength),
    4: str(TerminationCondition.unbounded),
    5: str(TerminationCondition.userInterrupt),
    6: str(TerminationCondition.feasible),
    -1: str(TerminationCondition.maxIterations),
    -2: str(TerminationCondition.noSolution),
    -3: str(TerminationCondition.solverFailure),
    -4: str(TerminationCondition.maxTimeLimit),
    -5: str(TerminationCondition.maxTimeLimit),
    -10: str(TerminationCondition.invalidProblem),
    -11: str(TerminationCondition.invalidProblem),
    -12: str(TerminationCondition.error),
    -13: str(TerminationCondition.internalSolverError),
    -100: str(TerminationCondition.internalSolverError),
    -101: str(TerminationCondition.error),
    -102: str(TerminationCondition.resourceInterrupt),
    -199: str(TerminationCondition.internalSolverError),
}


def pynumero_library() -> Path | None:
    """Where ``make install`` puts PyNumero's ASL library: inside the environment."""
    path = Path(sys.prefix) / "lib" / PYNUMERO_LIBRARY
    return path if path.exists() else None


def ensure_pynumero() -> None:
    """Point PyNumero at the library built by ``make install`` (no variables needed)."""
    from pyomo.contrib.pynumero.asl import AmplInterface

    lib = pynumero_library()
    if lib is not None and not AmplInterface.available():
        AmplInterface.libname = str(lib)
    if not AmplInterface.available():
        raise SolverUnavailableError(
            "PyNumero's ASL library (libpynumero_ASL.so) was not found in "
            f"{Path(sys.prefix) / 'lib'}; run `make install`, which builds it"
        )


@dataclass(frozen=True)
class SolveResult:
    """The outcome of one solve.

    status: 'optimal', 'acceptable' or the failure's name; iterations: Ipopt's count
    (None where the interface does not report it); wall_time_s: the solver call's wall
    time [s]; ipopt_time_s: the part of it spent inside Ipopt itself, i.e. without the
    Python callbacks that evaluate the model (None where not measured) [s].
    """

    status: str
    message: str
    iterations: int | None
    wall_time_s: float
    ipopt_time_s: float | None = None
    retried_cold: bool = False  # a warm-started solve failed and was solved again cold

    @property
    def usable(self) -> bool:
        return self.status in USABLE


class IpoptSolver:
    """Ipopt in process ('cyipopt') or through an executable ('ipopt')."""

    def __init__(
        self,
        name: str = "cyipopt",
        options: dict | None = None,
        reuse_nlp: bool = True,
        warm_options: dict | None = None,
    ) -> None:
        self.name = name
        self.options = dict(options or {})
        self.reuse_nlp = reuse_nlp
        # options added to a solve that starts from shifted multipliers (see warm_duals)
        self.warm_options = dict(WARM_OPTIONS if warm_options is None else warm_options)
        self.warm_duals = False  # set by a controller that shifts its last solution
        if name == "cyipopt":
            ensure_pynumero()
            import cyipopt  # noqa: F401  (fail here, not in the first solve)
        elif name == "ipopt":
            self._solver = pyo.SolverFactory("ipopt")
            if not self._solver.available(exception_flag=False):
                raise SolverUnavailableError(
                    "solver 'ipopt' is not available: put an `ipopt` executable on PATH "
                    "or use controller.solver.name: cyipopt"
                )
        else:
            raise SolverUnavailableError(f"unknown solver {name!r}; use cyipopt or ipopt")

    def solve(self, mdl: pyo.ConcreteModel) -> SolveResult:
        """Solve from the model's current values; load the solution if it is usable."""
        t0 = time.perf_counter()
        try:
            if self.name != "cyipopt":
                return self._solve_executable(mdl)
            session = self._session(mdl)
            if not (self.warm_duals and session.duals is not None):
                return session.solve(self.options)
            warm = session.solve({**self.options, **self.warm_options}, warm_duals=True)
            if warm.usable:
                return warm
            # the warm start failed: solve again from the same primal point, cold
            log.warning("warm-started solve ended %s; solving again cold", warm.status)
            cold = session.solve(self.options)
            return SolveResult(
                status=cold.status,
                message=f"{cold.message} (after a warm-started solve ended {warm.status})",
                iterations=(cold.iterations or 0) + (warm.iterations or 0),
                wall_time_s=cold.wall_time_s + warm.wall_time_s,
                ipopt_time_s=(cold.ipopt_time_s or 0.0) + (warm.ipopt_time_s or 0.0),
                retried_cold=True,
            )
        except Exception as exc:  # a solver that raises must not end the run
            log.warning("solver raised %s: %s", type(exc).__name__, exc)
            return SolveResult(
                "error", f"{type(exc).__name__}: {exc}", None, time.perf_counter() - t0
            )

    def warm_state(self, mdl: pyo.ConcreteModel) -> tuple[np.ndarray, ...] | None:
        """The multipliers that the next solve of ``mdl`` would warm-start from."""
        session = getattr(mdl, "_hvacsim_nlp_session", None)
        return None if session is None else session.duals

    def set_warm_state(self, mdl: pyo.ConcreteModel, duals: tuple[np.ndarray, ...]) -> None:
        """Restore multipliers saved by :meth:`warm_state` (a resumed run)."""
        if self.name == "cyipopt" and self.reuse_nlp and hasattr(mdl, "data_names"):
            self._session(mdl).duals = tuple(np.asarray(d, dtype=float) for d in duals)

    def _session(self, mdl: pyo.ConcreteModel) -> NlpSession:
        reusable = self.reuse_nlp and hasattr(mdl, "data_names")
        if not reusable:
            return NlpSession(mdl)
        session = getattr(mdl, "_hvacsim_nlp_session", None)
        if session is None:
            session = NlpSession(mdl)
            mdl._hvacsim_nlp_session = session
        return session

    def _solve_executable(self, mdl: pyo.ConcreteModel) -> SolveResult:
        t0 = time.perf_counter()
        results = self._solver.solve(
            mdl, options=self.options, load_solutions=False, io_options=NL_OPTIONS
        )
        wall = time.perf_counter() - t0
        tc = results.solver.termination_condition
        message = str(results.solver.message or "")
        if tc == TerminationCondition.optimal:
            status = "optimal"
        elif tc == TerminationCondition.feasible and "acceptable" in message.lower():
            status = "acceptable"
        else:
            status = str(tc)
        if status in USABLE:
            mdl.solutions.load_from(results)
        return SolveResult(status, message, None, wall)


class NlpSession:
    """A model's NLP as PyNumero sees it, with cyipopt to solve it.

    Data that the model declares in ``mdl.data_names`` are variables held by equal
    bounds; :meth:`solve` reads their current bounds from the Pyomo model, so the NLP
    stays valid across solves while only those bounds change.
    """

    def __init__(self, mdl: pyo.ConcreteModel) -> None:
        from pyomo.contrib.pynumero.interfaces.pyomo_nlp import PyomoNLP

        self.nlp = PyomoNLP(mdl, nl_file_options=NL_OPTIONS)
        self.variables = self.nlp.get_pyomo_variables()
        self.lb = self.nlp.primals_lb().copy()
        self.ub = self.nlp.primals_ub().copy()
        # data that no constraint uses (e.g. irradiance in a building without solar
        # apertures) are not in the NLP at all
        in_nlp = ComponentSet(self.variables)
        data = [
            v
            for name in getattr(mdl, "data_names", [])
            for v in getattr(mdl, name).values()
            if v in in_nlp
        ]
        self.data_vars = data
        self.data_idx = np.asarray(self.nlp.get_primal_indices(data), dtype=int)
        timed = getattr(mdl, "time_first_index", set())
        self.var_shift = _shift_map(self.variables, timed)
        self.con_shift = _shift_map(self.nlp.get_pyomo_constraints(), timed)
        self.duals: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def solve(self, options: dict, warm_duals: bool = False) -> SolveResult:
        """Solve from the Pyomo model's current values.

        warm_duals: also start from the last usable solve's multipliers, shifted one
        step forward in time (needs ``mdl.time_first_index``), with Ipopt's
        warm_start_init_point.
        """
        t0 = time.perf_counter()
        if len(self.data_idx):
            self.lb[self.data_idx] = [v.lb for v in self.data_vars]
            self.ub[self.data_idx] = [v.ub for v in self.data_vars]
        x0 = np.array([v.value if v.value is not None else 0.0 for v in self.variables])
        problem = _Problem(self.nlp, self.lb, self.ub, x0)
        for key, value in options.items():
            problem.add_option(key, value)
        problem.add_option("print_level", int(options.get("print_level", 0)))
        problem.add_option("sb", str(options.get("sb", "yes")))  # no banner
        kwargs = {}
        if warm_duals and self.duals is not None:
            mult_g, z_l, z_u = self.duals
            kwargs = {
                "lagrange": mult_g[self.con_shift],
                "zl": z_l[self.var_shift],
                "zu": z_u[self.var_shift],
            }
            problem.add_option("warm_start_init_point", "yes")
        t_solve = time.perf_counter()
        x, info = problem.solve(x0, **kwargs)
        wall_solve = time.perf_counter() - t_solve
        status = _IPOPT_STATUS.get(int(info["status"]), f"ipopt-status-{info['status']}")
        message = info["status_msg"]
        if isinstance(message, bytes):
            message = message.decode(errors="replace")
        if status in USABLE:
            for v, val in zip(self.variables, x, strict=True):
                v.set_value(float(val), skip_validation=True)
            self.duals = (
                np.asarray(info["mult_g"]).copy(),
                np.asarray(info["mult_x_L"]).copy(),
                np.asarray(info["mult_x_U"]).copy(),
            )
        return SolveResult(
            status=status,
            message=str(message),
            iterations=problem.iterations,
            wall_time_s=time.perf_counter() - t0,
            ipopt_time_s=max(0.0, wall_solve - problem.callback_time_s),
        )


def _shift_map(components: list, timed: set[str]) -> np.ndarray:
    """For each position, the position of the same component one time step later.

    Components whose name is in ``timed`` have the time step as the first element of
    their index; the last step (and everything else) maps to itself.
    """
    where: dict[tuple, int] = {}
    keys = []
    for p, c in enumerate(components):
        name = c.parent_component().local_name
        idx = c.index()
        idx = idx if isinstance(idx, tuple) else (idx,)
        key = (name, *idx) if name in timed else None
        keys.append(key)
        if key is not None:
            where[key] = p
    out = np.arange(len(components))
    for p, key in enumerate(keys):
        if key is not None:
            out[p] = where.get((key[0], key[1] + 1, *key[2:]), p)
    return out


class _Problem(CyIpoptNLP):
    """CyIpoptNLP with the bounds and initial point of this solve, timing its callbacks."""

    def __init__(self, nlp, lb: np.ndarray, ub: np.ndarray, x0: np.ndarray) -> None:
        self._lb, self._ub, self._x0 = lb, ub, x0
        self.iterations = 0
        self.callback_time_s = 0.0
        super().__init__(nlp)

    def x_lb(self):
        return self._lb

    def x_ub(self):
        return self._ub

    def x_init(self):
        return self._x0

    def intermediate(self, alg_mod, iter_count, *args):
        self.iterations = int(iter_count)
        return True

    def _timed(self, method, *args):
        t = time.perf_counter()
        try:
            return method(self, *args)
        finally:
            self.callback_time_s += time.perf_counter() - t

    def objective(self, x):
        return self._timed(CyIpoptNLP.objective, x)

    def gradient(self, x):
        return self._timed(CyIpoptNLP.gradient, x)

    def constraints(self, x):
        return self._timed(CyIpoptNLP.constraints, x)

    def jacobian(self, x):
        return self._timed(CyIpoptNLP.jacobian, x)

    def hessian(self, x, y, obj_factor):
        return self._timed(CyIpoptNLP.hessian, x, y, obj_factor)
