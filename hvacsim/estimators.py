"""State estimators: from what the plant measures to the initial state of a controller's model.

A model-based controller predicts from the node temperatures of its RC model, but a plant
measures room temperatures (and the SOC); only a simulated RC plant can also report every
node. An estimator bridges the two. The controller calls :meth:`Estimator.estimate` at
the start of each step and :meth:`Estimator.applied` with the control it chose.

- :class:`FullStateEstimator` (``full-state``): the plant reports every node; take them.
  Exact when the plant is the controller's own RC network (the default).
- :class:`KalmanFilter` (``kalman``): a Kalman filter on the controller's RC model, for a
  plant that reports room temperatures only (a real building, EnergyPlus). The model is
  linear given the measured room temperatures: over the step after a measurement y the
  room input v = u∘(T_s − y) is known, so x⁺ = A x + B v + E d + w, y = C x + e, with
  process noise w ~ N(0, q² I) and measurement noise e ~ N(0, r² I). Where the zones have
  heat pumps, the heat of the control applied enters as well, + H q_h.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from hvacsim.physics import rc_network
from hvacsim.physics.reduction import Reduction
from hvacsim.system import Control, StepData, Structure

__all__ = ["Estimator", "FullStateEstimator", "KalmanFilter", "ReducedStateEstimator"]


@runtime_checkable
class Estimator(Protocol):
    """Turns a step's measurement into the model's initial state (node temperatures)."""

    def estimate(self, data: StepData) -> np.ndarray:
        """Return the model's node temperatures at the start of the step [°C]."""
        ...

    def applied(self, control: Control, data: StepData) -> None:
        """Tell the estimator the control applied over the step of ``data``."""
        ...

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return what the estimator carries to the next step, as arrays."""
        ...

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint`."""
        ...


class FullStateEstimator:
    """The plant measures every node of the model: the estimate is the measurement."""

    def estimate(self, data: StepData) -> np.ndarray:
        """Return the measured node temperatures [°C]."""
        nodes = data.measurement.node_temps_c
        if nodes is None:
            raise ValueError(
                "the plant reports room temperatures only; the controller needs an estimator "
                "of the other nodes (controller.estimator.kind: kalman)"
            )
        return np.array(nodes, dtype=float)

    def applied(self, control: Control, data: StepData) -> None:
        """Nothing to remember."""

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Nothing to carry."""
        return {}

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Nothing to restore."""


