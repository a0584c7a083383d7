"""The real panel of examples/real_panel.toml (a clamped, heated [45/-45/0/90]s
carbon-fibre skin with two patches in flow at 30 degrees) through every
analysis from Python: against independent figures (the critical temperature
bracketed by the lowest frequency, the sweep's crossing of Re lambda = 0,
the response's growth against the least stable eigenvalue) and against the
CLI's JSON for the same file, to the bit."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT

import aeroplate

CASE = ROOT / "examples" / "real_panel.toml"


@pytest.fixture(scope="module")
def panel() -> aeroplate.Model:
    return aeroplate.Model.from_toml(CASE)


def cli_json(cli: Path, *args: str) -> dict:
    out = subprocess.run([str(cli), *args], check=True, capture_output=True, text=True, timeout=120)
    return json.loads(out.stdout)


def test_buckling_and_frequencies_bracket_the_critical_temperature(panel: aeroplate.Model) -> None:
    b = panel.buckling()
    dt_cr = 20.0 * b.load_factor
    w0 = panel.with_(**{"load.delta_t": 0.0}).frequencies().omega[0]
    for t in (0.5, 0.999):
        w = panel.with_(**{"load.delta_t": t * dt_cr}).frequencies().omega[0]
        # omega_1^2 is concave in dT and vanishes at dT_cr: at least 1 - t of its cold value.
        assert (w / w0) ** 2 >= (1.0 - t) * (1.0 - 1e-9)
    assert (w / w0) ** 2 < 0.01
    with pytest.raises(aeroplate.ConfigError, match="load"):
        panel.with_(**{"load.delta_t": 1.001 * dt_cr}).frequencies()


def test_flutter_is_the_sweeps_crossing_and_the_study_row(panel: aeroplate.Model) -> None:
    r = panel.critical_mach()
    mc = r.critical_mach
    assert mc is not None and r.to_dict()["spillover"]["stable"]
    step = 0.01
    machs = np.arange(1.5, mc + 0.2, step)
    s = panel.sweep(machs)
    top = s.values.real.max(axis=1)
    k = int(np.argmax(top > 0.0))
    assert k > 0
    crossing = machs[k - 1] + step * top[k - 1] / (top[k - 1] - top[k])
    assert abs(crossing - mc) < step
    st = aeroplate.study(panel, {"load.delta_t": [20.0]}, threads=1)
    assert st.critical_mach[0] == mc


def test_response_follows_the_least_stable_eigenvalue(panel: aeroplate.Model) -> None:
    mc = panel.critical_mach().critical_mach
    for ratio in (0.95, 1.05):
        mach = panel.mach_at_ratio(ratio)
        eta = panel.eigenvalues(mach).real.max()
        assert np.sign(eta) == np.sign(ratio - 1.0)
        r = panel.response(mach, 4.0 / abs(eta), 4001)
        w = r.w[0]
        n = len(w) // 5
        growth = np.log(np.abs(w[-n:]).max() / np.abs(w[:n]).max())
        assert np.sign(growth) == np.sign(eta), (ratio, growth, eta, mc)
        assert r.voltages is not None and r.voltages.shape == (2, len(r.time))


def test_the_real_panel_equals_the_cli(cli: Path, panel: aeroplate.Model) -> None:
    p = str(CASE)
    assert panel.frequencies().to_list() == cli_json(cli, "frequencies", p, "--format", "json")["modes"]
    assert panel.buckling().load_factor == cli_json(cli, "buckling", p, "--json")["load_factor"]
    ours = panel.critical_mach().to_dict()
    theirs = cli_json(cli, "flutter", p, "--format", "json")
    for key, value in ours.items():
        assert theirs[key] == value, key
    s = panel.sweep(np.array([1.9, 2.0, 2.1]))
    sw = cli_json(cli, "sweep", p, "--mach", "1.9:2.1:0.1", "--format", "json")
    for b, branch in enumerate(sw["branches"]):
        assert branch["real"] == s.values[:, b].real.tolist()
        assert branch["imag"] == s.values[:, b].imag.tolist()
    r = panel.response(2.0, 0.01, 11)
    rc = cli_json(cli, "response", p, "--mach", "2.0", "--duration", "0.01", "--samples", "11", "--format", "json")
    assert rc["probes"][0]["w"] == r.w[0].tolist()
    assert rc["peak_voltages"] == r.peak_voltages


def test_the_thermal_preset_is_a_study_of_the_temperature_rise() -> None:
    assert "thermal" in aeroplate.preset_names()
    info = aeroplate.preset_info("thermal")
    assert info["kind"] == "study" and info["critical_mach"]
    temps = info["grid"]["load.delta_t"]
    m = aeroplate.preset("thermal")
    dt_cr = m.to_dict()["load"]["delta_t"] * m.buckling().load_factor
    assert temps[0] == 0.0 and max(temps) < dt_cr
