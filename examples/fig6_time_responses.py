"""Figs. 6, 7, 9, 10, 12, 13, 15: the plate centre's deflection in time from
1 mm of the (1, 1) sine mode, at the figure's Mach numbers, without and with
feedback.

The paper's Mach numbers (3.08 just below, 3.09 at its flutter point) are
taken as the same fractions of the computed flutter point of the
uncontrolled plate, since the computed Ma_c differs from the paper's (the
paper does not state its air or its number of modes).

    python examples/fig6_time_responses.py --preset fig10 [--quick] [--output fig10.png]
"""

from __future__ import annotations

from _common import model, parser, pyplot, save

import aeroplate


def main() -> None:
    args = parser(__doc__, "", presets=["fig10", "fig6", "fig7", "fig9", "fig12", "fig13", "fig15"]).parse_args()
    info = aeroplate.preset_info(args.preset)
    base = model(args.preset, args.quick)
    uncontrolled = base.with_(**{"control.kd": 0.0, "control.ka": 0.0})
    duration = 0.5
    samples = 1001 if args.quick else 5001
    plt = pyplot()
    ratios = info["relative_to_critical"]
    fig, axes = plt.subplots(len(ratios), 1, figsize=(7, 2.8 * len(ratios)), squeeze=False, sharex=True)
    for row, (ratio, paper_mach) in enumerate(zip(ratios, info["mach"])):
        mach = uncontrolled.mach_at_ratio(ratio)
        ax = axes[row, 0]
        for series in info["series"]:
            r = base.with_(**series["set"]).response(mach, duration, samples)
            ax.plot(r.time, r.w[0] * 1e3, lw=0.9, label=series["label"])
        ax.set_ylabel("w at the centre (mm)")
        ax.set_title(f"Ma = {mach:.3f} = {ratio:g} x computed $Ma_c$ (paper: {paper_mach})", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(info["title"], fontsize=8)
    save(fig, args.output or f"{args.preset}.png")


if __name__ == "__main__":
    main()
