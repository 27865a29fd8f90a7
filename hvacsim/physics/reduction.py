"""Reduced-order prediction models: balanced truncation of the discretised RC network.

An MPC's work per step grows with the states of its model: a row of 16 rooms has 97 nodes.
The room temperatures, which are all the MPC's objective and constraints see, depend on
far fewer directions of the state: the response of the rooms to the inputs (each zone's
room input v = u ∘ (T_sa − y), the outdoor temperature, the irradiance, the internal
gains and the heat pumps' heat) is captured by a few states per room. Balanced truncation
keeps the states that are both well excited by the inputs and well seen in the rooms
(the largest Hankel singular values of the system scaled by its input ranges), in
square-root form: the controllability and observability gramians W_c, W_o of
(A, [B E H] diag(ranges), C), their factors W_c = L_c L_cᵀ, W_o = L_o L_oᵀ, the SVD
L_oᵀ L_c = U Σ Vᵀ, and the projection x_r = Σ_r^{-1/2} U_rᵀ L_oᵀ x, x ≈ L_c V_r Σ_r^{-1/2} x_r.

The reduced model keeps the form x⁺ = A x + B v + E d (+ H q_h) with the rooms as its
first states (its coordinates are changed so that C = [I 0]): the NL-EMPC's bilinear room
input u ∘ (T_sa − y) and its comfort constraints are written the same for either model.
The plant keeps the full network.

The order is chosen by a stated bound on the error of the rooms' prediction over the
controller's window (W steps), for inputs within their ranges (:class:`InputRanges`):

- the inputs' part is the window's peak-to-peak gain of the error system,
  max over rooms of Σ_{k<W} Σ_j |C A^k b_j − C_r A_r^k b_r,j| · range_j, which bounds the
  error for every input sequence within the ranges and is reached by one of them;
- the initial state's part: the reduced initial state is the least-squares fit of the
  full one's free response over the window, with the rooms exact (:attr:`Reduction.projection`);
  for initial states x₀ = c·1 + δ with |c| ≤ ``initial_level_c`` and |δ_i| ≤
  ``initial_spread_k`` the error of the free response is at most
  max_{j, room} (|c| · |R_j 1| + spread · Σ_i |R_j,i|), R_j = C A^j − C_r A_r^j P.

Their sum bounds the window's room prediction error from the same initial state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from hvacsim.physics.rc_network import DiscreteModel

__all__ = [
    "InputRanges",
    "Reduction",
    "balanced_truncation",
    "error_bound_k",
    "hankel_singular_values",
    "reduce_model",
]

# the reduced model's states after the rooms are named MODE_PREFIX + 1, 2, ...
MODE_PREFIX = "mode_"
# Hankel singular values below this fraction of the largest are round-off: no order
# reaches them (their states would be scaled by 1/√σ)
SINGULAR_FLOOR = 1e-12


@dataclass(frozen=True)
class InputRanges:
    """The magnitudes the error bound (and the balancing's input scaling) allows.

    Parameters
    ----------
    room_input_kg_s_k
        Per zone, the largest |v_z| = |u_z (T_sa,z − y_z)| [kg/s·K]: the most flow times
        the largest supply-to-room temperature difference.
    outdoor_temp_c
        The largest |T_out| [°C].
    solar_w_m2
        The largest irradiance [W/m²].
    internal_gain_w
        The largest internal gains [W].
    heat_kw
        Per zone, the heat pumps' largest heat [kW]; None where the model has no heat input.
    initial_level_c
        The largest common temperature of an initial state [°C].
    initial_spread_k
        How far each node of an initial state may lie from that common temperature [K].
    """

    room_input_kg_s_k: np.ndarray
    outdoor_temp_c: float
    solar_w_m2: float
    internal_gain_w: float
    heat_kw: np.ndarray | None = None
    initial_level_c: float = 40.0
    initial_spread_k: float = 5.0

    def input_scale(self, model: DiscreteModel) -> np.ndarray:
        """Return the ranges of the model's input columns [B | E | H], in that order."""
        d = [self.outdoor_temp_c, self.solar_w_m2, self.internal_gain_w]
        parts = [np.asarray(self.room_input_kg_s_k, dtype=float), np.asarray(d, dtype=float)]
        if model.h is not None:
            if self.heat_kw is None:
                raise ValueError("the model has a heat input but the ranges no heat_kw")
            parts.append(np.asarray(self.heat_kw, dtype=float))
        return np.concatenate(parts)


@dataclass(frozen=True)
class Reduction:
    """A reduced model, how to map a full state into it, and its error bound.

    Parameters
    ----------
    model
        The reduced model; its first states are the rooms (named as the zones), the others
        ``mode_1``, ``mode_2``, ...
    projection
        P (order × full states): the reduced initial state P x of a full state x. Its
        first rows select the rooms, so the reduced model starts from the rooms as they are.
    full_node_names
        The states of the model that was reduced.
    bound_k
        The stated bound on the rooms' prediction error over the window [K]: the sum of
        ``input_bound_k`` and ``initial_bound_k`` (module docstring).
    input_bound_k, initial_bound_k
        Its inputs' and its initial state's parts [K].
    horizon_steps
        The window the bound is over.
    hankel_singular_values
        All of the scaled system's, largest first; the order kept the first ``order``.
    """

    model: DiscreteModel
    projection: np.ndarray
    full_node_names: tuple[str, ...]
    bound_k: float
    input_bound_k: float
    initial_bound_k: float
    horizon_steps: int
    hankel_singular_values: np.ndarray

    @property
    def order(self) -> int:
        """The reduced model's number of states."""
        return len(self.model.node_names)

    def initial_state(self, full_state: np.ndarray) -> np.ndarray:
        """Return the reduced state of a full one (node temperatures [°C])."""
        return self.projection @ np.asarray(full_state, dtype=float)

    def summary(self) -> str:
        """Say what was kept, in one line."""
        return (
            f"balanced truncation: {self.order} of {len(self.full_node_names)} states; the "
            f"rooms' prediction over {self.horizon_steps} steps within {self.bound_k:.3g} K "
            f"(inputs {self.input_bound_k:.3g} K, initial state {self.initial_bound_k:.3g} K)"
        )


def _output_matrix(model: DiscreteModel) -> np.ndarray:
    m, n = len(model.zone_names), len(model.node_names)
    c = np.zeros((m, n))
    c[np.arange(m), model.zone_index] = 1.0
    return c


def _input_matrix(model: DiscreteModel) -> np.ndarray:
    cols = [model.b, model.e] if model.h is None else [model.b, model.e, model.h]
    return np.hstack(cols)


def _psd_factor(w: np.ndarray) -> np.ndarray:
    """Return a factor L with L Lᵀ = W of a symmetric positive semidefinite W."""
    vals, vecs = np.linalg.eigh(0.5 * (w + w.T))
    return vecs * np.sqrt(np.clip(vals, 0.0, None))


def hankel_singular_values(model: DiscreteModel, ranges: InputRanges) -> np.ndarray:
    """Return the Hankel singular values of the model scaled by its input ranges."""
    return _balancing(model, ranges)[1]


def _balancing(model: DiscreteModel, ranges: InputRanges):
    a = model.a
    if np.max(np.abs(np.linalg.eigvals(a))) >= 1.0:
        raise ValueError("balanced truncation needs a stable model (every |eigenvalue| < 1)")
    bs = _input_matrix(model) * ranges.input_scale(model)
    c = _output_matrix(model)
    lc = _psd_factor(sla.solve_discrete_lyapunov(a, bs @ bs.T))
    lo = _psd_factor(sla.solve_discrete_lyapunov(a.T, c.T @ c))
    u, s, vt = sla.svd(lo.T @ lc, lapack_driver="gesvd")
    return (u, vt, lc, lo), s


def _markov(a: np.ndarray, b: np.ndarray, c: np.ndarray, steps: int) -> np.ndarray:
    """C A^k B for k = 0 … steps − 1 (steps × outputs × inputs)."""
    out = np.empty((steps, c.shape[0], b.shape[1]))
    ca = c.copy()
    for k in range(steps):
        out[k] = ca @ b
        ca = ca @ a
    return out


def _observability(a: np.ndarray, c: np.ndarray, steps: int) -> np.ndarray:
    """C A^j for j = 0 … steps (steps + 1 × outputs × states)."""
    out = np.empty((steps + 1, c.shape[0], a.shape[0]))
    ca = c.copy()
    for j in range(steps + 1):
        out[j] = ca
        ca = ca @ a
    return out


class _FullResponse:
    """The full model's window responses, computed once for every order tried."""

    def __init__(self, model: DiscreteModel, ranges: InputRanges, steps: int) -> None:
        self.model, self.ranges, self.steps = model, ranges, steps
        self.scale = ranges.input_scale(model)
        self.c = _output_matrix(model)
        self.markov = _markov(model.a, _input_matrix(model) * self.scale, self.c, steps)
        self.obs = _observability(model.a, self.c, steps)

    def projection(self, reduced: DiscreteModel) -> np.ndarray:
        """Return P: the rooms exact, the rest the best fit of the free response over the window."""
        m = len(self.model.zone_names)
        o_full = self.obs.reshape(-1, self.obs.shape[2])
        o_red = _observability(reduced.a, _output_matrix(reduced), self.steps)
        o_red = o_red.reshape(-1, o_red.shape[2])
        rest = np.linalg.lstsq(o_red[:, m:], o_full - o_red[:, :m] @ self.c, rcond=None)[0]
        return np.vstack([self.c, rest])

    def bound(self, reduced: DiscreteModel, projection: np.ndarray) -> tuple[float, float]:
        """Return the inputs' and the initial state's parts of the bound [K]."""
        c_red = _output_matrix(reduced)
        if _input_matrix(reduced).shape[1] != len(self.scale):
            raise ValueError("the two models have different inputs")
        h_red = _markov(reduced.a, _input_matrix(reduced) * self.scale, c_red, self.steps)
        inputs = float(np.abs(self.markov - h_red).sum(axis=(0, 2)).max())
        r = self.obs - np.einsum(
            "jmr,rn->jmn", _observability(reduced.a, c_red, self.steps), projection
        )
        level = np.abs(r.sum(axis=2)) * self.ranges.initial_level_c
        spread = np.abs(r).sum(axis=2) * self.ranges.initial_spread_k
        return inputs, float((level + spread).max())


def error_bound_k(
    full: DiscreteModel,
    reduced: DiscreteModel,
    projection: np.ndarray,
    ranges: InputRanges,
    horizon_steps: int,
) -> tuple[float, float]:
    """Return the bound on the rooms' prediction error over a window (module docstring).

    Returns
    -------
    tuple[float, float]
        The inputs' part and the initial state's part [K].
    """
    return _FullResponse(full, ranges, horizon_steps).bound(reduced, projection)


def balanced_truncation(
    model: DiscreteModel, ranges: InputRanges, order: int, horizon_steps: int
) -> Reduction:
    """Reduce ``model`` to ``order`` states (module docstring).

    Parameters
    ----------
    model
        The discretised network; it must be stable.
    ranges
        The input ranges that scale the inputs and define the error bound.
    order
        The states kept, from the number of zones to the model's states.
    horizon_steps
        The window of the error bound and of the initial state's fit.

    Returns
    -------
    Reduction
        The reduced model, its projection and its bound.

    Raises
    ------
    ValueError
        If the order is out of range, or the model is unstable, or the rooms are not
        independent in the reduced coordinates.
    """
    full = _FullResponse(model, ranges, horizon_steps)
    return _truncate(full, order, *_balancing(model, ranges))


def _truncate(full: _FullResponse, order: int, factors, hsv) -> Reduction:
    model = full.model
    n, m = len(model.node_names), len(model.zone_names)
    if not m <= order <= n:
        raise ValueError(f"the order must be between the zones ({m}) and the states ({n})")
    if order == n:
        return _rooms_first(full, hsv)
    u, vt, lc, lo = factors
    if hsv[order - 1] <= SINGULAR_FLOOR * hsv[0]:
        raise ValueError(
            f"the scaled system has fewer than {order} states that matter (Hankel singular "
            f"value {order} is {hsv[order - 1] / hsv[0]:.1e} of the largest)"
        )
    s = hsv[:order] ** -0.5
    lift = lc @ vt[:order].T * s  # x ≈ lift x_b
    proj = (u[:, :order] * s).T @ lo.T  # x_b = proj x
    a_b = proj @ model.a @ lift
    c_b = _output_matrix(model) @ lift
    # coordinates whose first m entries are the rooms: rows C_b, then a basis of its kernel
    _, sv, c_vt = np.linalg.svd(c_b)
    if sv[-1] < 1e-10 * sv[0]:
        raise ValueError("the rooms are not independent in the reduced coordinates")
    t = np.vstack([c_b, c_vt[m:]])
    t_inv = np.linalg.inv(t)
    modes = tuple(f"{MODE_PREFIX}{i}" for i in range(1, order - m + 1))
    clash = set(modes) & set(model.zone_names)
    if clash:
        raise ValueError(f"zone names {sorted(clash)} clash with the reduced model's modes")
    reduced = DiscreteModel(
        node_names=tuple(model.zone_names) + modes,
        zone_names=tuple(model.zone_names),
        dt_s=model.dt_s,
        a=t @ a_b @ t_inv,
        b=t @ proj @ model.b,
        e=t @ proj @ model.e,
        c=np.hstack([np.eye(m), np.zeros((m, order - m))]),
        h=None if model.h is None else t @ proj @ model.h,
    )
    return _bounded(full, reduced, full.projection(reduced), hsv)


def _bounded(
    full: _FullResponse, reduced: DiscreteModel, projection: np.ndarray, hsv: np.ndarray
) -> Reduction:
    """Return the reduction of ``full`` to ``reduced``, with its bound."""
    inputs, initial = full.bound(reduced, projection)
    return Reduction(
        model=reduced,
        projection=projection,
        full_node_names=tuple(full.model.node_names),
        bound_k=inputs + initial,
        input_bound_k=inputs,
        initial_bound_k=initial,
        horizon_steps=full.steps,
        hankel_singular_values=hsv,
    )


def _rooms_first(full: _FullResponse, hsv: np.ndarray) -> Reduction:
    """Return the full model itself, its states reordered so that the rooms come first."""
    model = full.model
    room = list(model.zone_index)
    order = room + [i for i in range(len(model.node_names)) if i not in room]
    perm = np.eye(len(order))[order]
    names = tuple(model.node_names[i] for i in order)
    reduced = DiscreteModel(
        node_names=names,
        zone_names=tuple(model.zone_names),
        dt_s=model.dt_s,
        a=perm @ model.a @ perm.T,
        b=perm @ model.b,
        e=perm @ model.e,
        c=model.c @ perm.T,
        h=None if model.h is None else perm @ model.h,
    )
    return _bounded(full, reduced, perm, hsv)


def reduce_model(
    model: DiscreteModel,
    ranges: InputRanges,
    horizon_steps: int,
    *,
    order: int | None = None,
    tolerance_k: float | None = None,
) -> Reduction:
    """Reduce to a given order, or to the lowest whose bound is within a tolerance.

    Parameters
    ----------
    model, ranges, horizon_steps
        As :func:`balanced_truncation`.
    order
        The order; None: the lowest from the number of zones up whose
        :attr:`Reduction.bound_k` is at most ``tolerance_k``, found by bisection (the
        bound falls as the order grows).
    tolerance_k
        The bound to meet [K] when ``order`` is None.

    Returns
    -------
    Reduction
        The reduced model; if no lower order meets the tolerance, the full model itself
        with its rooms first (exact).

    Raises
    ------
    ValueError
        If neither or both of ``order`` and ``tolerance_k`` are given.
    """
    if (order is None) == (tolerance_k is None):
        raise ValueError("give exactly one of order and tolerance_k")
    factors, hsv = _balancing(model, ranges)
    full = _FullResponse(model, ranges, horizon_steps)
    if order is not None:
        return _truncate(full, order, factors, hsv)
    n, m = len(model.node_names), len(model.zone_names)
    # orders whose states all matter; the bound falls with the order: bisect
    top = m + int(np.count_nonzero(hsv[m - 1 : n - 1] > SINGULAR_FLOOR * hsv[0]))
    tried: dict[int, Reduction] = {}

    def meets(r: int) -> bool:
        if r not in tried:
            tried[r] = _truncate(full, r, factors, hsv)
        return tried[r].bound_k <= tol

    tol = float(tolerance_k)  # type: ignore[arg-type]
    if top <= m or not meets(top - 1):
        return _rooms_first(full, hsv)
    lo, hi = m, top - 1  # the lowest order that meets the tolerance lies in [lo, hi]
    while lo < hi:
        mid = (lo + hi) // 2
        if meets(mid):
            hi = mid
        else:
            lo = mid + 1
    return tried[lo] if lo in tried else _truncate(full, lo, factors, hsv)
