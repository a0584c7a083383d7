"""The Python results equal the CLI's for the same case: the same core,
read from the same TOML file, gives the same numbers to the last bit
(JSON carries shortest round-trip floats)."""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import aeroplate

CASE = """
[patch]
x = [0.2, 0.4]
y = [0.1, 0.3]

[gpl]
pattern = "O"
weight_fraction = 0.008

[control]
kd = 1.5e5
ka = 0.3

[modes]
x = 8
y = 4
retained = 16
"""


def run(cli: Path, *args: str) -> str:
    out = subprocess.run([str(cli), *args], check=True, capture_output=True, text=True, timeout=120)
    return out.stdout


@pytest.fixture(scope="module")
def case(tmp_path_factory: pytest.TempPathFactory) -> Path:
    f = tmp_path_factory.mktemp("cli") / "case.toml"
    f.write_text(CASE)
    return f


def test_frequencies_equal_the_cli(cli: Path, case: Path) -> None:
    ours = aeroplate.Model.from_toml(case).frequencies().to_list()
    theirs = json.loads(run(cli, "frequencies", str(case), "--format", "json"))["modes"]
    assert ours == theirs


def test_flutter_equals_the_cli(cli: Path, case: Path) -> None:
    ours = aeroplate.Model.from_toml(case).critical_mach().to_dict()
    theirs: dict[str, Any] = json.loads(run(cli, "flutter", str(case), "--format", "json"))
    for key, value in ours.items():
        assert theirs[key] == value, key


def test_convergence_report_equals_the_cli(cli: Path, case: Path) -> None:
    theirs: dict[str, Any] = json.loads(run(cli, "flutter", str(case), "--format", "json"))
    if theirs.get("convergence") is None:
        pytest.skip("this CLI build reports no convergence")
    c = aeroplate.Model.from_toml(case).critical_mach_converged()
    conv = theirs["convergence"]
    assert [((s["modes"][0], s["modes"][1]), s["critical_mach"]) for s in conv["sequence"]] == c.sequence
    assert conv["extrapolated"] == c.extrapolated and conv["estimated_error"] == c.estimated_error
    assert conv["order"] == c.order and conv["relative_error_of_value"] == c.relative_error_of_value
    assert conv["aligned"] == c.aligned and tuple(conv["periods"]) == c.periods
    assert conv["retained_effect"] == c.retained_effect
    assert theirs["critical_mach"] == c.result.critical_mach


def test_set_overrides_equal_with_(cli: Path, case: Path) -> None:
    m = aeroplate.Model.from_toml(case).with_(**{"gpl.pattern": "X", "control.kd": 3e5})
    theirs = json.loads(
        run(cli, "flutter", str(case), "--set", "gpl.pattern=X", "--set", "control.kd=3e5", "--format", "json")
    )
    assert theirs["critical_mach"] == m.critical_mach().critical_mach


def test_sweep_equals_the_cli(cli: Path, case: Path) -> None:
    s = aeroplate.Model.from_toml(case).sweep(np.array([2.0, 2.5, 3.0]))
    theirs = json.loads(run(cli, "sweep", str(case), "--mach", "2:3:0.5", "--format", "json"))
    assert len(theirs["branches"]) == len(s)
    for b, branch in enumerate(theirs["branches"]):
        assert (branch["p"], branch["q"]) == s.labels[b]
        assert branch["real"] == s.values[:, b].real.tolist()
        assert branch["imag"] == s.values[:, b].imag.tolist()


def test_study_equals_the_cli(cli: Path, case: Path) -> None:
    m = aeroplate.Model.from_toml(case)
    s = aeroplate.study(m, {"gpl.weight_fraction": [0.004, 0.008], "gpl.pattern": ["X", "O"]})
    rows = [
        json.loads(line)
        for line in run(
            cli,
            "study",
            str(case),
            "--vary",
            "gpl.weight_fraction=0.004,0.008",
            "--vary",
            "gpl.pattern=X,O",
            "--format",
            "json",
            "--threads",
            "2",
        ).splitlines()
        if line.strip()
    ]
    rows.sort(key=lambda r: r["index"])
    assert len(rows) == len(s)
    for row, point, mach, ext in zip(rows, s.points, s.critical_mach, s.extrapolated_mach):
        assert row["gpl.weight_fraction"] == point["gpl.weight_fraction"]
        assert row["gpl.pattern"] == point["gpl.pattern"]
        assert (row["critical_mach"] is None and math.isnan(mach)) or row["critical_mach"] == mach
        theirs = (row["convergence"] or {}).get("extrapolated")
        assert (theirs is None and math.isnan(ext)) or theirs == ext


def test_presets_equal_the_cli(cli: Path) -> None:
    sets = {"modes.x": 6, "modes.y": 3, "modes.retained": 12}
    m = aeroplate.preset("section42").with_(**sets)
    args = [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    theirs = json.loads(run(cli, "flutter", "--preset", "section42", *args, "--format", "json"))
    assert theirs["critical_mach"] == m.critical_mach().critical_mach


def test_bad_input_is_refused_alike(cli: Path, tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[gpl]\nweight_fraction = -0.5\n")
    out = subprocess.run([str(cli), "flutter", str(bad)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    with pytest.raises(aeroplate.ConfigError) as e:
        aeroplate.Model.from_toml(bad)
    # Same message: "<file>: invalid `gpl.weight_fraction` = -0.5: ...".
    assert str(e.value) in out.stderr
