#!/bin/bash
# Session 16 A/B: abn.sh OUT.csv BIN "TAG1:args" "TAG2:args" ... -- files
# each file solved by each config in turn (one process at a time), --time-limit ${TL:-10}
OUT=$1; BIN=$2; shift 2
confs=()
while [ "$1" != "--" ]; do confs+=("$1"); shift; done; shift
echo "instance,run,status,objective,bound,nodes,time_s,certified" > "$OUT"
for f in "$@"; do
  for c in "${confs[@]}"; do
    tag=${c%%:*}; args=${c#*:}
    $BIN optimal --instance "$f" --time-limit "${TL:-10}" --format json $args 2>/dev/null | /usr/bin/python3 -c "
import json, sys
d = json.load(sys.stdin)
print(','.join(str(x) for x in ['$(basename "$f" .json)', '$tag', d['status'], d['objective'], d['bound'], d['nodes'], d['time_s'], d['certified']]))" >> "$OUT"
  done
done
