"""Figs. 5, 8, 11, 14: real and imaginary parts of the eigenvalues against
the Mach number (tracked branches), one column per gain set of the figure,
with the computed flutter point marked.

    python examples/fig5_eigenvalue_sweeps.py --preset fig8 [--quick] [--output fig8.png]
"""

from __future__ import annotations

import numpy as np
from _common import model, parser, pyplot, save

import aeroplate

BRANCHES = 4  # the lowest branches are the ones that coalesce


def main() -> None:
    args = parser(__doc__, "", presets=["fig5", "fig8", "fig11", "fig14"]).parse_args()
    info = aeroplate.preset_info(args.preset)
    start, stop, step = info["mach"]
    if args.quick:
        step = 0.1
    machs = np.arange(start, stop + step / 2, step)
    base = model(args.preset, args.quick)
    plt = pyplot()
    n = len(info["series"])
    fig, axes = plt.subplots(2, n, figsize=(max(4.2 * n, 6.5), 6), squeeze=False, sharex=True)
    for col, series in enumerate(info["series"]):
        m = base.with_(**series["set"])
        sweep = m.sweep(machs)
        flutter = m.critical_mach(convergence=False)  # the flutter point of the swept model itself
        for b in range(min(BRANCHES, len(sweep))):
            label = "({}, {})".format(*sweep.labels[b])
            axes[0, col].plot(sweep.mach, sweep.values[:, b].real, label=label)
            axes[1, col].plot(sweep.mach, sweep.values[:, b].imag, label=label)
        axes[0, col].axhline(0.0, color="k", lw=0.6)
        if flutter.critical_mach is not None:
            for ax in axes[:, col]:
                ax.axvline(flutter.critical_mach, color="r", ls="--", lw=0.8)
            axes[0, col].set_title(f"{series['label']}: $Ma_c$ = {flutter.critical_mach:.3f}")
        else:
            axes[0, col].set_title(f"{series['label']}: {flutter.status}")
        axes[0, col].set_ylabel(r"Re $\lambda$ (1/s)")
        axes[1, col].set_ylabel(r"Im $\lambda$ (rad/s)")
        axes[1, col].set_xlabel("Mach number")
        axes[0, col].legend(fontsize=7, title="branch (p, q)", title_fontsize=7)
    fig.suptitle(info["title"], fontsize=8)
    save(fig, args.output or f"{args.preset}.png")


if __name__ == "__main__":
    main()
