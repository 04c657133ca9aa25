"""Session 15's branching-settings sweep (run.sh's CSVs, a header added): per file, the solves
proven within 1 s, proven in 10 s, the median time and the node counts. Timings were taken
alongside other work on the machine (builds, profiles): compare node counts, not times.
  python3 sum.py *.csv"""
import csv
import statistics
import sys

for f in sys.argv[1:]:
    rows = list(csv.DictReader(open(f)))
    t = [float(r["time_s"]) for r in rows]
    ok = [r for r in rows if r["status"] == "optimal"]
    le1 = sum(float(r["time_s"]) <= 1.0 for r in ok)
    print(f"{f:22s} n={len(rows):2d}  <=1s {le1:2d}  proven {len(ok):2d}  "
          f"median {statistics.median(t):.3f}  nodes {' '.join(r['nodes'] for r in rows)}")
