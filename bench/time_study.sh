#!/bin/sh
# times the full `beams study table2` (4 codes x 100 windows x 1000 turns, ideal and
# experiment-like receivers) on 1 and 2 threads, checks that both give the same numbers and
# that the peak memory does not grow with the number of turns (docs/performance.md).
# usage: bench/time_study.sh [BUILD_DIR]
set -eu
build=${1:-build}
beams="$build/workbench/beams"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for threads in 2 1; do
  start=$(date +%s.%N)
  "$beams" study table2 --threads "$threads" --format json > "$out/t$threads.json"
  end=$(date +%s.%N)
  echo "study table2 --threads $threads: $(echo "$end - $start" | bc) s wall"
done
cmp -s "$out/t1.json" "$out/t2.json" || { echo "1 and 2 threads differ" >&2; exit 1; }
echo "1 and 2 threads: identical output"
rss() { /usr/bin/time -f "%M" "$@" 2>&1 >/dev/null | tail -1; }
small=$(rss "$beams" study table2 --windows 4 --turns 1000)
large=$(rss "$beams" study table2 --windows 4 --turns 100000)
echo "peak RSS: 1000 turns ${small} kB, 100000 turns ${large} kB"
if [ "$large" -gt $((small + 2048)) ]; then
  echo "memory grows with the number of turns" >&2
  exit 1
fi
