"""Controllers: each maps a step's data (measurement and forecast) to the step's control.

Every controller implements :class:`~hvacsim.controllers.base.Controller`. The scenario's
``controller.kind`` chooses one by the name it is registered under; a kind's factory builds
it from the scenario and the building's :class:`~hvacsim.system.Structure`. The built-in
kinds are ``nl-empc`` (:mod:`~hvacsim.controllers.nl_empc`), ``linear-mpc``
(:mod:`~hvacsim.controllers.linear_mpc`), ``thermostat``
(:mod:`~hvacsim.controllers.thermostat`) and ``excitation``, an identification experiment
(:mod:`~hvacsim.controllers.excitation`); :func:`register_controller` adds one.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import replace
from importlib import import_module
from typing import TYPE_CHECKING, Any

import numpy as np

from hvacsim.controllers.base import Controller
from hvacsim.errors import ScenarioError
from hvacsim.mpc.stages import Stages
from hvacsim.physics import rc_network, reduction
from hvacsim.physics.reduction import Reduction
from hvacsim.system import Structure

if TYPE_CHECKING:
    from hvacsim.estimators import Estimator
    from hvacsim.scenario import Scenario

log = logging.getLogger(__name__)

__all__ = [
    "CONTROLLERS",
    "Controller",
    "ControllerFactory",
    "make_controller",
    "make_estimator",
    "input_ranges",
    "prediction_model",
    "prediction_structure",
    "predictive_parts",
    "register_controller",
    "configured_solver",
]

# factory(scenario, structure, solver) -> controller; solver: an IpoptSolver to use instead
# of the configured one (None: the scenario's), ignored by controllers that solve nothing
ControllerFactory = Callable[["Scenario", Structure, Any], Controller]

# controller kind -> its factory, or "module:function" of one (imported when first used)
CONTROLLERS: dict[str, ControllerFactory | str] = {
    "nl-empc": "hvacsim.controllers.nl_empc:make_nl_empc",
    "linear-mpc": "hvacsim.controllers.linear_mpc:make_linear_mpc",
    "thermostat": "hvacsim.controllers.thermostat:make_thermostat",
    "excitation": "hvacsim.controllers.excitation:make_excitation",
}


def register_controller(kind: str, factory: ControllerFactory) -> None:
    """Make ``factory(scenario, structure, solver)`` the controller of ``kind``."""
    CONTROLLERS[kind] = factory


def make_controller(scenario: Scenario, structure: Structure, solver: Any = None) -> Controller:
    """Build the controller that ``controller.kind`` names.

    Parameters
    ----------
    scenario
        The validated scenario.
    structure
        The building's structure (the plant's exact model; an MPC predicts with
        :func:`prediction_structure` of it).
    solver
        An :class:`~hvacsim.mpc.solver.IpoptSolver` to use instead of the one the
        scenario configures (tests inject failing solvers this way).
    """
    kind = scenario.controller.kind
    try:
        factory = CONTROLLERS[kind]
    except KeyError:
        raise ValueError(
            f"unknown controller kind {kind!r}; known: {sorted(CONTROLLERS)}"
        ) from None
    if isinstance(factory, str):
        module, _, name = factory.partition(":")
        factory = CONTROLLERS[kind] = getattr(import_module(module), name)
    return factory(scenario, structure, solver)


def prediction_structure(scenario: Scenario, structure: Structure) -> Structure:
    """Return the structure an MPC predicts with (that of :func:`prediction_model`)."""
    return prediction_model(scenario, structure)[0]


def prediction_model(
    scenario: Scenario, structure: Structure
) -> tuple[Structure, Reduction | None]:
    """Return the structure an MPC predicts with, and the reduction that made it, if any.

    It is the plant's — or, with ``controller.model``, the RC network of that building
    with the plant's equipment (:func:`hvacsim.identify.model.model_network`) — with the
    entries of A, B and E below ``controller.prune_below`` of their reference left out
    (the plant keeps the exact model; see :func:`hvacsim.physics.rc_network.pruned`),
    reduced to fewer states with ``controller.reduction``
    (:func:`hvacsim.physics.reduction.reduce_model`), its window cut into stages with
    ``controller.stages`` (:mod:`hvacsim.mpc.stages`).

    Raises
    ------
    ScenarioError
        If ``controller.reduction.order`` exceeds the network's states, or
        ``controller.model``'s network has other nodes than the plant's and the estimator
        is the full-state one.
    """
    model = scenario.controller.model
    if model is not None:  # controller.model: the identified building's network
        from hvacsim.identify.model import model_network

        thermal = rc_network.discretise(
            model_network(model.building, scenario.building), structure.thermal.dt_s
        )
        plant_nodes = structure.thermal.node_names
        if thermal.node_names != plant_nodes and scenario.controller.estimator.kind == "full-state":
            raise ScenarioError(
                f"controller.model's network has the nodes {list(thermal.node_names)}, not the "
                f"plant's {list(plant_nodes)}: the full-state estimator takes the plant's "
                "nodes as the model's; use controller.estimator.kind: kalman, which estimates "
                "the model's own from the measured rooms",
                key="controller.estimator.kind",
            )
        structure = replace(structure, thermal=thermal)
    tol = scenario.controller.prune_below
    if tol != 0:
        thermal, pruning = rc_network.pruned(structure.thermal, tol)
        if any(pruning.dropped.values()):
            log.info(
                "prediction model: entries below %g of their reference left out (%s)",
                tol,
                pruning.summary(),
            )
        structure = replace(structure, thermal=thermal)
    steps = scenario.stage_steps
    if steps is not None:  # controller.stages: a multi-rate window (hvacsim.mpc.stages)
        structure = replace(structure, stages=Stages(*steps, prune_below=tol))
    cfg = scenario.controller.reduction
    if cfg is None:
        return structure, None
    n = len(structure.thermal.node_names)
    if cfg.order is not None and cfg.order > n:
        raise ScenarioError(
            f"controller.reduction.order ({cfg.order}) exceeds the {n} states of the "
            "network it reduces",
            key="controller.reduction.order",
        )
    red = reduction.reduce_model(
        structure.thermal,
        input_ranges(scenario, structure),
        scenario.horizon_steps,
        order=cfg.order,
        tolerance_k=cfg.tolerance_k,
    )
    if cfg.tolerance_k is not None and red.order == n:
        log.warning(
            "controller.reduction.tolerance_k %g K: no order below the network's %d states "
            "meets it; the controller predicts with the full network",
            cfg.tolerance_k,
            n,
        )
    else:
        log.info("prediction model: %s", red.summary())
    return replace(structure, thermal=red.model), red


# the ranges of the reduced model's error bound (hvacsim.physics.reduction.InputRanges)
# that are not the scenario's own: the largest supply-to-room temperature difference [K]
# (13 °C supply air into a 31 °C room, or −14 °C outdoor air into a 31 °C room), the
# largest |T_out| [°C] and irradiance [W/m²]
ROOM_INPUT_SPAN_K = 45.0
OUTDOOR_TEMP_RANGE_C = 45.0
SOLAR_RANGE_W_M2 = 1200.0


def input_ranges(scenario: Scenario, structure: Structure) -> reduction.InputRanges:
    """Return the input ranges of a scenario's reduced model's error bound.

    Each zone's room input up to its most flow times :data:`ROOM_INPUT_SPAN_K`, the
    outdoor temperature and irradiance up to the module's constants, the internal gains
    up to the scenario's largest (its occupied and unoccupied levels, or its CSV's
    largest value) and each heat pump up to its capacity.
    """
    occ = scenario.occupancy
    if occ.internal_gain_w is not None:
        gains = max(occ.internal_gain_w.values())
    else:
        import pandas as pd

        assert occ.internal_gain_csv is not None  # the schema gives one of the two
        gains = float(pd.read_csv(occ.internal_gain_csv)["internal_gain_w"].max())
    hp = structure.heat_pumps
    return reduction.InputRanges(
        room_input_kg_s_k=structure.air_handler.flow_max_kg_s * ROOM_INPUT_SPAN_K,
        outdoor_temp_c=OUTDOOR_TEMP_RANGE_C,
        solar_w_m2=SOLAR_RANGE_W_M2,
        internal_gain_w=float(gains),
        heat_kw=None if hp is None else np.asarray(hp.capacity_kw, dtype=float),
    )


def predictive_parts(scenario: Scenario, structure: Structure) -> tuple[Structure, Estimator]:
    """Return what a model-based controller predicts with, and its estimator.

    The structure is :func:`prediction_model`'s; the estimator (:func:`make_estimator`)
    works on that structure's RC model (a reduced one's states: see
    :class:`hvacsim.estimators.ReducedStateEstimator`).
    """
    st, red = prediction_model(scenario, structure)
    return st, make_estimator(scenario, st, red)


def configured_solver(scenario: Scenario, extra_options: dict | None = None) -> Any:
    """Build the Ipopt solver that ``controller.solver`` configures.

    Parameters
    ----------
    scenario
        The validated scenario.
    extra_options
        Options under the configured ones (the linear MPC's constant-derivative flags).

    Raises
    ------
    ScenarioError
        If Ipopt refuses one of the options, naming its key.
    """
    from hvacsim.mpc.solver import IpoptSolver, SolverOptionError

    cfg = scenario.controller.solver
    try:
        return IpoptSolver(
            cfg.name,
            {**(extra_options or {}), **cfg.options},
            reuse_nlp=cfg.reuse_nlp,
            warm_options=cfg.warm_options,
            cold_options=cfg.cold_options,
        )
    except SolverOptionError as exc:
        where = exc.group
        given = exc.name in cfg.options or where != "options"
        key = f"controller.solver.{where}.{exc.name}" if given else "controller.solver"
        raise ScenarioError(str(exc), key=key) from None


def make_estimator(
    scenario: Scenario, structure: Structure, reduced: Reduction | None = None
) -> Estimator:
    """Build the estimator of ``controller.estimator`` on the controller's model.

    With a reduced model (``reduced``), the full-state estimator's node temperatures are
    mapped into the reduced states (:class:`~hvacsim.estimators.ReducedStateEstimator`),
    and the Kalman filter works on the reduced model, starting from the reduced state of
    a building at one temperature.
    """
    from hvacsim.estimators import FullStateEstimator, KalmanFilter, ReducedStateEstimator

    cfg = scenario.controller.estimator
    if cfg.kind == "full-state":
        if reduced is None:
            return FullStateEstimator()
        return ReducedStateEstimator(FullStateEstimator(), reduced)
    return KalmanFilter(
        structure,
        initial_std_k=cfg.initial_std_k,
        process_std_k=cfg.process_std_k,
        measurement_std_k=cfg.measurement_std_k,
        uniform_state=None
        if reduced is None
        else reduced.initial_state(np.ones(len(reduced.full_node_names))),
    )
