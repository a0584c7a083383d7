"""examples/getting_started.ipynb runs top to bottom in a fresh kernel
(nbclient), draws its figures, and is stored without outputs."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
from conftest import ROOT

NOTEBOOK = ROOT / "examples" / "getting_started.ipynb"

nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed (pip install nbformat)")


def test_the_notebook_is_saved_without_outputs() -> None:
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code, "the notebook has no code cell"
    for c in code:
        assert c.outputs == [] and c.execution_count is None, c.source[:80]


def test_the_notebook_runs_top_to_bottom(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed (pip install nbclient ipykernel)")
    for need in ("ipykernel", "matplotlib", "xarray", "h5netcdf"):
        pytest.importorskip(need, reason=f"{need} is not installed (pip install -r tests/python/requirements.txt)")
    # matplotlib's inline backend (Agg rendering, no display) so the figures become image outputs.
    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    t0 = time.perf_counter()
    client.execute()  # raises CellExecutionError on the first failing cell
    elapsed = time.perf_counter() - t0
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) >= 2, "the study plot and the comparison plot"
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assert "netCDF round trip identical: True" in text
    assert "notebook run time" in text
    # Nothing written beside the notebook: the netCDF file goes to a temporary directory.
    assert list(tmp_path.iterdir()) == []
    print(f"notebook executed in {elapsed:.1f} s")
