# The Python module against independent expectations (docs/python.md): triangulation against
# hand geometry, the vectorised call against row-by-row calls, and every other function
# against the `beams` command of the same build on the same scene and seed (the numbers of
# the command's JSON read back as doubles must be the module's, bit for bit).
import json
import math
import os
import struct
import subprocess

import numpy as np
import pytest

import beams

BEAMS_EXE = os.environ["BEAMS_EXE"]
SOURCE_DIR = os.environ["BEAMS_SOURCE_DIR"]

# the three beacons of the hand geometry and the bearings of a robot at (1, 1) heading 0.
HAND_BEACONS = [[0.0, 0.0], [3.0, 0.0], [0.0, 4.0]]
HAND_BEARINGS_DEG = [-135.0, math.degrees(math.atan2(-1, 2)), math.degrees(math.atan2(3, -1))]
# a fix from exact bearings: round-off of a few ulps of the metre-sized inputs.
FIX_TOLERANCE = 1e-9


def scene_path(name):
    return os.path.join(SOURCE_DIR, "scenes", name)


def cli(*args):
    run = subprocess.run([BEAMS_EXE, *args], capture_output=True, text=True)
    return run


def cli_json_lines(*args):
    run = cli(*args)
    assert run.returncode == 0, run.stderr
    return [json.loads(line) for line in run.stdout.splitlines() if line.strip()]


def heading_diff_deg(a, b):
    return (a - b + 180.0) % 360.0 - 180.0


def bearings_from(pose, beacons):
    """bearings in degrees, robot frame, of beacons seen from pose (x, y, heading_deg)."""
    x, y, h = pose
    return [math.degrees(math.atan2(by - y, bx - x)) - h for bx, by in beacons]


# ---- load_scene


def test_load_scene_reads_the_scene():
    s = beams.load_scene(scene_path("eurobot.json"))
    assert s.name == "eurobot"
    assert s.beacons_m.shape == (3, 2)
    assert s.beacon_names == ["B1", "B2", "B3"]
    assert s.table_m == (3.0, 2.0)


def test_a_missing_scene_raises_the_loaders_message(tmp_path):
    path = str(tmp_path / "nowhere.json")
    with pytest.raises(beams.InputError) as e:
        beams.load_scene(path)
    assert isinstance(e.value, ValueError)
    assert path in str(e.value)


def test_a_bad_scene_raises_the_same_message_as_the_cli(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"beacons": [{"x_m": "far"}]}')
    run = cli("simulate", str(path))
    assert run.returncode == 2
    with pytest.raises(beams.InputError) as e:
        beams.load_scene(str(path))
    assert run.stderr.strip() == "beams: " + str(e.value)


# ---- triangulate


def test_triangulate_three_beacons_hand_geometry():
    pose, status = beams.triangulate(HAND_BEACONS, HAND_BEARINGS_DEG)
    assert status == "ok"
    assert pose.shape == (3,)
    assert pose[0] == pytest.approx(1.0, abs=FIX_TOLERANCE)
    assert pose[1] == pytest.approx(1.0, abs=FIX_TOLERANCE)
    assert heading_diff_deg(pose[2], 0.0) == pytest.approx(0.0, abs=1e-7)


def test_triangulate_least_squares_with_a_fourth_beacon():
    beacons = HAND_BEACONS + [[3.0, 4.0]]
    bearings = HAND_BEARINGS_DEG + [math.degrees(math.atan2(3, 2))]
    poses, status = beams.triangulate(beacons, [bearings])
    assert poses.shape == (1, 3) and status.shape == (1,)
    assert status[0] == "ok"
    assert poses[0, :2] == pytest.approx([1.0, 1.0], abs=FIX_TOLERANCE)
    assert heading_diff_deg(poses[0, 2], 0.0) == pytest.approx(0.0, abs=1e-7)


@pytest.mark.parametrize("beacons", [HAND_BEACONS, HAND_BEACONS + [[3.0, 4.0], [1.5, -1.0]]])
def test_triangulate_vectorised_rows_equal_row_by_row_calls(beacons):
    rng = np.random.default_rng(5)
    truth = np.column_stack([rng.uniform(0.3, 2.7, 50), rng.uniform(0.3, 3.7, 50), rng.uniform(0, 360, 50)])
    bearings = np.array([bearings_from(p, beacons) for p in truth])
    poses, status = beams.triangulate(np.array(beacons), bearings)
    assert poses.shape == (50, 3) and status.shape == (50,)
    for k in range(50):
        one, one_status = beams.triangulate(beacons, bearings[k])
        assert one_status == status[k]
        np.testing.assert_array_equal(one, poses[k])
        if status[k] == "ok":
            assert poses[k, :2] == pytest.approx(truth[k, :2], abs=1e-6)
            assert heading_diff_deg(poses[k, 2], truth[k, 2]) == pytest.approx(0.0, abs=1e-6)
    # the robot is never on the circle through these beacons' spots here.
    assert (status == "ok").sum() >= 48


