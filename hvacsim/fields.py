"""The number types of the scenario schema's fields: finite by construction.

Every float of a scenario (hvacsim.scenario and the component models that are its
sections, hvacsim.components.battery and .pv) is a :data:`FiniteFloat` or one of the
bounded types built on it, so that NaN and ±infinity (YAML ``.nan``, ``.inf``, ``1e400``)
are refused with the key that holds them instead of flowing into the simulation. The
types live apart from :mod:`hvacsim.scenario` so that the components can use them
without importing the schema that imports them.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

__all__ = ["Efficiency", "FiniteFloat", "Fraction", "NonNegFloat", "PosFloat"]

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
"""A float that is neither NaN nor infinite."""

PosFloat = Annotated[FiniteFloat, Field(gt=0)]
"""A finite float > 0."""

NonNegFloat = Annotated[FiniteFloat, Field(ge=0)]
"""A finite float ≥ 0."""

Fraction = Annotated[FiniteFloat, Field(ge=0, le=1)]
"""A finite float in [0, 1]."""

Efficiency = Annotated[FiniteFloat, Field(gt=0, le=1)]
"""A finite float in (0, 1]."""
