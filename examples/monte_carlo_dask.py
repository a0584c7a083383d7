"""Monte Carlo study on Dask: the distribution of the critical Mach number
when the GPL properties are uncertain.

The GPL's Young's modulus, aspect (length, width, thickness) and weight
fraction are drawn at random around the paper's Section 4.3 values; each
draw is one point of an ``aeroplate.study`` of the base model (a list of
points), a chunk of draws per task on a worker. Models
pickle as their TOML text, so the same code runs on a ``LocalCluster`` (as
here and in the tests) or on a real cluster (pass its scheduler address).

    python examples/monte_carlo_dask.py --samples 200 --workers 2
    python examples/monte_carlo_dask.py --scheduler tcp://host:8786 --samples 5000
    python examples/monte_carlo_dask.py --plot mc.png          # needs matplotlib

Each worker process runs one study at a time per thread; the studies release
the GIL and run ``--threads`` points at once.
"""

from __future__ import annotations

import argparse
import math
import operator
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

import aeroplate


def draw(n: int, seed: int = 0) -> list[dict[str, float]]:
    """``n`` random GPL property sets (overrides for ``Model.with_``)."""
    rng = np.random.default_rng(seed)
    e = rng.normal(1.01e12, 0.05e12, n)  # E_GPL (Pa), 5 % scatter
    length = rng.lognormal(math.log(2.5e-6), 0.1, n)
    width = rng.lognormal(math.log(1.5e-6), 0.1, n)
    thickness = rng.lognormal(math.log(1.5e-9), 0.1, n)
    g = rng.uniform(0.005, 0.007, n)  # 0.6 % +- 0.1 %
    return [
        {
            "gpl.youngs_modulus": float(e[i]),
            "gpl.length": float(length[i]),
            "gpl.width": float(width[i]),
            "gpl.thickness": float(thickness[i]),
            "gpl.weight_fraction": float(g[i]),
        }
        for i in range(n)
    ]


def solve(model: aeroplate.Model, overrides: dict[str, float]) -> Optional[float]:
    """Critical Mach number of one draw (None if no flutter in the range)."""
    # One search per draw on the basis as given (a convergence report would triple the cost).
    return model.with_(**overrides).critical_mach(convergence=False).critical_mach


@dataclass
class Summary:
    """The distribution of Ma_c over the draws."""

    samples: np.ndarray  # Ma_c per draw (NaN where none in the range)
    mean: float
    std: float
    p05: float
    p95: float

    def __str__(self) -> str:
        return (
            f"Ma_c over {self.samples.size} draws: mean {self.mean:.4f}, std {self.std:.4f}, "
            f"5-95 % [{self.p05:.4f}, {self.p95:.4f}]"
        )


def summarise(values: list[Optional[float]]) -> Summary:
    """Mean, standard deviation and 5 / 95 % quantiles of the finite values."""
    a = np.array([np.nan if v is None else v for v in values], dtype=float)
    ok = a[np.isfinite(a)]
    q05, q95 = np.quantile(ok, [0.05, 0.95]) if ok.size else (math.nan, math.nan)
    return Summary(
        a, float(ok.mean()) if ok.size else math.nan, float(ok.std()) if ok.size else math.nan, float(q05), float(q95)
    )


def run(
    model: aeroplate.Model,
    n: int,
    *,
    client: Any = None,
    workers: int = 2,
    threads: int = 1,
    seed: int = 0,
    chunk: int = 16,
) -> Summary:
    """Solve ``n`` draws on ``client`` (a ``distributed.Client``), or on a
    ``LocalCluster`` of ``workers`` processes started (and closed) here, in
    tasks of ``chunk`` draws each."""
    from distributed import Client, LocalCluster

    draws = draw(n, seed)
    if client is None:
        with LocalCluster(
            n_workers=workers, threads_per_worker=threads, processes=True, dashboard_address=None
        ) as cluster:
            with Client(cluster) as c:
                return run(model, n, client=c, threads=threads, seed=seed, chunk=chunk)
    # Ship the model once; every task refers to it. The tasks are the
    # package's own methods (Model.with_, then critical_mach), so the workers
    # need aeroplate installed but not this file.
    shared = client.scatter(model, broadcast=True)
    # Each task is a study of `chunk` draws (aeroplate.study over a list of
    # points): its points share what they can and start from their nearest
    # finished neighbour in the drawn values, as the CLI's studies do.
    chunks = [draws[i : i + chunk] for i in range(0, n, chunk)]
    studies = client.map(aeroplate.study, [shared] * len(chunks), chunks, threads=threads, pure=False)
    arrays = client.map(operator.attrgetter("critical_mach"), studies, pure=False)
    ma: list[np.ndarray] = client.gather(arrays)
    values = [float(v) for a in ma for v in a]
    return summarise([None if math.isnan(v) else v for v in values])


def main(argv: Optional[list[str]] = None) -> Summary:
    """Command-line entry point; returns the summary it prints."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--samples", type=int, default=100)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--threads", type=int, default=1, help="threads per worker")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--modes", type=int, nargs=3, metavar=("X", "Y", "RETAINED"), help="sine basis and retained modes")
    ap.add_argument("--plot", help="save a histogram to this file (needs matplotlib)")
    args = ap.parse_args(argv)

    model = aeroplate.Model()
    if args.modes:
        x, y, r = args.modes
        model = model.with_(**{"modes.x": x, "modes.y": y, "modes.retained": r})
    client = None
    if args.scheduler:
        from distributed import Client

        client = Client(args.scheduler)
    summary = run(model, args.samples, client=client, workers=args.workers, threads=args.threads, seed=args.seed)
    print(summary)
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4))
        ok = summary.samples[np.isfinite(summary.samples)]
        ax.hist(ok, bins=max(5, int(math.sqrt(ok.size))), color="tab:blue", alpha=0.8)
        ax.axvline(summary.mean, color="k", lw=1, label=f"mean {summary.mean:.3f}")
        ax.set_xlabel("critical Mach number $Ma_c$")
        ax.set_ylabel("draws")
        ax.set_title("Monte Carlo over GPL properties")
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
    return summary


if __name__ == "__main__":
    main()
