"""A whole run: closed loop, result files, log and figures in one folder."""

from __future__ import annotations

import contextlib
import errno
import logging
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hvacsim.checks import scenario_warnings
from hvacsim.errors import HvacsimError, ScenarioError
from hvacsim.io import results
from hvacsim.kpis import bill_kpis, boptest_kpis, compute_kpis
from hvacsim.report import REPORT, write_report
from hvacsim.scenario import (
    PREDICTIVE_KINDS,
    Scenario,
    data_file_keys,
    dump_scenario,
    parse_duration,
    value_at,
)
from hvacsim.simulate import ClosedLoop, StepRecord
from hvacsim.system import Measurement

log = logging.getLogger("hvacsim")

StepCallback = Callable[[dict[str, Any]], None]


def trace_row(rec: StepRecord, loop: ClosedLoop) -> dict[str, Any]:
    """Return one trace.csv row: states at the start of the step, the step's held powers.

    Parameters
    ----------
    rec
        The step as the loop recorded it.
    loop
        The loop that ran it (its profiles, structure and plant name the columns).

    Returns
    -------
    dict
        The row by trace.csv column: temperatures [°C], flows [kg/s], powers [kW], the
        price [currency/kWh], the step's cost [currency] and the solve's figures.
    """
    p = loop.profiles
    zones = loop.structure.thermal.zone_names
    k = rec.step
    row: dict[str, Any] = {
        "time": p.index[k].isoformat(),
        "step": k,
        "occupied": bool(p.occupied[k]),
        "temp_min_c": p.temp_min_c[k],
        "temp_max_c": p.temp_max_c[k],
    }
    for c in ("outdoor_temp_c", "solar_w_m2", "internal_gain_w"):
        row[c] = getattr(rec.truth, c)
        row[f"{c}_forecast"] = getattr(rec.forecast, c)
    for n, t in zip(loop.plant.node_names, recorded_temps_c(rec.measurement), strict=True):
        row[f"temp_{n}_c"] = float(t)
    applied = rec.applied  # the flows the plant applied (the command, within 1e-6 kg/s)
    u = rec.decision.control.flow_kg_s if applied is None else applied.flow_kg_s
    for z, name in enumerate(zones):
        row[f"flow_{name}_kg_s"] = float(u[z])
        row[f"supply_temp_{name}_c"] = (
            float(applied.supply_temp_c[z])
            if applied is not None and applied.supply_temp_c is not None
            else float("nan")
        )
        row[f"heat_{name}_kw"] = (
            float(applied.heat_kw[z])
            if applied is not None and applied.heat_kw is not None
            else 0.0
        )
        row[f"comfort_violation_{name}_k"] = float(rec.comfort_violation_k[z])
    reported = plant_sensible_kw(loop, k)
    if reported is not None:
        for name, q in zip(zones, reported, strict=True):
            row[results.zone_plant_sensible_column(name)] = float(q)
    m = rec.meter
    row.update(
        fan_power_kw=m.fan_power_kw,
        chiller_power_kw=m.chiller_power_kw,
        heating_power_kw=m.heating_power_kw,
        hvac_power_kw=m.hvac_power_kw,
        cooling_thermal_kw=m.cooling_kw,
        load_kw=m.load_kw,
        load_kw_forecast=rec.forecast.load_kw,
        pv_kw=m.pv_kw,
        pv_kw_forecast=rec.forecast.pv_kw,
        battery_power_kw=m.battery_power_kw,
        battery_power_kw_commanded=rec.decision.control.battery_power_kw,
        soc=rec.measurement.soc if rec.measurement.soc is not None else float("nan"),
        grid_power_kw=m.grid_power_kw,
        pv_curtailed_kw=m.pv_curtailed_kw,
        price_per_kwh=rec.price_per_kwh,
        cost=rec.cost,
        objective=rec.decision.objective,
        solve_time_s=rec.decision.solve_time_s,
        solver_time_s=rec.decision.solver_time_s,
        ipopt_time_s=rec.decision.ipopt_time_s,
        solver_status=rec.decision.status,
        solver_retried_cold=rec.decision.retried_cold,
        iterations=rec.decision.iterations,
    )
    return row


