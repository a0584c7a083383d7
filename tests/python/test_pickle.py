"""Models and results pickle (so that a study can run on any distributed
engine) and compare equal after the round trip."""

from __future__ import annotations

import copy
import pickle

import numpy as np

import aeroplate


def roundtrip(x: object) -> object:
    return pickle.loads(pickle.dumps(x, protocol=pickle.HIGHEST_PROTOCOL))


def test_model_pickles_as_its_case(small: aeroplate.Model) -> None:
    m = small.with_(**{"control.kd": 1.5e5, "gpl.pattern": "O", "flow.air_density": 0.4135})
    back = roundtrip(m)
    assert isinstance(back, aeroplate.Model) and back == m and hash(back) == hash(m)
    assert back.to_toml() == m.to_toml()
    np.testing.assert_array_equal(back.eigenvalues(3.0), m.eigenvalues(3.0))
    assert copy.deepcopy(m) == m and copy.copy(m) == m
    assert roundtrip(aeroplate.Model()) == aeroplate.Model()


def test_results_pickle(small: aeroplate.Model) -> None:
    r = small.critical_mach()
    assert roundtrip(r) == r
    none = small.with_(**{"analysis.mach_max": 2.0}).critical_mach()
    assert roundtrip(none) == none
    f = small.frequencies()
    fb = roundtrip(f)
    assert fb == f
    assert isinstance(fb, aeroplate.NaturalModes)
    np.testing.assert_array_equal(fb.omega_bar, f.omega_bar)
    s = small.sweep(np.linspace(2, 3, 5))
    assert roundtrip(s) == s and roundtrip(s).flutter == s.flutter
    b = small.with_(**{"load.nx": -100.0}).buckling()
    bb = roundtrip(b)
    assert isinstance(bb, aeroplate.Buckling) and bb == b and bb.to_dict() == b.to_dict()
    c = small.critical_mach_converged()
    assert roundtrip(c) == c
    st = aeroplate.study(small, {"control.kd": [0.0, 3e5]}, compute="both")
    sb = roundtrip(st)
    assert isinstance(sb, aeroplate.StudyResult)
    np.testing.assert_array_equal(sb.critical_mach, st.critical_mach)
    assert sb.points == st.points and sb.shape == st.shape and sb.status == st.status
    assert sb.results == st.results and sb.frequencies == st.frequencies and sb.errors == st.errors
