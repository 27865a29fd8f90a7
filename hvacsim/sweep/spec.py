"""Sweep files: read, validate and expand into cases (docs/sweeps.md).

A sweep file names a ``base`` scenario (a path relative to the sweep file, or an
inline mapping) and parameters by dotted key path, the same paths and YAML values as
``hvacsim run --set``. The parameter blocks ``cases`` (labelled lists of overrides),
``grid`` (Cartesian product), ``zip`` (same-length lists) and ``random`` (seeded
samples) are combined by Cartesian product, in that order. Every expanded case is
validated as a scenario by :func:`expand_cases` before anything runs.

Errors are :class:`SweepError` (a :class:`~hvacsim.errors.ScenarioError`): they name
the file, the key path and, where known, the YAML line.
"""

from __future__ import annotations

import contextlib
import copy
import datetime as _dt
import difflib
import hashlib
import itertools
import json
import logging
import math
import re
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hvacsim.errors import ScenarioError
from hvacsim.scenario import (
    Scenario,
    _line_index,
    assign,
    data_file_keys,
    parse_duration,
    read_yaml,
    resolve_data_paths,
    validate_data,
    value_at,
)

TOP_KEYS = (
    "name",
    "description",
    "base",
    "set",
    "cases",
    "grid",
    "zip",
    "random",
    "chain",
    "pivot",
    "plot",
)
CASE_KEYS = ("id", "label", "tags", "set")
RANDOM_KEYS = ("samples", "seed", "params")
DISTRIBUTIONS = ("uniform", "loguniform", "integers", "choice")
PIVOT_KEYS = ("rows", "columns", "metric", "format", "title", "reference")
PLOT_KEYS = ("x", "lines", "metric")
# columns of summary.csv that tags may not shadow
FIXED_COLUMNS = ("case_id", "label", "status", "error", "wall_time_s", "scenario_hash")
ID_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+=-]*$")
MAX_ID_LENGTH = 120
# bump when the hashed content changes meaning. 2: every data file (DataFile) is hashed
# by its contents, not only weather/loads/pv csv
HASH_FORMAT = 2


class SweepError(ScenarioError):
    """A sweep file (or a case it expands to) is malformed or invalid. When several
    cases are invalid, ``errors`` holds each one's error."""

    errors: list[SweepError]

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.errors = [self]


# --------------------------------------------------------------------- data types
@dataclass(frozen=True)
class Param:
    """One override: a dotted key path and its value, as in ``--set KEY=VALUE``."""

    key: str
    value: Any
    line: int | None = None  # line of the sweep file that gives the value


@dataclass(frozen=True)
class CaseDef:
    """One entry of ``cases:``."""

    id: str
    label: str
    tags: dict[str, Any]
    set: tuple[Param, ...]
    line: int | None


@dataclass(frozen=True)
class RandomSpec:
    """``random:``: ``samples`` draws of ``params`` from ``numpy.random.default_rng(seed)``."""

    samples: int
    seed: int
    params: dict[str, tuple[str, Any]]  # key -> (distribution, its arguments)
    lines: dict[str, int | None]


@dataclass(frozen=True)
class Reference:
    """Published numbers shown beside ours in table.md: ``values[row][column]``."""

    name: str
    values: dict[str, dict[str, float]]


@dataclass(frozen=True)
class PivotSpec:
    """table.md: ``metric`` of each case by ``rows`` × ``columns`` (summary columns)."""

    rows: str
    columns: str
    metric: str
    format: str = ".4g"
    title: str | None = None
    reference: Reference | None = None


@dataclass(frozen=True)
class PlotSpec:
    """sweep.png: ``metric`` against ``x``, one line per value of ``lines``."""

    x: str
    metric: str = "total_cost"
    lines: str | None = None


