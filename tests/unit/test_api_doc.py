"""docs/api.md is what scripts/api_doc.py makes of the package's docstrings now."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_api_page_is_up_to_date():
    spec = importlib.util.spec_from_file_location("api_doc", ROOT / "scripts" / "api_doc.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    want = module.render()
    got = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    assert got == want, "docs/api.md is out of date: run python scripts/api_doc.py"
    assert "## `hvacsim.plants`" in got and "class Plant (protocol)" in got
