"""The scenario file itself: a device, a FIFO, a huge file or a deeply nested document is
refused at once with exit status 2 naming the file, never read without bound or hung on."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hvacsim import scenario as scenario_mod
from hvacsim.cli import app
from hvacsim.errors import ScenarioError
from hvacsim.scenario import YAML_MAX_DEPTH, read_yaml, yaml_load

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.yaml"
HVACSIM = Path(sys.executable).with_name("hvacsim")
MEMORY_LIMIT_BYTES = 2 * 1024**3  # a reader without bound fails here, not the machine


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT_BYTES, MEMORY_LIMIT_BYTES))


def run_cli(args: list[str], unblock: Path | None = None) -> subprocess.CompletedProcess[str]:
    """Run hvacsim in a process of bounded memory; fail if it has not ended in 60 s."""
    proc = subprocess.Popen(
        [str(HVACSIM), *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        preexec_fn=_limit_memory,
    )
    try:
        out, _ = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        if unblock is not None:
            os.close(os.open(unblock, os.O_WRONLY | os.O_NONBLOCK))
        proc.kill()
        proc.communicate()
        pytest.fail(f"hvacsim {' '.join(args)} did not end within 60 s")
    return subprocess.CompletedProcess(args, proc.returncode, out, "")


def _refused(r: subprocess.CompletedProcess[str], path: Path | str, fragment: str) -> None:
    assert r.returncode == 2, r.stdout
    assert "Traceback" not in r.stdout
    assert r.stdout.startswith(f"error: {path}: {fragment}"), r.stdout


@pytest.mark.parametrize("command", ["validate", "run"])
def test_dev_zero_as_the_scenario_is_refused_at_once(command, tmp_path):
    args = [command, "/dev/zero"] + (["--out", str(tmp_path / "x")] if command == "run" else [])
    _refused(run_cli(args), "/dev/zero", "expected a YAML file, found a character device")
    assert not (tmp_path / "x").exists()


def test_a_fifo_as_the_scenario_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "s.yaml"
    os.mkfifo(fifo)
    _refused(
        run_cli(["validate", str(fifo)], unblock=fifo), fifo, "expected a YAML file, found a FIFO"
    )


def test_a_directory_as_the_scenario_is_refused(tmp_path):
    r = CliRunner().invoke(app, ["validate", str(tmp_path)])
    assert r.exit_code == 2, r.output
    assert r.output.startswith(f"error: {tmp_path}: expected a YAML file, found a directory")


def test_a_file_larger_than_the_bound_is_refused_before_it_is_parsed(tmp_path):
    """A valid scenario padded with comments to one byte over the bound: refused by its
    size (the parse would take minutes at PyYAML's speed); at the bound it is read."""
    text = SMOKE.read_text()
    big = tmp_path / "big.yaml"
    pad = scenario_mod.YAML_MAX_BYTES + 1 - len(text.encode())
    big.write_text(text + "#" * (pad - 1) + "\n")
    assert big.stat().st_size == scenario_mod.YAML_MAX_BYTES + 1
    r = run_cli(["validate", str(big)])
    _refused(r, big, "the file is larger than 2 MiB")
    assert 2 * 1024**2 == scenario_mod.YAML_MAX_BYTES


def test_the_size_bound_counts_the_file_s_bytes(tmp_path, monkeypatch):
    """At exactly the bound the file is read, one byte over it is not (os.stat's size
    is the reference)."""
    path = tmp_path / "s.yaml"
    path.write_text(SMOKE.read_text())
    size = os.stat(path).st_size
    monkeypatch.setattr(scenario_mod, "YAML_MAX_BYTES", size)
    data, _ = read_yaml(path)
    assert data["name"] == "smoke"
    monkeypatch.setattr(scenario_mod, "YAML_MAX_BYTES", size - 1)
    with pytest.raises(ScenarioError, match="larger than") as exc:
        read_yaml(path)
    assert exc.value.file == str(path)


def _nested(levels: int) -> str:
    """A mapping holding ``levels`` - 1 nested sequences: ``levels`` levels in all."""
    inner = levels - 1
    return "a: " + "[" * inner + "1" + "]" * inner + "\n"


def test_nesting_up_to_the_bound_is_read_and_beyond_it_is_refused():
    data = yaml_load(_nested(YAML_MAX_DEPTH))
    depth, node = 1, data["a"]
    while isinstance(node, list):
        depth, node = depth + 1, node[0]
    assert (depth, node) == (YAML_MAX_DEPTH, 1)
    with pytest.raises(ScenarioError, match=f"deeper than {YAML_MAX_DEPTH} levels at line 1"):
        yaml_load(_nested(YAML_MAX_DEPTH + 1))


@pytest.mark.parametrize("block", [False, True])
def test_a_thousand_levels_deep_scenario_is_refused_naming_its_line(tmp_path, block):
    """Flow style ([[[…]]]) and block style (indented mappings), 1000 levels deep."""
    text = SMOKE.read_text()
    if block:
        deep = "".join("  " * i + "a:\n" for i in range(1, 1001))
        path = tmp_path / "deep-block.yaml"
        path.write_text(text.replace("description:", "ignored:\n" + deep + "description:", 1))
        line = text[: text.index("description:")].count("\n") + 1 + YAML_MAX_DEPTH
    else:
        path = tmp_path / "deep-flow.yaml"
        path.write_text(text + "extra: " + "[" * 1000 + "]" * 1000 + "\n")
        line = text.count("\n") + 1
    r = CliRunner().invoke(app, ["validate", str(path)])
    assert r.exit_code == 2, r.output
    assert "Traceback" not in r.output
    assert r.output.startswith(f"error: {path}:{line}: mappings and sequences nest deeper"), (
        r.output
    )


def test_a_deeply_nested_set_value_is_refused_naming_the_key():
    r = CliRunner().invoke(
        app, ["validate", str(SMOKE), "--set", "description=" + "[" * 1000 + "]" * 1000]
    )
    assert r.exit_code == 2, r.output
    assert "key 'description'" in r.output and "nest deeper than" in r.output, r.output
