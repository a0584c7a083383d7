"""Model.regime_chart through Python, on a heated aluminium square (0.3 m,
2 mm, 12 x 4 sine modes, a six-mode von Karman model; the 3 x 3 grid takes
about a second): the dict's arrays and scalars, the regimes the core
measured at four points, the row of the CLI's ``aeroplate chart`` at one
point, and errors naming the key or the Mach number."""

from __future__ import annotations

import csv
import io
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import aeroplate

CASE = """
[plate]
length = 0.3
width = 0.3
[analysis]
mach_min = 1.5
mach_max = 60
[materials.al]
kind = "isotropic"
youngs_modulus = 70e9
poisson_ratio = 0.3
density = 2700
thermal_expansion = 23e-6
[[layer]]
thickness = 0.002
material = "al"
[modes]
x = 12
y = 4
[nonlinear]
modes = 6
"""

VALUES = [0.0, 4.89018, 9.78036]
MACHS = [2.0, 5.0, 8.0]


@pytest.fixture(scope="module")
def plate() -> aeroplate.Model:
    return aeroplate.Model.from_toml_str(CASE)


@pytest.fixture(scope="module")
def chart(plate: aeroplate.Model) -> dict[str, Any]:
    return plate.regime_chart("load.delta_t", VALUES, np.array(MACHS))


def at(chart: dict[str, Any], value: float, mach: float) -> int:
    (i,) = np.flatnonzero((chart["value"] == value) & (chart["mach"] == mach))
    return int(i)


def test_shapes_and_scalars(chart: dict[str, Any]) -> None:
    for k in ("value", "mach", "amplitude", "mean"):
        assert isinstance(chart[k], np.ndarray) and chart[k].dtype == np.float64 and chart[k].shape == (9,), k
    assert chart["levels"].dtype == np.int64 and chart["levels"].shape == (9,)
    for k in ("regime", "error"):
        assert isinstance(chart[k], list) and len(chart[k]) == 9 and all(isinstance(s, str) for s in chart[k]), k
    assert chart["key"] == "load.delta_t" and chart["modes"] == 6
    # Values slowest, Mach fastest.
    assert chart["value"].tolist() == [v for v in VALUES for _ in MACHS]
    assert chart["mach"].tolist() == MACHS * 3
    assert chart["error"] == [""] * 9
    assert set(chart["regime"]) <= {"flat", "buckled", "periodic", "chaotic"}


def test_the_measured_regimes(chart: dict[str, Any]) -> None:
    r = chart["regime"]
    assert r[at(chart, 0.0, 2.0)] == "flat"
    cycle = at(chart, 0.0, 8.0)
    assert (r[cycle], chart["levels"][cycle]) == ("periodic", 1)
    assert chart["amplitude"][cycle] == pytest.approx(0.371499, abs=1e-4)
    buckled = at(chart, 4.89018, 2.0)
    assert r[buckled] == "buckled"
    assert chart["mean"][buckled] == pytest.approx(0.602041, abs=1e-4)
    assert r[at(chart, 9.78036, 5.0)] == "chaotic"


def test_the_row_of_the_cli(chart: dict[str, Any], cli: Path, tmp_path: Path) -> None:
    case = tmp_path / "heat.toml"
    case.write_text(CASE)
    args = [str(cli), "chart", str(case), "--vary", "load.delta_t=0", "--mach", "8", "--format", "csv"]
    out = subprocess.run(args, capture_output=True, text=True)
    if out.returncode == 2 and "unrecognized subcommand" in out.stderr:
        pytest.skip("the CLI found is older than `aeroplate chart`")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[0] == "delta_t,mach,regime,amplitude,mean,levels,error"
    (row,) = list(csv.DictReader(io.StringIO(out.stdout)))
    i = at(chart, 0.0, 8.0)
    assert row["regime"] == chart["regime"][i] and row["error"] == ""
    assert float(row["amplitude"]) == chart["amplitude"][i]
    assert float(row["mean"]) == chart["mean"][i]
    assert int(row["levels"]) == chart["levels"][i]


@pytest.mark.parametrize(
    "key, values, machs, named",
    [
        ("plate.length", [1.0, 2.0], [2.0], "key"),
        ("load.delta_t", [0.0] * 101, [2.0] * 100, "key"),
        ("load.delta_t", [1.0], [0.5], "mach"),
        ("load.delta_t", [float("nan")], [2.0], "load.delta_t"),
    ],
)
def test_errors_name_the_key(
    plate: aeroplate.Model, key: str, values: list[float], machs: list[float], named: str
) -> None:
    with pytest.raises(aeroplate.ConfigError) as e:
        plate.regime_chart(key, values, machs)
    assert (e.value.kind, e.value.key) == ("invalid_parameter", named)
