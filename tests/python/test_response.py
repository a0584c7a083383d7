"""Model.response: the core's exact propagator through Python, checked
against the eigenvalues (growth rate above the flutter point) and the
energy of the undamped in-vacuo system."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import aeroplate


def test_default_response_shapes(tiny: aeroplate.Model) -> None:
    r = tiny.response(3.0, 0.05, 501)
    assert len(r) == 501 and r.time.shape == (501,) and r.w.shape == (1, 501)
    assert r.probes == [(0.3, 0.2)] and r.mach == 3.0
    assert r.w[0, 0] == pytest.approx(1e-3, abs=1e-15)  # 1 mm of r_(1,1) at the centre
    assert r.coordinates is None and r.voltage is not None
    assert pickle.loads(pickle.dumps(r)) == r


def test_growth_rate_is_the_leading_eigenvalue(tiny: aeroplate.Model) -> None:
    """Far above the flutter point the response grows as exp(Re(lambda_max) t)."""
    mc = tiny.critical_mach().critical_mach
    assert mc is not None
    mach = 1.05 * mc
    growth = tiny.eigenvalues(mach).real.max()
    t_end = 40.0 / growth if growth > 0 else 1.0
    r = tiny.response(mach, t_end, 4001, coordinates=True)
    assert r.coordinates is not None
    amp = np.abs(r.coordinates).max(axis=0)
    late = slice(3000, 4001)
    # Envelope slope of log|r| over the last quarter ~ growth rate.
    peaks = np.log(np.maximum.accumulate(amp[late]))
    slope = (peaks[-1] - peaks[0]) / (r.time[late][-1] - r.time[late][0])
    assert slope == pytest.approx(growth, rel=0.05)


def test_in_vacuo_energy_is_conserved() -> None:
    m = aeroplate.Model.from_dict({"modes": {"x": 4, "y": 2}})  # no patch: conservative in vacuo
    r = m.response(3.0, 0.02, 201, aerodynamics=False, coordinates=True, initial={"mode": (2, 1), "amplitude": 2e-3})
    assert r.mach is None and r.coordinates is not None and r.velocities is not None
    mats = m.matrices(3.0)
    e = [0.5 * (v @ mats["Ms"] @ v + x @ mats["Ks"] @ x) for x, v in zip(r.coordinates.T, r.velocities.T)]
    np.testing.assert_allclose(e, e[0], rtol=1e-9)


def test_loads_and_mach_ratio(small: aeroplate.Model) -> None:
    ctrl = small.with_(**{"control.kd": 1.5e5})
    r = ctrl.response(
        3.0, 0.05, 101, load={"shape": "step", "pressure": 200.0, "start": 0.01}, initial={"impulse": 0.0}
    )
    assert r.pressure[0] == 0.0 and r.pressure[-1] == 200.0
    assert r.peak_voltage is not None and r.peak_voltage > 0
    h = small.response(3.0, 0.05, 101, load={"shape": "harmonic", "pressure": 10.0, "frequency_hz": 50.0})
    assert np.abs(h.pressure).max() == pytest.approx(10.0, rel=1e-2)
    mc = small.critical_mach().critical_mach
    assert small.mach_at_ratio(0.99) == pytest.approx(0.99 * mc)


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"mach": 0.8}, "mach"),
        ({"samples": 1}, None),
        ({"initial": {"amplitud": 1.0}}, "initial.amplitud"),
        ({"initial": {"mode": "one"}}, "initial.mode"),
        ({"load": {"shape": "saw", "pressure": 1.0}}, "load.shape"),
        ({"load": {"shape": "pulse", "pressure": 1.0}}, "load.duration"),
        ({"load": {"pressure": float("nan")}}, "load.pressure"),
        ({"load": {"pressure": 1.0, "duration": 0.1}}, "load.duration"),
        ({"initial": {"static_pressure": 1.0, "impulse": 1.0}}, "initial.impulse"),
        ({"probes": [(5.0, 5.0)]}, None),
    ],
)
def test_bad_response_arguments(small: aeroplate.Model, kwargs: dict, key: str | None) -> None:
    args = {"mach": 3.0, "duration": 0.01, "samples": 11, **kwargs}
    with pytest.raises(aeroplate.ConfigError) as e:
        small.response(**args)
    if key is not None:
        assert e.value.key == key, str(e.value)
