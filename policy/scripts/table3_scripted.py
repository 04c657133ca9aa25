#!/usr/bin/python3
"""Runs `formbench eval` for every (environment, N) cell of the paper's Table III with a given
controller and prints a Markdown table side by side with the paper's MAPPO numbers.

  policy/scripts/table3_scripted.py [--policy scripted:load-feedback] [--runs 150] [--jobs 2]
                                    [--formbench build/bin/formbench] [--json OUT.json]
"""
import argparse
import json
import subprocess
import sys
import time

# Paper Table III (SR %, MES) for E1..E5 x N = 3, 5, 10, 15, 20.
PAPER = {
    "E1": [(94.00, 62.6), (100, 59.23), (98.67, 62.69), (99.33, 47.23), (99.33, 49.54)],
    "E2": [(93.07, 62.8), (96.67, 66.38), (96.00, 63.62), (99.8, 47.63), (99.33, 50.09)],
    "E3": [(92.33, 66.17), (98.68, 66.26), (94.00, 63.43), (96.67, 49.52), (95.33, 58.03)],
    "E4": [(92.00, 85.78), (98.67, 80.83), (93.33, 83.11), (94.67, 70.71), (94.60, 70.37)],
    "E5": [(73.67, 82.48), (84.67, 105.10), (86.67, 94.62), (93.33, 74.27), (91.33, 77.31)],
}
NS = [3, 5, 10, 15, 20]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--policy", default="scripted:load-feedback")
    p.add_argument("--runs", type=int, default=150)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--formbench", default="build/bin/formbench")
    p.add_argument("--json")
    a = p.parse_args()
    cells = {}
    t0 = time.time()
    for env in PAPER:
        for n in NS:
            out = subprocess.run([a.formbench, "eval", "--policy", a.policy, "--env", env, "--n", str(n),
                                  "--runs", str(a.runs), "--jobs", str(a.jobs), "--format", "json"],
                                 check=True, capture_output=True, text=True).stdout
            r = json.loads(out)
            cells["%s/%d" % (env, n)] = {k: r[k] for k in ("sr", "mes", "mean_return", "collisions_per_episode", "wall_s")}
            print("%s N=%d: SR %.2f%% MES %.2f (%.1f s)" % (env, n, 100 * r["sr"], r["mes"], r["wall_s"]), file=sys.stderr)
    total = time.time() - t0
    head = "| Env | " + " | ".join("N=%d SR (paper) | MES (paper)" % n for n in NS) + " |"
    print(head)
    print("|" + "---|" * (1 + 2 * len(NS)))
    for env, paper in PAPER.items():
        row = ["| " + env]
        for n, (psr, pmes) in zip(NS, paper):
            c = cells["%s/%d" % (env, n)]
            row.append("%.1f%% (%.1f%%)" % (100 * c["sr"], psr))
            row.append("%.1f (%.1f)" % (c["mes"], pmes))
        print(" | ".join(row) + " |")
    print("\n%s, %d runs per cell, seeds 0..%d, --jobs %d: %.0f s wall" % (a.policy, a.runs, a.runs - 1, a.jobs, total))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"policy": a.policy, "runs": a.runs, "jobs": a.jobs, "wall_s": total, "cells": cells,
                       "paper": PAPER}, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
