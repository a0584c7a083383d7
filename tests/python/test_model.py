"""Model construction, copies, conversions, and results checked against
independent figures (closed forms, numpy's own eigen-solver)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import aeroplate


def test_default_is_the_papers_section_43_case() -> None:
    m = aeroplate.Model()
    assert m == aeroplate.Model.default()
    d = m.to_dict()
    assert d["gpl"]["pattern"] == "X" and d["gpl"]["weight_fraction"] == 0.006
    assert d["plate"] == {"length": 0.6, "width": 0.4, "thickness": 0.006, "layers": 10}
    # Under the default kind = "auto" a patch case is on the spline basis
    # (12 spans, degree 4, graded: 26 x 26 functions) reduced to 40 modes;
    # the sine basis, one key away, is 48 x 16 reduced to 40.
    assert "patch" in d and d["discretization"] == {"kind": "auto"}
    assert m.basis == "spline" and m.modes == (26, 26) and m.dof == 40
    sine = m.with_(**{"discretization.kind": "sine"})
    assert sine.basis == "sine" and sine.modes == (48, 16) and sine.dof == 40
    assert "spline 26x26 -> 40 modes" in repr(m) and "sine 48x16 -> 40 modes" in repr(sine)


def test_with_returns_a_changed_copy(small: aeroplate.Model) -> None:
    changed = small.with_(**{"control.kd": 3e5, "gpl.pattern": "O"})
    assert changed is not small and changed != small
    assert small.to_dict()["control"]["kd"] == 0.0
    assert changed.to_dict()["control"]["kd"] == 3e5
    assert changed.to_dict()["gpl"]["pattern"] == "O"
    # Positional mapping, numpy scalars and arrays are values too.
    same = small.with_({"control.kd": np.float64(3e5)}, **{"gpl.pattern": "O"})
    assert same == changed
    moved = small.with_(**{"patch.x": np.array([0.1, 0.3])})
    assert moved.to_dict()["patch"]["x"] == [0.1, 0.3]


def test_toml_and_dict_round_trip(small: aeroplate.Model, tmp_path: Path) -> None:
    text = small.to_toml()
    assert aeroplate.Model.from_toml_str(text) == small
    f = tmp_path / "case.toml"
    f.write_text(text)
    assert aeroplate.Model.from_toml(f) == small
    assert aeroplate.Model.from_toml(str(f)) == small
    assert aeroplate.Model.from_dict(small.to_dict()) == small
    assert hash(aeroplate.Model.from_dict(small.to_dict())) == hash(small)


def test_from_dict_reads_like_a_file() -> None:
    # A missing [patch] table means no patch, as in a file.
    m = aeroplate.Model.from_dict({"modes": {"x": 4, "y": 2}, "gpl": {"pattern": "O"}})
    d = m.to_dict()
    assert "patch" not in d and d["gpl"]["pattern"] == "O" and m.modes == (4, 2)


def isotropic_frequencies(
    p: np.ndarray, q: np.ndarray, a: float, b: float, h: float, e: float, nu: float, rho: float
) -> np.ndarray:
    """Navier's closed form for a simply supported isotropic Kirchhoff plate."""
    d = e * h**3 / (12 * (1 - nu**2))
    return np.pi**2 * np.sqrt(d / (rho * h)) * ((p / a) ** 2 + (q / b) ** 2)


def test_pure_epoxy_plate_matches_navier() -> None:
    m = aeroplate.Model.from_dict(
        {
            "gpl": {"weight_fraction": 0.0},
            "modes": {"x": 5, "y": 4},
            "plate": {"length": 0.6, "width": 0.4, "thickness": 0.006},
        }
    )
    f = m.frequencies()
    assert len(f) == 20
    expect = isotropic_frequencies(f.p, f.q, 0.6, 0.4, 0.006, 3.0e9, 0.34, 1200.0)
    np.testing.assert_allclose(f.omega, expect, rtol=1e-10)
    np.testing.assert_allclose(f.frequency_hz, f.omega / (2 * np.pi), rtol=1e-14)
    np.testing.assert_allclose(f.omega_bar, f.omega * 0.006 * math.sqrt(1200.0 / 3.0e9), rtol=1e-14)
    assert (np.diff(f.omega) >= 0).all() and (f.p[0], f.q[0]) == (1, 1)
    assert f.to_list()[0] == {
        "p": 1,
        "q": 1,
        "omega": f.omega[0],
        "frequency_hz": f.frequency_hz[0],
        "omega_bar": f.omega_bar[0],
    }


