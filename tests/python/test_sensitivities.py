"""Flutter sensitivities dMa_c/dp from Python: the same numbers as the CLI's
``flutter --sensitivities``, and dMa_c/dKd against a central difference of
whole-space runs through the Python API (an independent figure)."""

import json
import subprocess

import pytest

import aeroplate


def _plate() -> aeroplate.Model:
    return aeroplate.Model().with_({"control.kd": 3e5, "analysis.tolerance": 1e-10})


def test_kd_sensitivity_matches_a_central_difference():
    m = _plate()
    r = m.critical_mach(convergence=False, sensitivities=True)
    s = r.sensitivities
    assert s is not None and r.sensitivity_notes == []
    assert set(s) >= {"control.kd", "control.kv", "control.ka", "patch.x[0]", "control.sensor[1]"}
    h = 2e4

    def mach(kd: float) -> float:
        value = m.with_({"control.kd": kd}).critical_mach(convergence=False).critical_mach
        assert value is not None
        return value

    fd = (mach(3e5 + h) - mach(3e5 - h)) / (2 * h)
    assert s["control.kd"] == pytest.approx(fd, rel=1e-4)


def test_without_asking_there_are_none():
    r = _plate().critical_mach(convergence=False)
    assert r.sensitivities is None and r.sensitivity_notes == []


def test_the_cli_gives_the_same_numbers(cli):
    out = subprocess.run(
        [
            str(cli),
            "flutter",
            "--no-convergence",
            "--sensitivities",
            "--format",
            "json",
            "--set",
            "control.kd=3e5",
            "--set",
            "analysis.tolerance=1e-10",
        ],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    theirs = json.loads(out)["sensitivities"]
    ours = _plate().critical_mach(convergence=False, sensitivities=True).sensitivities
    assert theirs == ours
