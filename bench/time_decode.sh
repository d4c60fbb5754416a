#!/bin/sh
# decodes a ~1 GB capture file (engine/scene.h limits) and checks that the decoder's peak memory
# does not grow with the capture's size: a 0.01 GB and a 1 GB capture of the default scene
# (beams simulate --edges), decoded to /dev/null (docs/performance.md).
# usage: bench/time_decode.sh [BUILD_DIR] [TURNS]   (TURNS for the large one, default 1150000, about 1 GB)
set -eu
build=${1:-build}
turns=${2:-1150000}
beams="$build/workbench/beams"
scene="$(dirname "$0")/../scenes/eurobot.json"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
rss() { /usr/bin/time -f "%M" "$@" 2>&1 >/dev/null | tail -1; }
"$beams" simulate "$scene" --turns 17000 --summary --edges "$dir/small.csv" > /dev/null
"$beams" simulate "$scene" --turns "$turns" --summary --edges "$dir/large.csv" > /dev/null
echo "captures: $(wc -c < "$dir/small.csv") bytes and $(wc -c < "$dir/large.csv") bytes"
start=$(date +%s.%N)
"$beams" decode "$dir/large.csv" --scene "$scene" --format csv > /dev/null
end=$(date +%s.%N)
echo "decode of the large capture: $(echo "$end - $start" | bc) s wall"
small=$(rss "$beams" decode "$dir/small.csv" --scene "$scene" --format csv)
large=$(rss "$beams" decode "$dir/large.csv" --scene "$scene" --format csv)
echo "peak RSS: small capture ${small} kB, large capture ${large} kB"
if [ "$large" -gt $((small + 2048)) ]; then
  echo "memory grows with the capture's size" >&2
  exit 1
fi
