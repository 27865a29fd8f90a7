"""The sweep folder on disk: case folders and their done markers, summary.csv, table.md.

Only the process that holds the sweep folder's lock (:class:`hvacsim.io.results.FolderLock`,
taken by :func:`hvacsim.sweep.run_sweep`) writes here. A case folder ``DIR/cases/<id>/``
is *complete* once its marker ``done.json`` exists, holds the scenario hash of the case
and lists files that are all there with the recorded sizes.
The marker is removed first and written last (atomically), so a sweep killed at any
moment leaves either a complete folder or one that is run again.
"""

from __future__ import annotations

import csv
import io
import json
import logging
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hvacsim.io import results
from hvacsim.io.tables import cell_text, flatten
from hvacsim.sweep.spec import FIXED_COLUMNS, Case, PivotSpec, display

CASES = "cases"
DONE = "done.json"
ERROR = "error.txt"
SUMMARY = "summary.csv"
TABLE = "table.md"
FIGURE = "sweep.png"
LOG = "sweep.log"
SPEC_COPY = "sweep.yaml"
log = logging.getLogger(__name__)
_SAFE_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


def case_dir(out: Path, case_id: str) -> Path:
    """Return the folder of case ``case_id`` in the sweep folder ``out``."""
    return out / CASES / case_id


