"""aeroplate.study: the grid's order and shape, lists of points, what is
computed, and per-point errors; each point equals the same model solved alone."""

from __future__ import annotations

import math

import numpy as np
import pytest

import aeroplate


def test_grid_order_shape_and_values(small: aeroplate.Model) -> None:
    g = np.array([0.003, 0.006])
    s = aeroplate.study(small, {"gpl.pattern": ["X", "O"], "gpl.weight_fraction": g})
    assert len(s) == 4 and s.shape == (2, 2)
    assert s.points == [
        {"gpl.pattern": "X", "gpl.weight_fraction": 0.003},
        {"gpl.pattern": "X", "gpl.weight_fraction": 0.006},
        {"gpl.pattern": "O", "gpl.weight_fraction": 0.003},
        {"gpl.pattern": "O", "gpl.weight_fraction": 0.006},
    ]
    for point, r in zip(s.points, s.results):
        alone = small.with_(**point).critical_mach()
        assert r == alone
    grid = s.critical_mach.reshape(s.shape)
    assert grid.shape == (2, 2)
    # More GPL, stiffer plate, later flutter (paper's Fig. 4); X above O.
    assert grid[0, 1] > grid[0, 0] and grid[1, 1] > grid[1, 0]
    assert grid[0, 1] > grid[1, 1]
    assert s.status == ["flutter"] * 4 and s.errors == [None] * 4
    assert np.isfinite(s.flutter_frequency_hz).all()


def test_convergence_reports_per_point(small: aeroplate.Model) -> None:
    s = aeroplate.study(small, {"gpl.pattern": ["X", "O"]})
    for point, r, ext, err in zip(s.points, s.results, s.extrapolated_mach, s.estimated_error):
        alone = small.with_(**point).critical_mach()
        assert r is not None and r.convergence == alone.convergence
        assert ext == alone.extrapolated_mach and err == alone.estimated_error
        assert np.isfinite(ext) and err >= 0
    plain = aeroplate.study(small, {"gpl.pattern": ["X", "O"]}, convergence=False)
    assert np.isnan(plain.extrapolated_mach).all() and np.isnan(plain.estimated_error).all()
    np.testing.assert_array_equal(plain.critical_mach, s.critical_mach)
    assert all(r is not None and r.convergence is None for r in plain.results)


def test_list_of_points(small: aeroplate.Model) -> None:
    pts = [{"control.kd": 1e5}, {"control.kd": 2e5, "control.ka": 0.3}, {"gpl.weight_fraction": -1.0}]
    s = aeroplate.study(small, pts)
    assert s.shape == (3,) and s.points == pts
    assert s.results[0] == small.with_(**pts[0]).critical_mach()
    assert s.results[1] == small.with_(**pts[1]).critical_mach()
    # The refused point is an error in its own row; the others are solved.
    assert s.status[2] == "error" and s.results[2] is None and math.isnan(s.critical_mach[2])
    err = s.errors[2]
    assert err is not None and "gpl.weight_fraction" in err


def test_frequencies_study(small: aeroplate.Model) -> None:
    s = aeroplate.study(small, {"gpl.weight_fraction": [0.0, 0.01]}, compute="frequencies")
    assert s.status == [None, None] and s.results == [None, None]
    f0, f1 = s.frequencies
    assert f0 is not None and f1 is not None
    assert f1.omega[0] > f0.omega[0]
    assert f0 == small.with_(**{"gpl.weight_fraction": 0.0}).frequencies()


def test_unknown_key_and_bad_options(small: aeroplate.Model) -> None:
    with pytest.raises(aeroplate.ConfigError, match="nope"):
        aeroplate.study(small, {"gpl.nope": [1, 2]})
    with pytest.raises(aeroplate.ConfigError, match="no values"):
        aeroplate.study(small, {"gpl.weight_fraction": []})
    with pytest.raises(aeroplate.ConfigError, match="threads"):
        aeroplate.study(small, {"control.kd": [0.0]}, threads=0)
    with pytest.raises(aeroplate.ConfigError, match="compute"):
        aeroplate.study(small, {"control.kd": [0.0]}, compute="nope")
    empty = aeroplate.study(small, [])
    assert len(empty) == 0 and empty.critical_mach.shape == (0,)


def test_a_gain_study_shares_the_structure_and_equals_each_point_alone(small: aeroplate.Model) -> None:
    # The points differ only in their gains: the study assembles and solves
    # the structure once per level and block pattern; each result (its
    # convergence report, spillover check and eigen-solve count included)
    # is the one of the model solved alone, to the bit.
    kd = [0.0, 1.5e5, 3e5]
    kv = [0.0, 20.0]
    s = aeroplate.study(small, {"control.kd": kd, "control.kv": kv}, threads=2)
    assert s.shape == (3, 2) and s.errors == [None] * 6
    for point, r in zip(s.points, s.results):
        alone = small.with_(**point).critical_mach()
        assert r is not None and r == alone
        assert r.to_dict() == alone.to_dict()
    plain = aeroplate.study(small, {"control.kd": kd, "control.kv": kv}, convergence=False)
    for point, r in zip(plain.points, plain.results):
        assert r == small.with_(**point).critical_mach(convergence=False)
