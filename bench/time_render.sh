#!/bin/sh
# times whole `beams render` processes (docs/performance.md "Rendering"): the default scene
# at its own size, then the match scene at every size from the documented minimum up, each
# RUNS times; prints min and median wall seconds per case. Run it on a quiet machine
# (slot --all bench/time_render.sh build).
# usage: bench/time_render.sh [BUILD_DIR] [RUNS]
set -eu
build=${1:-build}
runs=${2:-7}
beams="$build/workbench/beams"
root="$(cd "$(dirname "$0")/.." && pwd)"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
unset DISPLAY WAYLAND_DISPLAY
# min and median of the numbers on stdin.
stats() { sort -n | awk '{v[NR] = $1} END {m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "min %.3f s, median %.3f s (%d runs)", v[1], m, NR}'; }
case_() {
  name=$1
  shift
  for i in $(seq "$runs"); do
    start=$(date +%s.%N)
    "$beams" "$@" -o "$out/x.png" > /dev/null 2>&1
    end=$(date +%s.%N)
    echo "$end - $start" | bc
  done | stats
  echo "  $name"
}
case_ "render scenes/eurobot.json (1600x1100)" render "$root/scenes/eurobot.json"
case_ "render scenes/heatmap.json (1600x1100, heatmap)" render "$root/scenes/heatmap.json"
for size in 320x240 400x300 500x340 800x550 1600x1100; do
  case_ "render scenes/match.json --size $size" render "$root/scenes/match.json" --size "$size"
done
