"""The .pyi stubs match the compiled module (mypy.stubtest), and typed
user code checks against them (mypy)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

import aeroplate


def test_py_typed_ships() -> None:
    pkg = Path(aeroplate.__file__).parent
    assert (pkg / "py.typed").is_file() and (pkg / "_aeroplate.pyi").is_file()


def test_stubtest_against_the_compiled_module() -> None:
    pytest.importorskip("mypy", reason="mypy is not installed (pip install mypy)")
    proc = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "aeroplate"],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT / "tests",
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


USER_CODE = """
from typing import Any
import numpy as np
import numpy.typing as npt
import aeroplate

m: aeroplate.Model = aeroplate.Model().with_(**{"modes.x": 4, "modes.y": 2, "modes.retained": 8})
f: npt.NDArray[np.float64] = m.frequencies().omega_bar
ev: npt.NDArray[np.complex128] = m.eigenvalues(mach=3.0)
r: aeroplate.FlutterResult = m.critical_mach()
mc: float | None = r.critical_mach
s: aeroplate.StudyResult = aeroplate.study(m, {"control.kd": [0.0, 1e5]}, threads=2)
sw: aeroplate.Sweep = m.sweep(np.linspace(2, 3, 3))
case: str | None = s.case
grid: bool = s.is_grid
marker: float | None = sw.flutter.critical_mach
b: aeroplate.Buckling = m.with_(**{"load.nx": -100.0}).buckling()
s_cr: float = b.load_factor
fig4: aeroplate.StudyResult = aeroplate.study_preset("fig4", set={"modes.x": 4}, threads=1)
rep: aeroplate.Reproduction = aeroplate.reproduce("out", quick=True)
md: str | None = rep.text("report.md")
t: aeroplate.Response = m.response(None, 0.01, 11, mach_ratio=0.9)
nl: dict[str, Any] = m.response(8.0, 0.01, 11, nonlinear=True)
lc: dict[str, Any] = m.lco(np.linspace(8, 9, 3), probe=(0.3, 0.2))
pb: dict[str, Any] = m.postbuckling("load.delta_t", np.linspace(0, 40, 5))
rc: dict[str, Any] = m.regime_chart("load.delta_t", np.linspace(0, 10, 3), [2.0, 5.0])
sl: aeroplate.StudyResult = aeroplate.study(m, {"control.kd": [0.0]}, compute="lco")
amp: npt.NDArray[np.float64] = sl.lco_amplitude
vp: npt.NDArray[np.float64] = sl.lco_voltage_peak
st_ok: npt.NDArray[np.bool_] = sl.lco_stable
try:
    aeroplate.preset("fig8")
except aeroplate.ConfigError as e:
    key: str | None = e.key
"""


def test_user_code_type_checks(tmp_path: Path) -> None:
    pytest.importorskip("mypy", reason="mypy is not installed (pip install mypy)")
    f = tmp_path / "user.py"
    f.write_text(USER_CODE)
    bad = tmp_path / "bad.py"
    bad.write_text("import aeroplate\nx: int = aeroplate.Model().critical_mach()\n")
    ok = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--python-version", "3.10", str(f)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert ok.returncode == 0, ok.stdout + ok.stderr
    wrong = subprocess.run(
        [sys.executable, "-m", "mypy", str(bad)], capture_output=True, text=True, timeout=300, cwd=tmp_path
    )
    assert wrong.returncode == 1 and "FlutterResult" in wrong.stdout