@dataclass(frozen=True)
class SweepSpec:
    """A parsed and structurally validated sweep file."""

    path: Path
    text: str
    name: str
    description: str
    base: dict[str, Any]  # raw scenario data, `set:` not yet applied, data paths absolute
    base_file: Path | None  # None: inline base
    base_text: str | None
    common: tuple[Param, ...]  # `set:`
    cases: tuple[CaseDef, ...] | None
    grid: dict[str, tuple[Param, ...]] | None
    zip: dict[str, tuple[Param, ...]] | None
    random: RandomSpec | None
    chain: bool
    pivot: PivotSpec | None
    plot: PlotSpec | None
    plot_disabled: bool = False
    lines: dict[tuple, int] = field(default_factory=dict, repr=False)

    @property
    def folder(self) -> Path:
        return self.path.resolve().parent

    def line(self, *path: Any) -> int | None:
        """Line of a key path of the sweep file (or of its nearest parent)."""
        for n in range(len(path), -1, -1):
            if path[:n] in self.lines:
                return self.lines[path[:n]]
        return None

    def varied_keys(self) -> list[str]:
        """Dotted keys set by cases, grid, zip or random, in order of first appearance."""
        keys: list[str] = []
        for c in self.cases or ():
            keys += [p.key for p in c.set]
        keys += list(self.grid or {}) + list(self.zip or {})
        keys += list(self.random.params) if self.random else []
        return list(dict.fromkeys(keys))

    def tag_names(self) -> list[str]:
        return list(dict.fromkeys(t for c in self.cases or () for t in c.tags))


@dataclass
class Case:
    """One expanded case: its id, label, parameters and validated scenario."""

    index: int
    id: str
    label: str
    tags: dict[str, Any]
    params: dict[str, Any]  # the varied parameters of this case (summary columns)
    own: tuple[Param, ...]  # overrides of this case, applied after `set:` (and any carry)
    scenario: Scenario
    spec: SweepSpec = field(repr=False)
    line: int | None = None

    def build(self, carry: Sequence[Param] = ()) -> Scenario:
        """The case's scenario; ``carry`` overrides are applied before the case's own
        (they replace the base's values, the case's own parameters win)."""
        return build_scenario(self.spec, [*carry, *self.own], case_id=self.id)

    def data(self, carry: Sequence[Param] = ()) -> dict[str, Any]:
        """The raw scenario data that :meth:`build` validates."""
        return build_data(self.spec, [*carry, *self.own], case_id=self.id)


# ------------------------------------------------------------------------ helpers
def _err(spec_path: Path | str, lines: dict, path: tuple, message: str) -> SweepError:
    line = None
    for n in range(len(path), -1, -1):
        if path[:n] in lines:
            line = lines[path[:n]]
            break
    key = ".".join(str(p) for p in path) or None
    return SweepError(message, file=str(spec_path), key=key, line=line)


def _unknown(found: str, allowed: Sequence[str]) -> str:
    close = difflib.get_close_matches(found, allowed, n=1)
    hint = f" — did you mean '{close[0]}'?" if close else ""
    return f"unknown key{hint} Expected one of: {', '.join(allowed)}"


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def apply_override(data: dict[str, Any], key: str, value: Any) -> None:
    """Set ``key`` (a dotted path) to a copy of ``value`` in raw scenario data, as ``--set``
    does (:func:`hvacsim.scenario.assign`)."""
    assign(data, key, copy.deepcopy(value))


def _check_key(spec_path: Path, lines: dict, where: tuple, key: Any) -> str:
    if not isinstance(key, str) or not key.strip():
        raise _err(spec_path, lines, where, f"expected a dotted key path, found {key!r}")
    parts = key.split(".")
    if not all(p.strip() == p and p for p in parts):
        raise _err(spec_path, lines, where, f"malformed key path {key!r}")
    return key


def display(value: Any) -> str:
    """A parameter value as text (summary.csv, labels, table.md): numbers and strings
    as they are, anything else as JSON (null, true, lists, mappings)."""
    if isinstance(value, str):
        return value
    if _is_number(value):
        return repr(float(value)) if isinstance(value, float) else str(value)
    if isinstance(value, _dt.date | _dt.datetime):
        return value.isoformat(sep=" ") if isinstance(value, _dt.datetime) else value.isoformat()
    return json.dumps(value, default=str, separators=(",", ":"))


def _slug(text: str, *, leading_dash: bool = False) -> str:
    """Text made safe for a folder name; ``leading_dash`` keeps a minus sign in front
    (a negative value inside an id)."""
    s = re.sub(r"-{2,}", "-", re.sub(r"[^A-Za-z0-9._+=-]+", "-", text))
    s = s.rstrip("-") if leading_dash and text.startswith("-") else s.strip("-")
    return s or "x"


def _canonical(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, default=str, separators=(",", ":"))


def _short_hash(obj: Any) -> str:
    return hashlib.sha256(_canonical(obj).encode()).hexdigest()[:8]


