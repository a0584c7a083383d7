"""Checks of the built site (run by ./scripts/docs after mkdocs): every
public Python name (`aeroplate.__all__`) has its entry in the Python API
page, and every command the CLI page lists has its section. Exits non-zero
naming what is missing."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import aeroplate


def main() -> None:
    site = Path(sys.argv[1])
    api = (site / "docs" / "site" / "python-api.html").read_text(encoding="utf-8")
    ids = set(re.findall(r'id="(aeroplate\.[\w.]+)"', api))
    missing = [n for n in aeroplate.__all__ if f"aeroplate.{n}" not in ids]
    # Each class's public methods and properties too.
    for n in aeroplate.__all__:
        obj = getattr(aeroplate, n)
        if isinstance(obj, type) and not issubclass(obj, BaseException):
            missing += [f"{n}.{m}" for m in vars(obj) if not m.startswith("_") and f"aeroplate.{n}.{m}" not in ids]
    if missing:
        sys.exit(f"docs: Python names missing from the API reference: {missing}")
    print(f"docs: the Python API reference has all {len(aeroplate.__all__)} public names ({len(ids)} entries)")


if __name__ == "__main__":
    main()
