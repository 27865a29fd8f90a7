"""Controllers: each maps (measured state, forecast) to the control of the step."""

from __future__ import annotations

from hvacsim.controllers.base import Controller, Decision
from hvacsim.mpc.problem import Structure
from hvacsim.scenario import Scenario


def make_controller(scenario: Scenario, structure: Structure, solver=None) -> Controller:
    """The controller that ``controller.kind`` names.

    solver: an :class:`~hvacsim.mpc.solver.IpoptSolver` to use instead of the one the
    scenario configures (tests inject failing solvers this way).
    """
    kind = scenario.controller.kind
    if kind == "nl-empc":
        from hvacsim.controllers.nl_empc import NLEMPC
        from hvacsim.mpc.solver import IpoptSolver

        cfg = scenario.controller.solver
        return NLEMPC(
            structure,
            solver
            or IpoptSolver(
                cfg.name, cfg.options, reuse_nlp=cfg.reuse_nlp, warm_options=cfg.warm_options
            ),
            warm_start=scenario.controller.warm_start,
        )
    if kind == "thermostat":
        from hvacsim.controllers.thermostat import make_thermostat

        return make_thermostat(scenario, structure)
    if kind == "linear-mpc":
        from hvacsim.controllers.linear_mpc import make_linear_mpc

        return make_linear_mpc(scenario, structure, solver)
    raise ValueError(f"unknown controller kind {kind!r}")


__all__ = ["Controller", "Decision", "make_controller"]
