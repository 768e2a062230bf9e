#!/usr/bin/env python3
"""The two mode maps of run.sh as a text figure (for docs/large-angle-model.md,
which shows it; results/large_angle_maps.png is the same in colour).

    python3 text_figure.py MAP_SMALL.csv MAP_LARGE.csv > large_angle_maps.txt

For each model the up sweep's roll amplitude against nu, one column per
NU_STEP (the grid speed nearest the column's centre), the symbol at the
amplitude's row saying the regime; under it the regime strip of both sweeps
(up, then down)."""
import csv
import sys

NU_LO, NU_HI, NU_STEP = 0.5, 3.5, 0.05
AMP_HI, AMP_STEP = 1.6, 0.1
SYMBOL = {"rest": "_", "yaw-only": ".", "constant-roll": "o", "beating": "#",
          "irregular": "%", "unsettled": "?", "diverged": "X"}


def read(path):
    rows = {"up": [], "down": []}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows[r["sweep"]].append((float(r["nu"]), r["regime"],
                                     float(r["roll_amp"])))
    return rows


def nearest(rows, nu):
    return min(rows, key=lambda r: abs(r[0] - nu))


def columns():
    n = int(round((NU_HI - NU_LO) / NU_STEP)) + 1
    return [NU_LO + i * NU_STEP for i in range(n)]


def panel(title, rows):
    cols = columns()
    up = [nearest(rows["up"], nu) for nu in cols]
    down = [nearest(rows["down"], nu) for nu in cols]
    nrow = int(round(AMP_HI / AMP_STEP)) + 1
    out = [title]
    for k in range(nrow):
        level = AMP_HI - k * AMP_STEP
        line = "".join(SYMBOL.get(r[1], "?")
                       if abs(r[2] - level) <= AMP_STEP / 2 else " "
                       for r in up)
        label = "%4.1f |" % level if k % 2 == 0 else "     |"
        out.append(label + line.rstrip())
    out.append("     +" + "-" * len(cols))
    out.append("  up  " + "".join(SYMBOL.get(r[1], "?") for r in up))
    out.append("  down" + "".join(SYMBOL.get(r[1], "?") for r in down))
    ticks = [" "] * len(cols)
    labels = [" "] * (len(cols) + 2)
    for i, nu in enumerate(cols):
        if abs(nu * 2 - round(nu * 2)) < 1e-9:
            ticks[i] = "|"
            text = "%.1f" % nu
            start = max(0, i - 1)
            labels[start:start + len(text)] = list(text)
    out.append("      " + "".join(ticks))
    out.append("      " + "".join(labels).rstrip() + "  nu")
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: text_figure.py MAP_SMALL.csv MAP_LARGE.csv")
    small, large = read(sys.argv[1]), read(sys.argv[2])
    lines = ["roll amplitude (rad) of the up sweep against nu; regimes: "
             + ", ".join("%s %s" % (v, k) for k, v in SYMBOL.items()), ""]
    lines += panel("system (10), model = small", small) + [""]
    lines += panel("the large-angle model, model = large", large)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
