"""The battery: its parameters, state-of-charge update and MPC variables, per model.

Two models share one interface (:class:`Battery`) and differ in how power becomes stored
energy, ``stored_kw``; the state of charge then follows, for both::

    SOC⁺ = (1 − ν) SOC + stored_kw · τ / Q

- ``paper`` (:class:`PaperBattery`): stored_kw = ρ P_b for the net power P_b (> 0
  charging). The same factor multiplies charge and discharge, so on discharge the battery
  loses less than it delivers; it is kept because the source paper uses it.
- ``split`` (:class:`SplitBattery`): stored_kw = η_c P_ch − P_dis / η_d with P_ch,
  P_dis ≥ 0: losses in both directions, the physically right one.

The parameters are declared once, here, as the scenario's ``battery:`` section (a pydantic
model per battery model, chosen by its ``model`` key). Each class gives the numpy update
(:meth:`Battery.soc_next`, used by the plant), the limits a rule-based controller needs
(:meth:`Battery.charge_limit_kw`, :meth:`Battery.discharge_limit_kw`) and its part of an
MPC model (:meth:`Battery.add_to_model`, Pyomo; :meth:`Battery.start_values` and
:meth:`Battery.net_power_kw` for the values of its variables).

``battery.terminal`` (:class:`TerminalRule`) is the condition on the energy left in the
battery when the run ends: ``soc_min`` (the default: end at or above ``soc_initial``),
``value`` (a price on the stored energy in the MPC's objective) or ``none``. Its
``value_per_kwh`` (:meth:`Battery.value_per_kwh`) is also what the KPIs credit for each kWh
the run leaves in the battery beyond what it started with (docs/controllers.md).
"""

from __future__ import annotations

from typing import Annotated, Any, ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from hvacsim.errors import KeyedError
from hvacsim.fields import Efficiency, FiniteFloat, Fraction, NonNegFloat, PosFloat

__all__ = [
    "BATTERY_MODELS",
    "TERMINAL_RULES",
    "Battery",
    "PaperBattery",
    "SplitBattery",
    "TerminalRule",
    "split_net_power",
]

TERMINAL_RULES = ("none", "soc_min", "value")


def split_net_power(power_kw: float) -> tuple[float, float]:
    """Charge and discharge parts (both ≥ 0) of a net battery power [kW]."""
    return max(power_kw, 0.0), max(-power_kw, 0.0)


