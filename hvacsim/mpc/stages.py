"""A multi-rate prediction window: the first steps at the plant's step, the rest coarser.

With ``controller.stages`` the NL-EMPC's window of W plant steps is cut into S < W
*stages*: about ``fine_steps`` stages of one step, then stages of ``coarse_steps`` (the
last one shorter where the window ends inside one). The program then has S stages instead
of W, and a solve costs about S/W of one over the whole window at the plant's step.

The coarse stages start where the day's step count divides by ``coarse_steps`` (on the
hour, for hourly stages): the fine part runs from the window's start to the first such
step at least ``fine_steps`` ahead. As the window moves on, a coarse stage stays where it
is until the fine part reaches it, so the last plan's stages are this step's stages, whole:
the warm start carries them over as they are, and a warm solve takes as few iterations as
on the single-rate window. There are ``coarse_steps`` alignments, each a model of its own
(built at its first use); each step's solve starts from the multipliers of the step
before, on another alignment's model, mapped by time (:meth:`hvacsim.mpc.solver.NlpSession.
shift_from`; the multipliers of a stage's cost-carrying quantities scaled by the ratio of
the stages' lengths, :data:`hvacsim.mpc.model.PER_STEP`). Measured, 16 rooms, a reduced
model, W = 96, stages of 2 h / 1 h, 12 steps: the warm solves take 3-4 iterations, 11-33
with stages that move with the window.

Over a stage of n steps the controls are held: flows u, room input v, heat q_h and the
battery's power. With v and q_h held the RC network's n steps are exact::

    x_{k+1} = Aⁿ x_k + (Σ_{j<n} Aʲ B) v_k + (Σ_{j<n} Aʲ H) q_h,k + Σ_{j<n} A^{n−1−j} E d_{t_k+j}

(the forcing sums the plant-step disturbances, not their mean). What is approximate: the
room input v = u (T_sa − y) and the powers are those of the stage's start temperature and
mean outdoor temperature, prices, loads and PV are the stage's means (exact for the
energy bought when the power is held), and the comfort band is checked at the stage's
end, with the strictest limit of its steps, weighted by the number of steps that have it.
The plan is brought back to the plant's steps (:func:`hvacsim.mpc.model.expanded_plan`):
the controls held, the temperatures simulated step by step with the held v and q_h.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from hvacsim.physics.rc_network import DiscreteModel, pruned

__all__ = ["StageGrid", "Stages", "stage_model"]


@dataclass(frozen=True)
class Stages:
    """The rule that cuts a window into stages (``controller.stages``).

    Parameters
    ----------
    fine_steps
        Stages of one plant step at the window's start at least, ≥ 0 (the scenario asks
        for one or more).
    coarse_steps
        The length of each later stage in plant steps, ≥ 2 (the last may be shorter).
    prune_below
        The prediction model's pruning tolerance (``controller.prune_below``), applied to
        the matrices of a stage of several steps as to those of one.
    phase
        The window's first step modulo ``coarse_steps``, counted from the day's first
        step: the coarse stages start where that count is a multiple of
        ``coarse_steps`` (on the hour, for hourly stages), so that they stay where they
        are as the window moves on (:meth:`at`). The fine part is then ``fine_steps`` to
        ``fine_steps + coarse_steps − 1`` steps long.
    """

    fine_steps: int
    coarse_steps: int
    prune_below: float = 0.0
    phase: int = 0

    def __post_init__(self) -> None:
        """Refuse stages that are not a multi-rate window."""
        if self.fine_steps < 0 or self.coarse_steps < 2:
            raise ValueError(
                f"stages need fine_steps ≥ 0 and coarse_steps ≥ 2, got {self.fine_steps} "
                f"and {self.coarse_steps}"
            )

    def at(self, step_of_day: int | None) -> Stages:
        """Return these stages for a window that starts ``step_of_day`` steps into a day.

        None (not known): phase 0.
        """
        phase = 0 if step_of_day is None else int(step_of_day) % self.coarse_steps
        return self if phase == self.phase else replace(self, phase=phase)

    def grid(self, horizon_steps: int) -> StageGrid:
        """Return the stages of a window of ``horizon_steps`` plant steps."""
        fine = self.fine_steps + (-(self.phase + self.fine_steps)) % self.coarse_steps
        fine = min(fine, horizon_steps)
        full, part = divmod(horizon_steps - fine, self.coarse_steps)
        lengths = (1,) * fine + (self.coarse_steps,) * full + ((part,) if part else ())
        return StageGrid(lengths)


@dataclass(frozen=True)
class StageGrid:
    """The stages of one window: their lengths in plant steps, in order."""

    lengths: tuple[int, ...]

    @property
    def count(self) -> int:
        """S, the number of stages."""
        return len(self.lengths)

    @property
    def horizon_steps(self) -> int:
        """W, the plant steps the stages cover."""
        return int(sum(self.lengths))

    @cached_property
    def starts(self) -> np.ndarray:
        """The plant step at which each stage starts (S values, the first 0)."""
        return np.concatenate([[0], np.cumsum(self.lengths)[:-1]]).astype(int)

    @cached_property
    def boundaries(self) -> np.ndarray:
        """The plant step of each stage state 0…S (S + 1 values, the last W)."""
        return np.concatenate([[0], np.cumsum(self.lengths)]).astype(int)

    @property
    def fine_count(self) -> int:
        """Return the number of one-step stages at the window's start."""
        n = 0
        for length in self.lengths:
            if length != 1:
                break
            n += 1
        return n

    def mean(self, steps: np.ndarray) -> np.ndarray:
        """Each stage's mean of a W-long (first axis) array of step values."""
        steps = np.asarray(steps, dtype=float)
        return self.total(steps) / np.reshape(self.lengths, (-1,) + (1,) * (steps.ndim - 1))

    def total(self, steps: np.ndarray) -> np.ndarray:
        """Each stage's sum of a W-long (first axis) array of step values."""
        steps = np.asarray(steps, dtype=float)
        if steps.shape[0] != self.horizon_steps:
            raise ValueError(f"{steps.shape[0]} steps for stages over {self.horizon_steps}")
        return np.add.reduceat(steps, self.starts, axis=0)

    def states(self, states: np.ndarray) -> np.ndarray:
        """Return the stage states' rows of a (W+1)-long array of step states."""
        return np.asarray(states)[self.boundaries]

    def held(self, stages: np.ndarray) -> np.ndarray:
        """Hold a stage array (S along the first axis) over each stage's steps (W)."""
        return np.repeat(np.asarray(stages), self.lengths, axis=0)

    def forcing(self, a: np.ndarray, w_steps: np.ndarray) -> np.ndarray:
        """Each stage's Σ_{j<n} A^{n−1−j} w_{t+j}: the disturbances' forcing over its steps.

        ``w_steps`` (W × nodes) is the forcing E d of each plant step.
        """
        w_steps = np.asarray(w_steps, dtype=float)
        out = np.empty((self.count, w_steps.shape[1]))
        for s, (start, n) in enumerate(zip(self.starts, self.lengths, strict=True)):
            acc = w_steps[start]
            for j in range(1, n):
                acc = a @ acc + w_steps[start + j]
            out[s] = acc
        return out


def stage_model(model: DiscreteModel, steps: int, prune_below: float = 0.0) -> DiscreteModel:
    """Return the network over ``steps`` plant steps with its inputs held.

    A = Aⁿ, and B, E, H become Σ_{j<n} Aʲ B (and so on); the matrices are then pruned at
    ``prune_below`` as the one-step model is (:func:`hvacsim.physics.rc_network.pruned`).
    One step gives ``model`` itself.
    """
    if steps < 1:
        raise ValueError(f"a stage has at least one step, got {steps}")
    if steps == 1:
        return model
    a = np.asarray(model.a, dtype=float)
    power = np.eye(a.shape[0])
    series = np.zeros_like(a)  # Σ_{j<n} Aʲ
    for _ in range(steps):
        series += power
        power = power @ a
    out = replace(
        model,
        dt_s=model.dt_s * steps,
        a=power,
        b=series @ model.b,
        e=series @ model.e,
        h=None if model.h is None else series @ model.h,
    )
    if prune_below > 0:
        out = pruned(out, prune_below)[0]
    return out
