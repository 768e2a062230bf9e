#!/usr/bin/env python3
"""One fit's result (cylstab fit --json) in a few lines: the best set, the
misfit, each observation, the profiles' verdicts. Usage: summary.py FILE.json"""
import json
import sys

j = json.load(open(sys.argv[1]))
best = ", ".join("%s = %.6g" % kv for kv in j["best"].items())
print("best: %s" % best)
print("misfit %.6g (search %.6g), reproduced %s, %d evaluations (fit %d), %.0f s (fit %.0f s, "
      "%.3g s per evaluation)" % (j["misfit"], j.get("misfit_search", float("nan")), j["reproduced"], j["evaluations"],
                                  j["evaluations_fit"], j["seconds"],
                                  j["seconds_fit"],
                                  j["seconds_fit"] / max(1, j["evaluations_fit"])))
for o in j["observations"]:
    print("  %-4s %-28s want %-14s got %s" % ("ok" if o["ok"] else "NOT", o["key"],
                                              o["want"], o["text"]))
for p in j.get("profiles", []):
    pts = " ".join("%.4g:%.3g%s" % (q["value"], q["misfit"],
                                    "*" if q["consistent"] else "")
                   for q in p["points"])
    print("  profile %s: %s (%.4g .. %.4g)\n    %s" % (p["key"], p["verdict"],
                                                     p["lo"] if p["lo"] is not None else float("nan"),
                                                     p["hi"] if p["hi"] is not None else float("nan"),
                                                     pts))
