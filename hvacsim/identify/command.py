"""``hvacsim identify``: read the template and the data, fit, write identified.yaml."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hvacsim.errors import ScenarioError
from hvacsim.identify.data import IdentificationData, Period, data_zones, read_data
from hvacsim.identify.fit import FitResult, identify
from hvacsim.identify.output import identified_yaml, report_data
from hvacsim.identify.template import NAMED_TEMPLATES, Template, named_template, parse_template

__all__ = ["Identification", "load_template_and_data", "run_identification"]


@dataclass
class Identification:
    """A finished identification: the fit, its data and periods, identified.yaml's text."""

    result: FitResult
    data: IdentificationData
    train: Period
    validate: Period | None
    text: str


def load_template_and_data(
    data_path: Path, building: str, couplings: list[tuple[str, str]] | None = None
) -> tuple[Template, IdentificationData]:
    """Return the template (a YAML file or a ready template's name) and the data read for it.

    ``couplings`` (pairs of zones joined by a resistance) apply to a ready template.

    Raises
    ------
    ScenarioError
        A template that is neither a file nor a ready template, a malformed template,
        couplings with a template file, or data that break a rule of
        :mod:`hvacsim.identify.data`.
    """
    from hvacsim.scenario import read_yaml

    path = Path(building)
    if building in NAMED_TEMPLATES and not path.exists():
        zones = data_zones(str(data_path))
        data = read_data(str(data_path), zones)
        flows = {z: float(data.flow_kg_s[:, k].max()) for k, z in enumerate(zones)}
        supply = {}
        for k, z in enumerate(zones):
            on = data.flow_kg_s[:, k] > 0
            supply[z] = float(np.median(data.supply_temp_c[on, k])) if on.any() else 13.0
        template = named_template(
            building, zones, flow_max_kg_s=flows, supply_air_temp_c=supply, couplings=couplings
        )
        return template, data
    if not path.exists():
        raise ScenarioError(
            f"--building {building!r} is neither a file nor a ready template; expected a YAML "
            f"building section or one of {', '.join(NAMED_TEMPLATES)}",
            file=building,
        )
    if couplings:
        raise ScenarioError(
            "--couple applies to a ready template; a template file writes its resistances "
            "between zones in resistances_k_per_w",
            key="--couple",
        )
    raw, _ = read_yaml(path)
    template = parse_template(raw, file=str(path))
    return template, read_data(str(data_path), template.zones)


def run_identification(
    data_path: Path,
    building: str,
    *,
    train: str | None = None,
    validate: str | None = None,
    starts: int = 4,
    seed: int = 0,
    loss: str = "linear",
    couplings: list[tuple[str, str]] | None = None,
) -> Identification:
    """Fit the template ``building`` to the data file and return identified.yaml's text.

    Parameters
    ----------
    data_path
        The CSV data (a trace.csv is valid).
    building
        A template file or a ready template's name.
    train, validate
        ``START/END`` of the periods; no train: the whole data; no validate: none.
    starts, seed, loss
        As :func:`hvacsim.identify.fit.identify`.
    couplings
        Pairs of zones joined by a resistance (a ready template only).

    Returns
    -------
    Identification
        The fit and the text to write.

    Raises
    ------
    ScenarioError
        Bad template or data (:func:`load_template_and_data`), a period outside the data,
        or a training period over which nothing varies.
    """
    template, data = load_template_and_data(data_path, building, couplings)
    train_rows = data.period(train, "--train")
    validate_rows = None if validate is None else data.period(validate, "--validate")
    data.check_excited(train_rows)
    result = identify(
        template, data, train_rows, validate_rows, starts=starts, seed=seed, loss=loss
    )
    options = f"--starts {starts} --seed {seed} --loss {loss}" + "".join(
        f" --couple {a}:{b}" for a, b in couplings or []
    )
    text = identified_yaml(
        result,
        data=data,
        template=building,
        train=train_rows,
        validate=validate_rows,
        options=options,
    )
    return Identification(result, data, train_rows, validate_rows, text)


def write_report(run: Identification, folder: Path) -> list[Path]:
    """Write the report into ``folder`` (created): fit.json, parameters.csv, the figures.

    The figures are :func:`hvacsim.identify.report.write_figures`'.
    """
    from hvacsim.identify.report import write_figures, write_parameter_table

    folder.mkdir(parents=True, exist_ok=True)
    out = folder / "fit.json"
    out.write_text(json.dumps(report_data(run.result), indent=2) + "\n")
    table = write_parameter_table(run.result, folder / "parameters.csv")
    return [out, table, *write_figures(run.result, run.data, folder)]