class TerminalRule(BaseModel):
    """The battery's condition at the end of the run (``battery.terminal``).

    A model-based controller plans each window up to its *terminal state*: the run's
    last state once the run's end lies inside the window, the window's last state before
    that. The rule acts on the SOC there:

    - ``soc_min`` (the default): a hard constraint SOC ≥ ``soc_min`` (default
      ``soc_initial``): the run ends with at least the energy it started with, so its
      cost is not lowered by spending a store it was given.
    - ``value``: the stored energy there is worth ``value_per_kwh`` per kWh, subtracted
      from the objective (a terminal cost); the run may end anywhere.
    - ``none``: nothing (the source paper's formulation: the energy left at the window's
      end is worth nothing to the plan).

    ``value_per_kwh`` is also the value of a kWh stored that the KPIs use under every rule
    (``adjusted_cost``); None there: the run's lowest price divided by the energy stored
    per kWh charged, the cheapest way to buy the energy back
    (:meth:`Battery.value_per_kwh`).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    rule: Literal["none", "soc_min", "value"] = Field(
        default="soc_min", description="terminal rule: none, soc_min or value"
    )
    soc_min: Fraction | None = Field(
        default=None,
        description="rule soc_min: the lowest SOC at the run's end [-]; null: soc_initial",
    )
    value_per_kwh: NonNegFloat | None = Field(
        default=None,
        description="value of a kWh stored [currency/kWh]: the MPC's terminal value (rule "
        "value, which needs it) and the KPIs' under every rule; null: the run's lowest "
        "price / the energy stored per kWh charged",
    )

    @model_validator(mode="after")
    def _keys(self) -> TerminalRule:
        if self.soc_min is not None and self.rule != "soc_min":
            raise KeyedError(
                "soc_min", f"soc_min applies to rule 'soc_min' only, not to rule '{self.rule}'"
            )
        if self.rule == "value" and self.value_per_kwh is None:
            raise KeyedError(
                "value_per_kwh",
                "rule 'value' needs value_per_kwh, the value of a kWh left in the battery "
                "[currency/kWh] (e.g. the price it would displace)",
            )
        return self


class Battery(BaseModel):
    """What every battery model has: capacity, SOC limits, power limits, self-discharge."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    model: str
    capacity_kwh: PosFloat = Field(description="Q_bat [kWh]")
    soc_initial: Fraction = Field(description="SOC at the start [-]")
    soc_min: Fraction = Field(0.0, description="E- [-]")
    soc_max: Fraction = Field(1.0, description="E+ [-]")
    charge_max_kw: NonNegFloat = Field(description="c_r [kW]")
    discharge_max_kw: NonNegFloat = Field(description="d_r [kW]")
    decay_per_step: Annotated[FiniteFloat, Field(ge=0, lt=1)] = Field(
        0.0, description="nu, self-discharge per step [-]"
    )
    terminal: TerminalRule = Field(
        default_factory=TerminalRule,
        description="condition on the SOC at the run's end (rule soc_min, value or none)",
    )

    # names of the MPC variables that hold its power (see add_to_model)
    POWER_VARIABLES: ClassVar[tuple[str, ...]] = ()

    @model_validator(mode="before")
    @classmethod
    def _own_keys(cls, data: Any) -> Any:
        """Name the keys that belong to another battery model as such."""
        if isinstance(data, dict):
            mine = set(cls.model_fields)
            others = {k for c in BATTERY_MODELS.values() for k in c.model_fields} - mine
            bad = sorted(others & set(data))
            if bad:
                model = data.get("model", cls.model_fields["model"].default)
                raise KeyedError(bad[0], f"{bad} do not apply to battery model '{model}'")
        return data

    @model_validator(mode="after")
    def _limits(self) -> Battery:
        if self.soc_min > self.soc_max:
            raise KeyedError(
                "soc_min", f"soc_min ({self.soc_min}) must not exceed soc_max ({self.soc_max})"
            )
        if not self.soc_min <= self.soc_initial <= self.soc_max:
            raise KeyedError(
                "soc_initial",
                f"soc_initial ({self.soc_initial}) must lie in [soc_min, soc_max] = "
                f"[{self.soc_min}, {self.soc_max}]",
            )
        end = self.terminal.soc_min
        if end is not None and not self.soc_min <= end <= self.soc_max:
            raise KeyedError(
                "terminal.soc_min",
                f"terminal.soc_min ({end}) must lie in [soc_min, soc_max] = "
                f"[{self.soc_min}, {self.soc_max}]",
            )
        return self

    # ------------------------------------------------------------ terminal rule
    def terminal_soc_min(self) -> float | None:
        """Return the lowest SOC the run may end at [-]; None unless the rule is ``soc_min``."""
        if self.terminal.rule != "soc_min":
            return None
        return self.soc_initial if self.terminal.soc_min is None else self.terminal.soc_min

    def terminal_in_model(self) -> bool:
        """Whether the terminal rule adds anything to an MPC model.

        Rule ``value`` does; rule ``soc_min`` only with a bound above E⁻ (``soc_min``), which
        every predicted SOC respects anyway; rule ``none`` does not.
        """
        target = self.terminal_soc_min()
        return self.terminal.rule == "value" or (target is not None and target > self.soc_min)

    def value_per_kwh(self, lowest_price_per_kwh: float) -> float:
        """Return the value of a kWh stored [currency/kWh].

        ``terminal.value_per_kwh`` if set; otherwise what buying the kWh back costs at
        the lowest price: ``lowest_price_per_kwh`` / :meth:`stored_per_charged`.
        """
        if self.terminal.value_per_kwh is not None:
            return float(self.terminal.value_per_kwh)
        return float(lowest_price_per_kwh) / self.stored_per_charged()

    def highest_soc_after(self, steps: int, dt_h: float) -> float:
        """Return the SOC reached from ``soc_initial`` by ``steps`` steps of charging at the limit.

        Each step charges at :meth:`charge_limit_kw` (full rate, cut at E⁺) [-].
        """
        soc = self.soc_initial
        for _ in range(steps):
            soc = self.soc_next(soc, self.charge_limit_kw(soc, dt_h), dt_h)
        return float(soc)

    # ------------------------------------------------------------------ physics
    def soc_after(self, soc: Any, stored_kw: Any, dt_h: float, steps: Any = 1) -> Any:
        """SOC⁺ = (1 − ν) SOC + stored_kw · τ / Q [-] (numbers, arrays or symbolic terms).

        Over ``steps`` steps with ``stored_kw`` held (a multi-rate window's stage):
        (1 − ν)ⁿ SOC + Σ_{j<n} (1 − ν)ʲ stored_kw · τ / Q, exactly.

        Parameters
        ----------
        soc
            SOC at the start of the step [-].
        stored_kw
            Power going into storage, after losses [kW].
        dt_h
            Step τ [h].
        steps
            n, the steps (an integer, or an array of them).
        """
        keep = 1.0 - self.decay_per_step
        if isinstance(steps, int) and steps == 1:
            return keep * soc + stored_kw * dt_h / self.capacity_kwh
        n = np.asarray(steps) if not isinstance(steps, int) else steps
        held = n if keep == 1.0 else (1.0 - keep**n) / (1.0 - keep)  # Σ_{j<n} (1 − ν)ʲ
        return keep**n * soc + stored_kw * held * dt_h / self.capacity_kwh

    def soc_next(self, soc: float, power_kw: float, dt_h: float) -> float:
        """SOC after a step at the net power ``power_kw`` (> 0 charging) [kW]."""
        raise NotImplementedError

    def charge_limit_kw(self, soc: float, dt_h: float) -> float:
        """Return the highest charge power of a step that keeps SOC⁺ ≤ E⁺ [kW]."""
        room_kwh = max(0.0, self.soc_max - (1.0 - self.decay_per_step) * soc) * self.capacity_kwh
        return float(min(self.charge_max_kw, room_kwh / (self.stored_per_charged() * dt_h)))

    def discharge_limit_kw(self, soc: float, dt_h: float) -> float:
        """Return the highest discharge power of a step that keeps SOC⁺ ≥ E⁻ [kW]."""
        stored_kwh = max(0.0, (1.0 - self.decay_per_step) * soc - self.soc_min) * self.capacity_kwh
        return float(min(self.discharge_max_kw, self.deliverable_kw(stored_kwh, dt_h)))

    def applied_kw(self, commanded_kw: float, soc: float, dt_h: float, demand_kw: float) -> float:
        """Return the net power the battery applies for a command (> 0 charging) [kW].

        A plant's battery keeps its limits whatever it is told: it charges at most
        :meth:`charge_limit_kw`, discharges at most :meth:`discharge_limit_kw`, and no more
        than the building draws without it (there is no export).

        Parameters
        ----------
        commanded_kw
            The controller's command [kW].
        soc
            SOC at the start of the step [-].
        dt_h
            Step τ [h].
        demand_kw
            What the building draws without the battery, HVAC + load − PV [kW].
        """
        applied = min(commanded_kw, self.charge_limit_kw(soc, dt_h))
        if applied < 0.0:
            most_kw = min(self.discharge_limit_kw(soc, dt_h), max(0.0, demand_kw))
            applied = max(applied, -most_kw)
        return float(applied)

    def stored_per_charged(self) -> float:
        """Energy stored per unit of energy charged [-]."""
        raise NotImplementedError

    def deliverable_kw(self, stored_kwh: float, dt_h: float) -> float:
        """Return the power that discharges ``stored_kwh`` in a step of ``dt_h`` hours [kW]."""
        raise NotImplementedError

    # ---------------------------------------------------------------- MPC model
    def add_to_model(
        self, mdl: Any, dt_h: float, stage_steps: tuple[int, ...] | None = None
    ) -> None:
        """Add the battery to an MPC model over the steps ``mdl.K`` and states ``mdl.J``.

        Declares the SOC ``soc[j]`` (bounded on the predicted states only: the measured
        SOC is what it is, held by ``initial_soc`` at the datum ``soc0``), the power
        variables, the expression ``pbat[k]`` (net power, > 0 charging) and the
        constraints ``soc_dynamics[k]``. With ``stage_steps`` (a multi-rate window,
        :mod:`hvacsim.mpc.stages`) step k lasts ``stage_steps[k]`` steps of ``dt_h`` with
        its power held: SOC⁺ = (1 − ν)ⁿ SOC + Σ_{j<n} (1 − ν)ʲ stored_kw · τ / Q, exact.

        Where the terminal rule adds something (:meth:`terminal_in_model`) also the datum
        ``wend[j]`` (1 at the window's terminal state, 0 elsewhere, over the states J1; see
        :meth:`terminal_weights`) and either the constraint ``terminal_soc``
        (Σ_j wend[j] soc[j] ≥ the terminal SOC, rule ``soc_min``) or the expression
        ``terminal_value`` (value_per_kwh · Q · Σ_j wend[j] soc[j], rule ``value``, which
        the objective subtracts).
        """
        import pyomo.environ as pyo

        from hvacsim.mpc.model import declare_datum

        declare_datum(mdl, "soc0")
        mdl.soc = pyo.Var(
            mdl.J,
            bounds=lambda _, j: (self.soc_min, self.soc_max) if j > 0 else (None, None),
            initialize=self.soc_min,
        )
        self._add_power(mdl)

        @mdl.Constraint(mdl.K)
        def soc_dynamics(b, k):
            n = 1 if stage_steps is None else stage_steps[k]
            return b.soc[k + 1] == self.soc_after(b.soc[k], self._stored_term(b, k), dt_h, n)

        @mdl.Constraint()
        def initial_soc(b):
            return b.soc[0] == b.soc0

        if not self.terminal_in_model():
            return
        rule = self.terminal.rule
        declare_datum(mdl, "wend", mdl.J1)

        def terminal_soc_of(b):
            return sum(b.wend[j] * b.soc[j] for j in b.J1)

        if rule == "soc_min":
            target = self.terminal_soc_min()

            @mdl.Constraint()
            def terminal_soc(b):
                return terminal_soc_of(b) >= target

        else:  # rule "value" (the schema requires its value_per_kwh)
            value = float(self.terminal.value_per_kwh or 0.0) * self.capacity_kwh

            @mdl.Expression()
            def terminal_value(b):
                return value * terminal_soc_of(b)

    def terminal_weights(self, horizon_steps: int, steps_to_end: int | None) -> np.ndarray:
        """Return ``wend``: 1 at the window's terminal state, 0 at the others (states 1…W).

        The terminal state is the run's end once it lies inside the window, the window's
        end before that: state min(W, ``steps_to_end``) (W where ``steps_to_end`` is None).

        Parameters
        ----------
        horizon_steps
            W, steps in the window.
        steps_to_end
            Steps from the window's first step to the run's end (≥ 1), or None.
        """
        j = horizon_steps if steps_to_end is None else min(horizon_steps, int(steps_to_end))
        if j < 1:
            raise ValueError(f"the run has ended ({steps_to_end} steps to its end)")
        out = np.zeros(horizon_steps)
        out[j - 1] = 1.0
        return out

    def _add_power(self, mdl: Any) -> None:
        raise NotImplementedError

    def _stored_term(self, b: Any, k: int) -> Any:
        raise NotImplementedError

    def start_values(self, net_power_kw: np.ndarray) -> dict[str, np.ndarray]:
        """Return the power variables' values for net powers ``net_power_kw`` [kW].

        Each value lies within its variable's bounds.
        """
        raise NotImplementedError

    def net_power_kw(self, values: dict[str, np.ndarray]) -> np.ndarray:
        """Net power (> 0 charging) [kW] from the values of the power variables."""
        raise NotImplementedError


