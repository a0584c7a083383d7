"""The Python API's results for the golden cases equal the stored ones to
9 significant digits (tests/golden/python; the rule is tests/golden/README.md's,
the same as the CLI's golden test). ``AEROPLATE_BLESS=1`` rewrites the stored
files from this build instead (as ``golden_cases.py --write`` does)."""

from __future__ import annotations

import json
import math
import os
from typing import Any, Optional

import pytest
from golden_cases import GOLDEN, cases, compute

DIGITS = 9


def _scale(v: Any) -> float:
    items = v.values() if isinstance(v, dict) else v if isinstance(v, list) else []
    nums = [abs(x) for x in items if isinstance(x, float) or (isinstance(x, int) and not isinstance(x, bool))]
    return max(nums, default=0.0)


def differ(path: str, want: Any, got: Any, scale: float = 0.0) -> Optional[str]:
    """The first difference beyond DIGITS digits, with its path; None if none."""
    if isinstance(want, float) or isinstance(got, float):
        numbers = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in (want, got))
        if not numbers:
            return f"{path}: {got!r} instead of {want!r}"
        if math.isnan(want) and math.isnan(got):
            return None
        tol = 10.0**-DIGITS * max(abs(want), abs(got), scale)
        return None if abs(want - got) <= tol else f"{path}: {got!r} instead of {want!r}"
    if isinstance(want, list) and isinstance(got, list):
        if len(want) != len(got):
            return f"{path}: {len(got)} items instead of {len(want)}"
        s = max(_scale(want), _scale(got))
        for i, (a, b) in enumerate(zip(want, got)):
            d = differ(f"{path}[{i}]", a, b, s)
            if d:
                return d
        return None
    if isinstance(want, dict) and isinstance(got, dict):
        if sorted(want) != sorted(got):
            return f"{path}: keys {sorted(got)} instead of {sorted(want)}"
        s = max(_scale(want), _scale(got))
        for k in want:
            d = differ(f"{path}.{k}", want[k], got[k], s)
            if d:
                return d
        return None
    return None if want == got and type(want) is type(got) else f"{path}: {got!r} instead of {want!r}"


def test_the_comparison_keeps_its_digits() -> None:
    assert differ("", {"x": 3.141592653589793}, {"x": 3.1415926535897936}) is None
    assert differ("", {"v": [1e-15, 700.0]}, {"v": [-3e-14, 700.0]}) is None
    assert differ("", {"x": 3.14159265}, {"x": 3.14159268})
    assert differ("", {"n": 12}, {"n": 13})
    assert differ("", {"x": 1.0}, {"y": 1.0})
    assert differ("", {"v": 1e-15}, {"v": 3e-14})


@pytest.mark.parametrize("name", sorted(cases()))
def test_golden(name: str) -> None:
    path = GOLDEN / f"{name}.json"
    got = compute(name)
    if os.environ.get("AEROPLATE_BLESS") == "1":
        path.write_text(got + "\n")
        return
    d = differ(name, json.loads(path.read_text()), json.loads(got))
    assert d is None, d
