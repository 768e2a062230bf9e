"""Section 4 of the paper from Python: the regime map of both models (system
(10) and the large-angle model) and the paper's observations in one figure.

    make python
    PYTHONPATH=build/python /usr/bin/python3 examples/python/section4.py \
        [--step 0.01] [--threads 2] [--out results/section4_python.png]

Top: the roll amplitude of the settled motion against the speed nu, both
sweeps of both models, each point coloured by its regime. Bottom: the
regime along nu as strips, one per model and sweep, and the paper's
observations below them: a yaw oscillation at low speed, constant-amplitude
roll at nu = 2.28 (Fig. 3, v = 7.1 m/s), beating from nu = 2.3 on and at
nu = 2.6 (Fig. 4, v = 8.1 m/s). With the default parameters
(docs/model.md) about a minute on two threads.
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

import cylstab  # noqa: E402

# the colours of plots/mode_map.gp
COLOURS = {
    "yaw-only": "#4a90d9",
    "constant-roll": "#2ca02c",
    "beating": "#d62728",
    "irregular": "#9467bd",
    "diverged": "#000000",
    "unsettled": "#aaaaaa",
    "rest": "#e8d8a0",
}
MODELS = [("small", "system (10)"), ("large", "large-angle model")]


def regime_strips(ax, y, table, step):
    """One horizontal strip of coloured bars: the regime at each speed."""
    for regime, colour in COLOURS.items():
        nus = table["nu"][table["regime"] == regime]
        if len(nus):
            ax.broken_barh([(nu - step / 2, step) for nu in nus], (y - 0.4, 0.8),
                           facecolors=colour, edgecolor="none")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--step", type=float, default=0.01)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="results/section4_python.png")
    args = ap.parse_args()

    maps = {}
    for model, _ in MODELS:
        maps[model] = cylstab.map((0.5, 3.5, args.step), sweep="both",
                                  threads=args.threads, set={"model": model})

    fig, (top, bottom) = plt.subplots(
        2, 1, figsize=(11, 8), sharex=True,
        gridspec_kw={"height_ratios": [3, 2]})
    fig.suptitle("cylstab: the settled motion against the flow speed, "
                 "both models, and the paper's Section 4")

    # roll amplitude, coloured by regime: up sweep filled circles, down
    # sweep open triangles; system (10) large marks, the large model small
    for model, label in MODELS:
        t = maps[model]
        for sweep, marker in (("up", "o"), ("down", "^")):
            s = t[t["sweep"] == sweep]
            colours = [COLOURS.get(r, "#aaaaaa") for r in s["regime"]]
            size = 22 if model == "small" else 9
            if sweep == "up":
                top.scatter(s["nu"], s["roll_amp"], s=size, c=colours,
                            marker=marker, linewidths=0)
            else:
                top.scatter(s["nu"], s["roll_amp"], s=size, marker=marker,
                            facecolors="none", edgecolors=colours,
                            linewidths=0.8)
        up = t[t["sweep"] == "up"]
        top.plot(up["nu"], up["roll_amp"], lw=0.6,
                 color="#555555" if model == "small" else "#bbbbbb",
                 label=label + " (up sweep)")
    top.axhline(0.05, ls=":", color="#888888", lw=1)
    top.text(0.52, 0.06, "roll_amp_min", color="#888888", fontsize=8)
    top.set_ylabel("roll amplitude (rad)")
    top.grid(alpha=0.3)
    top.legend(loc="upper left", fontsize=9)

    # regime strips: both models, both sweeps, then the paper
    rows = []
    for model, label in MODELS:
        for sweep in ("up", "down"):
            t = maps[model]
            rows.append(("%s, %s" % (label, sweep), t[t["sweep"] == sweep]))
    for i, (label, t) in enumerate(rows):
        regime_strips(bottom, len(rows) - i, t, args.step)
    paper_y = 0
    # the paper's observations (Section 4): yaw at low speed, constant roll
    # at 2.28, beating from 2.3 on and at 2.6
    bottom.annotate("", xy=(1.2, paper_y), xytext=(0.5, paper_y),
                    arrowprops={"arrowstyle": "-", "lw": 6,
                                "color": COLOURS["yaw-only"], "alpha": 0.5})
    bottom.text(0.55, paper_y + 0.25, "yaw oscillation at low speed (no bound given)",
                fontsize=8)
    bottom.annotate("", xy=(3.5, paper_y), xytext=(2.3, paper_y),
                    arrowprops={"arrowstyle": "->", "lw": 2,
                                "color": COLOURS["beating"]})
    bottom.text(2.95, paper_y + 0.25, "beating from 2.3 on", fontsize=8)
    for nu, regime, what in ((2.28, "constant-roll", "Fig. 3, 7.1 m/s"),
                             (2.6, "beating", "Fig. 4, 8.1 m/s")):
        bottom.plot([nu], [paper_y], "D", ms=9, color=COLOURS[regime],
                    markeredgecolor="black")
        bottom.text(nu, paper_y - 0.65, what, fontsize=8, ha="center")
        for ax in (top, bottom):
            ax.axvline(nu, ls="--", color="#444444", lw=0.8)
    bottom.set_yticks(range(len(rows) + 1))
    bottom.set_yticklabels(["paper (Section 4)"] +
                           [label for label, _ in reversed(rows)])
    bottom.set_ylim(-1, len(rows) + 0.6)
    bottom.set_xlim(0.5, 3.5)
    bottom.set_xlabel("flow speed nu = v / sqrt(g l)")
    present = {r for t in maps.values() for r in t["regime"]}
    bottom.legend(handles=[Patch(color=c, label=r) for r, c in COLOURS.items()
                           if r in present],
                  loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=7,
                  fontsize=9, frameon=False)

    fig.tight_layout()
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    fig.savefig(args.out, dpi=110)
    for model, label in MODELS:
        t = maps[model]
        beat = t["nu"][(t["sweep"] == "up") & (t["regime"] == "beating")]
        print("%s: beating (up sweep) %s" % (
            label, "at nu %.2f-%.2f" % (beat.min(), beat.max())
            if len(beat) else "nowhere"))
    print("wrote " + args.out)


if __name__ == "__main__":
    main()