class PaperBattery(Battery):
    """The source paper's model: one net power P_b and one efficiency ρ."""

    model: Literal["paper"] = Field("paper", description="battery model")
    efficiency: Efficiency = Field(0.95, description="rho [-]")

    POWER_VARIABLES: ClassVar[tuple[str, ...]] = ("pb",)

    def stored_kw(self, power_kw: Any) -> Any:
        """ρ P_b [kW]."""
        return self.efficiency * power_kw

    def soc_next(self, soc: float, power_kw: float, dt_h: float) -> float:
        """SOC after a step at the net power ``power_kw`` (> 0 charging) [kW]."""
        return self.soc_after(soc, self.stored_kw(power_kw), dt_h)

    def stored_per_charged(self) -> float:
        """ρ [-]."""
        return self.efficiency

    def deliverable_kw(self, stored_kwh: float, dt_h: float) -> float:
        """Return stored / (ρ τ) [kW]: the paper's ρ also divides what a discharge delivers."""
        return stored_kwh / (self.efficiency * dt_h)

    def _add_power(self, mdl: Any) -> None:
        import pyomo.environ as pyo

        mdl.pb = pyo.Var(mdl.K, bounds=(-self.discharge_max_kw, self.charge_max_kw), initialize=0.0)

        @mdl.Expression(mdl.K)
        def pbat(b, k):
            return b.pb[k]

    def _stored_term(self, b: Any, k: int) -> Any:
        return self.stored_kw(b.pb[k])

    def start_values(self, net_power_kw: np.ndarray) -> dict[str, np.ndarray]:
        """``pb`` at the net powers [kW], within ±its limits."""
        return {"pb": np.clip(net_power_kw, -self.discharge_max_kw, self.charge_max_kw)}

    def net_power_kw(self, values: dict[str, np.ndarray]) -> np.ndarray:
        """``pb`` [kW]."""
        return np.asarray(values["pb"], dtype=float)


