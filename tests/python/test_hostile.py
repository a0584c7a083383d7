"""Hostile values through ``Model.with_`` and ``Model.from_dict``: never a
PanicException, every ConfigError names its key, and no NaN or infinity
in a result of a case that is accepted."""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
import pytest

import aeroplate

KEYS = [
    "plate.length",
    "plate.thickness",
    "plate.layers",
    "matrix.youngs_modulus",
    "gpl.weight_fraction",
    "gpl.pattern",
    "patch.x",
    "patch.y",
    "patch.thickness",
    "patch.e31",
    "control.kd",
    "control.ka",
    "control.sensor",
    "flow.air_density",
    "modes.x",
    "modes.retained",
    "analysis.mach_min",
    "analysis.mach_step",
    "analysis.tolerance",
    "analysis.theory",
]
VALUES: list[Any] = [
    0,
    -1,
    1,
    2,
    1.5,
    1e308,
    -1e308,
    1e-308,
    5e-324,
    float("nan"),
    float("inf"),
    -float("inf"),
    2**63 - 1,
    -(2**63),
    "X",
    "A",
    "mindlin",
    "junk",
    "Q" * 5000,
    True,
    [0.1, 0.2],
    [0.1],
    [0.2, 0.4, "junk"],
    [],
    1731,
]


def checked(m: aeroplate.Model) -> None:
    """A cheap analysis of an accepted case: finite results (or a typed error)."""
    try:
        f = m.frequencies().omega_bar
        assert np.all(np.isfinite(f))
        ev = m.eigenvalues(mach=3.0)
        assert np.all(np.isfinite(ev))
    except (aeroplate.ConfigError, aeroplate.SolverError) as e:
        assert not isinstance(e, aeroplate.ConfigError) or e.key is not None, str(e)


def with_no_panic(base: aeroplate.Model, overrides: dict[str, Any]) -> None:
    try:
        m = base.with_(**overrides)
    except aeroplate.ConfigError as e:
        assert e.key is not None, f"{overrides}: {e}"
        assert len(str(e)) < 3000, f"{overrides}: a message of {len(str(e))} characters"
        return
    except BaseException as e:  # PanicException derives from BaseException
        assert type(e).__name__ != "PanicException", f"{overrides}: {e}"
        assert isinstance(e, (TypeError, ValueError, OverflowError)), f"{overrides}: {type(e)} {e}"
        return
    checked(m)


def test_every_key_with_every_hostile_value(tiny: aeroplate.Model) -> None:
    for key, value in itertools.product(KEYS, VALUES):
        with_no_panic(tiny, {key: value})


def test_pairs_of_hostile_values(tiny: aeroplate.Model) -> None:
    rng = np.random.default_rng(7)
    for _ in range(300):
        k1, k2 = rng.choice(len(KEYS), 2, replace=False)
        v1, v2 = rng.choice(len(VALUES), 2)
        with_no_panic(tiny, {KEYS[k1]: VALUES[v1], KEYS[k2]: VALUES[v2]})


@pytest.mark.parametrize(
    "d, key",
    [
        ({"patch": {"y": 1731}}, "patch.y"),
        ({"gpl": {"pattern": 5}}, "gpl.pattern"),
        ({"patch": {"x": [0.2, 0.4, 0.5]}}, "patch.x"),
        ({"plate": {"length": 1e308}}, "plate.length"),
        ({"modes": {"x": 2**63 - 1}}, "modes.x"),
        ({"modes": {"x": 4, "y": 2, "retained": 9}}, "modes.retained"),
    ],
)
def test_from_dict_names_the_key(d: dict[str, Any], key: str) -> None:
    with pytest.raises(aeroplate.ConfigError) as e:
        aeroplate.Model.from_dict(d)
    assert e.value.key == key, str(e.value)


def test_no_patch_is_added_by_one_key() -> None:
    plain = aeroplate.preset("section42")
    with pytest.raises(aeroplate.ConfigError) as e:
        plain.with_(**{"patch.thickness": 0.001})
    assert e.value.key == "patch.thickness" and "no [patch] table" in str(e.value)


def test_huge_numbers_are_shown_short() -> None:
    with pytest.raises(aeroplate.ConfigError) as e:
        aeroplate.Model().with_(**{"plate.length": 1e308})
    assert "1e308" in str(e.value) and len(str(e.value)) < 200
    assert not math.isnan(0.0)
