"""Linear buckling and the prestress through Python, against the closed
form of the simply supported isotropic plate (MODEL.md section 11):
N_cr = k pi^2 D / b^2, k = min_m (m b/a + a/(m b))^2."""

from __future__ import annotations

import math

import pytest

import aeroplate

E, NU, H = 3.0e9, 0.34, 0.006
D = E * H**3 / (12 * (1 - NU**2))


def plate(a: float, b: float, **extra: object) -> aeroplate.Model:
    base = aeroplate.Model.from_dict(
        {
            "plate": {"length": a, "width": b, "thickness": H, "layers": 10},
            "gpl": {"weight_fraction": 0.0},
            "modes": {"x": 6, "y": 3},
        }
    )
    return base.with_(**extra)


@pytest.mark.parametrize("ratio", [1.0, 1.5, 2.0])
def test_uniaxial_buckling_matches_the_closed_form(ratio: float) -> None:
    b = 0.3
    k, m = min(((mm / ratio + ratio / mm) ** 2, mm) for mm in range(1, 10))
    n_cr = k * math.pi**2 * D / b**2
    r = plate(ratio * b, b, **{"load.nx": -1000.0}).buckling()
    assert isinstance(r, aeroplate.Buckling)
    assert r.critical["nx"] == pytest.approx(-n_cr, rel=1e-10)
    assert r.load_factor == pytest.approx(n_cr / 1000.0, rel=1e-10)
    assert r.mode == (m, 1)
    assert r.modes == (6, 3)
    assert r.residual < 1e-10
    d = r.to_dict()
    assert set(d) == {"load_factor", "mode", "critical", "modes", "residual"}
    assert d["load_factor"] == r.load_factor and d["mode"] == [m, 1] and d["critical"] == r.critical


def test_no_load_and_a_buckled_plate_name_load() -> None:
    with pytest.raises(aeroplate.ConfigError, match="`load`"):
        plate(0.3, 0.3).buckling()
    n_cr = 4 * math.pi**2 * D / 0.09
    # Past buckling the Model builds (its large-deflection analyses run),
    # and each linear analysis raises the refusal naming `load`.
    past = plate(0.3, 0.3, **{"load.nx": -1.5 * n_cr})
    with pytest.raises(aeroplate.ConfigError, match="buckles at load factor"):
        past.frequencies()
    with pytest.raises(aeroplate.ConfigError, match="buckles at load factor"):
        past.eigenvalues(2.0)
    assert past.buckling().load_factor == pytest.approx(1 / 1.5, rel=1e-6)


def test_prestress_enters_the_frequencies_and_the_matrices() -> None:
    a = b = 0.3
    nx = -0.5 * 4 * math.pi**2 * D / b**2
    m = plate(a, b, **{"load.nx": nx})
    w11 = math.sqrt((math.pi**4 * D * (2 / a**2) ** 2 + math.pi**2 * nx / a**2) / (1200.0 * H))
    assert m.frequencies().omega[0] == pytest.approx(w11, rel=1e-10)
    mats = m.matrices(2.0)
    assert "Kg" in mats and "Kg" not in plate(a, b).matrices(2.0)
    assert mats["Kg"][0, 0] == pytest.approx(nx * (math.pi / a) ** 2 * a * b / 4, rel=1e-12)