def short_keys(keys: Sequence[str]) -> dict[str, str]:
    """The shortest dotted suffix of each key that no other key ends with."""
    out = {}
    for k in keys:
        parts = k.split(".")
        for n in range(1, len(parts) + 1):
            cand = ".".join(parts[-n:])
            if not any(o != k and (o == cand or o.endswith("." + cand)) for o in keys):
                break
        out[k] = cand
    return out


# ------------------------------------------------------------------------ parsing
def _params_mapping(spec_path: Path, lines: dict, where: tuple, raw: Any) -> tuple[Param, ...]:
    """A mapping of dotted key -> value (``set:``)."""
    if not isinstance(raw, dict):
        raise _err(
            spec_path,
            lines,
            where,
            f"expected a mapping of dotted key paths to values, found {type(raw).__name__}",
        )
    return tuple(
        Param(_check_key(spec_path, lines, (*where, k), k), v, _line(lines, (*where, k)))
        for k, v in raw.items()
    )


def _line(lines: dict, path: tuple) -> int | None:
    for n in range(len(path), -1, -1):
        if path[:n] in lines:
            return lines[path[:n]]
    return None


def _value_list(spec_path: Path, lines: dict, where: tuple, raw: Any) -> list[Any]:
    """The values of one grid or zip parameter: a list, or ``{start, step, count}``."""
    if isinstance(raw, list):
        if not raw:
            raise _err(spec_path, lines, where, "expected at least one value")
        return raw
    if isinstance(raw, dict):
        if set(raw) != {"start", "step", "count"}:
            raise _err(
                spec_path,
                lines,
                where,
                "expected a list of values or a sequence {start, step, count}, "
                f"found the keys {sorted(raw)}",
            )
        count = raw["count"]
        if not isinstance(count, int) or isinstance(count, bool) or count < 1:
            raise _err(
                spec_path, lines, (*where, "count"), f"expected a positive integer, found {count!r}"
            )
        start, step = raw["start"], raw["step"]
        if _is_number(start) and _is_number(step):
            digits = 12
            return [round(start + i * step, digits) for i in range(count)]
        if isinstance(start, str | _dt.datetime | _dt.date) and isinstance(step, str):
            try:
                t0 = pd.Timestamp(start)
                dt = parse_duration(step)
            except (ValueError, TypeError) as exc:
                raise _err(spec_path, lines, where, f"bad time sequence: {exc}") from None
            if pd.isna(t0) or t0.tzinfo is not None:
                raise _err(
                    spec_path,
                    lines,
                    (*where, "start"),
                    f"expected a local time 'YYYY-MM-DD HH:MM', found {start!r}",
                )
            return [(t0 + i * dt).strftime("%Y-%m-%d %H:%M") for i in range(count)]
        raise _err(
            spec_path,
            lines,
            where,
            "a sequence needs numbers for start and step, or a local time "
            f"'YYYY-MM-DD HH:MM' and a duration such as '1d'; found {start!r} and {step!r}",
        )
    raise _err(
        spec_path,
        lines,
        where,
        "expected a list of values or a sequence {start, step, count}, "
        f"found {type(raw).__name__} (a fixed value belongs in 'set:')",
    )


def _parse_block(spec_path: Path, lines: dict, name: str, raw: Any) -> dict[str, tuple[Param, ...]]:
    if not isinstance(raw, dict) or not raw:
        raise _err(
            spec_path,
            lines,
            (name,),
            "expected a non-empty mapping of dotted key paths to lists of values",
        )
    out = {}
    for k, v in raw.items():
        _check_key(spec_path, lines, (name, k), k)
        vals = _value_list(spec_path, lines, (name, k), v)
        out[k] = tuple(
            Param(
                k, x, _line(lines, (name, k, i)) if isinstance(v, list) else _line(lines, (name, k))
            )
            for i, x in enumerate(vals)
        )
    if name == "zip":
        lengths = {k: len(v) for k, v in out.items()}
        if len(set(lengths.values())) > 1:
            raise _err(
                spec_path,
                lines,
                (name,),
                "zip lists must have the same length, found "
                + ", ".join(f"{k}: {n}" for k, n in lengths.items()),
            )
    return out


