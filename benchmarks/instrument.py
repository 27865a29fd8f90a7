"""Timing wrappers around hvacsim's NL-EMPC step, installed in the benchmark process only.

:func:`install` wraps (without changing hvacsim's files)

- ``hvacsim.mpc.model.build_model`` (the Pyomo model, once per run),
- ``hvacsim.mpc.model.data_values`` and ``start_values`` (each step's data and starting
  point as arrays),
- ``hvacsim.mpc.solver.IpoptSolver.solve`` (the solver call), and inside it
  ``NlpSession.__init__`` (PyNumero's NLP, once per run), ``_Problem.__init__``
  (cyipopt's problem object, every solve) and ``_Problem.solve`` (the Ipopt run, whose
  model callbacks ``_Problem`` itself times as ``callback_time_s``),
- ``hvacsim.mpc.model.plan_from_values`` (the result extraction).

Each call adds its wall time to the :class:`StepTimes` of the current step
(:func:`new_step`). The controller (hvacsim.controllers.nl_empc) looks these functions up
as module attributes at call time, so the wrappers see every call.
"""

from __future__ import annotations

import functools
import time
from dataclasses import asdict, dataclass

FIELDS = (
    "build_model",  # Pyomo model (first step only)
    "nlp_build",  # PyNumero NLP (first solve only)
    "data_values",
    "start_values",
    "solver_call",  # IpoptSolver.solve, all of it
    "cyipopt_setup",  # constructing cyipopt's problem object (inside solver_call)
    "ipopt_run",  # cyipopt Problem.solve wall (inside solver_call)
    "callbacks",  # of which in the Python callbacks that evaluate the model
    "plan_from_values",
)


@dataclass
class StepTimes:
    build_model: float = 0.0
    nlp_build: float = 0.0
    data_values: float = 0.0
    start_values: float = 0.0
    solver_call: float = 0.0
    cyipopt_setup: float = 0.0
    ipopt_run: float = 0.0
    callbacks: float = 0.0
    plan_from_values: float = 0.0

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


_current = StepTimes()
_installed = False


def new_step() -> StepTimes:
    """Start collecting the times of a new step; returns its record."""
    global _current
    _current = StepTimes()
    return _current


def _timed(name: str, fn):
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        t = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            rec = _current
            setattr(rec, name, getattr(rec, name) + time.perf_counter() - t)

    wrapper.__wrapped_by_bench__ = True
    return wrapper


def install() -> None:
    """Install the wrappers (idempotent)."""
    global _installed
    if _installed:
        return
    from hvacsim.mpc import model, solver

    for name in ("build_model", "data_values", "start_values", "plan_from_values"):
        setattr(model, name, _timed(name, getattr(model, name)))
    solver.IpoptSolver.solve = _timed("solver_call", solver.IpoptSolver.solve)
    solver.NlpSession.__init__ = _timed("nlp_build", solver.NlpSession.__init__)
    solver._Problem.__init__ = _timed("cyipopt_setup", solver._Problem.__init__)
    run = solver._Problem.solve  # cyipopt's Problem.solve, inherited

    def solve(self, *args, **kwargs):
        t = time.perf_counter()
        before = self.callback_time_s
        try:
            return run(self, *args, **kwargs)
        finally:
            _current.ipopt_run += time.perf_counter() - t
            _current.callbacks += self.callback_time_s - before

    solver._Problem.solve = solve
    _installed = True