def plant_sensible_kw(loop: ClosedLoop, step: int) -> np.ndarray | None:
    """Return the sensible rate the plant reports it gave each zone over ``step`` [kW].

    A plant that simulates its air system itself (the EnergyPlus plant) offers
    ``reported_sensible_kw(step)``: trace.csv records it as ``plant_sensible_<zone>_kw``,
    a cross-check of the flows and temperatures hvacsim's meters use. None for a plant
    without one (the RC plant, whose trace has no such column).
    """
    reported = getattr(loop.plant, "reported_sensible_kw", None)
    return None if reported is None else np.asarray(reported(step), dtype=float)


def recorded_temps_c(m: Measurement) -> np.ndarray:
    """Return the temperatures that trace.csv records [°C].

    They are every node's where the plant reports them, the rooms' otherwise (the
    plant's ``node_names`` name them).
    """
    return m.node_temps_c if m.node_temps_c is not None else m.room_temps_c


@dataclass
class RunResult:
    """A finished run: its folder and its KPIs (as kpis.json holds them).

    ``completed`` names the outputs that a resume of a run killed after its last step
    wrote without simulating again (figures, report.html); empty for a run that ran.
    """

    out_dir: Path
    kpis: dict[str, Any]
    completed: tuple[str, ...] = ()


class _RunLog(logging.FileHandler):
    """run.log's handler: a record it cannot write (a full disk) is left out silently.

    logging's default prints a traceback on stderr for each such record; the run's next
    write into its folder fails too, and :func:`_writing` reports that once, clearly.
    """

    def handleError(self, record: logging.LogRecord) -> None:  # noqa: N802 - logging's name
        """Leave the record out (see the class)."""


def _file_logger(path: Path, append: bool = False) -> logging.Handler:
    """Return a handler that writes hvacsim's log records of INFO and up to ``path``."""
    handler = _RunLog(path, mode="a" if append else "w", encoding="utf-8")
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
    handler.setLevel(logging.INFO)
    return handler


@contextlib.contextmanager
def _logging_to(path: Path, append: bool):
    """Write hvacsim's log records of INFO and up to ``path`` (run.log) while inside."""
    handler = _file_logger(path, append=append)
    root = logging.getLogger("hvacsim")
    root.addHandler(handler)
    old_level = root.level
    root.setLevel(min(old_level or logging.INFO, logging.INFO))
    try:
        yield
    finally:
        root.removeHandler(handler)
        root.setLevel(old_level)
        handler.close()


# the errors of a file system that cannot take more: the run's files so far are kept
_FULL = (errno.ENOSPC, getattr(errno, "EDQUOT", errno.ENOSPC), errno.EFBIG)


def output_error(out: Path, exc: OSError) -> ScenarioError:
    """Return the error of a run whose folder ``out`` could not be made or written.

    Parameters
    ----------
    out
        The run's folder (``--out`` or results/<name>).
    exc
        What the operating system said.

    Returns
    -------
    ScenarioError
        Naming the file (or folder) that could not be written and why, and what the
        user can do: free space and resume (the folder keeps every complete step), or
        pick another folder.
    """
    where = exc.filename if exc.filename is not None else out
    reason = exc.strerror or str(exc)
    if exc.errno in _FULL:
        if (out / results.KPIS).exists():
            then = (
                f"free space, then write the missing figures and report with `hvacsim run "
                f"--resume {out}` (or `hvacsim plot {out}` and `hvacsim report {out}`)"
            )
        elif (out / results.CHECKPOINT).exists():
            then = f"free space, then continue the run with `hvacsim run --resume {out}`"
        else:
            then = "free space and run it again (--force), or pick another folder with --out"
        return ScenarioError(f"cannot write the run's files ({reason}); {then}", file=str(where))
    return ScenarioError(
        f"cannot write the run's files ({reason}); expected a folder that hvacsim can make "
        "and write: pick another one with --out",
        file=str(where),
    )