def _parse_cases(spec_path: Path, lines: dict, raw: Any) -> tuple[CaseDef, ...]:
    if not isinstance(raw, list) or not raw:
        raise _err(spec_path, lines, ("cases",), "expected a non-empty list of cases")
    out, seen = [], {}
    for i, c in enumerate(raw):
        where = ("cases", i)
        if not isinstance(c, dict):
            raise _err(
                spec_path,
                lines,
                where,
                f"expected a mapping with id, label, tags, set; found {type(c).__name__}",
            )
        for k in c:
            if k not in CASE_KEYS:
                raise _err(spec_path, lines, (*where, k), _unknown(str(k), CASE_KEYS))
        label = c.get("label")
        if label is not None and not isinstance(label, str):
            raise _err(spec_path, lines, (*where, "label"), f"expected text, found {label!r}")
        cid = c.get("id")
        if cid is None:
            if label is None:
                raise _err(spec_path, lines, where, "a case needs an 'id' or a 'label'")
            cid = _slug(label)
        if not isinstance(cid, str) or not ID_PATTERN.match(cid) or len(cid) > MAX_ID_LENGTH:
            raise _err(
                spec_path,
                lines,
                (*where, "id"),
                "a case id names its folder: letters, digits and . _ + = - (not first), "
                f"at most {MAX_ID_LENGTH} characters; found {cid!r}",
            )
        if cid.lower() in seen:
            raise _err(
                spec_path,
                lines,
                (*where, "id"),
                f"case id {cid!r} repeats case {seen[cid.lower()]} (ids must differ, "
                "also in letter case)",
            )
        seen[cid.lower()] = i
        tags = c.get("tags") or {}
        if not isinstance(tags, dict):
            raise _err(spec_path, lines, (*where, "tags"), "expected a mapping of name: value")
        for t, v in tags.items():
            if not isinstance(t, str) or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", t):
                raise _err(
                    spec_path,
                    lines,
                    (*where, "tags", t),
                    f"a tag name is a word (letters, digits, _), found {t!r}",
                )
            if t in FIXED_COLUMNS:
                raise _err(
                    spec_path,
                    lines,
                    (*where, "tags", t),
                    f"tag {t!r} would shadow the summary column of that name",
                )
            if isinstance(v, dict | list):
                raise _err(
                    spec_path,
                    lines,
                    (*where, "tags", t),
                    f"a tag value is a number or text, found {v!r}",
                )
        sets = _params_mapping(spec_path, lines, (*where, "set"), c.get("set") or {})
        out.append(
            CaseDef(cid, label if label is not None else cid, dict(tags), sets, _line(lines, where))
        )
    return tuple(out)


def _parse_random(spec_path: Path, lines: dict, raw: Any) -> RandomSpec:
    where = ("random",)
    if not isinstance(raw, dict):
        raise _err(spec_path, lines, where, "expected a mapping with samples, seed, params")
    for k in raw:
        if k not in RANDOM_KEYS:
            raise _err(spec_path, lines, (*where, k), _unknown(str(k), RANDOM_KEYS))
    n = raw.get("samples")
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise _err(
            spec_path, lines, (*where, "samples"), f"expected a positive integer, found {n!r}"
        )
    seed = raw.get("seed")
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise _err(
            spec_path,
            lines,
            (*where, "seed"),
            f"expected a non-negative integer seed (required: samples are reproducible), "
            f"found {seed!r}",
        )
    params = raw.get("params")
    if not isinstance(params, dict) or not params:
        raise _err(
            spec_path,
            lines,
            (*where, "params"),
            "expected a mapping of dotted key paths to {uniform|loguniform|integers: [lo, hi]} "
            "or {choice: [values]}",
        )
    out: dict[str, tuple[str, Any]] = {}
    line_of: dict[str, int | None] = {}
    for k, d in params.items():
        w = (*where, "params", k)
        _check_key(spec_path, lines, w, k)
        if not isinstance(d, dict) or len(d) != 1 or next(iter(d)) not in DISTRIBUTIONS:
            raise _err(
                spec_path,
                lines,
                w,
                "expected one of {uniform: [lo, hi]}, {loguniform: [lo, hi]}, "
                f"{{integers: [lo, hi]}}, {{choice: [values]}}; found {d!r}",
            )
        kind, args = next(iter(d.items()))
        if kind == "choice":
            if not isinstance(args, list) or not args:
                raise _err(spec_path, lines, w, "choice expects a non-empty list of values")
        else:
            ok = (
                isinstance(args, list)
                and len(args) == 2
                and all(_is_number(a) and math.isfinite(a) for a in args)
                and args[0] < args[1]
            )
            if kind == "integers":
                ok = ok and all(isinstance(a, int) for a in args)
            if kind == "loguniform":
                ok = ok and args[0] > 0
            if not ok:
                need = {
                    "uniform": "two finite numbers lo < hi",
                    "loguniform": "two numbers 0 < lo < hi",
                    "integers": "two integers lo < hi (both included)",
                }[kind]
                raise _err(spec_path, lines, w, f"{kind} expects {need}, found {args!r}")
        out[k] = (kind, args)
        line_of[k] = _line(lines, w)
    return RandomSpec(n, seed, out, line_of)