def read_done(folder: Path) -> dict[str, Any] | None:
    """Read the done marker of a case folder; None if it is missing or unreadable."""
    try:
        done = json.loads((folder / DONE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return done if isinstance(done, dict) else None


def complete(folder: Path, scenario_hash: str) -> dict[str, Any] | None:
    """Return the done marker if the case folder is complete for ``scenario_hash``.

    Parameters
    ----------
    folder
        The case folder.
    scenario_hash
        The hash of the case's scenario as the sweep has it now.

    Returns
    -------
    dict or None
        The marker, or None if it is missing, of another scenario, of a failed case, or
        lists a file that is missing or not of the recorded size.
    """
    done = read_done(folder)
    if done is None or done.get("scenario_hash") != scenario_hash or done.get("status") != "ok":
        return None
    files = done.get("files")
    if not isinstance(files, dict) or results.KPIS not in files:
        return None
    for name, size in files.items():
        try:
            if (folder / name).stat().st_size != size:
                return None
        except OSError:
            return None
    return done


def _clear(folder: Path) -> None:
    (folder / DONE).unlink(missing_ok=True)  # first: the folder is incomplete from here on
    for name in (*results.OUTPUT_FILES, ERROR):
        (folder / name).unlink(missing_ok=True)


def _safe(files: dict[str, bytes]) -> dict[str, bytes]:
    """Keep the files whose names are plain file names, logging the others.

    A worker's answer is not trusted to name paths outside the case folder.
    """
    out = {}
    for name, content in files.items():
        if _SAFE_NAME.match(name):
            out[name] = content
        else:
            log.warning("ignoring a result file named %r", name)
    return out


def write_case(
    folder: Path, files: dict[str, bytes], done: dict[str, Any], resolved_yaml: str
) -> None:
    """Replace a case folder's outputs by ``files`` and mark it complete.

    Parameters
    ----------
    folder
        The case folder; created if missing.
    files
        The run's output files by name, as the worker sent them; names that are not
        plain file names are left out.
    done
        The marker's content (scenario hash, status, …); the files and their sizes
        [bytes] are added.
    resolved_yaml
        The owner's text of the scenario, written as scenario.resolved.yaml (the
        worker's can name its own temporary copies of the data files).
    """
    folder.mkdir(parents=True, exist_ok=True)
    _clear(folder)
    files = {**_safe(files), results.RESOLVED: resolved_yaml.encode("utf-8")}
    for name, content in files.items():
        results.write_atomic(folder / name, content)
    marker = {**done, "files": {name: len(content) for name, content in sorted(files.items())}}
    results.write_json(folder / DONE, marker)


def write_failed_case(folder: Path, files: dict[str, bytes], error: str, tb: str) -> None:
    """Keep what a failed case wrote (run.log, a partial trace) and its error; no marker.

    Parameters
    ----------
    folder
        The case folder; created if missing.
    files
        What the run wrote, by name.
    error
        The error message.
    tb
        The traceback, written after the message in error.txt.
    """
    folder.mkdir(parents=True, exist_ok=True)
    _clear(folder)
    for name, content in _safe(files).items():
        results.write_atomic(folder / name, content)
    results.write_atomic(folder / ERROR, f"{error}\n\n{tb}".rstrip() + "\n")


def read_kpis(folder: Path) -> dict[str, Any]:
    """Read the kpis.json of a case folder."""
    return json.loads((folder / results.KPIS).read_text(encoding="utf-8"))


# ----------------------------------------------------------------------- summary
def summary_rows(
    cases: Sequence[Case],
    states: dict[str, dict[str, Any]],
    tag_names: Sequence[str],
    param_keys: Sequence[str],
) -> tuple[list[str], list[dict[str, Any]]]:
    """Build the columns and rows of summary.csv, one row per case in sweep order.

    Parameters
    ----------
    cases
        The sweep's cases.
    states
        By case id: status, error, kpis, wall_time_s [s], scenario_hash; a case without
        an entry is pending.
    tag_names
        The tags that get a column each.
    param_keys
        The swept parameters (dotted scenario keys) that get a column each.

    Returns
    -------
    tuple
        The column names (case_id, label, tags, parameters, status, error, the flattened
        KPIs, wall_time_s, scenario_hash) and the rows, as dicts by column.
    """
    kpi_cols: list[str] = []
    rows = []
    for c in cases:
        st = states.get(c.id, {})
        kpis = flatten(st.get("kpis") or {})
        for k in kpis:
            if k not in kpi_cols:
                kpi_cols.append(k)
        row: dict[str, Any] = {"case_id": c.id, "label": c.label}
        row.update({t: c.tags.get(t) for t in tag_names})
        row.update({k: display(c.params[k]) if k in c.params else None for k in param_keys})
        row.update(status=st.get("status", "pending"), error=st.get("error", ""))
        row.update(kpis)
        row.update(wall_time_s=st.get("wall_time_s"), scenario_hash=st.get("scenario_hash"))
        rows.append(row)
    taken = set(FIXED_COLUMNS) | set(tag_names) | set(param_keys)
    kpi_cols = [k for k in kpi_cols if k not in taken]
    columns = [
        "case_id",
        "label",
        *tag_names,
        *param_keys,
        "status",
        "error",
        *kpi_cols,
        "wall_time_s",
        "scenario_hash",
    ]
    return columns, rows


def write_summary(path: Path, columns: Sequence[str], rows: Sequence[dict[str, Any]]) -> None:
    """Write summary.csv atomically, floats in full precision (``repr``).

    Parameters
    ----------
    path
        The file.
    columns
        The columns, in order.
    rows
        The rows, as dicts by column; a missing column is an empty cell.
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow([cell_text(r.get(c)) for c in columns])
    results.write_atomic(path, buf.getvalue())


# ------------------------------------------------------------------------- pivot
def pivot_markdown(
    pivot: PivotSpec,
    rows: Sequence[dict[str, Any]],
    *,
    sweep_name: str,
) -> str:
    """Render table.md: ``pivot.metric`` by ``pivot.rows`` × ``pivot.columns``.

    The reference numbers (if any) are in a row below each of ours. A failed case reads
    'failed', a combination that no case has '–'.

    Parameters
    ----------
    pivot
        The sweep file's ``pivot`` section.
    rows
        The rows of summary.csv (:func:`summary_rows`).
    sweep_name
        The sweep's name, for the default title.

    Returns
    -------
    str
        The Markdown text.
    """

    def key(v: Any) -> str:
        return "" if v is None else display(v)

    row_vals = list(dict.fromkeys(key(r.get(pivot.rows)) for r in rows))
    col_vals = list(dict.fromkeys(key(r.get(pivot.columns)) for r in rows))
    cells: dict[tuple[str, str], str] = {}
    currencies = {r.get("currency") for r in rows if r.get("status") == "ok"}
    for r in rows:
        k = (key(r.get(pivot.rows)), key(r.get(pivot.columns)))
        v = r.get(pivot.metric)
        if r.get("status") != "ok":
            cells[k] = r.get("status") or "pending"
        elif isinstance(v, int | float) and not isinstance(v, bool):
            cells[k] = format(v, pivot.format)
        else:
            cells[k] = "" if v is None else display(v)
    title = pivot.title or f"{sweep_name}: {pivot.metric}"
    unit = ""
    if "cost" in pivot.metric and len(currencies) == 1 and None not in currencies:
        unit = f" ({next(iter(currencies))})"  # a cost in the runs' one currency
    intro = (
        f"`{pivot.metric}`{unit} of each case by `{pivot.rows}` (rows) and "
        f"`{pivot.columns}` (columns), from summary.csv"
    )
    if pivot.reference:
        name = pivot.reference.name
        intro += f"; each row '…, {name}' holds the reference numbers ({name})"
    out = [f"# {title}", "", intro + ".", ""]
    out.append("| " + " | ".join([pivot.rows, *col_vals]) + " |")
    out.append("|" + "---|" * (len(col_vals) + 1))
    for rv in row_vals:
        ours = [cells.get((rv, cv), "–") for cv in col_vals]
        out.append("| " + " | ".join([rv, *ours]) + " |")
        if pivot.reference and rv in pivot.reference.values:
            ref = pivot.reference.values[rv]
            theirs = [format(ref[cv], pivot.format) if cv in ref else "–" for cv in col_vals]
            out.append("| " + " | ".join([f"{rv}, {pivot.reference.name}", *theirs]) + " |")
    return "\n".join(out) + "\n"