@contextlib.contextmanager
def _writing(out: Path) -> Iterator[None]:
    """Report an OSError raised while the folder ``out`` is made or written as a ScenarioError.

    Raises
    ------
    ScenarioError
        From :func:`output_error`.
    """
    try:
        yield
    except HvacsimError:
        raise
    except OSError as exc:
        raise output_error(out, exc) from None


def run_scenario(
    scenario: Scenario,
    out_dir: Path,
    *,
    force: bool = False,
    plots: bool = True,
    on_step=None,
    resume: bool = False,
) -> RunResult:
    """Simulate ``scenario`` and write every output into ``out_dir``.

    The folder is locked (:class:`hvacsim.io.results.FolderLock`) from before anything
    in it is touched until the run ends, however it ends: a second run, ``force`` or
    resume of the folder meanwhile is refused.

    Parameters
    ----------
    scenario
        The validated scenario.
    out_dir
        The run's folder: scenario.resolved.yaml, trace.csv, plan.csv, kpis.json, the
        log, the figures and report.html.
    force
        Overwrite a folder that holds an earlier run (else that is an error).
    plots
        Draw the figures.
    on_step
        Called with each trace row (a dict) as it is written; None: nothing is.
    resume
        Continue the interrupted run in ``out_dir`` from its checkpoint (written after
        every step) instead of starting afresh; see :func:`resume_run`.

    Returns
    -------
    RunResult
        The folder and the run's KPIs.

    Raises
    ------
    ScenarioError
        If a data file or a setting refuses the scenario (before any output is
        written).
    SolverUnavailableError
        If the configured solver cannot be loaded (before any output is written).
    OutputExistsError
        If ``out_dir`` holds an earlier run and ``force`` is not set, or another process
        is writing it (the message names its PID).
    ScenarioError
        Also if ``out_dir`` cannot be made or written (read-only, full, a path through a
        file): naming the file and why (:func:`output_error`).
    """
    out = Path(out_dir)
    if resume:
        return _resume(out, scenario, plots=plots, on_step=on_step)
    # everything that can refuse the scenario (data files, controller settings, the
    # solver) does so before any output folder is made
    loop = ClosedLoop(scenario)
    inputs = _input_sha256(scenario)  # of the files the loop has just read
    with _writing(out), results.FolderLock(out):  # before anything in the folder is touched
        out = results.prepare_out_dir(out, force)
        (out / REPORT).unlink(missing_ok=True)  # hvacsim's own: an earlier run's report
        results.write_inputs(out, inputs)
        return _run(loop, out, plots=plots, on_step=on_step)


def _resume(
    out: Path, scenario: Scenario | None, *, plots: bool, on_step: StepCallback | None
) -> RunResult:
    """Continue the interrupted run in ``out``, holding its folder's lock throughout.

    ``scenario`` None: the folder's scenario.resolved.yaml, read once the folder is
    locked.
    """
    from hvacsim.scenario import load_scenario

    results.check_resumable(out)  # its message for a folder that does not exist
    with _writing(out), results.FolderLock(out, create=False):
        results.check_resumable(out)  # again: the holder before may have finished it
        missing = results.finished_run_missing(out)
        if missing:  # killed after kpis.json: nothing to simulate
            return _complete_outputs(out, missing, plots=plots)
        if scenario is None:
            scenario = load_scenario(out / results.RESOLVED)
        _check_inputs(out, scenario)  # before the loop reads them
        loop = ClosedLoop(scenario)
        return _run(loop, out, plots=plots, on_step=on_step, resume=True)