def _parse_pivot(spec_path: Path, lines: dict, raw: Any) -> PivotSpec:
    where = ("pivot",)
    if not isinstance(raw, dict):
        raise _err(spec_path, lines, where, "expected a mapping with rows, columns, metric")
    for k in raw:
        if k not in PIVOT_KEYS:
            raise _err(spec_path, lines, (*where, k), _unknown(str(k), PIVOT_KEYS))
    for k in ("rows", "columns", "metric"):
        if not isinstance(raw.get(k), str) or not raw[k]:
            raise _err(
                spec_path, lines, (*where, k), f"expected a column name, found {raw.get(k)!r}"
            )
    fmt = raw.get("format", ".4g")
    try:
        format(1.5, fmt)
    except (ValueError, TypeError):
        raise _err(
            spec_path,
            lines,
            (*where, "format"),
            f"expected a number format such as '.2f', found {fmt!r}",
        ) from None
    title = raw.get("title")
    if title is not None and not isinstance(title, str):
        raise _err(spec_path, lines, (*where, "title"), f"expected text, found {title!r}")
    ref = None
    if raw.get("reference") is not None:
        r = raw["reference"]
        w = (*where, "reference")
        if not isinstance(r, dict) or set(r) - {"name", "values"} or "values" not in r:
            raise _err(
                spec_path, lines, w, "expected a mapping {name, values: {row: {column: number}}}"
            )
        values: dict[str, dict[str, float]] = {}
        if not isinstance(r["values"], dict):
            raise _err(spec_path, lines, (*w, "values"), "expected {row: {column: number}}")
        for row, cols in r["values"].items():
            if not isinstance(cols, dict) or not all(_is_number(v) for v in cols.values()):
                raise _err(spec_path, lines, (*w, "values", row), "expected {column: number, ...}")
            values[display(row)] = {display(c): float(v) for c, v in cols.items()}
        ref = Reference(str(r.get("name", "reference")), values)
    return PivotSpec(raw["rows"], raw["columns"], raw["metric"], fmt, title, ref)


