"""Control design from Python: ``aeroplate.design`` gives the CLI's report
(``aeroplate design --format json``), its optimum is the gain's bound where
Ma_c rises with the gain (checked against the runs at the bounds), and bad
inputs are named."""

import json
import subprocess

import pytest

import aeroplate

_CASE = {"modes.x": 8, "modes.y": 4, "modes.retained": 16, "analysis.mach_max": 20.0}


def _coarse() -> aeroplate.Model:
    return aeroplate.Model().with_(_CASE)


def test_the_gain_goes_to_its_bound_where_ma_c_rises_with_it():
    m = _coarse()
    r = aeroplate.design(m, {"control.kd": (0.0, 3e5)})
    assert r["status"] == "optimal"
    (kd,) = r["free"]
    assert kd["key"] == "control.kd" and kd["value"] == 3e5 and kd["active"] == "upper"
    assert kd["gradient"] > 0
    at_bound = m.with_({"control.kd": 3e5}).critical_mach(convergence=False).critical_mach
    assert r["critical_mach"] == pytest.approx(at_bound, rel=1e-9)
    assert r["start_mach"] < r["critical_mach"]
    assert r["check_feasible"] is True


def test_the_cli_gives_the_same_report(cli):
    args = [f"--set={k}={v}" for k, v in _CASE.items()]
    out = subprocess.run(
        [str(cli), "design", "--free", "control.kd=0:3e5", "--format", "json", *args],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    theirs = json.loads(out)
    ours = aeroplate.design(_coarse(), {"control.kd": (0.0, 3e5)})
    assert theirs["critical_mach"] == ours["critical_mach"]
    assert theirs["free"] == ours["free"]
    assert theirs["status"] == ours["status"]


def test_bad_inputs_are_named():
    m = _coarse()
    with pytest.raises(aeroplate.ConfigError, match="design.free.control.kx"):
        aeroplate.design(m, {"control.kx": (0.0, 1.0)})
    with pytest.raises(aeroplate.ConfigError, match="constraints.voltage"):
        aeroplate.design(m, {"control.kd": (0.0, 1.0)}, {"voltage": 100.0})
    with pytest.raises(aeroplate.ConfigError, match="design.free.control.kd"):
        aeroplate.design(m, {"control.kd": (1.0, 2.0)})


def test_a_voltage_limit_binds_the_gain():
    m = _coarse()
    limits = {"max_voltage": 200.0, "voltage_mach": 7.7}
    r = aeroplate.design(m, {"control.kd": (0.0, 3e5)}, limits)
    assert r["status"] == "optimal"
    v = r["voltage"]
    assert v["active"] and 199.0 < v["value"] <= 200.0 and v["mach"] == 7.7
    assert r["free"][0]["value"] < 3e5 and r["free"][0]["active"] is None


def test_the_quick_design_study():
    s = aeroplate.design_study(quick=True)
    assert [d["name"].split(",")[0] for d in s["designs"]] == ["Kd alone", "Kv alone"]
    assert s["designs"][0]["gained"] >= 0.0
    assert all(d["report"]["voltage"]["value"] <= s["paper_voltage"] * (1 + 1e-12) for d in s["designs"])
    assert "| design |" in s["table"] and len(s["scan"]) == 13
    assert [row["modes"] for row in s["lqg"]] == [8, 8, 8, 8, 4]
    assert s["lqg"][4]["status"] == "below_range" and "| LQG controller |" in s["table"]
    assert all(row["peak_voltage"] <= s["paper_voltage"] for row in s["lqg"][2:4])
