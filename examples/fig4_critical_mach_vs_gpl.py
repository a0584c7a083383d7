"""Fig. 4: critical Mach number against the GPL weight fraction, X- vs
O-distributed GPL (Section 4.2 plate, no patch). As in the paper, a case
already unstable at the lowest Mach number searched is drawn at it.

    python examples/fig4_critical_mach_vs_gpl.py [--quick] [--output fig4.png]
"""

from __future__ import annotations

import numpy as np
from _common import model, parser, pyplot, save, study_grid

import aeroplate


def main() -> None:
    args = parser(__doc__, "fig4.png").parse_args()
    info = aeroplate.preset_info("fig4")
    grid = study_grid(info, args.quick)
    m = model("fig4", args.quick)
    s = aeroplate.study(m, grid, threads=args.threads, convergence=False)  # the figure plots Ma_c on its basis
    mach_min = m.to_dict()["analysis"]["mach_min"]
    ma_c = np.where(np.array(s.status) == "below_range", mach_min, s.critical_mach).reshape(s.shape)
    g = np.array(grid["gpl.weight_fraction"])
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    for j, pattern in enumerate(grid["gpl.pattern"]):
        ax.plot(g * 100, ma_c[:, j], marker="s", label=f"{pattern}-GPL")
    ax.set_xlabel("GPL weight fraction $g$ (%)")
    ax.set_ylabel("critical Mach number $Ma_c$")
    ax.set_title(info["title"].split(":")[0])
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, args.output)


if __name__ == "__main__":
    main()
