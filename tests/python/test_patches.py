"""Several patches through Python: every patch's voltage as one array, the
spillover check in the flutter result, and entry keys in errors and
``with_`` (MODEL.md section 13)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import aeroplate

TWO = """
[modes]
x = 8
y = 4
[[patch]]
x = [0.1, 0.25]
y = [0.05, 0.2]
kd = 1e5
[[patch]]
x = [0.35, 0.5]
y = [0.2, 0.35]
kd = -4e4
"""


def test_each_voltage_is_its_gain_times_the_sensor_displacement() -> None:
    m = aeroplate.Model.from_toml_str(TWO)
    probes = [(0.175, 0.125), (0.425, 0.275)]  # the patch centres: their sensors
    r = m.response(2.5, 0.01, 51, probes=probes)
    assert r.voltage is None and r.voltages.shape == (2, 51)
    for k, gain in enumerate([1e5, -4e4]):
        np.testing.assert_allclose(r.voltages[k], gain * r.w[k], rtol=0, atol=1e-9 * np.abs(r.voltages[k]).max())
        assert r.peak_voltages[k] == np.abs(r.voltages[k]).max()
    assert pickle.loads(pickle.dumps(r)) == r


def test_one_patch_gives_one_row() -> None:
    m = aeroplate.Model.from_toml_str("[modes]\nx = 6\ny = 3\n[patch]\n[control]\nkd = 1e5\n")
    r = m.response(2.5, 0.01, 11)
    assert r.voltages.shape == (1, 11)
    np.testing.assert_array_equal(r.voltages[0], r.voltage)


def test_spillover_is_reported_with_a_gain() -> None:
    m = aeroplate.Model.from_toml_str("[modes]\nx = 8\ny = 4\n[patch]\n[control]\nkv = 10.0\n")
    d = m.critical_mach(convergence=False).to_dict()
    assert d["spillover"]["stable"] is False
    assert tuple(d["spillover"]["unstable_mode"]) == (1, 1)


def test_entry_keys() -> None:
    m = aeroplate.Model.from_toml_str(TWO)
    assert m.with_(**{"patch.2.kd": 0.0}).to_dict()["patch"][1]["kd"] == 0.0
    with pytest.raises(ValueError, match="patch.3.kd"):
        m.with_(**{"patch.3.kd": 1.0})
