"""The B-spline basis through Python: the classical free-vibration tables
(Leissa 1969, NASA SP-160, Tables 4.23 and 4.50; the converged digits as
in Bardell 1992), the closed-form SSSS frequencies, the CLI's numbers to the
last bit, and every analysis of a clamped plate with a patch."""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

import aeroplate

E, NU, RHO, H, A = 70e9, 0.3, 2700.0, 0.01, 1.0
D = E * H**3 / (12 * (1 - NU**2))


def iso_square(edges: str, spans: int) -> aeroplate.Model:
    """A 1 m square isotropic plate, no patch, on the spline basis."""
    return aeroplate.Model.from_dict(
        {
            "plate": {"length": A, "width": A, "edges": edges},
            "materials": {
                "al": {"kind": "isotropic", "youngs_modulus": E, "poisson_ratio": NU, "density": RHO},
            },
            "layer": [{"thickness": H, "material": "al"}],
            "discretization": {"kind": "spline", "degree": 5, "spans": spans},
        }
    )


def omega_nd(m: aeroplate.Model, k: int) -> np.ndarray:
    """Omega = omega a^2 sqrt(rho h / D) of the lowest k modes."""
    return m.frequencies().omega[:k] * A**2 * math.sqrt(RHO * H / D)


@pytest.mark.parametrize(
    ("edges", "printed"),
    [("CCCC", [35.985, 73.394, 73.394, 108.217]), ("SFSF", [9.631, 16.135, 36.726, 38.945])],
)
def test_leissa_square_plates_to_the_printed_digits(edges: str, printed: list[float]) -> None:
    ours = omega_nd(iso_square(edges, 16), len(printed))
    # Within half a unit of the printed last digit.
    assert np.all(np.abs(ours - printed) <= 0.5e-3), ours


def test_ssss_equals_the_closed_form_with_half_wave_labels() -> None:
    f = iso_square("SSSS", 16).frequencies()
    exact = sorted((math.pi**2 * (p**2 + q**2), (p, q)) for p in range(1, 8) for q in range(1, 8))
    for i in range(6):
        w = f.omega[i] * A**2 * math.sqrt(RHO * H / D)
        assert w == pytest.approx(exact[i][0], rel=1e-8)
        # Degenerate pairs (p, q) / (q, p) may come in either order.
        assert {(f.p[i], f.q[i]), (f.q[i], f.p[i])} & {exact[i][1], exact[i][1][::-1]}


CASE = """
[plate]
edges = "CCSS"

[discretization]
kind = "spline"
spans = 6
levels = 1

[patch]
x = [0.2, 0.4]
y = [0.1, 0.3]

[control]
kd = 1.5e5

[modes]
retained = 16

[analysis]
mach_max = 20.0
"""


@pytest.fixture(scope="module")
def case(tmp_path_factory: pytest.TempPathFactory) -> Path:
    f = tmp_path_factory.mktemp("spline") / "case.toml"
    f.write_text(CASE)
    return f


def run(cli: Path, *args: str) -> str:
    return subprocess.run([str(cli), *args], check=True, capture_output=True, text=True, timeout=300).stdout


def test_frequencies_and_flutter_equal_the_cli(cli: Path, case: Path) -> None:
    m = aeroplate.Model.from_toml(case)
    assert m.frequencies().to_list() == json.loads(run(cli, "frequencies", str(case), "--format", "json"))["modes"]
    ours = m.critical_mach().to_dict()
    theirs = json.loads(run(cli, "flutter", str(case), "--format", "json"))
    for key, value in ours.items():
        assert theirs[key] == value, key
    assert theirs["critical_mach"] is not None