def _complete_outputs(out: Path, missing: list[str], *, plots: bool) -> RunResult:
    """Write the figures and report.html of the finished run in ``out`` (locked).

    The run was killed after kpis.json was written: its trace and KPIs are final, so
    nothing is simulated. Figures are drawn again (all three, from the trace) only with
    ``plots``; a checkpoint left by a kill just after kpis.json is removed.
    """
    kpis = results.read_kpis(out)  # a damaged kpis.json: ScenarioError naming it
    writes = [f for f in missing if plots or f not in results.FIGURES]
    with _logging_to(out / results.LOG, append=True):
        log.info(
            "%s: the run had finished its steps (kpis.json); writing the missing %s "
            "without simulating again",
            out,
            ", ".join(writes),
        )
        results.remove_checkpoint(out)
        if plots and any(f in results.FIGURES for f in missing):
            from hvacsim import plotting

            plotting.save_run_figures(out)
        write_report(out)
    return RunResult(out, kpis, completed=tuple(writes))


def _data_files(scenario: Scenario) -> dict[str, str]:
    """Return the data files that ``scenario`` names: dotted key -> path.

    A typical-year weather file named by ``weather.epw.tmy3`` is the installed file the
    name resolves to, so that a resume notices a changed package.
    """
    from hvacsim.io.typical_year import resolve_typical_year
    from hvacsim.scenario import TypicalYearName

    found = {key: value_at(scenario, key) for key in data_file_keys()}
    files = {key: path for key, path in found.items() if isinstance(path, str)}
    for key, value in found.items():
        if isinstance(value, TypicalYearName):
            files[f"{key}.tmy3"] = str(resolve_typical_year(value.tmy3).path)
    return files


def _input_sha256(scenario: Scenario) -> dict[str, str]:
    """Return the SHA-256 of each data file that ``scenario`` names, by its key."""
    digests = {}
    for key, path in _data_files(scenario).items():
        try:
            digests[key] = results.file_sha256(path)
        except OSError as exc:
            raise ScenarioError(
                f"cannot read the file: {exc.strerror}", file=path, key=key
            ) from None
    return digests


def _check_inputs(out: Path, scenario: Scenario) -> None:
    """Refuse to resume the run in ``out`` unless its data files are those it started with.

    A file is the same if its contents have the SHA-256 that inputs.json recorded when
    the run started (its path may differ: a moved checkout resumes).

    Raises
    ------
    ScenarioError
        Naming the file and its key: a file changed, missing or unreadable, or a data
        file the scenario names now but did not then (or the other way round); several
        such files are listed in one message.
    """
    started = results.read_inputs(out)
    files = _data_files(scenario)
    problems: list[ScenarioError] = []
    again = f"put it back as it was to resume, or start the run in {out} again (--force)"
    order = {key: i for i, key in enumerate(data_file_keys())}  # the schema's order
    for key in sorted(set(started) | set(files), key=lambda k: (order.get(k, len(order)), k)):
        path = files.get(key)
        if path is None:
            problems.append(
                ScenarioError(
                    f"the run started with a data file here (SHA-256 {started[key][:12]}…) "
                    "that the scenario no longer names",
                    file=str(out / results.RESOLVED),
                    key=key,
                )
            )
            continue
        if key not in started:
            problems.append(
                ScenarioError(
                    "the run started without a data file here: resuming would mix data the "
                    f"first steps did not see; start the run in {out} again (--force)",
                    file=path,
                    key=key,
                )
            )
            continue
        try:
            now = results.file_sha256(path)
        except FileNotFoundError:
            problems.append(
                ScenarioError(
                    f"file not found; the run started with it (SHA-256 {started[key][:12]}…): "
                    + again,
                    file=path,
                    key=key,
                )
            )
            continue
        except OSError as exc:
            problems.append(
                ScenarioError(f"cannot read the file: {exc.strerror}", file=path, key=key)
            )
            continue
        if now != started[key]:
            problems.append(
                ScenarioError(
                    f"changed since the run started (SHA-256 {started[key][:12]}… then, "
                    f"{now[:12]}… now): resuming would mix its old and new data; " + again,
                    file=path,
                    key=key,
                )
            )
    if len(problems) == 1:
        raise problems[0]
    if problems:
        listed = "\n".join(f"  {p}" for p in problems)
        raise ScenarioError(
            f"{len(problems)} data files are not those the run in {out} started with:\n{listed}"
        )


