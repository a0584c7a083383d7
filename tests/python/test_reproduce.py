"""``aeroplate.reproduce`` and ``aeroplate reproduce`` are one core function:
the same CSV files and report.md, byte for byte; and the report's numbers
are the files' numbers."""

from __future__ import annotations

import csv
import io
import subprocess
from pathlib import Path

import pytest

import aeroplate


def test_python_writes_the_cli_files_byte_for_byte(cli: Path, tmp_path: Path) -> None:
    a, b = tmp_path / "cli", tmp_path / "py"
    out = subprocess.run(
        [str(cli), "reproduce", "--quick", "--output-dir", str(a)],
        check=True,
        capture_output=True,
        text=True,
        timeout=600,
    )
    r = aeroplate.reproduce(b, quick=True)
    texts = sorted(p.name for p in a.iterdir() if p.suffix in (".csv", ".md"))
    assert "report.md" in texts and "table1.csv" in texts and "fig15.csv" in texts
    assert texts == sorted(p.name for p in b.iterdir() if p.suffix in (".csv", ".md"))
    for name in texts:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    # The CLI announces every file, in the report's order.
    announced = [Path(line.removeprefix("wrote ")).name for line in out.stdout.splitlines()]
    assert announced == [o["name"] for o in r.report["outputs"]]
    if r.plots_skipped is None:
        svgs = sorted(p.name for p in b.iterdir() if p.suffix == ".svg")
        assert svgs == sorted(p.name for p in a.iterdir() if p.suffix == ".svg")
        assert all((b / s).stat().st_size > 1000 for s in svgs)
    else:
        assert "matplotlib" in r.plots_skipped
        assert not any(p.suffix == ".svg" for p in b.iterdir())


def test_report_numbers_are_the_files_numbers(tmp_path: Path) -> None:
    r = aeroplate.reproduce(tmp_path, quick=True)
    rep = r.report
    assert rep["plan"]["quick"] is True
    # Table 1: each row's Kirchhoff value is the CSV's, and the paper's value beside it.
    rows = list(csv.DictReader(io.StringIO(r.text("table1.csv") or "")))
    assert len(rows) == len(rep["table1"]) > 0
    for row, t in zip(rows, rep["table1"]):
        assert float(row["omega_bar"]) == pytest.approx(t["kirchhoff"], abs=5e-7)
        if row["paper"] != "-":
            assert float(row["paper"]) == t["paper"]
    # An independent figure: the 6 x 6 Kirchhoff value of the first row is the model's own.
    first = rep["table1"][0]
    info = aeroplate.preset_info("table1")
    series = next(s for s in info["series"] if s["label"] == first["pattern"])
    m = aeroplate.preset("table1").with_(**{"discretization.kind": "sine", "modes.x": 6, "modes.y": 6, **series["set"]})
    modes = m.frequencies()
    k = [(int(p), int(q)) for p, q in zip(modes.p, modes.q)].index(tuple(first["mode"]))
    assert modes.omega_bar[k] == pytest.approx(first["kirchhoff"], rel=1e-12)
    # Figs. 5-14: the case's Ma_c is the one the sweep marks.
    for c in rep["eigen_cases"]:
        assert c["sweep"]["critical_mach"] == c["flutter"]["critical_mach"]
    # Responses: the fractions of the uncontrolled Ma_c.
    uc = rep["responses"]["uncontrolled_mach"]
    for f in rep["responses"]["figures"]:
        for row in f["rows"]:
            assert row["mach"] == pytest.approx(row["fraction_of_critical"] * uc, rel=1e-12)


def test_bad_override_is_refused_before_the_folder(tmp_path: Path) -> None:
    target = tmp_path / "never"
    with pytest.raises(aeroplate.ConfigError) as e:
        aeroplate.reproduce(target, quick=True, set=["plate.thicknes=0.01"])
    assert e.value.key is not None and "thicknes" in e.value.key
    assert not target.exists()
