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
"""

from __future__ import annotations

from typing import Annotated, Any, ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from hvacsim.errors import KeyedError
from hvacsim.fields import Efficiency, FiniteFloat, Fraction, NonNegFloat, PosFloat

__all__ = ["BATTERY_MODELS", "Battery", "PaperBattery", "SplitBattery", "split_net_power"]


def split_net_power(power_kw: float) -> tuple[float, float]:
    """Charge and discharge parts (both ≥ 0) of a net battery power [kW]."""
    return max(power_kw, 0.0), max(-power_kw, 0.0)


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
        return self

    # ------------------------------------------------------------------ physics
    def soc_after(self, soc: Any, stored_kw: Any, dt_h: float) -> Any:
        """SOC⁺ = (1 − ν) SOC + stored_kw · τ / Q [-] (numbers or Pyomo terms).

        Parameters
        ----------
        soc
            SOC at the start of the step [-].
        stored_kw
            Power going into storage, after losses [kW].
        dt_h
            Step τ [h].
        """
        return (1.0 - self.decay_per_step) * soc + stored_kw * dt_h / self.capacity_kwh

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

    def stored_per_charged(self) -> float:
        """Energy stored per unit of energy charged [-]."""
        raise NotImplementedError

    def deliverable_kw(self, stored_kwh: float, dt_h: float) -> float:
        """Return the power that discharges ``stored_kwh`` in a step of ``dt_h`` hours [kW]."""
        raise NotImplementedError

    # ---------------------------------------------------------------- MPC model
    def add_to_model(self, mdl: Any, dt_h: float) -> None:
        """Add the battery to an MPC model over the steps ``mdl.K`` and states ``mdl.J``.

        Declares the SOC ``soc[j]`` (bounded on the predicted states only: the measured
        SOC is what it is, held by ``initial_soc`` at the datum ``soc0``), the power
        variables, the expression ``pbat[k]`` (net power, > 0 charging) and the
        constraints ``soc_dynamics[k]``.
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
        keep = 1.0 - self.decay_per_step

        @mdl.Constraint(mdl.K)
        def soc_dynamics(b, k):
            return b.soc[k + 1] == keep * b.soc[k] + self._stored_term(b, k) * dt_h / (
                self.capacity_kwh
            )

        @mdl.Constraint()
        def initial_soc(b):
            return b.soc[0] == b.soc0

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
