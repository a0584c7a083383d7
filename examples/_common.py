"""Shared plumbing of the figure scripts: command line, quick mode, saving."""

from __future__ import annotations

import argparse
from typing import Any, Optional

import aeroplate

#: The basis of --quick runs (the tests use them): seconds, not minutes.
QUICK_MODES = {"modes.x": 6, "modes.y": 3, "modes.retained": 12}


def parser(doc: Optional[str], default_output: str, presets: Optional[list[str]] = None) -> argparse.ArgumentParser:
    """The common options: --quick, --output, --threads and, for scripts
    that serve several figures, --preset."""
    ap = argparse.ArgumentParser(description=(doc or "").strip().split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="small basis and coarse grids (a smoke run)")
    ap.add_argument("--output", default=default_output, help=f"image file to write (default {default_output})")
    ap.add_argument("--threads", type=int, default=None, help="worker threads of a study (default: one per core)")
    if presets:
        ap.add_argument("--preset", choices=presets, default=presets[0], help="which of the paper's figures")
    return ap


def model(name: str, quick: bool) -> aeroplate.Model:
    """The paper's case `name`, on the small basis when `quick`."""
    m = aeroplate.preset(name)
    return m.with_(**QUICK_MODES) if quick else m


def study_grid(info: dict[str, Any], quick: bool) -> dict[str, Any]:
    """The study grid of a preset (its `preset_info`); with --quick, every fifth weight fraction."""
    grid = dict(info["grid"])
    if quick:
        grid["gpl.weight_fraction"] = grid["gpl.weight_fraction"][::5]
    return grid


def pyplot() -> Any:
    """matplotlib.pyplot on a file backend (matplotlib is optional for the package)."""
    try:
        import matplotlib
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise SystemExit("these examples need matplotlib: pip install matplotlib") from e
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig: Any, path: str) -> None:
    """Write the figure and say where."""
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")
