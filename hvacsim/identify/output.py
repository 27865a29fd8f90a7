"""identified.yaml: the identified building section, with the fit's metadata as comments."""

from __future__ import annotations

import json
import math
from typing import Any

import yaml

from hvacsim.identify.data import IdentificationData, Period
from hvacsim.identify.fit import FitResult
from hvacsim.identify.metrics import FitMetrics

__all__ = ["identified_yaml", "report_data", "summary_lines"]


def _metrics_text(m: FitMetrics | None) -> str:
    if m is None:
        return "n/a (the period is shorter than the horizon)"
    return (
        f"RMSE {m.rmse_k:.4f} K, CV(RMSE) {m.cv_rmse_pct:.3f} %, NMBE {m.nmbe_pct:+.4f} % (n {m.n})"
    )


def summary_lines(result: FitResult) -> list[str]:
    """Return the fit's summary: metrics per period, the rank, the parameters' table."""
    lines = [
        f"Jacobian rank {result.rank} of {result.n_free} (parameters and unmeasured initial "
        f"temperatures); residual standard deviation {result.residual_std_k:.4f} K",
    ]
    for label, by_kind in result.metrics.items():
        for kind, m in by_kind.items():
            lines.append(f"{label} {kind.replace('_', ' ')}: {_metrics_text(m)}")
    for zone, periods in result.per_zone.items():
        if len(result.per_zone) > 1:
            for label, by_kind in periods.items():
                for kind, m in by_kind.items():
                    lines.append(f"  zone {zone}, {label} {kind}: {_metrics_text(m)}")
    lines.append("parameter, value, 95 % interval, determined by the data:")
    for e in result.estimates:
        lo, hi = e.ci95
        ci = f"[{lo:.5g}, {hi:.5g}]" if math.isfinite(hi) else "unbounded"
        state = "determined" if e.determined else f"NOT DETERMINED: {e.why}"
        lines.append(f"  {e.parameter.name} = {e.value:.6g} {e.parameter.unit}, {ci}, {state}")
    for p in result.fixed:
        lines.append(f"  {p.name} = {p.value:.6g} {p.unit}, fixed")
    return lines


def identified_yaml(
    result: FitResult,
    *,
    data: IdentificationData,
    template: str,
    train: Period,
    validate: Period | None,
    options: str = "",
) -> str:
    """Return identified.yaml: ``building:`` with the fitted numbers, metadata as comments.

    Parameters
    ----------
    result
        The fit.
    data
        The data it was fitted to (its file and times, for the comments).
    template
        The template's file or name.
    train, validate
        The periods.
    options
        The fit's settings as command-line options (starts, seed, loss, couplings): with
        the data, the template and the periods they make the fit reproducible.

    Returns
    -------
    str
        YAML text whose one key ``building`` is a building section that a scenario takes
        as it is.
    """

    def when(rows: Period) -> str:
        last = data.times[rows.stop - 1]
        return f"{data.times[rows.start].isoformat()} … {last.isoformat()} ({rows.n} samples)"

    head = [
        "Identified by hvacsim identify (docs/identify.md)",
        f"data: {data.file}",
        f"template: {template}",
        *([f"options: {options}"] if options else []),
        f"training: {when(train)}",
        *([f"validation: {when(validate)}"] if validate is not None else []),
        *summary_lines(result),
    ]
    if result.undetermined:
        names = ", ".join(e.parameter.name for e in result.undetermined)
        head.append(
            f"WARNING: the data do not determine {names}: their values are the fit's, but "
            "others would fit as well"
        )
    building = result.building()
    text = yaml.safe_dump(
        {"building": building},
        sort_keys=False,
        allow_unicode=True,
        width=100,
        default_flow_style=None,
    )
    return "".join(f"# {line}\n" for line in head) + text


def report_data(result: FitResult) -> dict[str, Any]:
    """Return the fit's figures as plain data (the report's fit.json)."""

    def metrics(m: FitMetrics | None) -> dict[str, Any] | None:
        return None if m is None else m.as_dict()

    return json.loads(
        json.dumps(
            {
                "rank": result.rank,
                "n_free": result.n_free,
                "residual_std_k": result.residual_std_k,
                "starts_cost": result.starts,
                "metrics": {
                    label: {k: metrics(v) for k, v in by.items()}
                    for label, by in result.metrics.items()
                },
                "zones": {
                    z: {label: {k: metrics(v) for k, v in by.items()} for label, by in p.items()}
                    for z, p in result.per_zone.items()
                },
                "parameters": [
                    {
                        "name": e.parameter.name,
                        "unit": e.parameter.unit,
                        "value": e.value,
                        "ci95": [e.ci95[0], e.ci95[1] if math.isfinite(e.ci95[1]) else None],
                        "determined": e.determined,
                        "why": e.why,
                    }
                    for e in result.estimates
                ],
                "initial_temps_c": result.initial_temps_c,
            }
        )
    )
