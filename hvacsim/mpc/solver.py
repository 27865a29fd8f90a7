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
import os
import sys
import tempfile
import time
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pyomo.environ as pyo
from pyomo.common.collections import ComponentSet
from pyomo.opt import TerminationCondition

from hvacsim.errors import HvacsimError, SolverUnavailableError
from hvacsim.mpc import model

try:
    import cyipopt
    from cyipopt import Problem as _ProblemBase
except ImportError:  # IpoptSolver("cyipopt") says so when it is asked for
    cyipopt = None
    _ProblemBase = object

log = logging.getLogger(__name__)
logging.getLogger("cyipopt").setLevel(logging.WARNING)  # it logs a line per problem at INFO

PYNUMERO_LIBRARY = "libpynumero_ASL.so"
# Ipopt outcomes whose point can be used: optimal, or the acceptable-level stop.
USABLE = {"optimal", "acceptable"}
NL_OPTIONS = {"export_defined_variables": False}
# A warm start from the last solution shifted by one step is close to optimal with
# complementarity near the last solve's final barrier parameter, so the barrier starts
# there and the point is barely pushed off its bounds. Measured on paper-occupancy-2
# (12 h, W = 96): 40 -> 6 iterations per step (median) with mu_init 1e-8, same optima
# (controls within 1e-6 when both start from the same problem). mu_init 1e-9, the final
# barrier parameter of a solve to tol 1e-8, then took the whole paper day from 900 to
# 668 iterations (median 6.5 -> 5); its closed loop stayed within 1.7e-4 kW of battery
# power, 6e-8 kg/s of flow and 4e-7 K of the 1e-8 run (1e-10: 703 iterations).
# The primal point is pushed 1e-6 off its bounds, not 1e-9: a variable left 1e-9 from a
# bound it moves away from (grid power, slacks, flows at their minimum) cuts Ipopt's first
# step to ~1e-7 by the fraction-to-the-boundary rule, and the line search then falls into
# the restoration phase. Measured per run (total iterations, same costs to 3e-10):
# paper-occupancy-1-battery 927 -> 535, paper-occupancy-2 647 -> 497, two-zone 1131 -> 796;
# row of 16 rooms, W = 24, warm steps 10-19 -> 5-6 iterations (0.58 -> 0.22 s, full
# network); W = 96 unchanged (5-6). 1e-5 and 1e-4 did as well on these but moved two-zone's
# cost by 1.2e-6 (another local optimum); 1e-7 did as badly as 1e-9.
WARM_OPTIONS = {"mu_init": 1e-9, "warm_start_bound_push": 1e-6, "warm_start_mult_bound_push": 1e-9}
# Ipopt options under the configured ones. MUMPS' fill-reducing ordering: AMD (0) instead
# of Ipopt's automatic choice (7). Measured with Ipopt's own time per warm step (median),
# the automatic choice and AMD alternated in one session: paper day (W = 96, 3 runs each)
# 48.7-63.8 ms -> 42.2-45.9 ms; 4 zones, W = 192: 411 -> 337 ms; 16 zones, W = 48:
# 1741 -> 1273 ms; the same iterations and objectives in every case.
BASE_OPTIONS = {"mumps_pivot_order": 0}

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


# Where `make install` keeps the wheel of cyipopt that it built against CasADi's Ipopt and
# installed in place of cyipopt-wheels' build (Makefile, target ipopt).
FAST_WHEEL_DIR = Path(sys.prefix) / "lib" / "hvacsim-wheels"


@dataclass(frozen=True)
class CyipoptBuild:
    """The cyipopt that this environment imports.

    location: the imported package's folder; ipopt_version: the Ipopt it was built
    against; distributions: the installed distributions that provide the package, as
    'name version'; fast_wheel: the wheel that `make install` built against CasADi's
    Ipopt (None where it has not run); fast_build_in_use: the compiled Ipopt interface
    that is imported is, byte for byte, the one in that wheel.
    """

    location: Path
    ipopt_version: str
    distributions: tuple[str, ...]
    fast_wheel: Path | None
    fast_build_in_use: bool


