"""The one atomic file writer and the result-table helpers of hvacsim.io."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hvacsim import compare
from hvacsim.io import results, tables
from hvacsim.sweep import store


def test_write_atomic_text_and_bytes(tmp_path: Path) -> None:
    path = tmp_path / "a.txt"
    results.write_atomic(path, "température 21 °C\n")
    assert path.read_bytes() == "température 21 °C\n".encode()
    results.write_atomic(path, b"\x00\xffraw", fsync=False)
    assert path.read_bytes() == b"\x00\xffraw"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]  # no temporary left


def test_write_atomic_failure_keeps_the_old_file_and_no_temporary(tmp_path: Path) -> None:
    path = tmp_path / "kpis.json"
    path.write_text("old\n", encoding="utf-8")
    with pytest.raises(TypeError):
        results.write_atomic(path, 12345)  # type: ignore[arg-type]  # neither str nor bytes
    assert path.read_text(encoding="utf-8") == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kpis.json"]


def test_checkpoint_round_trips_exact_floats(tmp_path: Path) -> None:
    arrays = {"k": np.array(3), "temps_c": np.array([0.1, 1 / 3, -2.5e-17])}
    results.write_checkpoint(tmp_path, arrays)
    with np.load(tmp_path / results.CHECKPOINT) as z:
        assert int(z["k"]) == 3
        assert z["temps_c"].tolist() == [0.1, 1 / 3, -2.5e-17]


def test_one_flatten_serves_compare_and_sweep() -> None:
    assert compare.flatten is tables.flatten
    assert store.flatten is tables.flatten
    nested = {"a": 1, "b": {"c": 2.5, "d": {"e": None}}, "f": {}, "g": [1, 2]}
    assert tables.flatten(nested) == {"a": 1, "b.c": 2.5, "b.d.e": None, "g": [1, 2]}
    assert tables.flatten({"x": {"y": 1}}, prefix="kpis.") == {"kpis.x.y": 1}


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (None, ""),
        (math.nan, ""),
        (True, "true"),
        (False, "false"),
        (0.1, "0.1"),
        (1 / 3, "0.3333333333333333"),
        (math.inf, "inf"),
        (7, "7"),
        ("ok", "ok"),
        ([1, 2.5], "[1,2.5]"),
        ({"a": 1}, '{"a":1}'),
    ],
)
def test_csv_cells(value: object, text: str) -> None:
    assert tables.cell_text(value) == text


def test_csv_floats_read_back_exactly() -> None:
    for v in (0.1, 1 / 3, 2.0**-40, 123456789.123456789):
        assert float(tables.cell_text(v)) == v


def test_a_style_changes_only_what_it_names() -> None:
    style = tables.CellStyle(
        missing="–", true="yes", false="no", real=lambda v: f"{v:.2f}", other=str
    )
    assert [tables.cell_text(v, style) for v in (None, math.nan, True, 1.005, 3, (1,))] == [
        "–",
        "–",
        "yes",
        "1.00",  # 1.005 is just below 1.005 in binary
        "3",
        "(1,)",
    ]