def _parse_plot(spec_path: Path, lines: dict, raw: Any) -> PlotSpec:
    where = ("plot",)
    if not isinstance(raw, dict):
        raise _err(spec_path, lines, where, "expected a mapping {x, lines, metric} or false")
    for k in raw:
        if k not in PLOT_KEYS:
            raise _err(spec_path, lines, (*where, k), _unknown(str(k), PLOT_KEYS))
    for k in PLOT_KEYS:
        v = raw.get(k)
        if v is not None and not (isinstance(v, str) and v):
            raise _err(spec_path, lines, (*where, k), f"expected a column name, found {v!r}")
    if not raw.get("x"):
        raise _err(spec_path, lines, (*where, "x"), "required key is missing")
    return PlotSpec(raw["x"], raw.get("metric") or "total_cost", raw.get("lines"))


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and structurally validate a sweep file (cases are checked by
    :func:`expand_cases`)."""
    path = Path(path)
    raw, text = read_yaml(path)
    lines = _line_index(text)
    if not isinstance(raw, dict):
        raise SweepError(
            f"expected a mapping of sweep keys at the top level, found {type(raw).__name__}",
            file=str(path),
        )
    for k in raw:
        if k not in TOP_KEYS:
            raise _err(path, lines, (k,), _unknown(str(k), TOP_KEYS))
    name = raw.get("name", path.stem)
    if not isinstance(name, str) or not name:
        raise _err(path, lines, ("name",), f"expected text, found {name!r}")
    description = raw.get("description", "")
    if not isinstance(description, str):
        raise _err(path, lines, ("description",), f"expected text, found {description!r}")

    # base scenario: a file relative to the sweep file, or an inline mapping
    if "base" not in raw:
        raise _err(path, lines, ("base",), "required key is missing: the scenario to sweep")
    b = raw["base"]
    folder = path.resolve().parent
    if isinstance(b, str):
        base_file = (folder / b).resolve()
        try:
            base, base_text = read_yaml(base_file)
        except ScenarioError as exc:
            raise SweepError(
                f"base scenario {b!r}: {exc}",
                file=str(path),
                key="base",
                line=_line(lines, ("base",)),
            ) from None
        if not isinstance(base, dict):
            raise SweepError(
                f"base scenario {b!r} is not a mapping of scenario keys",
                file=str(path),
                key="base",
                line=_line(lines, ("base",)),
            )
        base = copy.deepcopy(base)
        base.setdefault("name", base_file.stem)
        resolve_data_paths(base, base_file.parent)
    elif isinstance(b, dict):
        base_file, base_text = None, None
        base = copy.deepcopy(b)
        base.setdefault("name", name)
        resolve_data_paths(base, folder)
    else:
        raise _err(
            path,
            lines,
            ("base",),
            f"expected a scenario file path or an inline scenario mapping, found {b!r}",
        )

    common = _params_mapping(path, lines, ("set",), raw.get("set") or {})
    cases = _parse_cases(path, lines, raw["cases"]) if "cases" in raw else None
    grid = _parse_block(path, lines, "grid", raw["grid"]) if "grid" in raw else None
    zipped = _parse_block(path, lines, "zip", raw["zip"]) if "zip" in raw else None
    rnd = _parse_random(path, lines, raw["random"]) if "random" in raw else None

    # a key belongs to one block: the product would otherwise be ambiguous
    owner: dict[str, str] = {}
    blocks = [("grid", grid or {}), ("zip", zipped or {}), ("random", rnd.params if rnd else {})]
    for block, keys in blocks:
        for k in keys:
            if k in owner:
                raise _err(
                    path,
                    lines,
                    (block, k),
                    f"key {k!r} is also swept in '{owner[k]}'; a key belongs to one block",
                )
            owner[k] = block
    for i, c in enumerate(cases or ()):
        for p in c.set:
            if p.key in owner:
                raise _err(
                    path,
                    lines,
                    ("cases", i, "set", p.key),
                    f"key {p.key!r} is also swept in '{owner[p.key]}'",
                )
    for p in common:
        if p.key in owner:
            raise _err(
                path,
                lines,
                ("set", p.key),
                f"key {p.key!r} is also swept in '{owner[p.key]}'; a fixed value belongs "
                "in one place",
            )

    varied = set(owner) | {p.key for c in cases or () for p in c.set}
    for i, c in enumerate(cases or ()):
        for tag in c.tags:
            if tag in varied:
                raise _err(
                    path,
                    lines,
                    ("cases", i, "tags", tag),
                    f"tag {tag!r} has the name of a swept key: both would be the summary "
                    "column of that name",
                )
    chain = raw.get("chain", False)
    if not isinstance(chain, bool):
        raise _err(path, lines, ("chain",), f"expected true or false, found {chain!r}")
    pivot = _parse_pivot(path, lines, raw["pivot"]) if raw.get("pivot") is not None else None
    plot, plot_disabled = None, False
    if "plot" in raw:
        if raw["plot"] is False:
            plot_disabled = True
        else:
            plot = _parse_plot(path, lines, raw["plot"])
    return SweepSpec(
        path=path,
        text=text,
        name=name,
        description=description,
        base=base,
        base_file=base_file,
        base_text=base_text,
        common=common,
        cases=cases,
        grid=grid,
        zip=zipped,
        random=rnd,
        chain=chain,
        pivot=pivot,
        plot=plot,
        plot_disabled=plot_disabled,
        lines=lines,
    )


# ---------------------------------------------------------------------- expansion
@dataclass(frozen=True)
class _Part:
    id: str
    label: str
    params: tuple[Param, ...]
    tags: dict[str, Any] = field(default_factory=dict)
    line: int | None = None


def _value_parts(
    block: dict[str, tuple[Param, ...]], short: dict[str, str], rows: Iterable
) -> list[_Part]:
    out = []
    for row in rows:
        params = tuple(row)
        pid = "_".join(
            f"{short[p.key]}={_slug(display(p.value), leading_dash=True)}" for p in params
        )
        label = ", ".join(f"{short[p.key]}={display(p.value)}" for p in params)
        out.append(_Part(pid, label, params, line=params[0].line if params else None))
    return out


def _random_parts(r: RandomSpec, short: dict[str, str]) -> list[_Part]:
    rng = np.random.default_rng(r.seed)
    width = max(3, len(str(r.samples - 1)))
    out = []
    for i in range(r.samples):
        params = []
        for k, (kind, args) in r.params.items():
            if kind == "uniform":
                v: Any = float(rng.uniform(args[0], args[1]))
            elif kind == "loguniform":
                v = float(math.exp(rng.uniform(math.log(args[0]), math.log(args[1]))))
            elif kind == "integers":
                v = int(rng.integers(args[0], args[1], endpoint=True))
            else:
                v = copy.deepcopy(args[int(rng.integers(len(args)))])
            params.append(Param(k, v, r.lines[k]))
        shown = ", ".join(f"{short[p.key]}={_brief(p.value)}" for p in params)
        out.append(_Part(f"r{i:0{width}d}", f"r{i:0{width}d}: {shown}", tuple(params)))
    return out


def _brief(v: Any) -> str:
    return format(v, ".4g") if isinstance(v, float) else display(v)


def _unique_ids(parts: list[tuple[str, tuple[Param, ...]]]) -> list[str]:
    """Make generated ids unique and not too long: a colliding or long id gets a short
    hash of its parameters."""
    ids = []
    for pid, params in parts:
        if len(pid) > MAX_ID_LENGTH:
            pid = (
                pid[: MAX_ID_LENGTH - 9].rstrip("-_.")
                + "-"
                + _short_hash([(p.key, p.value) for p in params])
            )
        ids.append(pid)
    counts: dict[str, int] = {}
    for i in ids:
        counts[i.lower()] = counts.get(i.lower(), 0) + 1
    return [
        f"{i}-{_short_hash([(p.key, p.value) for p in params])}" if counts[i.lower()] > 1 else i
        for i, (_, params) in zip(ids, parts, strict=True)
    ]


@contextlib.contextmanager
def _quiet(logger: str) -> Iterator[None]:
    """Hold back a logger's INFO messages for the duration."""
    lg = logging.getLogger(logger)
    old = lg.level
    lg.setLevel(logging.WARNING)
    try:
        yield
    finally:
        lg.setLevel(old)