def _run(
    loop: ClosedLoop,
    out: Path,
    *,
    plots: bool,
    on_step: StepCallback | None,
    resume: bool = False,
) -> RunResult:
    """Run ``loop`` into the folder ``out``, which this process has locked."""
    scenario = loop.scenario
    nodes, zones = list(loop.plant.node_names), list(loop.structure.thermal.zone_names)
    columns = results.trace_columns(
        nodes, zones, plant_sensible=hasattr(loop.plant, "reported_sensible_kw")
    )
    if resume:
        saved, kept_rows = results.prepare_resume(out, columns)
        _restore(loop, saved, out)
    with _logging_to(out / results.LOG, append=resume):
        if not resume:
            results.write_atomic(out / results.RESOLVED, dump_scenario(scenario))
        _write_plant_model(loop, out)
        for warning in scenario_warnings(scenario):
            log.warning("%s", warning)
        tariff = scenario.tariff
        if tariff.demand_charge_per_kw > 0 and not _predicts(loop):
            log.warning(
                "the %s controller does not see the demand charge; kpis.json bills it",
                scenario.controller.kind,
            )
        for column, count in loop.profiles.clipped_steps.items():
            log.info(
                "forecast error made the true %s negative in %d of %d steps; set to 0 there",
                column,
                count,
                len(loop.profiles.index),
            )
        clipped = loop.profiles.forecast_clipped
        if clipped.get("solar_w_m2_daytime"):
            log.info(
                "forecast_error ar1: %d of %d daytime irradiance forecast values (issue time "
                "× lead) clipped to 0, %d to the bound",
                clipped["solar_w_m2_negative"],
                clipped["solar_w_m2_daytime"],
                clipped["solar_w_m2_above_bound"],
            )
        if resume:
            if loop.k != kept_rows:
                raise RuntimeError(f"checkpoint at step {loop.k} but trace holds {kept_rows} rows")
            log.info("resuming %s at step %d of %d", scenario.name, loop.k, loop.n_steps)
            if loop.k == loop.n_steps:
                log.info(
                    "every step was done before the interruption: writing kpis.json, the "
                    "figures and %s without simulating again",
                    REPORT,
                )
        else:
            log.info(
                "scenario %s: %d steps of %s",
                scenario.name,
                scenario.time.n_steps,
                scenario.time.step,
            )
        with results.TraceWriter(out / results.TRACE, columns, append=resume) as tw:

            def record(rec: StepRecord) -> None:
                row = trace_row(rec, loop)
                tw.append(row)
                if rec.step == 0:
                    _write_plan(out, loop, plan_node_names(loop), zones)
                results.write_checkpoint(out, loop.checkpoint())
                if rec.decision.failed:
                    log.warning("step %d: %s", rec.step, rec.decision.status)
                if on_step is not None:
                    on_step(row)

            final = loop.run(record)
        trace = results.read_trace(out / results.TRACE)
        kpis = compute_kpis(trace, loop.structure.dt_h, zones, loop.structure.battery)
        kpis["currency"] = scenario.tariff.currency
        bill = bill_kpis(
            trace,
            tariff.demand_charge_per_kw,
            tariff.billing_period,
            scenario.time.timezone,
            parse_duration(tariff.demand_interval) / pd.Timedelta("1h"),
            loop.structure.dt_h,
        )
        if tariff.demand_charge_per_kw == 0:
            bill.pop("billing_periods")
        kpis.update(bill)
        area = floor_area(loop)
        if area is not None:  # BOPTEST's normalised KPIs (docs/year.md)
            kpis.update(boptest_kpis(trace, loop.structure.dt_h, zones, area["floor_area_m2"]))
            kpis.update(area)
        first = trace["objective"].iloc[0]
        kpis["first_solve_objective"] = None if pd.isna(first) else float(first)
        kpis["truth_clipped_steps"] = loop.profiles.clipped_steps
        kpis["forecast_clipped_values"] = loop.profiles.forecast_clipped
        kpis["final_state"] = {
            **{
                f"temp_{n}_c": float(t) for n, t in zip(nodes, recorded_temps_c(final), strict=True)
            },
            "soc": final.soc,
        }
        results.write_json(out / results.KPIS, kpis)
        results.remove_checkpoint(out)
        log.info(
            "done: cost %.4f %s, discomfort %.4f K·h, %d solver failures",
            kpis["total_cost"],
            scenario.tariff.currency,
            kpis["thermal_discomfort_kh"],
            kpis["solver_failures"],
        )
        if plots:
            from hvacsim import plotting

            plotting.save_run_figures(out)
        write_report(out)
        return RunResult(out, kpis)