class ReducedStateEstimator:
    """Another estimator's node temperatures mapped into a reduced model's states.

    With ``controller.reduction`` the controller predicts with fewer states than the
    network has (:mod:`hvacsim.physics.reduction`); its initial state is the projection
    P x of the full estimate x, whose first entries are the rooms as estimated.

    Parameters
    ----------
    inner
        The estimator of the full network's node temperatures.
    reduction
        The reduction (its ``projection`` and the full network's node names).
    """

    def __init__(self, inner: Estimator, reduction: Reduction) -> None:
        self.inner = inner
        self.reduction = reduction

    def estimate(self, data: StepData) -> np.ndarray:
        """Return the reduced state of the inner estimate [°C for the rooms]."""
        full = self.inner.estimate(data)
        n = len(self.reduction.full_node_names)
        if full.shape != (n,):
            raise ValueError(
                f"the estimate has {full.size} node temperatures; the reduced model was made "
                f"from a network of {n} nodes"
            )
        return self.reduction.initial_state(full)

    def applied(self, control: Control, data: StepData) -> None:
        """Tell the inner estimator."""
        self.inner.applied(control, data)

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return the inner estimator's checkpoint."""
        return self.inner.checkpoint()

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Restore the inner estimator."""
        self.inner.restore(saved)


class KalmanFilter:
    """A Kalman filter of the node temperatures on the controller's RC model.

    Parameters
    ----------
    structure
        The controller's model (its RC network and air handlers).
    initial_temps_c
        The first estimate of every node [°C], or None for the mean of the first
        measured room temperatures at every node.
    initial_std_k
        Standard deviation of the first estimate's error [K].
    process_std_k
        q, standard deviation of the model's error in one step, every node [K].
    measurement_std_k
        r, standard deviation of a room temperature measurement's error [K].
    uniform_state
        The model's state of a building at 1 °C everywhere (for a reduced model, its
        projection of the full network's; None: every state 1, the nodes of a full
        network). The first estimate without ``initial_temps_c`` is the mean of the
        first measured room temperatures times this.
    """

    def __init__(
        self,
        structure: Structure,
        initial_temps_c: np.ndarray | None = None,
        initial_std_k: float = 2.0,
        process_std_k: float = 0.05,
        measurement_std_k: float = 0.1,
        uniform_state: np.ndarray | None = None,
    ) -> None:
        th = structure.thermal
        self.st = structure
        n, m = len(th.node_names), len(th.zone_names)
        self.q = process_std_k**2 * np.eye(n)
        self.r = measurement_std_k**2 * np.eye(m)
        self._initial = None if initial_temps_c is None else np.array(initial_temps_c, float)
        self._uniform = np.ones(n) if uniform_state is None else np.array(uniform_state, float)
        self._p0 = initial_std_k**2 * np.eye(n)
        self.x: np.ndarray | None = None  # the estimate after the last update [°C]
        self.p = self._p0.copy()  # its error covariance [K²]
        # the prediction of the next step: node temperatures [°C] and covariance [K²]
        self._pending: tuple[np.ndarray, np.ndarray] | None = None

    def estimate(self, data: StepData) -> np.ndarray:
        """Correct the prediction with the measured room temperatures.

        The first call starts from the initial estimate.
        """
        th = self.st.thermal
        y = np.asarray(data.measurement.room_temps_c, dtype=float)
        if self.x is None:
            prior = float(np.mean(y)) * self._uniform if self._initial is None else self._initial
            p_prior = self._p0
        else:
            if self._pending is None:
                raise RuntimeError("KalmanFilter.estimate called twice without applied()")
            prior, p_prior = self._pending
        c = th.c
        s = c @ p_prior @ c.T + self.r
        gain = np.linalg.solve(s, c @ p_prior).T  # P Cᵀ S⁻¹ (S and P symmetric)
        self.x = prior + gain @ (y - c @ prior)
        i_kc = np.eye(len(prior)) - gain @ c
        # Joseph form: stays symmetric and positive definite in floating point
        self.p = i_kc @ p_prior @ i_kc.T + gain @ self.r @ gain.T
        self._pending = None
        return self.x.copy()

    def applied(self, control: Control, data: StepData) -> None:
        """Predict the next step from the estimate, the control and the disturbance.

        The disturbance is the step's forecast (row 0 of the window); the control's heat
        pumps' heat (if any) enters through the model's heat input H.
        """
        if self.x is None:
            raise RuntimeError("KalmanFilter.applied called before estimate()")
        th = self.st.thermal
        v = self.st.air_handler.room_input(
            np.asarray(control.flow_kg_s, dtype=float),
            data.measurement.room_temps_c,
            data.disturbances[0, 0],
        )
        heat = None
        if th.h is not None:
            heat = np.zeros(len(th.zone_names)) if control.heat_kw is None else control.heat_kw
        x_next = rc_network.step_state(
            th, self.x, v, np.asarray(data.disturbances[0], dtype=float), heat
        )
        p_next = th.a @ self.p @ th.a.T + self.q
        self._pending = (x_next, p_next)

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return the estimate, its covariance and the pending prediction."""
        if self.x is None:
            return {}
        out = {"x": self.x.copy(), "p": self.p.copy()}
        if self._pending is not None:
            out["x_next"], out["p_next"] = (a.copy() for a in self._pending)
        return out

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint`."""
        if "x" in saved:
            self.x, self.p = np.array(saved["x"], float), np.array(saved["p"], float)
        if "x_next" in saved:
            self._pending = (np.array(saved["x_next"], float), np.array(saved["p_next"], float))
