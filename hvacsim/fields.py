"""The field types of the scenario schema: finite numbers and data-file paths.

Every float of a scenario (hvacsim.scenario and the component models that are its
sections, hvacsim.components.battery and .pv) is a :data:`FiniteFloat` or one of the
bounded types built on it, so that NaN and ±infinity (YAML ``.nan``, ``.inf``, ``1e400``)
are refused with the key that holds them instead of flowing into the simulation. A field
of type :data:`DataFile` names a data file. The types live apart from
:mod:`hvacsim.scenario` so that the components, whose parameters are sections of the
schema, can use them without importing the schema that imports them.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

__all__ = [
    "DATA_FILE",
    "DataFile",
    "DataFileMarker",
    "Efficiency",
    "FiniteFloat",
    "Fraction",
    "NonNegFloat",
    "PosFloat",
]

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


class DataFileMarker:
    """Mark of a scenario field whose value names a data file.

    The value is a path, relative to the scenario file in YAML and absolute once loaded.
    :func:`hvacsim.scenario.data_file_keys` finds the marked fields; the loader's and the
    sweep's path resolution, the sweep's scenario hash and the files sent to remote
    workers all follow it.
    """

    def __repr__(self) -> str:
        """Name the marker as it is imported."""
        return "DATA_FILE"


DATA_FILE = DataFileMarker()
DataFile = Annotated[str, DATA_FILE]
"""A path to a data file (CSV, EPW): give a field this type to make it one."""