def test_matrices_give_the_same_eigenvalues_to_numpy(tiny: aeroplate.Model) -> None:
    """The state matrix built here from M, C, K has the core's eigenvalues
    (the model keeps every structural mode, so the change of basis is exact)."""
    mach = 3.0
    mats = tiny.matrices(mach=mach)
    n = 18
    for k in ("M", "C", "K", "Ms", "Ks", "Mp", "Kp", "Ax", "Ad"):
        assert mats[k].shape == (n, n), k
    for k in ("K2", "W0", "F"):
        assert mats[k].shape == (n,), k
    np.testing.assert_allclose(mats["Ad"], mats["Ad"].T, atol=1e-15)
    np.testing.assert_allclose(mats["Ax"], -mats["Ax"].T, atol=1e-12)
    np.testing.assert_allclose(mats["M"], mats["Ms"] + mats["Mp"], rtol=1e-14)
    np.testing.assert_allclose(mats["C"], mats["mu"] * mats["Ad"], rtol=1e-14)
    np.testing.assert_allclose(mats["K"], mats["Ks"] + mats["Kp"] + mats["zeta"] * mats["Ax"], rtol=1e-13, atol=1e-6)
    # Piston theory by hand (sea-level air of the built-in case).
    rho, c = 1.225, 340.0
    u = mach * c
    assert mats["zeta"] == pytest.approx(rho * u**2 / math.sqrt(mach**2 - 1), rel=1e-14)
    assert mats["mu"] == pytest.approx(rho * u * (mach**2 - 2) / (mach**2 - 1) ** 1.5, rel=1e-14)
    minv = np.linalg.inv(mats["M"])
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ mats["K"], -minv @ mats["C"]]])
    ours = np.sort_complex(np.linalg.eigvals(a))
    core = np.sort_complex(tiny.eigenvalues(mach=mach))
    assert core.dtype == np.complex128 and core.shape == (2 * n,)
    scale = np.abs(core).max()
    np.testing.assert_allclose(ours, core, atol=1e-9 * scale)


def test_eigenvalues_come_in_conjugate_pairs(small: aeroplate.Model) -> None:
    v = small.eigenvalues(2.5)
    assert v.shape == (32,)
    np.testing.assert_allclose(np.sort_complex(v), np.sort_complex(v.conj()), atol=1e-9 * np.abs(v).max())
    assert (v.real < 0).all()  # stable below the flutter point


def test_control_adds_the_rank_one_active_matrices(small: aeroplate.Model) -> None:
    m = small.with_(**{"control.kd": 3e5, "control.ka": 0.5})
    mats = m.matrices(3.0)
    np.testing.assert_allclose(mats["Kp"], 3e5 * np.outer(mats["K2"], mats["W0"]), rtol=1e-12)
    np.testing.assert_allclose(mats["Mp"], -0.5 * np.outer(mats["K2"], mats["W0"]), rtol=1e-12)
    assert np.linalg.matrix_rank(mats["Kp"]) == 1
    assert m.labels()[0] == (1, 1) and len(m.labels()) == 32


def test_critical_mach_result(small: aeroplate.Model) -> None:
    r = small.critical_mach()
    assert r.status == "flutter" and r.is_flutter
    assert r.critical_mach is not None and 1.5 < r.critical_mach < 10
    assert r.flutter_frequency_hz is not None and r.flutter_frequency_hz > 0
    assert r.critical_eigenvalue is not None
    assert r.flutter_frequency_hz == pytest.approx(r.critical_eigenvalue.imag / (2 * math.pi))
    assert r.coalescing_modes == ((1, 1), (2, 1))
    assert r.modes == (8, 4) and r.eigen_solves > 0
    # eigenvalues() are those of the 16 retained modes, whose own flutter
    # point the search found (modal_mach); critical_mach is that point
    # refined in all 32 coordinates, where the unreduced basis goes unstable.
    assert r.modal_mach is not None and r.modal_mach != r.critical_mach
    assert small.eigenvalues(r.modal_mach - 1e-3).real.max() < 0
    assert small.eigenvalues(r.modal_mach + 1e-3).real.max() > 0
    full = small.with_(**{"modes.retained": 32})
    assert full.eigenvalues(r.critical_mach - 1e-3).real.max() < 0
    assert full.eigenvalues(r.critical_mach + 1e-3).real.max() > 0
    assert "critical_mach" in repr(r)


def test_feedback_raises_the_flutter_point(small: aeroplate.Model) -> None:
    """The paper's conclusions (1)-(3): positive gains, and both together, raise Ma_c."""
    base = small.critical_mach().critical_mach
    kd = small.with_(**{"control.kd": 3e5}).critical_mach().critical_mach
    both = small.with_(**{"control.kd": 3e5, "control.ka": 0.5}).critical_mach().critical_mach
    assert base is not None and kd is not None and both is not None
    assert base < kd < both


