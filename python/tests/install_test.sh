#!/bin/sh
# The Python module as a user meets it after `cmake --install` (docs/python.md "Install"):
# install the build into a fresh prefix, import beams from the prefix's site folder only,
# and check that it works there, drawing with the installed libbeams_draw.so.
# usage: install_test.sh BUILD_DIR SOURCE_DIR PYTHON SITE_DIR (relative to the prefix)
set -eu
build=$1
src=$2
python=$3
site=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cd "$work"
PYTHONPATH="$work/prefix/$site" "$python" - "$work/prefix" "$src" <<'PY'
import sys

import beams

prefix, src = sys.argv[1:]
assert beams.__file__.startswith(prefix + "/"), "imported from " + beams.__file__
scene = beams.load_scene(src + "/scenes/eurobot.json")
pose, status = beams.triangulate([[0, 0], [3, 0], [0, 4]], [-135, -26.565051177, 108.434948823])
assert status == "ok" and abs(pose[0] - 1) < 1e-6 and abs(pose[1] - 1) < 1e-6, (pose, status)
image = beams.render(scene, (400, 280))
assert image.png[:8] == b"\x89PNG\r\n\x1a\n" and (image.width_px, image.height_px) == (400, 280)
# the drawing module that drew it is the installed one.
drawing = {line.split()[-1] for line in open("/proc/self/maps") if line.rstrip().endswith("libbeams_draw.so")}
assert len(drawing) == 1 and drawing.pop().startswith(prefix + "/"), drawing
print("python install test: beams imported from", beams.__file__)
PY