@pytest.mark.parametrize("beacons", [HAND_BEACONS, HAND_BEACONS + [[3.0, 4.0], [1.5, -1.0]]])
def test_triangulate_equals_beams_triangulate(beacons):
    bearings = [b + 0.01 * k for k, b in enumerate(bearings_from((1.2, 0.8, 30.0), beacons))]
    pose, status = beams.triangulate(beacons, bearings)
    args = [f"--beacon={x!r},{y!r}" for x, y in beacons] + [f"--bearing={b!r}" for b in bearings]
    fix = json.loads(cli("triangulate", *args, "--format", "json").stdout)
    assert status == fix["status"] == "ok"
    assert list(pose) == [fix["x"], fix["y"], fix["heading_deg"]]


def test_triangulate_flags_the_circle_through_the_beacons():
    # beacons (0, 0), (2, 0), (0, 2): the circle has its centre at (1, 1); (2, 2) is on it.
    beacons = [[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]
    pose, status = beams.triangulate(beacons, bearings_from((2.0, 2.0, 0.0), beacons))
    assert status == "on_circle"
    assert np.isnan(pose).all()


def test_triangulate_bad_numbers_are_a_status():
    pose, status = beams.triangulate(HAND_BEACONS, [float("nan"), 0.0, 1.0])
    assert status == "invalid_input" and np.isnan(pose).all()


@pytest.mark.parametrize(
    "beacons, bearings",
    [
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [0, 1, 2]),  # 3 columns
        ([[0, 0], [1, 0]], [0, 1]),                       # 2 beacons
        (HAND_BEACONS, [[0, 1, 2, 3]]),                   # 4 bearings for 3 beacons
        (HAND_BEACONS, np.zeros((2, 3, 1))),              # 3-D
    ],
)
def test_triangulate_shape_errors_raise_value_error(beacons, bearings):
    with pytest.raises(ValueError, match="expected"):
        beams.triangulate(beacons, bearings)


# ---- simulate


SIMULATE_FLOATS = ["true_deg", "phi_r_deg", "phi_f_deg", "phi_b_deg", "phi_c_deg", "phi_w_deg", "error_deg", "window_deg",
                   "distance_m"]


@pytest.mark.parametrize("scene, seed", [("range_limit.json", 3), ("collision.json", 11), ("match.json", 2)])
def test_simulate_equals_the_cli_json_lines(scene, seed):
    rows = beams.simulate(beams.load_scene(scene_path(scene)), 12, seed)
    lines = cli_json_lines("simulate", scene_path(scene), "--turns", "12", "--seed", str(seed), "--format", "json")
    assert len(rows) == len(lines) > 0
    for row, line in zip(rows, lines):
        assert row["turn"] == line["turn"]
        for text in ["robot", "beacon", "status", "reason"]:
            assert row[text] == line[text]
        for name in SIMULATE_FLOATS:
            if line[name] is None:
                assert np.isnan(row[name]), name
            else:
                assert row[name] == line[name], name
        if "decoder" in line:
            assert row["decoder"] == line["decoder"]
            assert row["bad_durations"] == line["bad_durations"]
            assert list(row["code_hits"]) == line["code_hits"]
        else:
            assert row["decoder"] == "" and row["bad_durations"] == -1 and (row["code_hits"] == -1).all()


def test_simulate_seed_decides_the_numbers():
    s = beams.load_scene(scene_path("eurobot.json"))
    a, b, c = beams.simulate(s, 4, 1), beams.simulate(s, 4, 1), beams.simulate(s, 4, 2)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a["phi_b_deg"], c["phi_b_deg"])
    # one row per turn and beacon, turns in order.
    assert list(a["turn"]) == [0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3]


def test_simulate_bad_turns_raise():
    with pytest.raises(beams.InputError, match="turns"):
        beams.simulate(beams.load_scene(scene_path("eurobot.json")), 0)


# ---- precision_map


