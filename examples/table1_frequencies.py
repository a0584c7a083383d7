"""Table 1: dimensionless frequencies omega_bar = omega h sqrt(rho_M / E_M)
of Song et al.'s square plate, pure epoxy and 1 % X- and O-GPL, printed as
a table and drawn as grouped bars.

    python examples/table1_frequencies.py [--output table1.png]
"""

from __future__ import annotations

import numpy as np
from _common import parser, pyplot, save

import aeroplate


def main() -> None:
    args = parser(__doc__, "table1.png").parse_args()
    info = aeroplate.preset_info("table1")
    base = aeroplate.preset("table1")  # 6 x 6 exact sine modes: --quick changes nothing
    wanted = [tuple(pq) for pq in info["modes"]]
    table = {}
    for series in info["series"]:
        f = base.with_(**series["set"]).frequencies()
        by_mode = {(int(p), int(q)): w for p, q, w in zip(f.p, f.q, f.omega_bar)}
        table[series["label"]] = [by_mode[pq] for pq in wanted]
    print("(p, q)   " + "".join(f"{label:>10}" for label in table))
    for i, pq in enumerate(wanted):
        print(f"{str(pq):8} " + "".join(f"{table[label][i]:10.4f}" for label in table))
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    x = np.arange(len(wanted))
    width = 0.8 / len(table)
    for k, (label, values) in enumerate(table.items()):
        ax.bar(x + k * width, values, width, label=label)
    ax.set_xticks(x + width * (len(table) - 1) / 2, [f"({p},{q})" for p, q in wanted])
    ax.set_ylabel(r"$\bar\omega$")
    ax.set_title("Table 1 (Kirchhoff)")
    ax.legend()
    save(fig, args.output)


if __name__ == "__main__":
    main()