def build_data(spec: SweepSpec, overrides: Sequence[Param], *, case_id: str) -> dict[str, Any]:
    """The raw scenario data of a case (base + ``set:`` + ``overrides``, paths made
    absolute), not yet validated: what :func:`build_scenario` validates and what a worker
    validates again (so the worker's scenario is the owner's, whatever the YAML dump of a
    resolved scenario would round-trip to)."""
    data = copy.deepcopy(spec.base)
    applied = [*spec.common, *overrides]
    for p in applied:
        try:
            apply_override(data, p.key, p.value)
        except ScenarioError as exc:
            raise SweepError(
                f"case {case_id!r}: {exc.message}", file=str(spec.path), key=p.key, line=p.line
            ) from None
    data["name"] = case_id if "name" not in {p.key for p in applied} else data["name"]
    # the base's data paths are absolute already: a relative one comes from an override,
    # and is relative to the sweep file
    resolve_data_paths(data, spec.folder, relative_only=True)
    return data


def build_scenario(spec: SweepSpec, overrides: Sequence[Param], *, case_id: str) -> Scenario:
    """Base + ``set:`` + ``overrides``, validated; errors name the case and point at the
    sweep file's line when an override is at fault, else at the base scenario."""
    data = build_data(spec, overrides, case_id=case_id)
    applied = [*spec.common, *overrides]
    file = str(spec.base_file) if spec.base_file else str(spec.path)
    try:
        return validate_data(data, file=file, text=spec.base_text)
    except ScenarioError as exc:
        # the first problem, where it is; the case's others are counted (fix and re-run)
        first, *others = exc.message.split("\n  also: ")
        message = f"case {case_id!r}: {first}"
        if others:
            message += f" (and {len(others)} more problem{'s' if len(others) > 1 else ''})"
        culprit = _culprit(exc.key, applied)
        if culprit is not None:
            raise SweepError(message, file=str(spec.path), key=exc.key, line=culprit.line) from None
        if spec.base_file is None:  # inline base: the line is in the sweep file
            path = ("base", *(exc.key.split(".") if exc.key else ()))
            raise SweepError(
                message, file=str(spec.path), key=exc.key, line=spec.line(*path)
            ) from None
        raise SweepError(message, file=exc.file, key=exc.key, line=exc.line) from None


