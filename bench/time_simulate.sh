#!/bin/sh
# times `beams simulate --summary` over 2 000 000 turns and checks that its peak memory
# does not grow with the number of turns (docs/performance.md).
# usage: bench/time_simulate.sh [BUILD_DIR]
set -eu
build=${1:-build}
beams="$build/workbench/beams"
scene="$(dirname "$0")/../scenes/eurobot.json"
rss() { /usr/bin/time -f "%M" "$@" 2>&1 >/dev/null | tail -1; }
start=$(date +%s.%N)
"$beams" simulate "$scene" --turns 2000000 --summary > /dev/null
end=$(date +%s.%N)
echo "simulate 2000000 turns --summary: $(echo "$end - $start" | bc) s wall"
small=$(rss "$beams" simulate "$scene" --turns 10000 --summary)
large=$(rss "$beams" simulate "$scene" --turns 1000000 --summary)
echo "peak RSS: 10000 turns ${small} kB, 1000000 turns ${large} kB"
if [ "$large" -gt $((small + 2048)) ]; then
  echo "memory grows with the number of turns" >&2
  exit 1
fi
