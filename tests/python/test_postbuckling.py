"""Model.postbuckling through Python, on a heated aluminium square (0.3 m,
2 mm, sliding edges, 12 x 12 sine modes, a one-mode von Karman model: a call
takes milliseconds): the dict's arrays and scalars, the buckling temperature
and the one-mode centre deflection against their closed forms, the mirror
branches, the flat plate's stability on either side of the buckling value,
the rows of the CLI's ``aeroplate postbuckling``, and errors naming the key."""

from __future__ import annotations

import csv
import io
import math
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
inplane = "SSSS"
[materials.al]
kind = "isotropic"
youngs_modulus = 70e9
poisson_ratio = 0.3
density = 2700.0
thermal_expansion = 23e-6
[[layer]]
thickness = 0.002
material = "al"
[modes]
x = 12
y = 12
[nonlinear]
modes = 1
"""

#: pi^2 h^2 (1/a^2 + 1/b^2) / (12 (1 + nu) alpha).
CRITICAL = math.pi**2 * 0.002**2 * (2 / 0.3**2) / (12 * 1.3 * 23e-6)

#: sqrt((dT/dT_cr - 1) / 1.31625) at dT = 2 dT_cr.
AT_TWICE = 0.871627

VALUES = [1.0, 2 * 2.445090]

COLUMNS = ("value", "centre_deflection", "stable", "branch")


@pytest.fixture(scope="module")
def plate() -> aeroplate.Model:
    return aeroplate.Model.from_toml_str(CASE)


@pytest.fixture(scope="module")
def report(plate: aeroplate.Model) -> dict[str, Any]:
    return plate.postbuckling("load.delta_t", VALUES)


def check_columns(d: dict[str, Any], n: int) -> None:
    for k in ("value", "centre_deflection"):
        assert isinstance(d[k], np.ndarray) and d[k].dtype == np.float64 and d[k].shape == (n,), k
    assert d["stable"].dtype == np.bool_ and d["stable"].shape == (n,)
    assert d["branch"].dtype == np.int64 and d["branch"].shape == (n,)


def test_shapes_and_scalars(report: dict[str, Any]) -> None:
    check_columns(report, 4)
    curve = report["branch_curve"]
    assert set(curve) == set(COLUMNS)
    check_columns(curve, len(curve["value"]))
    assert len(curve["value"]) > 5
    assert report["key"] == "load.delta_t" and report["modes"] == 1
    assert isinstance(report["critical"], float)
    assert isinstance(report["stop"], str) and "largest requested" in report["stop"]


def test_the_closed_forms(report: dict[str, Any]) -> None:
    assert report["critical"] == pytest.approx(CRITICAL, abs=1e-5)
    assert report["critical"] == pytest.approx(2.445090, abs=1e-5)
    v, w, stable, branch = (report[k] for k in COLUMNS)
    # Below: the flat plate alone, stable.
    assert (v[0], w[0], stable[0], branch[0]) == (1.0, 0.0, True, 0)
    # Above: the flat plate unstable, and the two mirror branches, stable.
    above = v > report["critical"]
    assert above.sum() == 3 and sorted(branch[above].tolist()) == [0, 1, 2]
    flat = above & (branch == 0)
    assert w[flat].tolist() == [0.0] and not stable[flat].any()
    one, two = w[branch == 1][0], w[branch == 2][0]
    assert one == pytest.approx(AT_TWICE, abs=1e-5)
    assert two == -one
    assert stable[branch > 0].all()
    # The traced branch leaves the buckling point and is stable throughout.
    curve = report["branch_curve"]
    assert (curve["branch"] == 1).all() and curve["stable"].all()
    assert (curve["value"] > report["critical"] - 1e-9).all()


def test_a_compression_and_an_array(plate: aeroplate.Model) -> None:
    r = plate.with_(**{"nonlinear.modes": 4}).postbuckling("load.nx", np.array([-40000.0, -10000.0]))
    assert r["key"] == "load.nx" and r["critical"] < 0
    v, w, stable, branch = (r[k] for k in COLUMNS)
    assert ((v == -10000.0) & (branch == 0) & stable).any()
    assert ((v == -40000.0) & (branch == 1) & (w > 0.5)).any()


def test_the_rows_of_the_cli(report: dict[str, Any], cli: Path, tmp_path: Path) -> None:
    case = tmp_path / "heat.toml"
    case.write_text(CASE)
    vary = "load.delta_t=" + ",".join(repr(v) for v in VALUES)
    out = subprocess.run(
        [str(cli), "postbuckling", str(case), "--vary", vary, "--format", "csv"], capture_output=True, text=True
    )
    if out.returncode == 2 and "unrecognized subcommand" in out.stderr:
        pytest.skip("the CLI found is older than `aeroplate postbuckling`")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[0] == "delta_t,centre_deflection,stable,branch"
    rows = list(csv.DictReader(io.StringIO(out.stdout)))
    assert [float(x["delta_t"]) for x in rows] == report["value"].tolist()
    assert [float(x["centre_deflection"]) for x in rows] == report["centre_deflection"].tolist()
    assert [x["stable"] == "true" for x in rows] == report["stable"].tolist()
    assert [int(x["branch"]) for x in rows] == report["branch"].tolist()


@pytest.mark.parametrize(
    "key, values, named",
    [
        ("plate.length", [1.0, 2.0], "key"),
        ("load.delta_t", [], "load.delta_t"),
        ("load.delta_t", [1.0, float("nan")], "load.delta_t"),
    ],
)
def test_errors_name_the_key(plate: aeroplate.Model, key: str, values: list[float], named: str) -> None:
    with pytest.raises(aeroplate.ConfigError) as e:
        plate.postbuckling(key, values)
    assert (e.value.kind, e.value.key) == ("invalid_parameter", named)
    assert key in str(e.value)


def test_errors_of_the_model(plate: aeroplate.Model) -> None:
    with pytest.raises(aeroplate.ConfigError) as e:
        plate.with_(**{"nonlinear.modes": 0}).postbuckling("load.delta_t", [4.0])
    assert (e.value.kind, e.value.key) == ("invalid_parameter", "nonlinear.modes")
