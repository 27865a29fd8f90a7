"""Result tables: nested KPI dicts as flat columns, and values as the text of a cell.

comparison.csv and a sweep's summary.csv both name a nested kpis.json key by its dotted
path (``solve_time_s.median``); summary.csv and report.html both turn a KPI value into
a cell's text, each in its own :class:`CellStyle`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any


def flatten(d: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Flatten nested dicts to dotted keys: ``{"a": {"b": 1}}`` → ``{"a.b": 1}``.

    Parameters
    ----------
    d
        The nested mapping (e.g. a run's kpis.json); only dict values are descended
        into, an empty one leaves no key.
    prefix
        Put before every key of the result.

    Returns
    -------
    dict
        The leaves by dotted key, in the order of ``d``.
    """
    out: dict[str, Any] = {}
    for key, val in d.items():
        name = f"{prefix}{key}"
        if isinstance(val, dict):
            out.update(flatten(val, f"{name}."))
        else:
            out[name] = val
    return out


def _compact_json(value: Any) -> str:
    return json.dumps(value, separators=(",", ":"), default=str)


@dataclass(frozen=True)
class CellStyle:
    """How :func:`cell_text` writes each kind of value.

    Attributes
    ----------
    missing
        The text of None and of a NaN float.
    true, false
        The texts of the two booleans.
    real
        Formats a (finite or infinite) float.
    other
        Formats a value that is not None, a bool, a float, an int or a str.
    """

    missing: str
    true: str
    false: str
    real: Callable[[float], str]
    other: Callable[[Any], str]


CSV_STYLE = CellStyle(missing="", true="true", false="false", real=repr, other=_compact_json)
"""Machine-readable cells: floats in full precision (``repr`` reads back exactly), lists
and dicts as compact JSON."""


def cell_text(value: Any, style: CellStyle = CSV_STYLE) -> str:
    """Return the text of one table cell.

    Parameters
    ----------
    value
        A KPI or parameter value.
    style
        How None/NaN, booleans, floats and other values are written; ints and strings
        are always written as ``str`` does.

    Returns
    -------
    str
        The cell's text.
    """
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return style.missing
    if isinstance(value, bool):
        return style.true if value else style.false
    if isinstance(value, float):
        return style.real(value)
    if isinstance(value, int | str):
        return str(value)
    return style.other(value)
