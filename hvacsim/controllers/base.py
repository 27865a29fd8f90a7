"""What every controller returns, and the interface the closed loop relies on."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from hvacsim.mpc.problem import Plan, StepData
from hvacsim.plant import Control, PlantState


@dataclass(frozen=True)
class Decision:
    control: Control
    plan: Plan | None  # the solve's plan (None when it fell back)
    status: str  # 'optimal', 'acceptable', 'fallback-shifted-plan: …', 'fallback-safe-rule: …'
    iterations: int | None
    objective: float
    solve_time_s: float  # wall time of the whole controller step [s]
    solver_time_s: float  # wall time of the solver call alone [s]
    ipopt_time_s: float | None = None  # of which inside Ipopt, without model callbacks [s]
    retried_cold: bool = False  # the warm-started solve failed and was solved again cold

    @property
    def failed(self) -> bool:
        return self.status.startswith("fallback")


class Controller(Protocol):
    """Maps the measured state and the forecast of the window to the step's control.

    A controller that carries anything from one step to the next (a plan to warm-start
    from, an integral term) also has ``checkpoint() -> dict[str, numpy.ndarray]`` and
    ``restore(saved)``, so that a resumed run continues exactly where it stopped.
    """

    def step(self, state: PlantState, data: StepData) -> Decision: ...
