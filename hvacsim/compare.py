"""Several controllers on one scenario, side by side: ``hvacsim compare``.

Each controller runs the scenario with only ``controller.kind`` (and, for a
``<kind>-perfect`` / ``<kind>-noisy`` name, ``controller.forecast``) changed. The true
disturbances depend only on the scenario and ``forecast_error.seed``, never on the
controller, so every run sees the same weather, gains and loads; this is checked on the
traces afterwards. Outputs in the comparison folder DIR:

- ``DIR/<name>/``: each run's usual files (trace.csv, kpis.json, …);
- ``DIR/comparison.csv``: one row per controller: ``controller``, every kpis.json key
  (nested ones flattened with dots, e.g. ``solve_time_s.median``), ``rank`` (1 for the
  lowest ``adjusted_cost``), and the change against the thermostat:
  ``cost_saving_vs_thermostat`` [currency] = adjusted cost(thermostat) − adjusted cost,
  ``cost_saving_vs_thermostat_pct`` [%] = 100 × that / adjusted cost(thermostat), and
  ``discomfort_vs_thermostat_kh`` [K·h] = discomfort − discomfort(thermostat). They are
  empty when no thermostat is in the list. Costs are compared as ``adjusted_cost``, the
  energy cost with the energy each run leaves in the battery valued
  (:func:`hvacsim.kpis.battery_kpis`): controllers that end at different SOC would
  otherwise be credited with the energy they took from the battery for free;
- ``DIR/fig_comparison.png``: room temperature and purchased power of every controller.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, get_args

import numpy as np
import pandas as pd

from hvacsim.errors import HvacsimError, ScenarioError
from hvacsim.io import results
from hvacsim.io.tables import cell_text, flatten
from hvacsim.runner import RunResult, _writing, run_scenario
from hvacsim.scenario import PREDICTIVE_KINDS, ControllerConfig, Scenario, load_scenario

log = logging.getLogger(__name__)

COMPARISON_CSV = "comparison.csv"
COMPARISON_FIGURE = "fig_comparison.png"
REFERENCE = "thermostat"
KINDS: tuple[str, ...] = get_args(ControllerConfig.model_fields["kind"].annotation)
FORECASTS: tuple[str, ...] = get_args(ControllerConfig.model_fields["forecast"].annotation)
# the columns compared with the reference, and the truth every run must share
TRUTH_COLUMNS = ("outdoor_temp_c", "solar_w_m2", "internal_gain_w", "load_kw", "pv_kw")


class ControllerListError(HvacsimError, ValueError):
    """The --controllers list names an unknown controller or repeats one."""


@dataclass(frozen=True)
class Variant:
    """One entry of the list: a controller kind and, optionally, a forecast mode.

    forecast None keeps the scenario's ``controller.forecast``.
    """

    name: str
    kind: str
    forecast: str | None

    def overrides(self) -> list[str]:
        """Return the ``--set`` assignments that turn the scenario into this variant.

        A controller that predicts nothing (the thermostat) is compared without the
        scenario's prediction model and its reduction, which only an MPC has; every kind
        but the NL-EMPC without its multi-rate window (``controller.stages``).
        """
        out = [f"controller.kind={self.kind}"]
        if self.kind not in PREDICTIVE_KINDS:
            out += ["controller.model=null", "controller.reduction=null"]
        if self.kind != "nl-empc":
            out.append("controller.stages=null")
        if self.forecast is not None:
            out.append(f"controller.forecast={self.forecast}")
        return out


def _known() -> dict[str, tuple[str, str | None]]:
    """Every accepted name: the kinds, and each kind with a '-<forecast>' suffix."""
    out: dict[str, tuple[str, str | None]] = {k: (k, None) for k in KINDS}
    out.update({f"{k}-{f}": (k, f) for k in KINDS for f in FORECASTS})
    return out


def parse_controllers(text: str | Iterable[str]) -> list[Variant]:
    """Parse 'nl-empc,linear-mpc,thermostat,nl-empc-perfect' into variants, in order.

    Parameters
    ----------
    text
        The comma-separated list of ``--controllers``, or its names one by one.

    Returns
    -------
    list of Variant
        One per name, in the order given.

    Raises
    ------
    ControllerListError
        If the list is empty, names an unknown controller or repeats one.
    """
    names = text.split(",") if isinstance(text, str) else list(text)
    names = [n.strip() for n in names if n.strip()]
    known = _known()
    if not names:
        raise ControllerListError(
            f"--controllers: no controller given; expected a comma-separated list of "
            f"{', '.join(known)}"
        )
    out: list[Variant] = []
    for name in names:
        if name not in known:
            raise ControllerListError(
                f"--controllers: unknown controller {name!r}; expected a comma-separated "
                f"list of {', '.join(known)}"
            )
        if any(v.name == name for v in out):
            raise ControllerListError(f"--controllers: {name!r} is listed twice")
        out.append(Variant(name, *known[name]))
    return out


def comparison_table(kpis: dict[str, dict[str, Any]], reference: str | None) -> pd.DataFrame:
    """Tabulate the runs' KPIs and their change against the reference run.

    Parameters
    ----------
    kpis
        Each run's kpis.json, by controller name, in the order of the rows.
    reference
        The name of the run compared with (a thermostat), or None.

    Returns
    -------
    pandas.DataFrame
        One row per controller: ``controller``, the flattened KPIs and the columns
        ``rank`` (by ``adjusted_cost``, 1 the lowest), ``cost_saving_vs_thermostat``
        [currency], ``cost_saving_vs_thermostat_pct`` [%] and
        ``discomfort_vs_thermostat_kh`` [K·h] (see the module docstring); the last three
        are NaN without a reference.

    Raises
    ------
    KeyError
        If a run's KPIs lack ``adjusted_cost`` (kpis.json of an older hvacsim).
    """
    rows = []
    for name, k in kpis.items():
        if "adjusted_cost" not in k:
            raise KeyError(f"the KPIs of {name!r} have no adjusted_cost to compare")
        rows.append({"controller": name, **flatten(k)})
    df = pd.DataFrame(rows)
    cost, disc = df["adjusted_cost"].astype(float), df["thermal_discomfort_kh"].astype(float)
    df["rank"] = cost.rank(method="min").astype(int)
    if reference is not None:
        ref = df.index[df["controller"] == reference][0]
        c0, d0 = cost[ref], disc[ref]
        df["cost_saving_vs_thermostat"] = c0 - cost
        df["cost_saving_vs_thermostat_pct"] = 100.0 * (c0 - cost) / c0 if c0 != 0 else np.nan
        df["discomfort_vs_thermostat_kh"] = disc - d0
    else:
        for col in (
            "cost_saving_vs_thermostat",
            "cost_saving_vs_thermostat_pct",
            "discomfort_vs_thermostat_kh",
        ):
            df[col] = np.nan
    return df


def reference_of(variants: list[Variant]) -> str | None:
    """Pick the thermostat run that the others are compared with.

    Parameters
    ----------
    variants
        The controllers of the comparison.

    Returns
    -------
    str or None
        'thermostat' if listed, else the first thermostat variant, else None.
    """
    names = [v.name for v in variants]
    if REFERENCE in names:
        return REFERENCE
    return next((v.name for v in variants if v.kind == REFERENCE), None)


def _existing_outputs(out_dir: Path, variants: list[Variant]) -> list[Path]:
    found = [out_dir / f for f in (COMPARISON_CSV, COMPARISON_FIGURE) if (out_dir / f).exists()]
    for v in variants:
        found += [
            out_dir / v.name / f for f in results.OUTPUT_FILES if (out_dir / v.name / f).exists()
        ]
    return found


def check_same_truth(traces: dict[str, pd.DataFrame]) -> None:
    """Raise if the runs did not see identical true disturbances (a bug if so)."""
    names = list(traces)
    first = traces[names[0]]
    for name in names[1:]:
        t = traces[name]
        for col in TRUTH_COLUMNS:
            if not np.array_equal(first[col].to_numpy(float), t[col].to_numpy(float)):
                raise RuntimeError(
                    f"runs {names[0]!r} and {name!r} saw different true {col}; "
                    "the comparison would not be fair"
                )


@dataclass
class ComparisonResult:
    """What :func:`run_comparison` wrote.

    Attributes
    ----------
    out_dir
        The comparison folder.
    table
        The content of comparison.csv (:func:`comparison_table`).
    runs
        Each controller's run, by name.
    figure
        The path of fig_comparison.png.
    """

    out_dir: Path
    table: pd.DataFrame
    runs: dict[str, RunResult]
    figure: Path | None


def default_out_dir(scenario: Scenario) -> Path:
    """Return the comparison folder used without ``--out``: results/<name>-comparison."""
    return Path("results") / f"{scenario.name}-comparison"


def load_variants(
    path: Path | str, variants: list[Variant], overrides: Iterable[str] = ()
) -> dict[str, Scenario]:
    """Load and check each variant's scenario before anything runs.

    Each scenario is validated and its controller built once, as a check of the settings
    that only a controller checks (set-point, operating point).

    Parameters
    ----------
    path
        The scenario file.
    variants
        The controllers to compare.
    overrides
        ``--set`` assignments applied to every variant, before its own.

    Returns
    -------
    dict
        Each variant's :class:`~hvacsim.scenario.Scenario`, by name.

    Raises
    ------
    ScenarioError
        If a variant's scenario or controller settings are invalid (naming ``path``).
    """
    from hvacsim.controllers import make_controller
    from hvacsim.simulate import structure_of

    out = {}
    for v in variants:
        sc = load_scenario(path, [*overrides, *v.overrides()])
        try:
            make_controller(sc, structure_of(sc))
        except ScenarioError as exc:
            raise ScenarioError(exc.message, file=str(path), key=exc.key) from None
        out[v.name] = sc
    return out


def run_comparison(
    path: Path | str,
    variants: list[Variant],
    out_dir: Path | None = None,
    *,
    overrides: Iterable[str] = (),
    force: bool = False,
    plots: bool = True,
    on_run: Callable[[str, int, int], None] | None = None,
    on_done: Callable[[str, RunResult], None] | None = None,
) -> ComparisonResult:
    """Run ``variants`` on the scenario file ``path`` and write the comparison.

    Parameters
    ----------
    path
        The scenario file.
    variants
        The controllers to compare, in the order of the runs and of the table.
    out_dir
        The comparison folder; default :func:`default_out_dir`.
    overrides
        ``--set`` assignments applied to every variant (before its own).
    force
        Overwrite a previous comparison (only hvacsim's own files) in ``out_dir``.
    plots
        Draw each run's figures too (the comparison figure is always drawn).
    on_run
        Called as ``on_run(name, i, n)`` before run i (0-based) of n.
    on_done
        Called as ``on_done(name, result)`` after each run.

    Returns
    -------
    ComparisonResult
        The folder, the table, the runs and the figure.

    Raises
    ------
    OutputExistsError
        If ``out_dir`` holds a previous comparison and ``force`` is not set.
    """
    scenarios = load_variants(path, variants, list(overrides))
    first = scenarios[variants[0].name]
    out = Path(out_dir) if out_dir is not None else default_out_dir(first)
    # the folder is locked before anything in it is looked at or removed, and until the
    # comparison is written: a second comparison of it meanwhile is refused, naming us
    with _writing(out), results.FolderLock(out, what="comparison"):
        existing = _existing_outputs(out, variants)
        results.claim_out_dir(out, existing, force, "a comparison", show=4)
        for p in (out / COMPARISON_CSV, out / COMPARISON_FIGURE):
            p.unlink(missing_ok=True)
        return _compare(out, variants, scenarios, force, plots, on_run, on_done)


def _compare(
    out: Path,
    variants: list[Variant],
    scenarios: dict[str, Scenario],
    force: bool,
    plots: bool,
    on_run: Callable[[str, int, int], None] | None,
    on_done: Callable[[str, RunResult], None] | None,
) -> ComparisonResult:
    """Run the variants into the locked folder ``out`` and write the comparison."""
    first = scenarios[variants[0].name]
    runs: dict[str, RunResult] = {}
    for i, v in enumerate(variants):
        if on_run is not None:
            on_run(v.name, i, len(variants))
        log.info("comparison: running %s (%d of %d)", v.name, i + 1, len(variants))
        runs[v.name] = run_scenario(scenarios[v.name], out / v.name, force=force, plots=plots)
        if on_done is not None:
            on_done(v.name, runs[v.name])
    traces = {name: results.read_trace(r.out_dir / results.TRACE) for name, r in runs.items()}
    check_same_truth(traces)
    table = comparison_table({n: r.kpis for n, r in runs.items()}, reference_of(variants))
    # tables in a cell (kpis.json's monthly) as compact JSON, as in a sweep's summary.csv
    cells = table.map(lambda v: cell_text(v) if isinstance(v, list | dict) else v)
    results.write_atomic(out / COMPARISON_CSV, cells.to_csv(index=False))
    from hvacsim import plotting

    fig = plotting.comparison_figure(traces, tz=first.time.timezone, currency=first.tariff.currency)
    figure = plotting.save_figure(fig, out / COMPARISON_FIGURE)
    return ComparisonResult(out, table, runs, figure)
