"""LQG control (control.kind = "lqg") against independent figures: scipy's
Riccati solver for both design equations, numpy's eigenvalues for the
separation principle, and the model's own closed-loop eigenvalues."""

import numpy as np
import pytest
import scipy.linalg

import aeroplate

SINE = {
    "discretization.kind": "sine",
    "modes.x": 8,
    "modes.y": 4,
    "modes.retained": 8,
    "control.kind": "lqg",
    "control.lqg.modes": 8,
}


@pytest.fixture(scope="module")
def model():
    return aeroplate.Model.default().with_(SINE)


@pytest.fixture(scope="module")
def parts(model):
    return aeroplate.lqg_design(model)


def test_regulator_riccati_matches_scipy(parts):
    x = scipy.linalg.solve_continuous_are(parts["A"], parts["B"], parts["Q"], parts["R"])
    err = np.linalg.norm(parts["X"] - x) / np.linalg.norm(x)
    assert err < 1e-8, err
    k = np.linalg.solve(parts["R"], parts["B"].T @ x)
    assert np.linalg.norm(parts["K"] - k) / np.linalg.norm(k) < 1e-8


def test_estimator_riccati_matches_scipy(parts):
    a, c = parts["A"], parts["C"]
    p = scipy.linalg.solve_continuous_are(a.T, c.T, parts["W"], parts["V"])
    err = np.linalg.norm(parts["P"] - p) / np.linalg.norm(p)
    assert err < 1e-8, err
    gain = p @ c.T @ np.linalg.inv(parts["V"])
    assert np.linalg.norm(parts["L"] - gain) / np.linalg.norm(gain) < 1e-8
    assert max(parts["residuals"]) < 1e-10


def _matched(a, b):
    """Largest distance of each of a to its nearest unused b, relative to max |a|."""
    b = list(b)
    worst = 0.0
    for z in a:
        k = int(np.argmin([abs(z - w) for w in b]))
        worst = max(worst, abs(z - b.pop(k)))
    return worst / max(abs(z) for z in a)


def test_closed_loop_is_the_union_of_regulator_and_estimator(model, parts):
    a, b, c, k, gain = parts["A"], parts["B"], parts["C"], parts["K"], parts["L"]
    union = np.concatenate([np.linalg.eigvals(a - b @ k), np.linalg.eigvals(a - gain @ c)])
    # The model keeps exactly the design modes: its closed loop at the design
    # Mach number is the design's, eigenvalues in 1/s.
    ev = model.eigenvalues(parts["design_mach"]) / parts["time_scale"]
    assert len(ev) == 32
    assert _matched(ev, union) < 1e-8


def test_flutter_reports_the_controller(model):
    r = model.critical_mach(convergence=False).to_dict()
    assert r["controller"]["order"] == 16
    assert r["controller"]["design_modes"] == 8
    assert r["status"] == "flutter"


def test_static_gain_beside_lqg_is_named():
    with pytest.raises(aeroplate.ConfigError, match="control.kd"):
        aeroplate.Model.default().with_({**SINE, "control.kd": 1e5})
    with pytest.raises(aeroplate.ConfigError, match="control.kind"):
        aeroplate.lqg_design(aeroplate.Model.default())


def test_a_sweep_tracks_the_closed_loops_structural_branches(model):
    machs = np.linspace(6.0, 7.0, 5)
    s = model.sweep(list(machs))
    # One row per Mach number, one column per structural branch (8 kept).
    assert s.values.shape == (len(machs), 8)
    for k, m in enumerate(machs):
        closed = model.eigenvalues(m)
        assert len(closed) == 32
        for z in s.values[k]:
            assert np.min(np.abs(closed - z)) <= 1e-12 * max(abs(z), 1.0)