def test_every_analysis_on_a_clamped_plate_with_a_patch(case: Path) -> None:
    m = aeroplate.Model.from_toml(case)
    r = m.critical_mach(convergence=False)
    assert r.is_flutter
    mc = r.critical_mach
    # The tracked sweep runs in the retained modes: it straddles the
    # crossing of the reduction (modal_mach; critical_mach is refined in
    # every coordinate from it).
    mr = r.modal_mach
    assert mr is not None
    s = m.sweep(np.array([mr - 0.05, mr + 0.05]))
    assert s.first_crossing() is not None
    assert s.values[0].real.max() < 0 < s.values[1].real.max()
    # The time response grows above Ma_c and decays below it.
    omega_1 = m.frequencies().omega[0]
    t = 40 * 2 * math.pi / omega_1
    below = m.response(0.95 * mc, t, 401)
    above = m.response(1.05 * mc, t, 401)
    envelope = lambda w: np.abs(w[-100:]).max() / np.abs(w[:100]).max()  # noqa: E731
    assert envelope(below.w[0]) < 1 < envelope(above.w[0])
    assert below.voltages is not None and below.voltages.shape == (1, 401)
    # A study at the case's own gain equals the single search.
    st = aeroplate.study(m, {"control.kd": [1.5e5]}, convergence=False)
    assert st.critical_mach[0] == mc
    # The coordinate labels are the spline functions' (i, j) indices: the
    # clamped edges x = 0 and y = 0 drop the first two functions each way.
    labels = m.labels()
    assert len(labels) == m.matrices(2.0)["M"].shape[0] == len(set(labels))
    assert labels[0] == (3, 3)


def test_the_flutter_point_is_refined_in_every_coordinate(case: Path) -> None:
    # The search runs on the retained structural modes; Newton on the whole
    # space's equations then removes their truncation (docs/spline.md).
    m = aeroplate.Model.from_toml(case)
    r = m.critical_mach(convergence=False)
    assert r.modal_mach is not None and r.modal_mach != r.critical_mach
    assert r.to_dict()["modal_mach"] == r.modal_mach
    more = m.with_(**{"modes.retained": 24}).critical_mach(convergence=False)
    assert more.modal_mach != r.modal_mach
    assert more.critical_mach == pytest.approx(r.critical_mach, rel=1e-8)


def test_auto_runs_a_patch_case_converged_and_a_plain_plate_on_sine() -> None:
    # kind = "auto" (the default): the built-in case (a patch) goes to the
    # spline basis, grown until its reported relative error in Ma_c is
    # <= 1e-5; its converged value is 7.907000 +- 1e-6 (docs/spline.md, 12
    # ... 96 spans).
    m = aeroplate.Model()
    assert m == aeroplate.Model().with_(**{"discretization.kind": "auto"})
    r = m.critical_mach()
    c = r.convergence
    assert c is not None and c.aligned and c.order is not None
    assert c.estimated_error <= 1e-5 * c.extrapolated
    assert abs(c.extrapolated - 7.907000) <= c.estimated_error + 1e-6
    assert r.modal_mach is not None
    # A case file without [patch]: the plain plate, on the sine basis.
    plain = aeroplate.Model.from_dict({"discretization": {"kind": "auto"}})
    assert plain.critical_mach(convergence=False).modes == (48, 16), "the sine basis' default size"


def test_a_pair_the_basis_does_not_resolve_is_passed_over() -> None:
    # The yawed 2:1 aluminium plate: (6,4) and (8,3) are degenerate and not
    # coupled by the flow; the spline basis splits them by its own error.
    # The converged lambda_cr is 1231.696066 (a peer code, Bardell functions).
    model = aeroplate.Model.from_dict(
        {
            "plate": {"length": 0.6, "width": 0.3},
            "flow": {"aerodynamic_damping": False, "angle": 30.0},
            "analysis": {"mach_max": 60.0},
            "discretization": {"kind": "spline", "spans": 24},
            "materials": {
                "al": {"kind": "isotropic", "youngs_modulus": E, "poisson_ratio": NU, "density": RHO},
            },
            "layer": [{"thickness": 0.005, "material": "al"}],
        }
    )
    r = model.critical_mach(convergence=False)
    assert r.critical_lambda == pytest.approx(1231.696066, rel=1e-5)
    [pair] = r.unresolved_pairs
    assert [tuple(m) for m in pair["modes"]] == [(6, 4), (8, 3)]
    assert pair["split_hz"] < pair["accuracy_hz"]
    assert pair["mach"] < r.critical_mach
    assert r.to_dict()["unresolved_pairs"] == r.unresolved_pairs
