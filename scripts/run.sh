#!/usr/bin/env bash
# The main job of `make run`: a quick Table IV (every method, every N, fewer runs than the
# paper's 100), each formation scored by the MILP, into results/quick-table4/, plus the scenes
# E1-E5 as figures in results/scenes/.
set -euo pipefail
build=${1:-build}
bin="$build/bin/formbench"
runs=${FORMBENCH_QUICK_RUNS:-20}
methods=${FORMBENCH_QUICK_METHODS:-random,dud_em,ccvt,scripted:load-feedback}

mkdir -p results/scenes
for env in E1 E2 E3 E4 E5; do
  "$bin" scene --env "$env" --n 5 --seed 1 --out "results/scenes/$env.json" \
    --svg "results/scenes/$env.svg" >/dev/null
done

out=results/quick-table4
rm -rf "$out"
"$bin" table4 --methods "$methods" --n 3,5,10,15,20 --runs "$runs" --seed 1 \
  --jobs "$(nproc 2>/dev/null || echo 2)" --out "$out"
echo
echo "Quick Table IV ($runs runs per cell) in $out/; scenes E1-E5 in results/scenes/."
