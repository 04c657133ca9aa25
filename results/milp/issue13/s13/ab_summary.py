"""Summary of session 13's A/B CSVs (ab.sh's lines with a header): per class, proven within 1 s
and proven in 10 s by A and by B, the median time ratio B/A over the instances both proved
with either time above 0.05 s, and how many took the same node count; open instances' objective
and bound; any disagreement.  python3 ab_summary.py ab_*.csv"""
import csv
import statistics
import sys

rows = {}
for name in sys.argv[1:]:
    for r in csv.DictReader(open(name)):
        rows.setdefault(r["instance"], {})[r["run"]] = r


def proven(r):  # an infeasible answer is certified by the packing bound
    return r["status"] in ("optimal", "infeasible")


classes = {}
for inst, d in rows.items():
    classes.setdefault(inst.rsplit("_seed", 1)[0], []).append((inst, d))
for cls, items in sorted(classes.items()):
    both = [(i, d) for i, d in items if "A" in d and "B" in d]
    out = [cls, str(len(both))]
    for t in "AB":
        le1 = sum(proven(d[t]) and float(d[t]["time_s"]) <= 1.0 for _, d in both)
        pr = sum(proven(d[t]) for _, d in both)
        out.append(f"{t}: {le1} <= 1 s, {pr} proven")
    ratios = [float(d["B"]["time_s"]) / float(d["A"]["time_s"]) for _, d in both
              if d["A"]["status"] == d["B"]["status"] == "optimal"
              and max(float(d["A"]["time_s"]), float(d["B"]["time_s"])) > 0.05]
    same = sum(d["A"]["nodes"] == d["B"]["nodes"] for _, d in both)
    if ratios:
        out.append(f"median B/A {statistics.median(ratios):.3f} ({len(ratios)})")
    out.append(f"same nodes {same}")
    print(" | ".join(out))
    for i, d in both:
        a, b = d["A"], d["B"]
        if not (proven(a) and proven(b)):
            print(f"   open {i}: A {a['status']} {a['objective']} bound {a['bound']}; "
                  f"B {b['status']} {b['objective']} bound {b['bound']}")
        elif a["status"] == b["status"] == "optimal" and \
                abs(float(a["objective"]) - float(b["objective"])) > 1e-6:
            print(f"   DISAGREE {i}")
