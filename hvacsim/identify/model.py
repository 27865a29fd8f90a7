"""The RC network of ``controller.model.building``: another building than the plant's.

The file holds a building section (``hvacsim identify``'s identified.yaml, or a scenario
with a ``building`` key). Its nodes, resistances and c_a make the network the MPC predicts
with; the zones — their air handlers and heat pumps — stay the scenario's, as the
equipment is the plant's. The file's zones must be the scenario's, in the same order; its
nodes are its own (a 2R2C network per zone identified on the paper's building, say), and
plan.csv tabulates the plan under them. A network of other nodes than the plant's needs an
estimator of its own states (``controller.estimator.kind: kalman``;
:func:`hvacsim.controllers.prediction_model` says so).
"""

from __future__ import annotations

from pydantic import ValidationError

from hvacsim.errors import ScenarioError
from hvacsim.physics import rc_network

__all__ = ["model_network"]

KEY = "controller.model.building"


def model_network(path: str, plant_building) -> rc_network.ContinuousModel:
    """Return the network of the building in ``path`` with the plant's zones.

    Parameters
    ----------
    path
        The YAML file (resolved as every data file of the scenario).
    plant_building
        The scenario's :class:`hvacsim.scenario.BuildingConfig`.

    Returns
    -------
    rc_network.ContinuousModel
        The network, with the plant's zones (and heat pumps).

    Raises
    ------
    ScenarioError
        Naming the file and ``controller.model.building``: unreadable, not a valid
        building section, other zones than the scenario's, no node that a heat pump heats.
    """
    from hvacsim.scenario import BuildingConfig, read_yaml, validation_error

    raw, _ = read_yaml(path)
    section = raw["building"] if isinstance(raw, dict) and "building" in raw else raw
    if not isinstance(section, dict):
        raise ScenarioError(
            "expected a building section, or a mapping with the key building", file=path, key=KEY
        )
    try:
        model = BuildingConfig.model_validate(section)
    except ValidationError as exc:
        err = validation_error(exc, file=path, lines={}, model=BuildingConfig)
        raise ScenarioError(
            f"{KEY}: {err.message}", file=path, key=f"building.{err.key}" if err.key else KEY
        ) from None
    if list(model.zones) != list(plant_building.zones):
        raise ScenarioError(
            f"its zones {list(model.zones)} are not the scenario's {list(plant_building.zones)}: "
            "the controller commands the plant's zones; expected the same zones in the same "
            "order",
            file=path,
            key=KEY,
        )
    for z, zone in plant_building.zones.items():
        node = zone.heating.node if zone.heating is not None else None
        if node is not None and node not in model.nodes:
            raise ScenarioError(
                f"zone {z!r}'s heat pump heats node {node!r}, which is not a node of this "
                f"network (nodes {list(model.nodes)}); expected a network with that node",
                file=path,
                key=KEY,
            )
    merged = plant_building.model_copy(
        update={
            "nodes": model.nodes,
            "resistances_k_per_w": model.resistances_k_per_w,
            "cp_air_j_per_kg_k": model.cp_air_j_per_kg_k,
        }
    )
    return merged.network()
