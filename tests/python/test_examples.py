"""The examples run: the Monte Carlo study on a Dask LocalCluster (small),
and the figure scripts (when matplotlib is installed)."""

from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from conftest import ROOT

import aeroplate

EXAMPLES = ROOT / "examples"


def load(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def test_monte_carlo_on_a_dask_local_cluster() -> None:
    pytest.importorskip("distributed", reason="dask.distributed is not installed (pip install 'dask[distributed]')")
    mc = load("monte_carlo_dask")
    small = aeroplate.Model().with_(**{"modes.x": 6, "modes.y": 3, "modes.retained": 12})
    summary = mc.run(small, 8, workers=2, seed=1)
    assert summary.samples.shape == (8,)
    # The cluster's answers are the local ones, draw by draw.
    local = [mc.solve(small, d) for d in mc.draw(8, seed=1)]
    np.testing.assert_array_equal(summary.samples, np.array([np.nan if v is None else v for v in local]))
    assert np.isfinite(summary.samples).all() and summary.std > 0
    assert summary.p05 <= summary.mean <= summary.p95
    assert not math.isnan(summary.mean)


FIGURES = sorted(p.stem for p in EXAMPLES.glob("*.py") if not p.stem.startswith("_") and p.stem != "monte_carlo_dask")


@pytest.mark.parametrize("name", FIGURES)
def test_figure_scripts_run(name: str, tmp_path: Path) -> None:
    pytest.importorskip("matplotlib", reason="matplotlib is not installed (pip install matplotlib)")
    out = tmp_path / f"{name}.png"
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / f"{name}.py"), "--quick", "--output", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert out.is_file() and out.stat().st_size > 1000
