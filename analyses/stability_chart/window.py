#!/usr/bin/env python3
"""The torus (beating) window along lines KEY = q.

  window.py KEY "Q1 Q2 ..." DIR

DIR holds the outputs of run.sh: for each q the default branch at KEY = q,
KEY_branch_q.csv (`cylstab continue --from sim --nu0 1 --set KEY=q`), and
the map there, KEY_map_q.csv (`cylstab map --sweep both --set KEY=q`); the
curves KEY_ns_2.548.csv and KEY_ns_2.636.csv (the NS curves through the two
NS points that bound the default branch's window: one curve in each plane
here) and KEY_lpc_*.csv (the fold curves). For each q:
- the window of the branch: it opens at the NS point where the orbit,
  stable below (n_unstable = 0), loses stability, and closes at the next
  special point (NS or LPC) beyond which it is stable again; the branch's
  NS, LPC and PD points, and its real negative multiplier nearest -1 (a
  PD point needs one through -1);
- the crossings of the window's NS curves and of the LPC curves with
  KEY = q (linear interpolation between consecutive curve points: near a
  turning point of a curve this is coarse, the branch is the exact value;
  the same crossing from both files counted once, to 1e-3 in nu);
- the speeds the map calls beating on its sweep up and down.
Then the codimension-two points of the window's NS curves (fold: the window
closes beyond it; R1: its closing or opening side ends). Prints a Markdown
table; writes DIR/KEY_window.csv (key,value,opens,opens_type,closes,
closes_type,curve_ns,curve_lpc,map_up,map_down).
"""
import csv
import glob
import os
import sys


def read_curve(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return [(float(r[0]), float(r[1]), r[-1]) for r in rows[1:]]


def crossings(curve, q):
    out = []
    for (n0, q0, _), (n1, q1, _) in zip(curve, curve[1:]):
        if (q0 - q) * (q1 - q) < 0 or (q1 == q and q0 != q):
            out.append(n0 + (n1 - n0) * (q - q0) / (q1 - q0))
    return out


def merge(xs, tol=1e-3):
    xs = sorted(xs)
    out = []
    for x in xs:
        if not out or x - out[-1] > tol:
            out.append(x)
    return out


def branch_window(path):
    """The torus window of one branch CSV of `cylstab continue` (rows in
    branch order): it opens at the first NS row where the orbit, stable
    before (n_unstable = 0 on the regular row before it), is unstable
    after, and closes at the next special row (NS or LPC) after which it
    is stable again. Returns (opens, how, closes, how, the NS and LPC
    points as text)."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    specials = []
    for i, r in enumerate(rows):
        if r["label"] in ("NS", "LPC", "PD"):
            specials.append((i, r["label"], float(r["nu"])))

    def regular(i, step):
        j = i + step
        while 0 <= j < len(rows) and rows[j]["label"] != "":
            j += step
        return int(rows[j]["n_unstable"]) if 0 <= j < len(rows) else None

    opens = closes = None
    for i, lab, nu in specials:
        if opens is None:
            if lab == "NS" and regular(i, -1) == 0 and (regular(i, 1) or 0) > 0:
                opens = (nu, lab)
        elif regular(i, 1) == 0:
            closes = (nu, lab)
            break
    pts = " ".join("%s %.4f" % (lab, nu) for _, lab, nu in specials)
    # a flip (PD) needs a real multiplier through -1: the one nearest -1
    neg = None
    for r in rows:
        for k in range(1, 7):
            re_, im = float(r["mu%d_re" % k]), float(r["mu%d_im" % k])
            if im == 0.0 and re_ < 0.0 and (neg is None or
                                             abs(re_ + 1) < abs(neg + 1)):
                neg = re_
    pts += "; real multiplier < 0: %s" % ("none" if neg is None
                                          else "nearest -1 is %.4g" % neg)
    return opens, closes, pts or "none"


def beating(path, sweep):
    """The speeds the map calls beating on one sweep, as intervals."""
    if not os.path.exists(path):
        return "no map"
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["sweep"] == sweep]
    out, start, prev = [], None, None
    for r in rows:
        nu = float(r["nu"])
        if r["regime"] == "beating":
            if start is None:
                start = nu
            prev = nu
        elif start is not None:
            out.append((start, prev))
            start = None
    if start is not None:
        out.append((start, prev))
    return " ".join("%.3f-%.3f" % iv for iv in out) if out else "none"


def main(argv):
    if len(argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    key, qs, d = argv[1], argv[2].split(), argv[3]
    curves = [read_curve(os.path.join(d, "%s_ns_%s.csv" % (key, nu0)))
              for nu0 in ("2.548", "2.636")]
    folds = [read_curve(p) for p in sorted(glob.glob(
        os.path.join(d, "%s_lpc_*.csv" % key)))]
    print("| %s | branch: opens | closes | branch's NS, LPC, PD points "
          "| NS curves cross at | LPC curves cross at "
          "| map: beating (sweep up) | (sweep down) |" % key)
    print("|---|---|---|---|---|---|---|---|")
    with open(os.path.join(d, "%s_window.csv" % key), "w") as f:
        f.write("key,value,opens,opens_type,closes,closes_type,"
                "curve_ns,curve_lpc,map_up,map_down\n")
        for q in qs:
            bw = branch_window(os.path.join(d, "%s_branch_%s.csv" % (key, q)))
            if bw is None:
                bo = bc = ("no branch", "")
                bp = "no branch"
            else:
                bo = ("%.4f" % bw[0][0], bw[0][1]) if bw[0] else ("none", "")
                bc = ("%.4f" % bw[1][0], bw[1][1]) if bw[1] else ("none", "")
                bp = bw[2]
            x = merge(sum((crossings(c, float(q)) for c in curves), []))
            ns = " ".join("%.4f" % v for v in x) if x else "none"
            lp = merge(sum((crossings(c, float(q)) for c in folds), []))
            lp = " ".join("%.4f" % v for v in lp) if lp else "none"
            mp = os.path.join(d, "%s_map_%s.csv" % (key, q))
            up, down = beating(mp, "up"), beating(mp, "down")
            print("| %s | %s %s | %s %s | %s | %s | %s | %s | %s |"
                  % (q, bo[1], bo[0], bc[1], bc[0], bp, ns, lp, up, down))
            f.write("%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n"
                    % (key, q, bo[0], bo[1], bc[0], bc[1], ns, lp, up, down))
    seen = set()
    pts = []
    for c in curves:
        for nu, q, label in c:
            k = (label, "%.3g" % nu, "%.3g" % q)
            if label and k not in seen:
                seen.add(k)
                pts.append("%s (%.4f, %.5g)" % (label, nu, q))
    print("\ncodimension-two points of the window's curves (nu, %s): %s"
          % (key, "; ".join(pts) if pts else "none"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
