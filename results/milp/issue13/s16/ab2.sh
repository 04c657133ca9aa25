#!/bin/bash
# ab2.sh OUT.csv "ARGS" BIN_A BIN_B -- files : each file by A then B with the same args
OUT=$1; ARGS=$2; A=$3; B=$4; shift 5
echo "instance,run,status,objective,bound,nodes,time_s,certified" > "$OUT"
for f in "$@"; do for tag in A B; do
  if [ $tag = A ]; then bin=$A; else bin=$B; fi
  $bin optimal --instance "$f" --time-limit "${TL:-10}" --format json $ARGS 2>/dev/null | /usr/bin/python3 -c "
import json, sys
d = json.load(sys.stdin)
print(','.join(str(x) for x in ['$(basename "$f" .json)', '$tag', d['status'], d['objective'], d['bound'], d['nodes'], d['time_s'], d['certified']]))" >> "$OUT"
done; done
