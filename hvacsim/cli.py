"""The command line: parse, call the library, map known errors to exit codes.

Exit status: 0 success, 1 the run failed for another reason, 2 bad input (a
message naming the file, the key and what was expected; never a traceback).
"""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path
from typing import Annotated

import typer

from hvacsim.errors import HvacsimError, ScenarioError

app = typer.Typer(
    name="hvacsim",
    help="Nonlinear economic MPC of building HVAC with battery, PV and loads.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

SetOpt = Annotated[
    list[str] | None,
    typer.Option("--set", help="Override a key by its dotted path, value as YAML: KEY=VALUE"),
]


def _fail(exc: Exception, code: int = 2) -> typer.Exit:
    typer.echo(f"error: {exc}", err=True)
    return typer.Exit(code)


def _load(path: Path, overrides: list[str] | None):
    from hvacsim.scenario import load_scenario

    return load_scenario(path, overrides or [])


def _setup_logging(verbose: bool, quiet: bool) -> None:
    level = logging.WARNING if quiet else (logging.DEBUG if verbose else logging.INFO)
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(levelname)s: %(message)s"))
    handler.setLevel(level)
    root = logging.getLogger("hvacsim")
    root.handlers = [h for h in root.handlers if not isinstance(h, logging.StreamHandler)]
    root.addHandler(handler)
    root.setLevel(logging.INFO if level > logging.DEBUG else logging.DEBUG)
    root.propagate = False


@app.command()
def run(
    scenario: Annotated[
        Path | None, typer.Argument(help="scenario YAML file (not with --resume)")
    ] = None,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="output folder")] = None,
    force: Annotated[bool, typer.Option("--force", help="overwrite a previous run")] = False,
    resume: Annotated[
        Path | None,
        typer.Option("--resume", help="continue the interrupted run in this folder"),
    ] = None,
    set_: SetOpt = None,
    no_plots: Annotated[bool, typer.Option("--no-plots", help="skip the figures")] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="warnings only")] = False,
    verbose: Annotated[bool, typer.Option("--verbose", "-v", help="debug output")] = False,
) -> None:
    """Simulate a scenario in closed loop and write trace, plan, KPIs and figures."""
    from hvacsim.runner import default_out_dir, resume_run, run_scenario

    _setup_logging(verbose, quiet)
    live = not quiet and sys.stderr.isatty()

    def progress(row: dict) -> None:
        if live:
            typer.echo(
                f"\rstep {row['step'] + 1}  {row['time'][:16]}  "
                f"solve {row['solve_time_s']:.2f} s  {row['solver_status'][:24]:<24}",
                nl=False,
                err=True,
            )

    try:
        if resume is not None:
            if scenario is not None or set_ or out is not None or force:
                raise HvacsimError(
                    "--resume takes the run folder only: the scenario is its "
                    "scenario.resolved.yaml (no SCENARIO, --set, --out or --force)"
                )
            result = resume_run(resume, plots=not no_plots, on_step=progress)
        else:
            if scenario is None:
                raise HvacsimError("give a SCENARIO file (or --resume DIR)")
            sc = _load(scenario, set_)
            out_dir = out if out is not None else default_out_dir(sc)
            result = run_scenario(sc, out_dir, force=force, plots=not no_plots, on_step=progress)
    except HvacsimError as exc:
        raise _fail(exc) from None
    if live:
        typer.echo("", err=True)
    k = result.kpis
    typer.echo(
        f"{result.out_dir}: cost {k['total_cost']:.4f} {k['currency']}, "
        f"discomfort {k['thermal_discomfort_kh']:.4f} K·h, "
        f"peak {k['peak_grid_power_kw']:.3f} kW, solver failures {k['solver_failures']}"
    )


@app.command()
def validate(
    scenario: Annotated[Path, typer.Argument(help="scenario YAML file")],
    set_: SetOpt = None,
) -> None:
    """Check a scenario file (and the data files it names) without running it."""
    from hvacsim.checks import scenario_warnings
    from hvacsim.profiles import build_profiles

    try:
        sc = _load(scenario, set_)
        build_profiles(sc)
    except HvacsimError as exc:
        raise _fail(exc) from None
    for warning in scenario_warnings(sc):
        typer.echo(f"warning: {scenario}: {warning}", err=True)
    typer.echo(
        f"{scenario}: ok ({sc.time.n_steps} steps of {sc.time.step}, "
        f"window {sc.horizon_steps} steps, {len(sc.building.nodes)} nodes, "
        f"{len(sc.building.zones)} zone(s))"
    )


@app.command()
def plot(run_dir: Annotated[Path, typer.Argument(help="a run's output folder")]) -> None:
    """Redraw a run's figures from its CSV files."""
    from hvacsim import plotting

    if not (run_dir / "trace.csv").exists():
        raise _fail(ScenarioError("no trace.csv: not a run folder", file=str(run_dir)))
    for p in plotting.save_run_figures(run_dir):
        typer.echo(str(p))


@app.command()
def export(
    scenario: Annotated[Path, typer.Argument(help="scenario YAML file")],
    output: Annotated[Path, typer.Option("-o", "--output", help="JSON file to write")],
    step: Annotated[int, typer.Option("--step", help="step whose problem to export")] = 0,
    force: Annotated[bool, typer.Option("--force", help="overwrite the file")] = False,
    set_: SetOpt = None,
) -> None:
    """Write the optimisation problem of one step as JSON."""
    from hvacsim.export import export_problem
    from hvacsim.io.results import write_json

    _setup_logging(False, True)
    try:
        sc = _load(scenario, set_)
        if output.exists() and not force:
            raise HvacsimError(f"{output} exists; use --force to overwrite it")
        if not 0 <= step < sc.time.n_steps:
            raise ScenarioError(
                f"--step must lie in 0 … {sc.time.n_steps - 1}, found {step}", file=str(scenario)
            )
        problem = export_problem(sc, step)
    except HvacsimError as exc:
        raise _fail(exc) from None
    write_json(output, problem)
    typer.echo(f"{output}: step {step}, objective {problem['objective_value']}")


@app.command()
def doctor() -> None:
    """Check that Ipopt and PyNumero work: solve a two-variable problem."""
    import pyomo.environ as pyo

    from hvacsim.mpc.solver import IpoptSolver, pynumero_library

    try:
        solver = IpoptSolver("cyipopt", {"tol": 1e-10})
    except HvacsimError as exc:
        raise _fail(exc, 1) from None
    m = pyo.ConcreteModel()
    m.x = pyo.Var(initialize=0.0)
    m.y = pyo.Var(initialize=0.0)
    m.c = pyo.Constraint(expr=m.x + m.y == 1)
    m.o = pyo.Objective(expr=(m.x - 2) ** 2 + m.y**2)
    res = solver.solve(m)
    ok = res.status == "optimal" and abs(pyo.value(m.x) - 1.5) < 1e-6
    info = {
        "pynumero_library": str(pynumero_library()),
        "status": res.status,
        "x": pyo.value(m.x),
        "expected_x": 1.5,
    }
    typer.echo(json.dumps(info))
    if not ok:
        raise typer.Exit(1)


def main() -> None:
    app()


if __name__ == "__main__":
    main()