def cyipopt_build() -> CyipoptBuild:
    """Say which cyipopt is imported and whether it is the build of ``make install``.

    Returns
    -------
    CyipoptBuild
        Its folder, Ipopt version and distributions, and the comparison with the wheel
        in :data:`FAST_WHEEL_DIR`.

    Raises
    ------
    SolverUnavailableError
        cyipopt cannot be imported.
    """
    import zipfile
    from importlib import metadata

    if cyipopt is None:
        raise SolverUnavailableError("cyipopt could not be imported; run `make install`")
    location = Path(cyipopt.__file__).resolve().parent
    names = metadata.packages_distributions().get("cyipopt", [])
    distributions = tuple(f"{name} {metadata.version(name)}" for name in dict.fromkeys(names))
    wheels = sorted(FAST_WHEEL_DIR.glob("*.whl"))
    fast_wheel = wheels[-1] if wheels else None
    # the extension module that defines Problem: cyipopt/ipopt_wrapper*.so in a build from
    # cyipopt's source, a top-level ipopt_wrapper*.so in cyipopt-wheels' build
    module_file = sys.modules[cyipopt.Problem.__module__].__file__
    binary = None if module_file is None else Path(module_file).resolve()
    in_use = False
    if fast_wheel is not None and binary is not None and binary.is_relative_to(location.parent):
        member = binary.relative_to(location.parent).as_posix()
        with zipfile.ZipFile(fast_wheel) as whl:
            in_use = member in whl.namelist() and whl.read(member) == binary.read_bytes()
    return CyipoptBuild(
        location=location,
        ipopt_version=".".join(map(str, cyipopt.IPOPT_VERSION)),
        distributions=distributions,
        fast_wheel=fast_wheel,
        fast_build_in_use=in_use,
    )


class SolverOptionError(HvacsimError, ValueError):
    """Ipopt refuses an option (its name, its type, its value or its availability)."""

    def __init__(self, name: str, message: str) -> None:
        self.name = name
        # which of the solver's option sets holds it: options, warm_options or cold_options
        self.group = "options"
        super().__init__(message)


@contextmanager
def _captured_stdout():
    """Capture what C code prints to the process's standard output (Ipopt's messages).

    Yields a list that holds the captured text once the block ends.
    """
    out: list[str] = []
    sys.stdout.flush()
    saved = os.dup(1)
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        os.dup2(tmp.fileno(), 1)
        try:
            yield out
        finally:
            sys.stdout.flush()
            os.dup2(saved, 1)
            os.close(saved)
            tmp.seek(0)
            out.append(tmp.read().decode("utf-8", "replace"))


class _Quadratic:
    """min (x − 1)², the problem on which Ipopt's options are tried."""

    def objective(self, x: np.ndarray) -> float:
        return float((x[0] - 1.0) ** 2)

    def gradient(self, x: np.ndarray) -> np.ndarray:
        return np.array([2.0 * (x[0] - 1.0)])


def _reason(printed: str) -> str:
    """Return the first lines of what Ipopt printed about an option, on one line."""
    lines = [
        ln.strip()
        for ln in printed.splitlines()
        if ln.strip() and "###" not in ln and not ln.strip().startswith("Category:")
    ]
    return " ".join(lines[:4])[:400]


def check_ipopt_options(options: dict) -> dict:
    """Return ``options`` as Ipopt takes them, or raise if Ipopt refuses one.

    Each option is set, alone, on a one-variable problem (so its name, type and range are
    checked), which is then solved (so that, e.g., an unavailable linear solver shows);
    then all of them together. A whole number given for a real-valued option (``tol: 1``,
    ``max_cpu_time: 60`` in YAML) is passed as a float, which is what Ipopt expects.

    Raises
    ------
    SolverOptionError
        The first option Ipopt refuses, with what Ipopt says about it.
    """
    if cyipopt is None:
        return dict(options)  # IpoptSolver says so
    taken = {}
    for name, value in options.items():
        try:
            _try_options({name: value}, name)
        except SolverOptionError:
            if not (isinstance(value, int) and not isinstance(value, bool)):
                raise
            # a real-valued option written as a whole number (the error of this try says
            # more than the type error of the first: e.g. the option's range)
            _try_options({name: float(value)}, name)
            value = float(value)
        taken[name] = value
    _try_options(taken, ", ".join(taken))
    return taken


# Ipopt's Invalid_Problem_Definition, Invalid_Option, Invalid_Number_Detected,
# Unrecoverable_Exception, NonIpopt_Exception_Thrown, Insufficient_Memory, Internal_Error
_OPTION_FAILURES = frozenset({-11, -12, -13, -100, -101, -102, -199})


