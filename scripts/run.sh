#!/usr/bin/env bash
# The main job of `make run`. Until the benchmark harness lands it generates and renders one
# scene per environment E1-E5 into results/scenes/.
set -euo pipefail
build=${1:-build}
bin="$build/bin/formbench"
out=results/scenes
mkdir -p "$out"
for env in E1 E2 E3 E4 E5; do
  "$bin" scene --env "$env" --n 5 --seed 1 --out "$out/$env.json" --svg "$out/$env.svg"
done
echo "scenes written to $out/"
