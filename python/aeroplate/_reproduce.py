"""``aeroplate.reproduce``: the paper's tables and figures, written to a folder.

The core computes every number and renders every CSV and ``report.md``
(the same function as ``aeroplate reproduce``, so the files are the CLI's,
byte for byte); this module writes them and draws the plots from the
report's panels with matplotlib when it is installed.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional, Union

from ._aeroplate import _reproduce

# The CLI's palette (plotters), so that curves keep their colours.
_PALETTE = [
    "#0072b2",
    "#d55e00",
    "#009e73",
    "#cc79a7",
    "#56b4e9",
    "#e69f00",
    "#5a5a5a",
    "#a01e1e",
]


@dataclass(frozen=True)
class Reproduction:
    """What ``aeroplate.reproduce`` computed and wrote.

    ``report`` is the core's report as a dict: ``plan`` (bases, Mach step,
    overrides), ``table1`` (Table 1's frequencies beside the paper's),
    ``fig3_fig4``, ``eigen_cases`` (each gain set's Ma_c on two bases, the
    extrapolation, the spline's converged value, the tracked sweep),
    ``eigen_figures`` (with the paper's Ma_c), ``responses`` and ``outputs``
    (each file's text or plot panels). ``written`` lists the files written,
    in order; ``plots_skipped`` says why no plot was drawn (matplotlib not
    installed), else is None.
    """

    out_dir: Path
    report: dict[str, Any]
    written: list[Path]
    plots_skipped: Optional[str]

    def text(self, name: str) -> Optional[str]:
        """The text of the file ``name`` (a CSV or ``report.md``), or None."""
        for o in self.report["outputs"]:
            if o["kind"] == "text" and o["name"] == name:
                return str(o["text"])
        return None


def _finite(points: Sequence[Sequence[float]]) -> tuple[list[float], list[float]]:
    xs, ys = [], []
    for x, y in points:
        if x == x and y == y and abs(x) != float("inf") and abs(y) != float("inf"):
            xs.append(x)
            ys.append(y)
    return xs, ys


def _draw(path: Path, panels: list[dict[str, Any]]) -> None:
    from matplotlib.figure import Figure

    n = max(len(panels), 1)
    fig = Figure(figsize=(10, 4.5 * n))
    axes = fig.subplots(n, 1, squeeze=False)[:, 0]
    for ax, panel in zip(axes, panels):
        if panel["zero_line"]:
            ax.axhline(0.0, color="black", alpha=0.5, linewidth=1)
        for c in panel["curves"]:
            xs, ys = _finite(c["points"])
            color = _PALETTE[c["color"] % len(_PALETTE)]
            ax.plot(xs, ys, color=color, linewidth=2, label=c["label"], marker="o" if c["dots"] else None, ms=4)
        for m in panel["marks"]:
            x, y = m["at"]
            ax.plot([x], [y], "x", color="#c80000", ms=10, mew=3, label=m["label"])
        ax.set_title(panel["title"])
        ax.set_xlabel(panel["x_label"])
        ax.set_ylabel(panel["y_label"])
        if panel["curves"] or panel["marks"]:
            ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    tmp = path.with_name(path.name + ".tmp")
    fig.savefig(tmp, format="svg")
    os.replace(tmp, path)


def reproduce(
    out_dir: Union[str, os.PathLike[str]],
    quick: bool = False,
    threads: Optional[int] = None,
    set: Optional[Sequence[str]] = None,
) -> Reproduction:
    """Run every table and figure of the paper (Table 1, Figs. 3 to 15) and
    write into ``out_dir`` (created if absent) each one's CSV, its SVG plot
    (with matplotlib; skipped, and said in the result, without it) and
    ``report.md`` setting the computed numbers beside the paper's, with the
    basis used and a convergence column.

    ``quick=True`` uses small bases and a coarse Mach step (a smoke test; the
    numbers are not converged), ``threads`` the worker threads of the studies
    (None: one per core), ``set`` ``"KEY=VALUE"`` overrides applied to every
    case. The CSV files and ``report.md`` are those of ``aeroplate reproduce``
    with the same options, byte for byte. Bad overrides raise ``ConfigError``
    before the folder is created.
    """
    report: dict[str, Any] = _reproduce(quick=quick, threads=threads, set=list(set) if set is not None else None)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    try:
        import matplotlib  # noqa: F401

        skipped: Optional[str] = None
    except ImportError:
        skipped = "matplotlib is not installed (pip install matplotlib): the .svg plots were not drawn"
    written: list[Path] = []
    for o in report["outputs"]:
        path = out / o["name"]
        if o["kind"] == "text":
            tmp = path.with_name(path.name + ".tmp")
            tmp.write_bytes(o["text"].encode("utf-8"))
            os.replace(tmp, path)
        elif skipped is None:
            _draw(path, o["panels"])
        else:
            continue
        written.append(path)
    return Reproduction(out_dir=out, report=report, written=written, plots_skipped=skipped)