class SplitBattery(Battery):
    """Separate charge and discharge powers with their own efficiencies η_c, η_d."""

    model: Literal["split"] = Field(description="battery model")
    charge_efficiency: Efficiency = Field(0.95, description="eta_c [-]")
    discharge_efficiency: Efficiency = Field(0.95, description="eta_d [-]")

    POWER_VARIABLES: ClassVar[tuple[str, ...]] = ("pch", "pdis")

    def stored_kw(self, charge_kw: Any, discharge_kw: Any) -> Any:
        """η_c P_ch − P_dis / η_d [kW]."""
        return self.charge_efficiency * charge_kw - discharge_kw / self.discharge_efficiency

    def soc_next(self, soc: float, power_kw: float, dt_h: float) -> float:
        """SOC after a step at the net power ``power_kw`` (> 0 charging) [kW]."""
        return self.soc_after(soc, self.stored_kw(*split_net_power(power_kw)), dt_h)

    def stored_per_charged(self) -> float:
        """η_c [-]."""
        return self.charge_efficiency

    def deliverable_kw(self, stored_kwh: float, dt_h: float) -> float:
        """η_d · stored / τ [kW]."""
        return stored_kwh * self.discharge_efficiency / dt_h

    def _add_power(self, mdl: Any) -> None:
        import pyomo.environ as pyo

        mdl.pch = pyo.Var(mdl.K, bounds=(0.0, self.charge_max_kw), initialize=0.0)
        mdl.pdis = pyo.Var(mdl.K, bounds=(0.0, self.discharge_max_kw), initialize=0.0)

        @mdl.Expression(mdl.K)
        def pbat(b, k):
            return b.pch[k] - b.pdis[k]

    def _stored_term(self, b: Any, k: int) -> Any:
        return self.stored_kw(b.pch[k], b.pdis[k])

    def start_values(self, net_power_kw: np.ndarray) -> dict[str, np.ndarray]:
        """``pch``/``pdis``: the positive and negative parts of the net powers [kW]."""
        return {
            "pch": np.clip(np.maximum(net_power_kw, 0.0), 0.0, self.charge_max_kw),
            "pdis": np.clip(np.maximum(-net_power_kw, 0.0), 0.0, self.discharge_max_kw),
        }

    def net_power_kw(self, values: dict[str, np.ndarray]) -> np.ndarray:
        """``pch − pdis`` [kW]."""
        return np.asarray(values["pch"], dtype=float) - np.asarray(values["pdis"], dtype=float)


BATTERY_MODELS: dict[str, type[Battery]] = {"paper": PaperBattery, "split": SplitBattery}
