#!/bin/sh
# the batch path of `beams triangulate` end to end (docs/performance.md): 10^6 bearing sets
# of random poses on the EUROBOT table (uniform position and heading, exact bearings, 9
# decimals), one CSV and one JSON Lines file, answered as CSV; then the start-up of a
# single fix. hyperfine's min and median of several runs.
# usage: bench/time_triangulate.sh [BUILD_DIR] [SETS]   (SETS default 1000000)
set -eu
build=${1:-build}
sets=${2:-1000000}
beams="$build/workbench/beams"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
awk -v n="$sets" 'BEGIN {
  srand(1); pi = atan2(0, -1)
  bx[1] = -0.062; by[1] = -0.062; bx[2] = -0.062; by[2] = 2.062; bx[3] = 3.062; by[3] = 1.0
  print "bearing1_deg,bearing2_deg,bearing3_deg" > "'"$dir"'/sets.csv"
  for (k = 0; k < n; k++) {
    x = 3 * rand(); y = 2 * rand(); h = 2 * pi * rand()
    for (i = 1; i <= 3; i++) {
      a[i] = (atan2(by[i] - y, bx[i] - x) - h) * 180 / pi
      if (a[i] < 0) a[i] += 360
    }
    printf "%.9f,%.9f,%.9f\n", a[1], a[2], a[3] > "'"$dir"'/sets.csv"
    printf "{\"bearings_deg\":[%.9f,%.9f,%.9f]}\n", a[1], a[2], a[3] > "'"$dir"'/sets.jsonl"
  }
}'
beacons="--beacon=-0.062,-0.062 --beacon=-0.062,2.062 --beacon=3.062,1.0"
echo "$sets sets: $(wc -c < "$dir/sets.csv") bytes of CSV, $(wc -c < "$dir/sets.jsonl") bytes of JSON Lines"
"$beams" triangulate $beacons --input "$dir/sets.csv" --format csv | awk -F, 'NR > 1 && $6 != "ok" { bad++ } END { print NR - 1, "fixes,", bad + 0, "not ok" }'
hyperfine --warmup 1 --runs 5 --export-json "$dir/batch.json" \
  "$beams triangulate $beacons --input $dir/sets.csv --format csv > /dev/null" \
  "$beams triangulate $beacons --input $dir/sets.jsonl --format csv > /dev/null" \
  "$beams triangulate $beacons --input - --format csv < $dir/sets.csv > /dev/null"
hyperfine --warmup 3 --runs 30 -N \
  "$beams triangulate $beacons --bearing=-177.524164037 --bearing=104.169638226 --bearing=340.504782543"