@pytest.mark.parametrize("scene, grid_mm", [("eurobot.json", 100), ("collision.json", 50)])
def test_precision_map_equals_beams_map(scene, grid_mm):
    values, extent = beams.precision_map(beams.load_scene(scene_path(scene)), grid_mm)
    run = cli("map", scene_path(scene), "--grid-mm", str(grid_mm), "--format", "json")
    assert run.returncode == 0, run.stderr
    grid = json.loads(run.stdout)["grid"]
    nx, ny, cell_m = grid["nx"], grid["ny"], grid["cell_mm"] / 1000.0
    assert values.shape == (ny, nx)
    x0, y0 = grid["origin_m"]
    assert extent == pytest.approx((x0, x0 + nx * cell_m, y0, y0 + ny * cell_m), abs=1e-12)
    expected = np.array([np.nan if v is None else v for v in grid["values_mm"]]).reshape(ny, nx)
    np.testing.assert_array_equal(values, expected)
    # one cell through the CSV: cell (i, j) = (2, 1) is row j (along y), column i (along x),
    # centred half a cell in from the extent's corner.
    run = cli("map", scene_path(scene), "--grid-mm", str(grid_mm), "--format", "csv")
    rows = [line.split(",") for line in run.stdout.splitlines()[1:]]
    i, j, x_m, y_m, semi_major_mm = next(r[:5] for r in rows if r[0] == "2" and r[1] == "1")
    assert float(x_m) == pytest.approx(extent[0] + 2.5 * cell_m, abs=1e-12)
    assert float(y_m) == pytest.approx(extent[2] + 1.5 * cell_m, abs=1e-12)
    np.testing.assert_equal(values[1, 2], float(semi_major_mm) if semi_major_mm else np.nan)


def test_precision_map_extent_covers_the_table():
    s = beams.load_scene(scene_path("eurobot.json"))
    values, extent = beams.precision_map(s, 100)
    assert values.shape == (20, 30)
    assert extent == pytest.approx((0.0, 3.0, 0.0, 2.0))
    # three beacons around the table: every cell has a fix of a few millimetres.
    assert np.isfinite(values).all() and 0.1 < np.nanmedian(values) < 20.0


def test_precision_map_grid_errors_raise_value_error():
    s = beams.load_scene(scene_path("eurobot.json"))
    with pytest.raises(ValueError, match="grid_mm"):
        beams.precision_map(s, 0.01)


# ---- locate and track


def test_locate_equals_the_cli_records():
    s = beams.load_scene(scene_path("five_beacons.json"))
    records = beams.locate(s, 6, 4)
    lines = cli_json_lines("locate", scene_path("five_beacons.json"), "--turns", "6", "--seed", "4", "--format", "json")
    assert records == lines
    assert records[0]["status"] == "ok" and records[0]["used"] == 5


def test_locate_summary_equals_the_cli_summary_and_counts_the_records():
    s = beams.load_scene(scene_path("eurobot.json"))
    summary = beams.locate(s, 200, 3, summary=True)
    lines = cli_json_lines("locate", scene_path("eurobot.json"), "--turns", "200", "--seed", "3", "--summary",
                           "--format", "json")
    assert summary == lines
    # the coverage recomputed from the per-turn records of the same run
    records = beams.locate(s, 200, 3)
    fixes = [r for r in records if r["status"] == "ok"]
    assert summary[0]["turns"] == 200 and summary[0]["fixes"] == len(fixes)
    mean_mm = sum(r["error_mm"] for r in fixes) / len(fixes)
    assert abs(summary[0]["mean_error_mm"] - mean_mm) < 1e-9 * mean_mm
    assert abs(summary[0]["coverage"]["ellipse_1sigma"]["nominal"] - (1 - math.exp(-0.5))) < 1e-15


def test_track_equals_the_cli_document():
    s = beams.load_scene(scene_path("match.json"))
    doc = beams.track(s, seed=5, duration_s=1.5)
    run = cli("track", scene_path("match.json"), "--seed", "5", "--duration", "1.5", "--format", "json")
    assert run.returncode == 0, run.stderr
    assert doc == json.loads(run.stdout)
    assert doc["summary"]["robot"] == "all" and doc["turns_per_robot"] > 0


# ---- render


def png_size(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def test_render_gives_a_png_of_the_size_asked(tmp_path):
    s = beams.load_scene(scene_path("eurobot.json"))
    image = beams.render(s, (640, 440))
    assert png_size(image._repr_png_()) == (640, 440)
    assert (image.width_px, image.height_px) == (640, 440)
    out = tmp_path / "eurobot.png"
    image.save(str(out))
    assert out.read_bytes() == image.png
    assert png_size(beams.render(s, "500x350").png) == (500, 350)


def test_render_equals_beams_render(tmp_path):
    out = tmp_path / "cli.png"
    run = cli("render", scene_path("eurobot.json"), "-o", str(out), "--size", "560x400", "--seed", "3")
    assert run.returncode == 0, run.stderr
    image = beams.render(beams.load_scene(scene_path("eurobot.json")), "560x400", seed=3)
    assert image.png == out.read_bytes()


def test_render_reads_the_scene_it_loaded_from_any_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(SOURCE_DIR)
    s = beams.load_scene("scenes/eurobot.json")
    monkeypatch.chdir(tmp_path)
    assert png_size(beams.render(s, (360, 260)).png) == (360, 260)


def test_render_bad_size_raises_the_commands_message():
    s = beams.load_scene(scene_path("eurobot.json"))
    with pytest.raises(beams.InputError, match="WIDTHxHEIGHT"):
        beams.render(s, "big")
