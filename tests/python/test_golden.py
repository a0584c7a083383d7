"""The Python API's results for the golden cases equal the stored ones bit
for bit (tests/golden/python, written by `golden_cases.py --write` before a
change that must not alter any result)."""

from __future__ import annotations

import pytest
from golden_cases import GOLDEN, cases, compute


@pytest.mark.parametrize("name", sorted(cases()))
def test_golden(name: str) -> None:
    expected = (GOLDEN / f"{name}.json").read_text()
    assert compute(name) + "\n" == expected
