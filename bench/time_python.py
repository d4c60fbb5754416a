# The Python module's calls, timed (docs/performance.md "Python module"): min and median of
# repeated runs. usage: PYTHONPATH=build/python slot --all /usr/bin/python3 bench/time_python.py
import time

import numpy as np

import beams


def timed(what, call, runs):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    print(f"{what:42s} min {1e3 * min(times):8.1f} ms  median {1e3 * float(np.median(times)):8.1f} ms  ({runs} runs)")


scene = beams.load_scene("scenes/eurobot.json")
beacons = [[0.0, 0.0], [3.0, 0.0], [0.0, 4.0], [3.0, 4.0]]
rng = np.random.default_rng(1)
poses = np.column_stack([rng.uniform(0.3, 2.7, 100000), rng.uniform(0.3, 3.7, 100000), rng.uniform(0, 360, 100000)])
bearings = np.degrees(np.arctan2(np.array(beacons)[:, 1] - poses[:, 1:2], np.array(beacons)[:, 0] - poses[:, 0:1]))
bearings -= poses[:, 2:3]
timed("simulate eurobot, 10000 turns", lambda: beams.simulate(scene, 10000, 1), 5)
timed("triangulate 100000 rows, 3 beacons (ToTal)", lambda: beams.triangulate(beacons[:3], bearings[:, :3]), 5)
timed("triangulate 10000 rows, 4 beacons (LSQ)", lambda: beams.triangulate(beacons, bearings[:10000]), 5)
timed("precision_map eurobot, 10 mm", lambda: beams.precision_map(scene, 10), 5)
timed("render eurobot 800x550", lambda: beams.render(scene, (800, 550)), 3)
