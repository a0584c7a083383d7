"""Exceptions: every bad input is a ConfigError (a ValueError) with the
core's message, a failed analysis a SolverError (a RuntimeError), and no
input from Python produces a PanicException."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import aeroplate


def test_exception_hierarchy() -> None:
    assert issubclass(aeroplate.ConfigError, ValueError)
    assert issubclass(aeroplate.SolverError, RuntimeError)
    assert not issubclass(aeroplate.ConfigError, RuntimeError)


def test_invalid_value_names_key_value_and_reason(small: aeroplate.Model) -> None:
    with pytest.raises(aeroplate.ConfigError) as e:
        small.with_(**{"gpl.weight_fraction": -1})
    assert e.value.key == "gpl.weight_fraction"
    assert e.value.value == "-1"
    assert e.value.reason and "weight_fraction" in e.value.reason
    assert str(e.value).startswith("invalid `gpl.weight_fraction` = -1: ")


@pytest.mark.parametrize(
    "overrides, kind, key",
    [
        ({"gpl.nope": 1}, "unknown_key", "gpl.nope"),
        ({"nope.x": 1}, "unknown_key", "nope.x"),
        ({"gpl": 1}, "unknown_key", "gpl"),
        ({"gpl.pattern": "Q"}, "invalid_parameter", "gpl.pattern"),
        ({"plate.layers": 2.5}, "invalid_parameter", "plate.layers"),
        ({"plate.thickness": "thick"}, "invalid_parameter", "plate.thickness"),
        ({"plate.thickness": float("nan")}, "invalid_parameter", "plate.thickness"),
        ({"plate.thickness": object()}, "invalid_parameter", "plate.thickness"),
        ({"modes.x": 2**70}, "invalid_parameter", "modes.x"),
        ({"modes.retained": 1}, "invalid_parameter", "modes.retained"),
    ],
)
def test_bad_overrides(small: aeroplate.Model, overrides: dict[str, Any], kind: str, key: str) -> None:
    # The failure is read from the exception's attributes, never its text.
    with pytest.raises(aeroplate.ConfigError, match=None) as e:
        small.with_(**overrides)
    assert (e.value.kind, e.value.key) == (kind, key), str(e.value)


def test_bad_files_and_text(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        aeroplate.Model.from_toml(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[plate]\nthickness = -1\n")
    with pytest.raises(aeroplate.ConfigError) as e:
        aeroplate.Model.from_toml(bad)
    assert str(e.value).startswith(str(bad)) and e.value.key == "plate.thickness"
    with pytest.raises(aeroplate.ConfigError) as e2:
        aeroplate.Model.from_toml_str("[plate\n")
    assert e2.value.key is None and e2.value.kind == "parse"
    with pytest.raises(aeroplate.ConfigError) as e3:
        aeroplate.Model.from_toml_str("[plate]\nlenght = 1\n")
    assert (e3.value.kind, e3.value.key) == ("unknown_key", "plate.lenght")
    with pytest.raises(aeroplate.ConfigError):
        aeroplate.Model.from_dict({"plate": {"thickness": [1, 2]}})
    with pytest.raises(aeroplate.ConfigError):
        aeroplate.Model.from_dict({"plate": 3})


def test_subsonic_mach(small: aeroplate.Model) -> None:
    with pytest.raises(aeroplate.ConfigError, match="supersonic"):
        small.sweep([0.5, 2.0])
    with pytest.raises(aeroplate.ConfigError, match="no Mach numbers"):
        small.sweep([])
    # eigenvalues() and matrices() check the Mach number in the core.
    for bad in (0.5, 1.0, float("nan"), float("inf")):
        with pytest.raises(aeroplate.ConfigError, match="supersonic") as e:
            small.eigenvalues(bad)
        assert e.value.key == "mach"
        with pytest.raises(aeroplate.ConfigError, match="supersonic"):
            small.matrices(bad)


def test_unknown_preset_lists_the_names() -> None:
    with pytest.raises(aeroplate.ConfigError, match="fig8"):
        aeroplate.preset("fig99")
    with pytest.raises(aeroplate.ConfigError):
        aeroplate.preset_info("fig99")


def test_type_errors_are_type_errors(small: aeroplate.Model) -> None:
    with pytest.raises(TypeError):
        small.eigenvalues("three")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        small.sweep("1.5")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        aeroplate.study(small, 3)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        aeroplate.Model.from_dict([1])  # type: ignore[arg-type]


BAD_VALUES: list[Any] = [
    float("nan"),
    float("inf"),
    -float("inf"),
    -1,
    0,
    1,
    0.5,
    3,
    1e300,
    1e-300,
    -1e-300,
    2**63,
    -(2**63),
    2**64,
    "X",
    "",
    "1e5",
    [1],
    [float("nan"), 1.0],
    [],
    [[]],
    {"a": 1},
    True,
    False,
    None,
    b"x",
    object(),
    np.float32(2.0),
    np.int64(-3),
    np.array([0.1, 0.2]),
    np.array([[1.0]]),
    complex(1, 1),
]


def _call(f: Callable[[], Any]) -> None:
    try:
        f()
    except (ValueError, RuntimeError, TypeError, OverflowError):  # ConfigError, SolverError among them
        pass
    except BaseException as e:  # PanicException derives from BaseException
        pytest.fail(f"{type(e).__module__}.{type(e).__name__}: {e}")


def test_no_panic_from_any_key_and_value() -> None:
    base = aeroplate.Model().with_(**{"modes.x": 6, "modes.y": 3, "modes.retained": 12})
    keys = [f"{t}.{f}" for t, fields in base.to_dict().items() for f in fields]
    keys += ["control.sensor", "modes.retained", "nope.x", "gpl.", ".x", "a.b.c", "", "."]
    assert len(keys) > 30
    for k in keys:
        for v in BAD_VALUES:
            try:
                m = base.with_(**{k: v})
            except (aeroplate.ConfigError, aeroplate.SolverError, TypeError):
                continue
            except BaseException as e:
                pytest.fail(f"with_({k}={v!r}): {type(e).__name__}: {e}")
            _call(m.frequencies)
            _call(lambda: m.eigenvalues(3.0))
            _call(lambda: m.sweep([2.0, 2.1]))
            _call(lambda: m.matrices(3.0))
            _call(m.critical_mach)


def test_no_panic_from_analysis_arguments(small: aeroplate.Model) -> None:
    for mach in [0.0, -1.0, 1.0, math.nan, math.inf, -math.inf, 1e308, 1e-308, 1 + 1e-16]:
        _call(lambda: small.eigenvalues(mach))
        _call(lambda: small.matrices(mach))
        _call(lambda: small.sweep([mach]))
        _call(lambda: small.sweep([2.0, mach]))
    for grid in [
        {},
        {"gpl.weight_fraction": []},
        {"gpl.weight_fraction": 1},
        {"x": [1]},
        [],
        [{}],
        [{"gpl.nope": 1}],
        [1],
        {1: [1]},
    ]:
        _call(lambda: aeroplate.study(small, grid))  # type: ignore[arg-type]
    for threads in [0, 1, 3]:
        _call(lambda: aeroplate.study(small, {"control.kd": [0.0]}, threads=threads))
    _call(lambda: aeroplate.study(small, {"control.kd": [0.0]}, threads=-1))
    _call(lambda: aeroplate.study(small, {"control.kd": [0.0]}, compute="nope"))
    _call(lambda: aeroplate.FlutterResult("nope"))
    _call(lambda: aeroplate.NaturalModes([1], [], [], [], []))
    _call(lambda: aeroplate.Sweep([1.0], [[1j, 2j]], [(1, 1)], [0]))
    _call(lambda: aeroplate.StudyResult([{}], [1], [], [], []))
    for text in [
        "",
        "\x00",
        "[[plate]]",
        "modes = { x = -1 }",
        "[modes]\nx = 99999999999\n",
        "[modes]\nx=100\ny=100\n",
    ]:
        _call(lambda: aeroplate.Model.from_toml_str(text))


def test_errors_after_validation_name_the_file(tmp_path: Path) -> None:
    case = tmp_path / "plain.toml"
    case.write_text("[plate]\nlength = 0.6\nwidth = 0.4\n[modes]\nx = 4\ny = 2\n")
    m = aeroplate.Model.from_toml(case)
    with pytest.raises(aeroplate.ConfigError) as e:
        m.buckling()
    assert e.value.key == "load"
    assert str(e.value).startswith(f"{case}: invalid `load`")
    changed = m.with_(**{"flow.air_density": 0.5})
    with pytest.raises(aeroplate.ConfigError) as e:
        changed.buckling()
    assert str(e.value).startswith(f"{case}: invalid `load`")
    # Past buckling the model builds, and its linear analyses name `load`
    # after the file.
    with pytest.raises(aeroplate.ConfigError) as e:
        m.with_(**{"load.nx": -1e9}).frequencies()
    assert e.value.key == "load"
    assert str(e.value).startswith(f"{case}: invalid `load`")


def test_ply_and_material_keys_are_set_by_with_() -> None:
    text = (
        '[plate]\nlength = 0.6\nwidth = 0.4\n[materials.gr]\nkind = "orthotropic"\ne1 = 207e9\n'
        "e2 = 5.17e9\ng12 = 2.59e9\nnu12 = 0.25\ndensity = 1600.0\n"
        '[[layer]]\nthickness = 0.002\nmaterial = "gr"\n'
        '[[layer]]\nthickness = 0.002\nangle = 90\nmaterial = "gr"\n'
    )
    m = aeroplate.Model.from_toml_str(text)
    turned = m.with_(**{"layer.1.angle": 90, "materials.gr.e1": 300e9})
    d = turned.to_dict()
    assert d["layer"][0]["angle"] == 90
    assert d["materials"]["gr"]["e1"] == 300e9
    with pytest.raises(aeroplate.ConfigError) as e:
        m.with_(**{"layer.3.angle": 45})
    assert e.value.key == "layer.3.angle"
    with pytest.raises(aeroplate.ConfigError) as e:
        m.with_(**{"materials.gr.e1": -1.0})
    assert e.value.key == "materials.gr.e1"