def _culprit(key: str | None, applied: Sequence[Param]) -> Param | None:
    """The override that an error at ``key`` is about (the last one that set it)."""
    if key is None:
        return None
    for p in reversed(applied):
        if key == p.key or key.startswith(p.key + ".") or p.key.startswith(key + "."):
            return p
    return None


def expand_cases(spec: SweepSpec, *, check_data: bool = True, max_errors: int = 8) -> list[Case]:
    """Every case of the sweep, in order, each validated as a scenario.

    With ``check_data`` the data each case names (CSV files, their coverage) is checked
    too, as ``hvacsim validate`` does. All invalid cases are reported in one
    :class:`SweepError` (the first ``max_errors`` of them).
    """
    keys = [*(spec.grid or {}), *(spec.zip or {}), *(spec.random.params if spec.random else {})]
    short = short_keys(keys)
    blocks: list[list[_Part]] = []
    if spec.cases:
        blocks.append([_Part(c.id, c.label, c.set, c.tags, c.line) for c in spec.cases])
    if spec.grid:
        blocks.append(_value_parts(spec.grid, short, itertools.product(*spec.grid.values())))
    if spec.zip:
        blocks.append(_value_parts(spec.zip, short, zip(*spec.zip.values(), strict=True)))
    if spec.random:
        blocks.append(_random_parts(spec.random, short))
    combos = list(itertools.product(*blocks)) if blocks else [()]

    raw = []
    for combo in combos:
        params = tuple(p for part in combo for p in part.params)
        pid = "__".join(part.id for part in combo) or "base"
        raw.append((pid, params))
    ids = _unique_ids(raw)  # user ids (checked unique) come out as they are

    if check_data:
        from hvacsim.profiles import build_profiles

    cases, errors = [], []
    for i, (combo, cid) in enumerate(zip(combos, ids, strict=True)):
        own = tuple(p for part in combo for p in part.params)
        tags: dict[str, Any] = {}
        for part in combo:
            tags.update(part.tags)
        label = "; ".join(part.label for part in combo) or "base"
        line = next((part.line for part in combo if part.line), None)
        try:
            sc = build_scenario(spec, own, case_id=cid)
            if check_data:
                try:
                    with _quiet("hvacsim.profiles"):  # its notes belong to the run's log
                        build_profiles(sc)
                except ScenarioError as exc:
                    raise SweepError(
                        f"case {cid!r}: {exc.message}", file=exc.file, key=exc.key, line=exc.line
                    ) from None
        except SweepError as exc:
            errors.append(exc)
            continue
        params = {p.key: p.value for p in own}
        cases.append(Case(i, cid, label, tags, params, own, sc, spec, line))
    if len(errors) == 1:
        raise errors[0]
    if errors:
        n = len(errors)
        listed = "\n".join(f"  {e}" for e in errors[:max_errors])
        if n > max_errors:
            listed += f"\n  … and {n - max_errors} more"
        err = SweepError(
            f"{n} of {len(combos)} cases are invalid; nothing was run:\n{listed}",
            file=str(spec.path),
        )
        err.errors = errors  # each case's error, with its file, key and line
        raise err
    return cases


# ------------------------------------------------------------------------ hashing
def scenario_hash(scenario: Scenario) -> str:
    """Return the SHA-256 of what a case simulates.

    That is the resolved scenario without its name and description, with each data file
    (every key of :func:`~hvacsim.scenario.data_file_keys`) named by the SHA-256 of its
    contents: moving a checkout does not change it, editing a data file does.
    """
    data = scenario.to_dict()
    data.pop("name", None)
    data.pop("description", None)
    for key, path in data_files(scenario).items():
        try:
            digest = "sha256:" + hashlib.sha256(Path(path).read_bytes()).hexdigest()
        except OSError:
            digest = "unreadable:" + path
        assign(data, key, digest)
    blob = json.dumps({"hash_format": HASH_FORMAT, "scenario": data}, sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()


def data_files(scenario: Scenario) -> dict[str, str]:
    """Return the data files a scenario reads: dotted key (``weather.epw``) -> path."""
    out = {}
    for key in data_file_keys():
        path = value_at(scenario, key)
        if isinstance(path, str):
            out[key] = path
    return out
