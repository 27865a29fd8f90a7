"""Figures of a run drawn from a small synthetic run folder."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hvacsim import plotting
from hvacsim.io.results import trace_columns

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
TZ = "America/Los_Angeles"
ZONES = ["north", "south"]
NODES = ["north", "south", "wall"]
STEPS = 96  # one day of 15-min steps
WINDOW = 16


def _times(n: int) -> pd.DatetimeIndex:
    return pd.date_range("2026-07-15 00:00", periods=n, freq="15min", tz=TZ)


def make_trace(battery: bool = True, pv: bool = True) -> pd.DataFrame:
    t = _times(STEPS)
    hour = t.hour + t.minute / 60
    occupied = ((hour >= 8) & (hour < 18)).astype(int)
    rng = np.random.default_rng(0)
    df = pd.DataFrame({c: np.zeros(STEPS) for c in trace_columns(NODES, ZONES)})
    df["time"] = [x.isoformat() for x in t]
    df["step"] = np.arange(STEPS)
    df["occupied"] = occupied
    df["temp_min_c"] = np.where(occupied, 21.0, np.nan)
    df["temp_max_c"] = np.where(occupied, 24.0, 27.0)
    df["outdoor_temp_c"] = 22 + 8 * np.sin((hour - 9) / 24 * 2 * np.pi)
    for i, n in enumerate(NODES):
        df[f"temp_{n}_c"] = 22.5 + i * 0.7 + 1.2 * np.sin((hour - 12) / 24 * 2 * np.pi)
    for i, z in enumerate(ZONES):
        df[f"flow_{z}_kg_s"] = occupied * (0.4 + 0.1 * i) + 0.05
    df["fan_power_kw"] = 0.5 + occupied * 1.5
    df["chiller_power_kw"] = 1.0 + occupied * 4.0
    df["hvac_power_kw"] = df["fan_power_kw"] + df["chiller_power_kw"]
    df["load_kw"] = 3.0 + rng.random(STEPS)
    df["pv_kw"] = np.clip(6 * np.sin((hour - 6) / 12 * np.pi), 0, None) if pv else 0.0
    df["pv_curtailed_kw"] = 0.0
    df["battery_power_kw"] = np.where(hour < 12, 2.0, -2.0) if battery else 0.0
    df["soc"] = np.linspace(0.2, 0.8, STEPS) if battery else np.nan
    df["grid_power_kw"] = np.clip(
        df["hvac_power_kw"] + df["load_kw"] - df["pv_kw"] + df["battery_power_kw"], 0, None
    )
    df["price_per_kwh"] = np.where((hour >= 16) & (hour < 21), 0.45, 0.15)
    df["cost"] = df["price_per_kwh"] * df["grid_power_kw"] * 0.25
    df["solver_status"] = "optimal"
    df["iterations"] = 20
    return df


def make_plan(trace: pd.DataFrame) -> pd.DataFrame:
    plan = trace.iloc[: WINDOW + 1].copy().reset_index(drop=True)
    plan["time"] = [x.isoformat() for x in _times(WINDOW + 1)]
    for n in NODES:
        plan[f"temp_{n}_c"] = plan[f"temp_{n}_c"] + 0.3
    plan.loc[0, ["temp_min_c", "temp_max_c"]] = np.nan
    plan.loc[WINDOW, ["hvac_power_kw", "battery_power_kw", "grid_power_kw"]] = np.nan
    keep = ["time", "step", "temp_min_c", "temp_max_c", *[f"temp_{n}_c" for n in NODES]]
    keep += [f"flow_{z}_kg_s" for z in ZONES] + ["hvac_power_kw", "battery_power_kw", "soc"]
    return plan[keep]


def write_run(run_dir: Path, trace: pd.DataFrame, plan: pd.DataFrame | None) -> Path:
    run_dir.mkdir(parents=True, exist_ok=True)
    trace.to_csv(run_dir / "trace.csv", index=False)
    if plan is not None:
        plan.to_csv(run_dir / "plan.csv", index=False)
    (run_dir / "scenario.resolved.yaml").write_text(
        f"time: {{timezone: {TZ}}}\ntariff: {{currency: USD}}\n", encoding="utf-8"
    )
    return run_dir


def _read(path: Path) -> pd.DataFrame:
    df = pd.read_csv(path)
    df["time"] = pd.to_datetime(df["time"], format="ISO8601", utc=True)
    return df


def _check_pngs(paths: list[Path], run_dir: Path) -> None:
    assert [p.name for p in paths] == list(plotting.FIGURE_FILES)
    for p in paths:
        assert p.parent == run_dir and p.is_file()
        data = p.read_bytes()
        assert data[:8] == PNG_SIGNATURE
        assert len(data) > 20_000
    # No temporary files are left behind.
    assert sorted(f.name for f in run_dir.glob("*.png")) == sorted(plotting.FIGURE_FILES)
    assert not list(run_dir.glob(".*"))


def test_save_run_figures_writes_three_pngs(tmp_path: Path) -> None:
    trace = make_trace()
    run_dir = write_run(tmp_path / "run", trace, make_plan(trace))
    paths = plotting.save_run_figures(run_dir)
    _check_pngs(paths, run_dir)


@pytest.mark.parametrize("with_plan", [True, False])
def test_no_battery_no_pv(tmp_path: Path, with_plan: bool) -> None:
    trace = make_trace(battery=False, pv=False)
    run_dir = write_run(tmp_path / "run", trace, make_plan(trace) if with_plan else None)
    paths = plotting.save_run_figures(str(run_dir))
    _check_pngs(paths, run_dir)
    fig = plotting.power_figure(_read(run_dir / "trace.csv"), TZ)
    assert len(fig.axes) == 2  # no SOC twin axis without a battery
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert not any("battery" in lab or "PV" in lab for lab in labels)


def test_missing_resolved_yaml_defaults_to_utc(tmp_path: Path) -> None:
    run_dir = write_run(tmp_path / "run", make_trace(), None)
    (run_dir / "scenario.resolved.yaml").unlink()
    _check_pngs(plotting.save_run_figures(run_dir), run_dir)


def test_temperature_figure_plots_room_temperatures(tmp_path: Path) -> None:
    trace = make_trace()
    run_dir = write_run(tmp_path / "run", trace, make_plan(trace))
    tr, plan = _read(run_dir / "trace.csv"), _read(run_dir / "plan.csv")
    fig = plotting.temperature_figure(tr, plan, TZ)
    (ax,) = fig.axes
    lines = {line.get_label(): np.asarray(line.get_ydata(), float) for line in ax.get_lines()}
    for z in ZONES:
        np.testing.assert_allclose(lines[f"{z} (closed loop)"], tr[f"temp_{z}_c"])
        np.testing.assert_allclose(lines[f"{z} (first plan)"], plan[f"temp_{z}_c"])
        assert lines[f"{z} (closed loop)"].shape == (STEPS,)
    np.testing.assert_allclose(lines["outdoor"], tr["outdoor_temp_c"])
    # The wall node is not a zone and is not drawn.
    assert not any("wall" in label for label in lines)
    # The comfort band is shaded and lies inside the axes' limits where it is two-sided.
    assert any(c.get_label() == "comfort band" for c in ax.collections)
    ymin, ymax = ax.get_ylim()
    assert ymin < 21.0 and ymax > 27.0
    # Local time: the x data starts at local midnight of the scenario's zone.
    import matplotlib.dates as mdates

    x0 = mdates.num2date(ax.get_lines()[0].get_xdata(orig=False)[0], tz=TZ)
    assert (x0.hour, x0.minute) == (0, 0)


def test_hvac_figure_steps_and_shared_axis() -> None:
    trace = make_trace()
    trace["time"] = pd.to_datetime(trace["time"], format="ISO8601", utc=True)
    fig = plotting.hvac_figure(trace, TZ)
    ax_p, ax_f = fig.axes
    assert ax_p.get_shared_x_axes().joined(ax_p, ax_f)
    hvac = next(line for line in ax_p.get_lines() if line.get_label() == "HVAC total")
    assert hvac.get_drawstyle() == "steps-post"
    # Held values: the last step's value is extended to the end of its step.
    np.testing.assert_allclose(hvac.get_ydata()[:-1], trace["hvac_power_kw"])
    assert {line.get_label() for line in ax_f.get_lines()} == set(ZONES)


def test_comfort_band_covers_exactly_the_steps_with_limits() -> None:
    import matplotlib.dates as mdates

    trace = make_trace()
    trace.loc[40:47, ["temp_min_c", "temp_max_c"]] = np.nan  # no limit 10:00-12:00
    fig = plotting.temperature_figure(trace, None, TZ)
    (band,) = [c for c in fig.axes[0].collections if c.get_label() == "comfort band"]
    spans = sorted((p.vertices[:, 0].min(), p.vertices[:, 0].max()) for p in band.get_paths())
    t = pd.to_datetime(trace["time"], format="ISO8601", utc=True)
    edges = [mdates.date2num(x) for x in (t[0], t[40], t[48], t[95] + pd.Timedelta("15min"))]
    np.testing.assert_allclose(np.ravel(spans), edges)