def test_convergence_report(small: aeroplate.Model) -> None:
    c = small.critical_mach_converged()
    assert c.result == small.critical_mach(convergence=False)
    # critical_mach() carries the same report by default.
    r = small.critical_mach()
    assert r.convergence == c and r.critical_mach == c.result.critical_mach
    assert r.extrapolated_mach == c.extrapolated and r.estimated_error == c.estimated_error
    assert small.critical_mach(convergence=False).convergence is None
    # 8 x 4 is no multiple of the patch edges' periods (6, 4): plain levels, flagged.
    assert c.periods == (6, 4) and not c.aligned
    # The 16 retained modes' reduction is refined in all 32 coordinates of
    # the 8 x 4 basis: no retained-mode check, and the full basis gives the
    # same critical point.
    assert c.retained_check is None and c.retained_effect is None
    assert c.result.modal_mach is not None and c.result.modal_mach != c.result.critical_mach
    full = small.with_(**{"modes.retained": 32}).critical_mach(convergence=False)
    assert c.result.critical_mach == pytest.approx(full.critical_mach, abs=2e-6)  # the search tolerance
    assert c.sequence[-1] == ((8, 4), c.result.critical_mach)
    assert [lv[0] for lv in c.sequence] == sorted(lv[0] for lv in c.sequence) and len(c.sequence) >= 3
    if c.extrapolated is not None:
        assert c.estimated_error is not None and c.estimated_error >= 0
        assert c.relative_error_of_value == pytest.approx(abs(c.result.critical_mach - c.extrapolated) / c.extrapolated)
    assert c.previous == c.sequence[-2]


def test_status_outside_the_range(small: aeroplate.Model) -> None:
    none = small.with_(**{"analysis.mach_max": 2.0}).critical_mach()
    assert none.status == "none_in_range" and none.critical_mach is None and not none.is_flutter
    below = small.with_(**{"analysis.mach_min": 9.5}).critical_mach()
    assert below.status == "below_range" and below.critical_mach is None


def test_sweep_tracks_branches(small: aeroplate.Model) -> None:
    machs = np.linspace(1.5, 10.0, 171)
    s = small.sweep(machs)
    assert len(s) == 16 and s.values.shape == (171, 16) and s.values.dtype == np.complex128
    np.testing.assert_array_equal(s.mach, machs)
    assert s.labels[0] == (1, 1) and s.start_mode == list(range(16))
    assert (s.values.imag >= 0).all()
    np.testing.assert_allclose(s.frequency_hz, s.values.imag / (2 * np.pi))
    # The first branch starts at the fundamental frequency and moves smoothly.
    assert s.values[0, 0].imag == pytest.approx(small.frequencies().omega[0], rel=0.05)
    crossing = s.first_crossing()
    r = small.critical_mach()
    # The branches are the retained modes': they cross at the reduction's
    # flutter point (modal_mach), from which critical_mach was refined.
    assert crossing is not None and r.modal_mach is not None
    assert crossing[0] == pytest.approx(r.modal_mach, abs=0.05)
    # Each sample's eigenvalues are those of eigenvalues(mach) (upper half).
    k = 40
    upper = np.sort_complex(small.eigenvalues(machs[k])[-16:])
    np.testing.assert_allclose(np.sort_complex(s.values[k]), upper, atol=1e-9 * np.abs(upper).max())


def test_presets() -> None:
    names = aeroplate.preset_names()
    assert names[0] == "default" and "fig8" in names and "table1" in names
    assert aeroplate.preset("default") == aeroplate.Model()
    info = aeroplate.preset_info("fig8")
    assert info["kind"] == "sweep" and len(info["mach"]) == 3
    for series in info["series"]:
        m = aeroplate.preset("fig8").with_(**{**series["set"], "modes.x": 4, "modes.y": 2, "modes.retained": 8})
        assert m.to_dict()["control"]["kd"] == float(series["set"]["control.kd"])
    t1 = aeroplate.preset_info("table1")
    assert t1["kind"] == "frequencies" and (1, 1) in [tuple(x) for x in t1["modes"]]
    assert aeroplate.preset_info("fig4")["kind"] == "study"


def test_version() -> None:
    assert isinstance(aeroplate.__version__, str) and aeroplate.__version__.count(".") == 2


def test_frequencies_report_their_error() -> None:
    # The built-in case on its default spline space: omega_1 against its
    # converged 597.5049 rad/s (tests/spline.rs), inside the estimate.
    m = aeroplate.Model()
    c = m.frequencies_converged()
    omega = m.frequencies().omega
    assert len(c["relative_error"]) == len(omega) and len(c["levels"]) >= 3
    assert (c["omega"] == omega).all(), "a patch case keeps its basis"
    rel = c["relative_error"][0]
    assert abs(omega[0] / 597.5049 - 1) <= rel < 1e-4
    assert c["extrapolated"][0] == pytest.approx(597.5049, rel=rel)
