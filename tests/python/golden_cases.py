"""The Python API's results for the golden cases, as plain JSON-able data.

`python golden_cases.py --write` stores them in tests/golden/python/; the
test `test_golden.py` recomputes them and compares bit for bit (floats are
written with repr, the shortest round-trip form).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any, Callable, Dict

import numpy as np

import aeroplate

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "python"
SMALL = {"modes.x": 12, "modes.y": 4, "modes.retained": 16}


def plain(v: Any) -> Any:
    """numpy arrays, complex numbers and tuples as JSON lists."""
    if isinstance(v, np.ndarray):
        return plain(v.tolist())
    if isinstance(v, complex):
        return [v.real, v.imag]
    if isinstance(v, (list, tuple)):
        return [plain(x) for x in v]
    if isinstance(v, dict):
        return {str(k): plain(x) for k, x in v.items()}
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if hasattr(v, "to_dict"):
        return plain(v.to_dict())
    if hasattr(v, "to_list"):
        return plain(v.to_list())
    return v


def sweep_data(s: Any) -> Dict[str, Any]:
    return {
        "mach": plain(s.mach),
        "values": plain(s.values),
        "frequency_hz": plain(s.frequency_hz),
        "labels": plain(s.labels),
        "start_mode": plain(s.start_mode),
        "first_crossing": plain(s.first_crossing()),
    }


def response_data(r: Any) -> Dict[str, Any]:
    names = [n for n in dir(r) if not n.startswith("_") and not callable(getattr(r, n))]
    return {n: plain(getattr(r, n)) for n in sorted(names)}


def study_data(s: Any) -> Any:
    names = [n for n in dir(s) if not n.startswith("_") and not callable(getattr(s, n))]
    # The limit-cycle arrays of a study that computed none (NaN, False, None throughout) are left out.
    if all(v is None for v in s.lco):
        names = [n for n in names if not n.startswith("lco")]
    return {n: plain(getattr(s, n)) for n in sorted(names)}


def cases() -> Dict[str, Callable[[], Any]]:
    default = aeroplate.Model()
    sine = default.with_(**{"discretization.kind": "sine"})
    small = default.with_(**SMALL)
    fig14 = aeroplate.preset("fig14").with_(**{"control.kd": 1.5e5, "control.ka": 0.1})
    fig14_sine = fig14.with_(**{"discretization.kind": "sine"})
    s42 = aeroplate.preset("section42")
    return {
        "default_frequencies": lambda: default.frequencies().to_list(),
        "default_flutter": lambda: default.critical_mach().to_dict(),
        "sine_frequencies": lambda: sine.frequencies().to_list(),
        "sine_flutter": lambda: sine.critical_mach().to_dict(),
        "default_sweep": lambda: sweep_data(small.sweep(np.array([2.0, 2.5, 3.0]))),
        "default_study": lambda: study_data(aeroplate.study(small, {"control.kd": [0.0, 1.5e5, 3e5]}, threads=1)),
        "default_response": lambda: response_data(
            default.with_(**{"modes.x": 8, "modes.y": 4, "modes.retained": 32}).response(
                mach=3.0, duration=0.002, samples=5
            )
        ),
        "fig14_frequencies": lambda: fig14.frequencies().to_list(),
        "fig14_flutter": lambda: (
            fig14.with_(**{"modes.x": 24, "modes.y": 8, "modes.retained": 24}).critical_mach().to_dict()
        ),
        "fig14_response": lambda: response_data(fig14.response(mach=3.0, duration=0.002, samples=5)),
        "fig14_sine_frequencies": lambda: fig14_sine.frequencies().to_list(),
        "fig14_sine_response": lambda: response_data(fig14_sine.response(mach=3.0, duration=0.002, samples=5)),
        "section42_frequencies": lambda: s42.frequencies().to_list(),
        "section42_flutter": lambda: s42.critical_mach().to_dict(),
        "section42_sweep": lambda: sweep_data(s42.sweep(np.array([2.0, 2.5, 3.0]))),
        "section42_study": lambda: study_data(
            aeroplate.study(s42, {"gpl.weight_fraction": [0.0, 0.005, 0.01]}, threads=1)
        ),
    }


def compute(name: str) -> str:
    return json.dumps(plain(cases()[name]()), sort_keys=True, indent=1)


if __name__ == "__main__" and "--write" in sys.argv:
    GOLDEN.mkdir(parents=True, exist_ok=True)
    for name in cases():
        (GOLDEN / f"{name}.json").write_text(compute(name) + "\n")
        print("wrote", name)
