"""report.html: written next to each run, self-contained, and rendered by a real browser.

The EPW + pvwatts + demand-charge scenario runs from scenarios/ (shortened to three
midday hours); headless Chromium (Debian's chromium package, `make install`) takes a
screenshot of its report and dumps the DOM, whose text must show the KPI numbers.
"""

from __future__ import annotations

import base64
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from PIL import Image
from typer.testing import CliRunner

from hvacsim.cli import app

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
SHORT = [
    "--set",
    "time.start='2026-07-15 11:00'",
    "--set",
    "time.duration=3h",
    "--set",
    "controller.horizon=3h",
]


@pytest.fixture(scope="module")
def epw_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("epw") / "run"
    cwd = Path.cwd()
    os.chdir(ROOT / "scenarios")  # as a user would: `hvacsim run epw-pvwatts-demand.yaml`
    try:
        r = CliRunner().invoke(
            app, ["run", "epw-pvwatts-demand.yaml", "--out", str(out), "-q", *SHORT]
        )
    finally:
        os.chdir(cwd)
    assert r.exit_code == 0, r.output
    assert "demand" in r.output and "bill" in r.output
    return out, json.loads((out / "kpis.json").read_text())


def chromium(*args: str, tmp: Path) -> subprocess.CompletedProcess:
    if not Path(CHROMIUM).exists():
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed (make install installs it)")
        pytest.skip("chromium is not installed (apt-get install chromium)")
    profile = tmp / f"profile-{len(list(tmp.iterdir()))}"
    profile.mkdir()
    cmd = [
        CHROMIUM,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={profile}",
        *args,
    ]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)


def test_the_run_bills_energy_and_demand(epw_run):
    out, k = epw_run
    assert k["demand_cost"] == pytest.approx(0.5 * k["peak_grid_power_kw"], rel=1e-12)
    assert k["total_bill"] == pytest.approx(k["energy_cost"] + k["demand_cost"], rel=1e-12)
    assert k["pv_energy_used_kwh"] > 3.0  # pvwatts around noon on 4 kW for 3 h
    assert k["solver_failures"] == 0


def test_report_is_self_contained(epw_run):
    out, _ = epw_run
    page = (out / "report.html").read_text(encoding="utf-8")
    assert page.startswith("<!DOCTYPE html>")
    assert "<script" not in page and "<link" not in page and "@import" not in page
    assert not re.search(r"""(src|href)\s*=\s*["'](?!data:)""", page)
    assert "http://" not in page and "https://" not in page
    images = re.findall(r'src="data:image/png;base64,([^"]+)"', page)
    assert len(images) == 3
    for data, name in zip(
        images, ("fig_temperature.png", "fig_hvac.png", "fig_power.png"), strict=True
    ):
        assert base64.b64decode(data) == (out / name).read_bytes()
    assert "epw: paper-summer.epw" in page and "pvwatts" in page


def test_report_renders_in_chromium(epw_run, tmp_path):
    out, k = epw_run
    url = (out / "report.html").resolve().as_uri()
    shot = tmp_path / "shot.png"
    r = chromium(f"--screenshot={shot}", "--window-size=1200,2000", url, tmp=tmp_path)
    assert shot.exists(), r.stderr[-2000:]
    img = Image.open(shot).convert("RGB")
    assert img.size == (1200, 2000)
    colours = img.getcolors(maxcolors=1 << 20)
    assert colours is not None and len(colours) > 500  # text, tables and figures, not blank
    top = max(c for c, _ in colours)
    assert top < 0.9 * 1200 * 2000  # not one colour almost everywhere

    r = chromium("--dump-dom", url, tmp=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    text = re.sub(r"<[^>]+>", " ", r.stdout)
    for key in (
        "total_bill",
        "energy_cost",
        "demand_cost",
        "peak_grid_power_kw",
        "energy_purchased_kwh",
        "thermal_discomfort_kh",
    ):
        assert f"{k[key]:.4f}" in text, key
    assert "hvacsim run: epw-pvwatts-demand" in text
    assert "Key performance indicators" in text


def test_report_without_figures_says_so(smoke_run, tmp_path):
    from hvacsim.report import write_report

    out = tmp_path / "copy"
    shutil.copytree(smoke_run[1].out_dir, out)
    for f in out.glob("fig_*.png"):
        f.unlink()
    page = write_report(out).read_text(encoding="utf-8")
    assert "data:image/png" not in page and "--no-plots" in page
    assert f"{smoke_run[1].kpis['total_cost']:.4f}" in page
