"""The :data:`DataFile` marker of the scenario keys that name data files.

It lives apart from :mod:`hvacsim.scenario` so that the components, whose parameters are
sections of the scenario schema (:mod:`hvacsim.components.pv`'s ``csv``), can mark their
own keys without importing the schema that imports them.
"""

from __future__ import annotations

from typing import Annotated

__all__ = ["DATA_FILE", "DataFile", "DataFileMarker"]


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
