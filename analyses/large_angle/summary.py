"""The figures of analyses/large_angle side by side: Hopf points, map band
edges, special points of the periodic branches, for system (10)
(model = small), the large-angle model, and system (10) with the derived
stabilizer sign. Usage: python3 summary.py RESULTS_DIR (run.sh calls it)."""
import csv
import json
import os
import sys

out = sys.argv[1]
MODELS = [("small", "system (10)"), ("large", "large-angle model"),
          ("small_derived", "(10), stab_roll = derived")]


def path(name):
    return os.path.join(out, name)


def runs(rows, sweep):
    """Runs of equal regime along nu: [(regime, first nu, last nu)]."""
    pts = sorted((float(r["nu"]), r["regime"]) for r in rows
                 if r["sweep"] == sweep)
    res = []
    for nu, reg in pts:
        if res and res[-1][0] == reg:
            res[-1][2] = nu
        else:
            res.append([reg, nu, nu])
    return res


def fmt_runs(rs):
    return " | ".join("%s %.2f-%.2f" % (r, a, b) for r, a, b in rs)


def beating_extent(rows, sweep):
    """First and last speed of beating on the sweep, and how many of the
    grid speeds from the first to the last are beating."""
    pts = sorted((float(r["nu"]), r["regime"]) for r in rows
                 if r["sweep"] == sweep)
    b = [nu for nu, reg in pts if reg == "beating"]
    if not b:
        return None
    inside = [reg for nu, reg in pts if b[0] <= nu <= b[-1]]
    return b[0], b[-1], len(b), len(inside)


print("Side by side: system (10) and the large-angle model, default parameters")
print("=" * 76)
print()
print("Hopf points of the trivial equilibrium (nu in [0.3, 4]):")
hopf = {}
for key, label in MODELS:
    with open(path("large_angle_hopf_%s.csv" % key)) as f:
        hopf[key] = list(csv.DictReader(f))
    for r in hopf[key]:
        print("  %-27s nu = %.6f  omega = %.5f  l1 = %+.4g %s, %s pair" %
              (label, float(r["nu"]), float(r["omega"]), float(r["l1"]),
               r["criticality"], r["mode"]))
for i in range(min(len(hopf["small"]), len(hopf["large"]))):
    d = float(hopf["large"][i]["nu"]) - float(hopf["small"][i]["nu"])
    dd = float(hopf["small_derived"][i]["nu"]) - float(hopf["small"][i]["nu"])
    print("  shift of the %s Hopf point: large - (10) = %+.4f; (10) derived "
          "sign - (10) = %+.4f" % (hopf["small"][i]["mode"], d, dd))
print()
print("Regime maps (nu 0.5:3.5:0.01, both sweeps):")
maps = {}
for key, label in MODELS:
    with open(path("large_angle_map_%s.csv" % key)) as f:
        maps[key] = list(csv.DictReader(f))
    for sweep in ("up", "down"):
        print("  %-27s %-4s %s" % (label, sweep + ":",
                                   fmt_runs(runs(maps[key], sweep))))
print()
print("Beating: first and last speed, and how many grid speeds between are "
      "beating:")
for key, label in MODELS:
    for sweep in ("up", "down"):
        e = beating_extent(maps[key], sweep)
        if e is None:
            print("  %-27s %-4s none" % (label, sweep))
        else:
            print("  %-27s %-4s %.2f - %.2f  (width %.2f; %d of %d speeds "
                  "beating)" % (label, sweep, e[0], e[1], e[1] - e[0], e[2],
                                e[3]))
print("  the paper (Section 4): from 2.3 on, persisting past 3.0 in its model")
print()
print("Roll amplitude on the up sweep at the paper's speeds (rad):")
for nu in (2.28, 2.6):
    line = "  nu = %.2f:" % nu
    for key, label in MODELS[:2]:
        r = [x for x in maps[key] if x["sweep"] == "up" and
             abs(float(x["nu"]) - nu) < 1e-9][0]
        line += "  %s %s %.3f (roll_freq %.3f w0)" % (
            label, r["regime"], float(r["roll_amp"]), float(r["roll_freq"]))
    print(line)
print()
print("Periodic branches (special points):")
for key, label in MODELS[:2]:
    for name in ("low", "high"):
        with open(path("large_angle_branch_%s_%s.json" % (key, name))) as f:
            j = json.load(f)
        pts = [p for p in j["special_points"] if p["type"] not in ("START",)]
        print("  %-27s %-4s %s" % (label, name + ":", ", ".join(
            "%s %.4f%s" % (p["type"], p["nu"], " (angle %.3f)" % p["angle"]
                           if "angle" in p else "") for p in pts)))
        for e in j["ends"]:
            print("  %-27s      end %s: %s" % ("", e["direction"], e["reason"]))
print()
print("The large model's up sweep for (delta, mu) pairs (nu 2.0:3.4:0.02):")
with open(path("large_angle_grid_delta_mu.txt")) as f:
    for line in f:
        print("  " + line.rstrip())
print()
with open(path("large_angle_timing.txt")) as f:
    print("Run times:")
    for line in f:
        print("  " + line.rstrip())
