"""The record of a run's data files (inputs.json) and the digest it holds."""

from __future__ import annotations

import hashlib
import os

import pytest

from hvacsim.errors import ScenarioError
from hvacsim.io import results


def test_file_sha256_is_the_sha256_of_the_bytes(tmp_path):
    data = b"time,outdoor_temp_c\n2026-07-15T00:00-07:00,20.5\n" * 5000  # > one read block
    p = tmp_path / "w.csv"
    p.write_bytes(data)
    assert results.file_sha256(p) == hashlib.sha256(data).hexdigest()
    p.write_bytes(data[:-2] + b"6\n")  # one digit changed
    assert results.file_sha256(p) != hashlib.sha256(data).hexdigest()


def test_file_sha256_refuses_what_is_not_a_regular_file_without_blocking(tmp_path):
    with pytest.raises(OSError, match="not a regular file"):
        results.file_sha256(tmp_path)
    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)  # no writer: a blocking open would wait for ever
    with pytest.raises(OSError, match="not a regular file"):
        results.file_sha256(fifo)
    with pytest.raises(FileNotFoundError):
        results.file_sha256(tmp_path / "missing.csv")


def test_inputs_round_trip_and_bad_records_are_refused(tmp_path):
    digests = {"weather.csv": "a" * 64, "tariff.csv": "b" * 64}
    results.write_inputs(tmp_path, digests)
    assert results.read_inputs(tmp_path) == digests
    for text in ("[]", '{"format": 2, "sha256": {}}', '{"format": 1, "sha256": {"k": 1}}', "{"):
        (tmp_path / results.INPUTS).write_text(text)
        with pytest.raises(ScenarioError, match="inputs.json"):
            results.read_inputs(tmp_path)
    (tmp_path / results.INPUTS).unlink()
    with pytest.raises(ScenarioError, match="missing: the run was started by an earlier"):
        results.read_inputs(tmp_path)
