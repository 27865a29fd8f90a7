"""Controllers: each maps (measured state, forecast) to the control of the step."""

from __future__ import annotations

import logging
from dataclasses import replace

from hvacsim.controllers.base import Controller, Decision
from hvacsim.mpc.problem import Structure
from hvacsim.physics import rc_network
from hvacsim.scenario import Scenario

log = logging.getLogger(__name__)


def prediction_structure(scenario: Scenario, structure: Structure) -> Structure:
    """The structure an MPC predicts with: the plant's, with the entries of A, B and E
    below ``controller.prune_below`` of their reference left out (the plant keeps the
    exact model; see :func:`hvacsim.physics.rc_network.pruned`)."""
    tol = scenario.controller.prune_below
    if tol == 0:
        return structure
    thermal, pruning = rc_network.pruned(structure.thermal, tol)
    if any(pruning.dropped.values()):
        log.info(
            "prediction model: entries below %g of their reference left out (%s)",
            tol,
            pruning.summary(),
        )
    return replace(structure, thermal=thermal)


def make_controller(scenario: Scenario, structure: Structure, solver=None) -> Controller:
    """The controller that ``controller.kind`` names.

    solver: an :class:`~hvacsim.mpc.solver.IpoptSolver` to use instead of the one the
    scenario configures (tests inject failing solvers this way).
    """
    kind = scenario.controller.kind
    if kind in ("nl-empc", "linear-mpc"):
        structure = prediction_structure(scenario, structure)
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


__all__ = ["Controller", "Decision", "make_controller", "prediction_structure"]
