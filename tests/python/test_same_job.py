"""Where the CLI and Python do the same job they call one core function:
the sweep's flutter marker, the response at a fraction of Ma_c, and a study
preset's own axes give the same numbers from both."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import SMALL

import aeroplate

SETS = [x for k, v in SMALL.items() for x in ("--set", f"{k}={v}")]


def run(cli: Path, *args: str) -> str:
    out = subprocess.run([str(cli), *args], check=True, capture_output=True, text=True, timeout=300)
    return out.stdout


def test_sweep_marker_is_the_cli_marker(cli: Path, small: aeroplate.Model) -> None:
    machs = np.round(np.arange(2.0, 12.0 + 1e-9, 0.25), 10)
    s = small.sweep(machs)
    doc = json.loads(run(cli, "sweep", "--mach", "2:12:0.25", *SETS, "--format", "json"))
    assert s.flutter.status == doc["status"] == "flutter"
    assert s.flutter.critical_mach == doc["critical_mach"]
    # Independent figures: the marker lies in the sampled bracket where a
    # branch turns unstable, and equals the whole-range search to tolerance.
    crossing = s.first_crossing()
    assert crossing is not None
    k = int(np.searchsorted(machs, crossing[0]))
    assert machs[k - 1] <= s.flutter.critical_mach <= machs[k]
    full = small.critical_mach(convergence=False).critical_mach
    assert full is not None and s.flutter.critical_mach == pytest.approx(full, abs=2e-6)


def test_response_at_a_ratio_is_the_cli_response(cli: Path, small: aeroplate.Model) -> None:
    r = small.response(None, 0.002, 5, mach_ratio=0.9)
    doc = json.loads(
        run(cli, "response", "--mach-ratio", "0.9", "--duration", "0.002", "--samples", "5", *SETS, "--format", "json")
    )
    assert r.mach == doc["mach"]
    assert r.mach == pytest.approx(0.9 * small.mach_at_ratio(1.0), rel=1e-12)
    np.testing.assert_array_equal(r.w[0], doc["probes"][0]["w"])
    # The same run given absolutely.
    same = small.response(r.mach, 0.002, 5)
    np.testing.assert_array_equal(same.w, r.w)
    with pytest.raises(aeroplate.ConfigError, match="mach_ratio"):
        small.response(None, 0.002, 5, mach_ratio=-1.0)
    with pytest.raises(aeroplate.ConfigError, match="mach"):
        small.response(3.0, 0.002, 5, mach_ratio=0.9)


def test_study_preset_runs_the_cli_axes(cli: Path) -> None:
    sets = {"modes.x": 4, "modes.y": 2, "modes.retained": 8}
    s = aeroplate.study_preset("fig4", set=sets, threads=1, convergence=False)
    info = aeroplate.preset_info("fig4")
    assert s.shape == tuple(len(v) for v in info["grid"].values())
    args = [x for k, v in sets.items() for x in ("--set", f"{k}={v}")]
    lines = run(cli, "study", "--preset", "fig4", *args, "--threads", "1", "--no-convergence", "--format", "json")
    rows = [json.loads(line) for line in lines.splitlines() if line.strip()]
    assert len(rows) == len(s)
    for row, mc, st in zip(rows, s.critical_mach, s.status):
        assert row["status"] == st
        assert (row.get("critical_mach") is None and np.isnan(mc)) or row["critical_mach"] == mc
    with pytest.raises(aeroplate.ConfigError, match="study preset") as e:
        aeroplate.study_preset("fig5")
    assert e.value.key == "preset"


def test_response_preset_is_the_cli_series(cli: Path) -> None:
    sets = {"discretization.kind": "sine", **SMALL}
    runs = aeroplate.response_preset("fig9", 0.002, 5, relative=True, set=sets)
    args = [x for k, v in sets.items() for x in ("--set", f"{k}={v}")]
    cmd = ["response", "--preset", "fig9", "--relative", "--duration", "0.002", "--samples", "5"]
    doc = json.loads(run(cli, *cmd, *args, "--format", "json"))
    series = doc["series"]
    assert len(runs) == len(series) >= 2
    for (label, mach_label, r), s in zip(runs, series):
        assert s["label"] == f"{label}, {mach_label}"
        assert r.mach == s["mach"]
        np.testing.assert_array_equal(r.w[0], s["probes"][0]["w"])
    # The ratios are of the first (uncontrolled) series' Ma_c: an independent figure.
    info = aeroplate.preset_info("fig9")
    first = aeroplate.preset("fig9").with_(sets).with_(info["series"][0]["set"]).with_(sets)
    mc = first.mach_at_ratio(1.0)
    assert {round(r.mach / mc, 12) for _, _, r in runs} == {round(x, 12) for x in info["relative_to_critical"]}
    with pytest.raises(aeroplate.ConfigError, match="response preset") as e:
        aeroplate.response_preset("fig4")
    assert e.value.key == "preset"