def _try_options(options: dict, name: str) -> None:
    problem = cyipopt.Problem(n=1, m=0, problem_obj=_Quadratic(), lb=[-10.0], ub=[10.0])
    problem.add_option("sb", "yes")
    problem.add_option("hessian_approximation", "limited-memory")
    with _captured_stdout() as printed:
        try:
            for k, v in options.items():
                problem.add_option(k, v)
            problem.add_option("print_level", 0)
            refused = False
        except TypeError:  # cyipopt's "Error while assigning an option"
            refused = True
    if refused:
        value = options[name] if name in options else options
        raise SolverOptionError(
            name, f"Ipopt refuses the option {name} = {value!r}: {_reason(printed[0])}"
        )
    with _captured_stdout() as printed:
        _, info = problem.solve(np.array([0.0]))
    # statuses that mean Ipopt could not run with the options at all (an iteration or
    # time limit that stops this small problem early is the option doing its job)
    if info["status"] in _OPTION_FAILURES:
        message = info["status_msg"]
        message = message.decode() if isinstance(message, bytes) else str(message)
        said = _reason(printed[0])
        hint = " — is that linear solver part of this Ipopt build?"
        raise SolverOptionError(
            name,
            f"Ipopt cannot solve with {name} = {options.get(name, '…')!r} "
            f"({message.strip()}{': ' + said if said else ''})"
            + (hint if name == "linear_solver" else ""),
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
    # a usable solve's point, by variable (arrays shaped as hvacsim.mpc.model.component_shape;
    # variables outside the NLP keep their given value), and its objective value
    values: dict[str, np.ndarray] | None = None
    objective: float | None = None

    @property
    def usable(self) -> bool:
        """Whether the solve's point can be used (status 'optimal' or 'acceptable')."""
        return self.status in USABLE


class IpoptSolver:
    """Ipopt in process ('cyipopt') or through an executable ('ipopt').

    ``options`` apply to every solve; ``warm_options`` are added to a solve that starts from
    the last solution's multipliers shifted one step (``warm_duals``), ``cold_options`` to
    one that has no multipliers to start from (cyipopt only).
    """

    def __init__(
        self,
        name: str = "cyipopt",
        options: dict | None = None,
        reuse_nlp: bool = True,
        warm_options: dict | None = None,
        cold_options: dict | None = None,
    ) -> None:
        self.name = name
        self.options = {**BASE_OPTIONS, **(options or {})}
        self.reuse_nlp = reuse_nlp
        # options added to a solve that starts from shifted multipliers (see warm_duals)
        self.warm_options = dict(WARM_OPTIONS if warm_options is None else warm_options)
        # options added to a solve with no multipliers to start from (a coarser first solve)
        self.cold_options = dict(cold_options or {})
        self.warm_duals = False  # set by a controller that shifts its last solution
        self._last_session: NlpSession | None = None  # that of the last usable solve
        if name == "cyipopt":
            ensure_pynumero()
            try:  # fail here, not in the first solve
                import cyipopt  # noqa: F401
            except ImportError as exc:
                raise SolverUnavailableError(
                    f"cyipopt could not be imported ({exc}); run `make install`, which "
                    "installs it and builds it against CasADi's Ipopt"
                ) from None
            for group in ("options", "warm_options", "cold_options"):
                try:
                    setattr(self, group, check_ipopt_options(getattr(self, group)))
                except SolverOptionError as exc:
                    exc.group = group
                    raise
            # each option is checked alone above; a warm (cold) solve uses two sets together
            for group in ("warm_options", "cold_options"):
                together = {**self.options, **getattr(self, group)}
                try:
                    _try_options(together, ", ".join(together))
                except SolverOptionError as exc:
                    if exc.name in getattr(self, group):  # else the sets together: no one key
                        exc.group = group
                    raise
        elif name == "ipopt":
            self._solver = pyo.SolverFactory("ipopt")
            if not self._solver.available(exception_flag=False):
                raise SolverUnavailableError(
                    "solver 'ipopt' is not available: put an `ipopt` executable on PATH "
                    "or use controller.solver.name: cyipopt"
                )
        else:
            raise SolverUnavailableError(f"unknown solver {name!r}; use cyipopt or ipopt")

    def solve(
        self,
        mdl: pyo.ConcreteModel,
        data: dict[str, np.ndarray] | None = None,
        start: dict[str, np.ndarray] | None = None,
    ) -> SolveResult:
        """Solve the model and return the solution if it is usable.

        Without ``data`` and ``start``: from the model's current values and data bounds,
        and the solution is loaded into the model. With them (arrays by variable name,
        see :func:`hvacsim.mpc.model.write_values`): the data variables are held at
        ``data`` and the solve starts from ``start``; on a reused NLP these go straight
        into its vectors and the Pyomo model's values are left as they were.
        """
        t0 = time.perf_counter()
        try:
            session = None
            if self.name == "cyipopt" and self._reusable(mdl):
                session = self._session(mdl)
            elif data is not None or start is not None:
                model.write_values(mdl, data or {}, hold=True)
                model.write_values(mdl, start or {})
                data = start = None
            if self.name != "cyipopt":
                return self._solve_executable(mdl)
            if session is None:
                session = NlpSession(mdl)
            # the multipliers to start from: the last usable solve's, of this model or of
            # another one of the same window (a multi-rate window's other alignment)
            source = session
            last = self._last_session
            group = getattr(mdl, "shift_group", None)
            if (
                last is not None
                and group is not None
                and getattr(last.mdl, "shift_group", None) == group
            ):
                source = last
            if not (self.warm_duals and source.duals is not None):
                result = session.solve({**self.options, **self.cold_options}, data, start)
                self._solved(session, result)
                return result
            warm_opts = {**self.options, **self.warm_options}
            warm = session.solve(warm_opts, data, start, warm_duals=True, warm_from=source)
            if warm.usable:
                self._solved(session, warm)
                return warm
            # the warm start failed: solve again from the same primal point, cold
            log.warning("warm-started solve ended %s; solving again cold", warm.status)
            cold = session.solve(self.options, data, start)
            self._solved(session, cold)
            return replace(
                cold,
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

    def _solved(self, session: NlpSession, result: SolveResult) -> None:
        """Remember the session of the last usable solve: the next one starts from it."""
        if result.usable:
            self._last_session = session

    def last_solved_model(self) -> pyo.ConcreteModel | None:
        """Return the model whose last usable solve the next warm start shifts (or None)."""
        return None if self._last_session is None else self._last_session.mdl

    def warm_state(self, mdl: pyo.ConcreteModel) -> tuple[np.ndarray, ...] | None:
        """Return the multipliers that the next solve of ``mdl`` would warm-start from.

        Parameters
        ----------
        mdl : pyo.ConcreteModel
            The model solved before.

        Returns
        -------
        tuple[np.ndarray, ...] or None
            The constraint multipliers and those of the lower and upper bounds of the
            last usable solve; None where there is none (or no NLP is kept with ``mdl``).
        """
        session = getattr(mdl, "_hvacsim_nlp_session", None)
        return None if session is None else session.duals

    def set_warm_state(self, mdl: pyo.ConcreteModel, duals: tuple[np.ndarray, ...]) -> None:
        """Restore multipliers saved by :meth:`warm_state` (a resumed run).

        Parameters
        ----------
        mdl : pyo.ConcreteModel
            The model to solve next.
        duals : tuple[np.ndarray, ...]
            The constraint multipliers and those of the lower and upper bounds, as
            :meth:`warm_state` returned them.

        Raises
        ------
        ValueError
            ``duals`` does not hold three arrays.
        """
        if len(duals) != 3:
            raise ValueError(
                "a warm state is 3 arrays of multipliers (constraints, lower and upper "
                f"bounds), got {len(duals)}"
            )
        mult_g, z_l, z_u = (np.asarray(d, dtype=float) for d in duals)
        if self.name == "cyipopt" and self._reusable(mdl):
            session = self._session(mdl)
            session.duals = (mult_g, z_l, z_u)
            self._last_session = session

    def _reusable(self, mdl: pyo.ConcreteModel) -> bool:
        return self.reuse_nlp and hasattr(mdl, "data_names")

    def _session(self, mdl: pyo.ConcreteModel) -> NlpSession:
        """Return the model's NLP, built at its first solve and kept with it."""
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
        if status not in USABLE:
            return SolveResult(status, message, None, wall)
        mdl.solutions.load_from(results)
        return SolveResult(
            status, message, None, wall, values=model.read_values(mdl), objective=_objective(mdl)
        )


class NlpSession:
    """A model's NLP as PyNumero sees it, with cyipopt to solve it.

    Data that the model declares in ``mdl.data_names`` are variables held by equal
    bounds, so the NLP stays valid across solves while only those bounds change: a
    solve either takes them (and the starting point) as arrays by variable, written
    straight into the NLP's vectors, or reads them from the Pyomo model.
    """

    def __init__(self, mdl: pyo.ConcreteModel) -> None:
        from pyomo.contrib.pynumero.interfaces.pyomo_nlp import PyomoNLP

        self.mdl = mdl
        self.nlp = PyomoNLP(mdl, nl_file_options=NL_OPTIONS)
        self.variables = self.nlp.get_pyomo_variables()
        self.lb = self.nlp.primals_lb().copy()
        self.ub = self.nlp.primals_ub().copy()
        self.x = self.nlp.init_primals().copy()
        # each variable component's NLP positions, in the order of its index set; -1:
        # not in the NLP (e.g. irradiance data in a building without solar apertures)
        where = {id(v): p for p, v in enumerate(self.variables)}
        self.shapes: dict[str, tuple[int, ...]] = {}
        self.positions: dict[str, np.ndarray] = {}
        for comp in mdl.component_objects(pyo.Var, descend_into=False):
            name = comp.local_name
            self.shapes[name] = model.component_shape(comp)
            datas = model.component_datas(comp)
            self.positions[name] = np.array([where.get(id(v), -1) for v in datas], dtype=int)
        in_nlp = ComponentSet(self.variables)
        self.data_vars = [
            v
            for name in getattr(mdl, "data_names", [])
            for v in model.component_datas(getattr(mdl, name))
            if v in in_nlp
        ]
        self.data_idx = np.asarray(self.nlp.get_primal_indices(self.data_vars), dtype=int)
        # Ipopt sees the decision variables only: the data are held inside the callbacks
        self.callbacks = _Callbacks(self.nlp, self.data_idx)
        # each variable's and constraint's place in time, for the shifted multipliers
        timed: set[str] = getattr(mdl, "time_first_index", set())
        bounds = getattr(mdl, "stage_boundaries", None)
        per_step = frozenset(getattr(mdl, "per_step_components", ()))
        self.var_times = _TimeIndex(self.variables, timed, bounds, per_step)
        self.con_times = _TimeIndex(self.nlp.get_pyomo_constraints(), timed, bounds, per_step)
        self._shift_maps: dict[int, tuple[np.ndarray, ...]] = {}
        self.duals: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._scatter_plans: dict[tuple[str, ...], tuple] = {}
        # one Ipopt problem per set of options, reused from solve to solve (its bounds,
        # those of the decision variables, do not change)
        self._problems: dict[tuple, _Problem] = {}

    def solve(
        self,
        options: dict,
        data: dict[str, np.ndarray] | None = None,
        start: dict[str, np.ndarray] | None = None,
        warm_duals: bool = False,
        warm_from: NlpSession | None = None,
    ) -> SolveResult:
        """Solve the NLP once with cyipopt.

        With ``data`` or ``start``, the solve starts from ``start`` with the data held at
        ``data``; with neither, from the Pyomo model's current values and data bounds
        (then the solution is loaded back into the model).

        Parameters
        ----------
        options : dict
            Ipopt's options.
        data : dict[str, np.ndarray] or None
            Values of data variables by name, held by their bounds.
        start : dict[str, np.ndarray] or None
            Starting values of variables by name.
        warm_duals : bool
            Also start from the last usable solve's multipliers, shifted one step
            forward in time (needs ``mdl.time_first_index``), with Ipopt's
            warm_start_init_point.
        warm_from : NlpSession or None
            With ``warm_duals``: take the multipliers of that session's last usable solve
            (another model of the same window, e.g. a multi-rate window whose stages lie
            otherwise, :meth:`shift_from`); None: this session's own.

        Returns
        -------
        SolveResult
            The outcome, with the point by variable where it is usable.

        Raises
        ------
        ValueError
            A data variable is not held at one value by its bounds.
        """
        t0 = time.perf_counter()
        from_model = data is None and start is None
        if from_model:
            if len(self.data_idx):
                self.lb[self.data_idx] = [v.lb for v in self.data_vars]
                self.ub[self.data_idx] = [v.ub for v in self.data_vars]
            x0 = np.array([v.value if v.value is not None else 0.0 for v in self.variables])
        else:
            x0 = self.x.copy()
            if start:
                pos, vals = self._scatter(start)
                x0[pos] = vals
            if data:
                pos, vals = self._scatter(data)
                x0[pos] = self.lb[pos] = self.ub[pos] = vals
        held = self.lb[self.data_idx]
        if not np.array_equal(held, self.ub[self.data_idx]):
            raise ValueError("a data variable is not held at one value by its bounds")
        self.callbacks.hold(held)
        source = None
        if warm_duals:
            source = self if warm_from is None else warm_from
            if source.duals is None:
                source = None
        problem = self._problem(options, source is not None)
        kwargs = {}
        if source is not None and source.duals is not None:
            mult_g, z_l, z_u = source.duals
            con_map, con_scale, var_map, var_scale = self.shift_from(source)
            kwargs = {
                "lagrange": np.where(con_map >= 0, mult_g[np.maximum(con_map, 0)], 0.0) * con_scale,
                "zl": z_l[var_map] * var_scale,
                "zu": z_u[var_map] * var_scale,
            }
        problem.iterations, problem.callback_time_s = 0, 0.0
        t_solve = time.perf_counter()
        x, info = problem.solve(x0[self.callbacks.free], **kwargs)
        wall_solve = time.perf_counter() - t_solve
        status = _IPOPT_STATUS.get(int(info["status"]), f"ipopt-status-{info['status']}")
        message = info["status_msg"]
        if isinstance(message, bytes):
            message = message.decode(errors="replace")
        values = objective = None
        if status in USABLE:
            self.x = x0.copy()
            self.x[self.callbacks.free] = x
            self.duals = (
                np.asarray(info["mult_g"]).copy(),
                np.asarray(info["mult_x_L"]).copy(),
                np.asarray(info["mult_x_U"]).copy(),
            )
            objective = float(info["obj_val"])
            if from_model:
                for v, val in zip(self.variables, self.x, strict=True):
                    v.set_value(float(val), skip_validation=True)
                values = model.read_values(self.mdl)
            else:
                values = self._values(self.x, {**(start or {}), **(data or {})})
        return SolveResult(
            status=status,
            message=str(message),
            iterations=problem.iterations,
            wall_time_s=time.perf_counter() - t0,
            ipopt_time_s=max(0.0, wall_solve - problem.callback_time_s),
            values=values,
            objective=objective,
        )

    def shift_from(self, source: NlpSession) -> tuple[np.ndarray, ...]:
        """Map the multipliers of ``source``'s last solve one step forward onto this NLP.

        Returns, for each of this NLP's constraints, the position of the constraint of
        ``source`` at the same place one plant step later (-1: none, its multiplier
        starts at 0) and the factor on its multiplier; for each free variable, the free
        variable of ``source`` whose bound multipliers it starts from and their factor
        (the ratio of the stages' lengths for the model's ``per_step_components``, 1
        elsewhere). A component indexed by time maps to the same component at the stage
        of ``source`` that starts one step later, or holds that time (a stage of several
        steps, :mod:`hvacsim.mpc.stages`), the last one beyond its window; any other
        component maps to itself. ``source`` may be this session: the one-step shift of
        the same window.
        """
        key = id(source)
        maps = self._shift_maps.get(key)
        if maps is None:
            con_map = self.con_times.map_from(source.con_times)
            con_scale = self.con_times.scale_from(source.con_times, con_map)
            var_all = self.var_times.map_from(source.var_times)
            var_scale = self.var_times.scale_from(source.var_times, var_all)[self.callbacks.free]
            var_full = var_all[self.callbacks.free]
            var_red = np.where(var_full >= 0, source.callbacks.reduced[np.maximum(var_full, 0)], -1)
            own = np.arange(len(self.callbacks.free))
            if source is not self and (var_red < 0).any():
                raise ValueError("the NLPs' variables do not correspond: no shifted start")
            maps = (con_map, con_scale, np.where(var_red >= 0, var_red, own), var_scale)
            self._shift_maps[key] = maps
        return maps

    def _problem(self, options: dict, warm: bool) -> _Problem:
        key = (tuple(sorted((k, str(v)) for k, v in options.items())), warm)
        problem = self._problems.get(key)
        if problem is None:
            cb = self.callbacks
            problem = _Problem(cb, self.lb[cb.free], self.ub[cb.free])
            for k, v in options.items():
                problem.add_option(k, v)
            problem.add_option("print_level", int(options.get("print_level", 0)))
            problem.add_option("sb", str(options.get("sb", "yes")))  # no banner
            if warm:
                problem.add_option("warm_start_init_point", "yes")
            self._problems[key] = problem
        return problem

    def _scatter(self, values: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """Return the NLP positions of the variables in ``values`` and their values there.

        Elements outside the NLP are left out; the positions are worked out once per set
        of names.
        """
        names = tuple(values)
        plan = self._scatter_plans.get(names)
        if plan is None:
            sizes = [int(np.prod(self.shapes[n], dtype=int)) for n in names]
            pos = np.concatenate([self.positions[n] for n in names])
            plan = (sizes, pos[pos >= 0], np.flatnonzero(pos >= 0))
            self._scatter_plans[names] = plan
        sizes, pos, take = plan
        flat = [np.asarray(values[n], dtype=float).ravel() for n in names]
        for n, f, size in zip(names, flat, sizes, strict=True):
            if f.size != size:
                raise ValueError(f"{n}: {f.size} values for a variable of shape {self.shapes[n]}")
        return pos, np.concatenate(flat)[take]

    def _values(self, x: np.ndarray, given: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Return the point ``x`` by variable.

        Variables outside the NLP keep their ``given`` value (NaN without one).
        """
        out = {}
        for name, pos in self.positions.items():
            vals = x[np.maximum(pos, 0)]
            if (pos < 0).any():
                keep = np.broadcast_to(
                    np.asarray(given.get(name, np.nan), dtype=float), self.shapes[name]
                ).ravel()
                vals = np.where(pos >= 0, vals, keep)
            out[name] = vals.reshape(self.shapes[name])
        return out


def _objective(mdl: pyo.ConcreteModel) -> float:
    return float(pyo.value(next(mdl.component_data_objects(pyo.Objective, active=True))))


class _TimeIndex:
    """Where each of an NLP's components lies in time, for shifting a solution forward.

    Components whose name is in ``timed`` have the stage (or state) as the first element
    of their index; stage or state i starts ``boundaries[i]`` plant steps into the window
    (i itself without boundaries: a window of one-step stages).
    """

    def __init__(
        self,
        components: list,
        timed: set[str],
        boundaries: np.ndarray | None,
        per_step: frozenset[str] = frozenset(),
    ) -> None:
        self.per_step = per_step
        self.keys: list[tuple] = []
        self.where: dict[tuple, int] = {}
        first: dict[str, set[int]] = {}
        for p, c in enumerate(components):
            name = c.parent_component().local_name
            idx = c.index()
            idx = idx if isinstance(idx, tuple) else (idx,)
            key = (name, *idx)
            self.keys.append(key)
            self.where[key] = p
            if name in timed:
                first.setdefault(name, set()).add(int(idx[0]))
        self.timed = set(first)
        self.boundaries = None if boundaries is None else np.asarray(boundaries, dtype=int)
        # per timed name: its first indices, sorted, and the plant step each starts at
        self.first = {name: np.array(sorted(ix), dtype=int) for name, ix in first.items()}
        self.steps = {name: self.step_of(ix) for name, ix in self.first.items()}

    def step_of(self, index: np.ndarray) -> np.ndarray:
        """Return the plant steps at which stages (or states) ``index`` start."""
        index = np.asarray(index, dtype=int)
        return index if self.boundaries is None else self.boundaries[index]

    def index_at(self, name: str, steps: np.ndarray) -> np.ndarray:
        """Return the indices of ``name`` that start at ``steps``, or hold them (clamped)."""
        at = np.searchsorted(self.steps[name], steps, side="right") - 1
        return self.first[name][np.clip(at, 0, len(self.first[name]) - 1)]

    def length(self, index: int) -> float:
        """Return the plant steps of stage ``index``.

        1 without boundaries; the last stage's for the window's last state.
        """
        if self.boundaries is None:
            return 1.0
        i = min(int(index), len(self.boundaries) - 2)
        return float(self.boundaries[i + 1] - self.boundaries[i])

    def scale_from(self, source: _TimeIndex, positions: np.ndarray) -> np.ndarray:
        """Return the factor on each multiplier taken from ``source`` at ``positions``.

        A component named in ``per_step`` is a stage's quantity whose multiplier grows with
        the stage's length (its cost is paid over the stage's steps): its multiplier is
        scaled by this stage's length over that of the stage it comes from. 1 elsewhere.
        """
        out = np.ones(len(self.keys))
        for p, key in enumerate(self.keys):
            if key[0] in self.per_step and positions[p] >= 0:
                src = source.keys[positions[p]]
                out[p] = self.length(key[1]) / source.length(src[1])
        return out

    def map_from(self, source: _TimeIndex) -> np.ndarray:
        """For each component, the position in ``source`` of it one plant step later.

        -1 where ``source`` has no such component.
        """
        later: dict[tuple[str, int], int] = {}
        for name in self.timed & source.timed:
            ix = self.first[name]
            later.update(
                zip(
                    ((name, int(i)) for i in ix),
                    map(int, source.index_at(name, self.step_of(ix) + 1)),
                    strict=True,
                )
            )
        out = np.full(len(self.keys), -1, dtype=int)
        for p, key in enumerate(self.keys):
            shifted = later.get(key[:2]) if len(key) > 1 else None
            if shifted is not None:
                key = (key[0], shifted, *key[2:])
            out[p] = source.where.get(key, -1)
        return out


class _Callbacks:
    """The NLP's functions for Ipopt over its free variables, from the AMPL library.

    The AMPL solver library evaluates them directly. The variables at ``held`` (the data, see
    :meth:`hold`) are not Ipopt's: the callbacks put them into the full point themselves and
    leave their gradient, Jacobian and Hessian entries out, which is what Ipopt's own
    ``fixed_variable_treatment make_parameter`` would do with them as fixed variables. Ipopt's
    problem then keeps the same bounds from solve to solve. Otherwise the functions are what
    PyNumero's ``CyIpoptNLP`` gives (constraints as g(x) − rhs with the equalities' right-hand
    side moved to the left, the lower triangle of the Hessian of the Lagrangian), with the
    structures read once. Values are cached per point, and the Hessian is evaluated only after
    the objective and constraints at the same point (the library reuses their sweep).
    tests/unit/test_solver.py compares them with PyNumero's at random points.
    """

    def __init__(self, nlp, held: np.ndarray | None = None) -> None:
        self._error = cyipopt.CyIpoptEvaluationError
        self.asl = nlp._asl  # PyNumero's AmplInterface of this NLP (pyomo is pinned)
        n_full, self.m = nlp.n_primals(), nlp.n_constraints()
        # the held positions in the order given (that of hold's values)
        self.held = np.zeros(0, dtype=int) if held is None else np.asarray(held, dtype=int)
        is_free = np.ones(n_full, dtype=bool)
        is_free[self.held] = False
        self.free = np.flatnonzero(is_free)
        self.n = len(self.free)
        # full position -> position among the free variables (-1: held)
        self.reduced = np.full(n_full, -1, dtype=int)
        self.reduced[self.free] = np.arange(self.n)
        self.cl = nlp.constraints_lb().copy()
        self.cu = nlp.constraints_ub().copy()
        gl, gu = np.zeros(self.m), np.zeros(self.m)
        self.asl.get_g_lower_bounds(gl)
        self.asl.get_g_upper_bounds(gu)
        self.rhs = np.where(gl == gu, gu, 0.0)
        jac = nlp.evaluate_jacobian()
        rows, cols = np.asarray(jac.row), np.asarray(jac.col)
        self._jac_keep = is_free[cols]
        self.jac_structure = (rows[self._jac_keep], self.reduced[cols[self._jac_keep]])
        nh = self.asl.get_nnz_hessian_lag()
        hr, hc = np.zeros(nh, dtype=np.intc), np.zeros(nh, dtype=np.intc)
        self.asl.struct_hes_lag(hr, hc)
        hr, hc = hr.astype(int) - 1, hc.astype(int) - 1
        self._hess_keep = is_free[hr] & is_free[hc]
        r, c = self.reduced[hr[self._hess_keep]], self.reduced[hc[self._hess_keep]]
        self.hess_structure = (np.maximum(r, c), np.minimum(r, c))
        self._g = np.zeros(self.m)
        self._jac = np.zeros(len(rows))
        self._grad = np.zeros(n_full)
        self._hess = np.zeros(nh)
        self._full = nlp.init_primals().copy()  # the point the library evaluates at
        self._x = np.full(self.n, np.nan)
        self._have: dict[str, object] = {}

    def hold(self, values: np.ndarray) -> None:
        """Set the values of the held variables for the next evaluations.

        The values are in the order of the positions given at construction.
        """
        self._full[self.held] = values
        self._x[:] = np.nan  # every cached value is stale
        self._have = {}

    def full_point(self, x: np.ndarray) -> np.ndarray:
        """Return the point over all the NLP's variables for free values ``x``."""
        out = self._full.copy()
        out[self.free] = x
        return out

    def _at(self, x: np.ndarray) -> None:
        if not np.array_equal(x, self._x):
            self._x = np.array(x, dtype=float)
            self._full[self.free] = self._x
            self._have = {}

    def _eval(self, what: str, fn):
        if what not in self._have:
            try:
                self._have[what] = fn()
            except Exception as exc:  # PyNumeroEvaluationError: Ipopt backtracks
                raise self._error(f"error in the evaluation of the {what}: {exc}") from None
        return self._have[what]

    def objective(self, x):
        self._at(x)
        return self._eval("objective", lambda: self.asl.eval_f(self._full))

    def gradient(self, x):
        self._at(x)
        self._eval("gradient", lambda: self.asl.eval_deriv_f(self._full, self._grad))
        return self._grad[self.free]

    def constraints(self, x):
        self._at(x)

        def g():
            self.asl.eval_g(self._full, self._g)
            self._g -= self.rhs

        self._eval("constraints", g)
        return self._g.copy()

    def jacobian(self, x):
        self._at(x)
        self._eval("jacobian", lambda: self.asl.eval_jac_g(self._full, self._jac))
        return self._jac[self._jac_keep]

    def hessian(self, x, y, obj_factor):
        self.objective(x)
        self.constraints(x)
        y = np.asarray(y, dtype=float)
        try:
            self.asl.eval_hes_lag(self._full, y, self._hess, obj_factor=float(obj_factor))
        except Exception as exc:
            raise self._error(f"error in the evaluation of the Hessian: {exc}") from None
        return self._hess[self._hess_keep]


class _Problem(_ProblemBase):
    """An Ipopt problem over an NLP's :class:`_Callbacks`, solved again and again.

    It times the callbacks of a solve (``callback_time_s``) and counts its iterations.
    """

    def __init__(self, cb: _Callbacks, lb: np.ndarray, ub: np.ndarray) -> None:
        self.cb = cb
        self.iterations = 0
        self.callback_time_s = 0.0
        super().__init__(n=cb.n, m=cb.m, lb=lb, ub=ub, cl=cb.cl, cu=cb.cu)

    def jacobianstructure(self):
        return self.cb.jac_structure

    def hessianstructure(self):
        return self.cb.hess_structure

    def intermediate(self, alg_mod, iter_count, *args):
        self.iterations = int(iter_count)
        return True

    def _timed(self, method, *args):
        t = time.perf_counter()
        try:
            return method(*args)
        finally:
            self.callback_time_s += time.perf_counter() - t

    def objective(self, x):
        return self._timed(self.cb.objective, x)

    def gradient(self, x):
        return self._timed(self.cb.gradient, x)

    def constraints(self, x):
        return self._timed(self.cb.constraints, x)

    def jacobian(self, x):
        return self._timed(self.cb.jacobian, x)

    def hessian(self, x, y, obj_factor):
        return self._timed(self.cb.hessian, x, y, obj_factor)
