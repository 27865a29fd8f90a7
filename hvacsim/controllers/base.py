"""The interface the closed loop relies on: every controller implements :class:`Controller`."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from hvacsim.system import Decision, StepData

__all__ = ["Controller"]


@runtime_checkable
class Controller(Protocol):
    """Maps a step's data to the step's control.

    The data are the measurement, the forecast of the window, prices and comfort bands.

    A controller reads nothing but its :class:`~hvacsim.system.StepData` at each step
    (and what it was configured with). Whatever it carries from one step to the next (a
    plan to warm-start from, an integral term, an estimator's state) it gives as arrays in
    :meth:`checkpoint` and takes back in :meth:`restore`, so that a resumed run continues
    exactly where it stopped.
    """

    def step(self, data: StepData) -> Decision:
        """Decide the step that ``data`` describes."""
        ...

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Return what the controller carries to the next step, as arrays."""
        ...

    def restore(self, saved: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`checkpoint` of a controller configured the same way."""
        ...