def floor_area(loop: ClosedLoop) -> dict[str, Any] | None:
    """Return the floor area that BOPTEST's per-m² KPIs divide by, and where it comes from.

    A plant that knows its zones' floor areas (the EnergyPlus plant: EnergyPlus's Zone
    Floor Area of each mapped zone) offers ``floor_areas_m2``: their sum is used, and
    ``building.floor_area_m2``, if given, only compared with it (a warning where they differ
    by more than 1 %). Otherwise ``building.floor_area_m2``; None without either.

    Returns
    -------
    dict or None
        ``floor_area_m2`` [m²], ``floor_area_source`` (``"plant"`` or
        ``"building.floor_area_m2"``) and, from a plant, ``zone_floor_areas_m2`` by zone.
    """
    given = loop.scenario.building.floor_area_m2
    areas = getattr(loop.plant, "floor_areas_m2", None)
    if areas is None:
        if given is None:
            return None
        return {"floor_area_m2": float(given), "floor_area_source": "building.floor_area_m2"}
    zones = loop.structure.thermal.zone_names
    by_zone = {z: float(a) for z, a in zip(zones, np.asarray(areas, dtype=float), strict=True)}
    total = float(sum(by_zone.values()))
    if given is not None and abs(given - total) > 0.01 * total:
        log.warning(
            "building.floor_area_m2 (%g m²) differs from the %.2f m² of the plant's zones; "
            "the per-m² KPIs use the plant's",
            given,
            total,
        )
    return {
        "floor_area_m2": total,
        "floor_area_source": "plant",
        "zone_floor_areas_m2": by_zone,
    }


def _write_plant_model(loop: ClosedLoop, out: Path) -> None:
    """Write the building model the plant runs into the run folder, if it has one.

    A plant with a model file of its own (the EnergyPlus plant: the prepared epJSON, one
    ideal-loads unit per zone) offers ``write_model(path)``; the run folder gets that model
    as ``model.epJSON`` (:data:`hvacsim.io.results.MODEL`), so that it can be opened in
    EnergyPlus's tools. A resumed run writes it again (the same model: its inputs are checked).
    """
    write_model = getattr(loop.plant, "write_model", None)
    if write_model is not None:
        write_model(out / results.MODEL)
        log.info("the plant's building model: %s", out / results.MODEL)


