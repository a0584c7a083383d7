"""Fig. 3: relative change of the fundamental frequency with the GPL weight
fraction, X- vs O-distributed GPL (Section 4.2 plate, no patch).

    python examples/fig3_frequency_vs_gpl.py [--quick] [--output fig3.png]
"""

from __future__ import annotations

import numpy as np
from _common import model, parser, pyplot, save, study_grid

import aeroplate


def main() -> None:
    args = parser(__doc__, "fig3.png").parse_args()
    info = aeroplate.preset_info("fig3")
    grid = study_grid(info, args.quick)
    s = aeroplate.study(model("fig3", args.quick), grid, compute="frequencies", threads=args.threads)
    g = np.array(grid["gpl.weight_fraction"])
    patterns = grid["gpl.pattern"]
    # First key slowest: rows are weight fractions, columns patterns.
    w1 = np.array([f.omega[0] if f is not None else np.nan for f in s.frequencies]).reshape(s.shape)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    for j, pattern in enumerate(patterns):
        w = w1[:, j]
        ax.plot(g * 100, (w - w[0]) / w[0], marker="o", label=f"{pattern}-GPL")
    ax.set_xlabel("GPL weight fraction $g$ (%)")
    ax.set_ylabel(r"$(\omega_1 - \omega_{1M}) / \omega_{1M}$")
    ax.set_title(info["title"].split(":")[0])
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, args.output)


if __name__ == "__main__":
    main()
