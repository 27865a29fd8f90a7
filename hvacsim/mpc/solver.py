"""Solving the MPC model with Ipopt through Pyomo, and checking the outcome."""

from __future__ import annotations

import logging
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pyomo.environ as pyo
from pyomo.opt import TerminationCondition

from hvacsim.errors import SolverUnavailableError

log = logging.getLogger(__name__)
logging.getLogger("cyipopt").setLevel(logging.WARNING)  # it logs a line per problem at INFO

PYNUMERO_LIBRARY = "libpynumero_ASL.so"
# Ipopt outcomes whose point can be used: optimal, or the acceptable-level stop.
USABLE = {"optimal", "acceptable"}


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

    status: 'optimal', 'acceptable' or the failure's name; iterations: Ipopt's
    count (None where the interface does not report it); wall_time_s: the solver
    call's wall time [s].
    """

    status: str
    message: str
    iterations: int | None
    wall_time_s: float

    @property
    def usable(self) -> bool:
        return self.status in USABLE


class IpoptSolver:
    """Ipopt through Pyomo's in-process interface ('cyipopt') or its executable ('ipopt')."""

    def __init__(self, name: str = "cyipopt", options: dict | None = None) -> None:
        self.name = name
        self.options = dict(options or {})
        if name == "cyipopt":
            ensure_pynumero()
        self._solver = pyo.SolverFactory(name)
        if not self._solver.available(exception_flag=False):
            hint = (
                "install hvacsim with `make install`"
                if name == "cyipopt"
                else "put an `ipopt` executable on PATH or use controller.solver.name: cyipopt"
            )
            raise SolverUnavailableError(f"solver {name!r} is not available: {hint}")

    def solve(self, mdl: pyo.ConcreteModel) -> SolveResult:
        counter = {"iterations": 0}
        kwargs: dict = {"load_solutions": False}
        if self.name == "cyipopt":

            def count(
                nlp,
                problem,
                alg_mod,
                iter_count,
                obj_value,
                inf_pr,
                inf_du,
                mu,
                d_norm,
                regularization_size,
                alpha_du,
                alpha_pr,
                ls_trials,
            ):
                counter["iterations"] = int(iter_count)
                return True

            kwargs["intermediate_callback"] = count
            kwargs["options"] = self.options
        else:
            kwargs["options"] = self.options
        t0 = time.perf_counter()
        try:
            results = self._solver.solve(mdl, **kwargs)
        except Exception as exc:  # a solver that raises must not end the run
            log.warning("solver raised %s: %s", type(exc).__name__, exc)
            return SolveResult(
                "error", f"{type(exc).__name__}: {exc}", None, time.perf_counter() - t0
            )
        wall = time.perf_counter() - t0
        tc = results.solver.termination_condition
        message = results.solver.message
        if isinstance(message, bytes):
            message = message.decode(errors="replace")
        message = str(message or "")
        if tc == TerminationCondition.optimal:
            status = "optimal"
        elif tc == TerminationCondition.feasible and "Acceptable" in message:
            status = "acceptable"
        else:
            status = str(tc)
        if status in USABLE:
            mdl.solutions.load_from(results)
        iterations = counter["iterations"] if self.name == "cyipopt" else None
        return SolveResult(status, message, iterations, wall)