def _restore(loop: ClosedLoop, saved: dict[str, np.ndarray], out: Path) -> None:
    """Continue ``loop`` from the checkpoint ``saved`` of the run in ``out``.

    Raises
    ------
    ScenarioError
        Naming the checkpoint if its step lies beyond the run or its arrays are not
        those of this run's plant and controller; the message gives the command that
        starts the run again.
    """
    path = out / results.CHECKPOINT
    again = f"start the run again with `{results.restart_command(out)}`"
    k = int(saved["k"])
    if k > loop.n_steps:
        raise ScenarioError(
            f"the checkpoint is at step {k}, beyond the run's {loop.n_steps} steps; {again}",
            file=str(path),
        )
    try:
        loop.restore(saved)
    except HvacsimError:
        raise
    except (KeyError, ValueError, IndexError, TypeError) as exc:
        why = f"no array {exc.args[0]!r}" if isinstance(exc, KeyError) else f"{exc!s:.200}"
        raise ScenarioError(
            f"the checkpoint does not fit this run's plant and controller ({why}); " + again,
            file=str(path),
        ) from None


def plan_node_names(loop: ClosedLoop) -> list[str]:
    """Return the names of a plan's temperatures: the states of the controller's model.

    A controller that predicts with a model of its own says so by ``model_node_names``
    (:class:`~hvacsim.controllers.nl_empc.RecedingHorizonMPC`); otherwise the plant's nodes.
    """
    names = getattr(loop.controller, "model_node_names", None)
    return list(loop.structure.thermal.node_names if names is None else names)


def _predicts(loop: ClosedLoop) -> bool:
    """Whether the loop's controller predicts with a model (and so makes plans): the MPCs."""
    return loop.scenario.controller.kind in PREDICTIVE_KINDS


def _write_plan(out: Path, loop: ClosedLoop, nodes: list[str], zones: list[str]) -> None:
    """Write plan.csv as soon as the first solve is done (an interrupted run keeps it)."""
    if loop.first_plan is None or loop.first_data is None:  # the loop sets both at once
        if not _predicts(loop):
            log.info("the %s controller makes no plan: no plan.csv", loop.scenario.controller.kind)
        else:
            log.warning("the first solve failed: no plan.csv")
        return
    plan = results.plan_frame(
        loop.first_plan, loop.first_data, loop.profiles.index, nodes, zones, loop.structure.dt_h
    )
    results.write_atomic(out / results.PLAN, plan.to_csv(index=False))


def resume_run(out_dir: Path, *, plots: bool = True, on_step=None) -> RunResult:
    """Continue an interrupted run from its last complete step.

    The scenario is the folder's scenario.resolved.yaml; the plant state and whatever
    the controller carries between steps (its plan and multipliers for the warm start)
    come from the checkpoint, so the finished trace is the one an uninterrupted run
    would have written (timing columns aside). The folder is locked as
    :func:`run_scenario` locks it, from before the checkpoint is read until the end.

    A run killed after it wrote kpis.json (while it drew the figures or wrote the
    report) is completed without simulating again: the outputs it lacks are written
    (:func:`hvacsim.io.results.finished_run_missing`; figures only with ``plots``) and
    named in the result's ``completed``.

    Parameters
    ----------
    out_dir
        The folder of the interrupted run.
    plots
        Draw the figures.
    on_step
        Called with each trace row (a dict) as it is written; None: nothing is.

    Returns
    -------
    RunResult
        The folder and the finished run's KPIs.

    Raises
    ------
    OutputExistsError
        If ``out_dir`` holds no interrupted run, or a finished one with all its outputs,
        or another process is writing it (the message names its PID).
    """
    return _resume(Path(out_dir), None, plots=plots, on_step=on_step)


def default_out_dir(scenario: Scenario) -> Path:
    """Return the folder a run writes to unless told otherwise: results/<name>.

    Raises
    ------
    ScenarioError
        If the name would make a folder outside results/ (validation refuses such a
        name; a scenario made without validation is checked here again).
    """
    out = Path("results") / scenario.name
    if out.parent != Path("results") or scenario.name in ("", ".", ".."):
        raise ScenarioError(
            f"name {scenario.name!r} would write outside results/; expected a folder name "
            "without '/', '.' or '..'",
            key="name",
        )
    return out
