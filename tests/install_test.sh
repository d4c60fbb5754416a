#!/bin/sh
# The package as a user meets it (docs/design.md "Using the onboard library"): install the
# build into a fresh prefix, build examples/onboard against it with find_package(beams),
# run it on docs/samples/eurobot-capture.csv and check every pose against the scene's robot
# (1.0 m, 0.7 m, 30 deg in scenes/eurobot.json); then run the installed `beams`, once for a
# command that draws nothing and once for one that opens the drawing module from <libdir>/beams.
# usage: install_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$src/examples/onboard" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/example" > "$work/build.log"
"$work/example/onboard_pose" "$src/docs/samples/eurobot-capture.csv" > "$work/poses.csv"
# 5 mm and 0.4 deg: three sigmas of one turn's fix at that pose (1.3-1.9 mm RMS,
# docs/positioning.md) and the uncorrected AGC bias of the heading (-0.19 deg on average).
awk -F, 'NR == 1 { next }
  { n++; dx = $2 - 1.0; dy = $3 - 0.7; dh = $4 - 30.0
    if (dx * dx + dy * dy > 25e-6 || dh > 0.4 || dh < -0.4 || $5 != 3) { print "off: " $0; bad++ } }
  END { if (n < 9) { print "expected a pose for at least 9 of the 10 turns, found " n; exit 1 } exit bad > 0 }' \
  "$work/poses.csv"
# the same capture through standard input, as a live stream.
"$work/example/onboard_pose" - < "$src/docs/samples/eurobot-capture.csv" | cmp - "$work/poses.csv"
# the installed CLI: no drawing module needed to triangulate, the module found to render.
# (the robot at (1, 1) heading 0 sees the three beacons at -135, atan2(-1, 2), atan2(3, -1))
"$work/prefix/bin/beams" triangulate --beacon=0,0 --beacon=3,0 --beacon=0,4 --format json \
  --bearing=-135 --bearing=-26.565051177 --bearing=108.434948823 > "$work/fix.json"
grep -q '"status":"ok"' "$work/fix.json"
"$work/prefix/bin/beams" render "$src/scenes/eurobot.json" -o "$work/eurobot.png" --size 800x550 > /dev/null
test -s "$work/eurobot.png"
echo "install test: $(($(wc -l < "$work/poses.csv") - 1)) poses from the installed library, CLI and drawing module ok"
