#!/bin/bash
# Session 13's A/B runs: each instance file solved by binary A, then by binary B, one after the
# other, `optimal --time-limit 10` (certified), one line per solve:
#   bash ab.sh OUT.txt "A/formbench optimal" "B/formbench optimal" DIR/*.json
# Instance files from `formbench bench-milp ... --instances-dir DIR` (seeds 1-20).
OUT=$1; A=$2; B=$3; shift 3
: > "$OUT"
for f in "$@"; do
  for tag in A B; do
    if [ $tag = A ]; then c="$A"; else c="$B"; fi
    $c --instance "$f" --time-limit "${TL:-10}" --format json 2>/dev/null | /usr/bin/python3 -c "
import json, sys
d = json.load(sys.stdin)
print('$(basename "$f" .json)', '$tag', d['status'], d['objective'], d['bound'], d['nodes'],
      d['time_s'], d['certified'])" >> "$OUT"
  done
done
