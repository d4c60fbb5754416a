#include "engine/scene.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "engine/calibrate.h"
#include "engine/grid.h"
#include "engine/json_reader.h"
#include "engine/number_format.h"
#include "engine/onboard/units.h"
#include "engine/trajectory.h"

namespace beams {

namespace {

SceneDef DefaultSceneNoBeacons() {
  SceneDef s;
  s.name = "eurobot";
  s.description = "EUROBOT table, 3 beacons";
  return s;
}

void ParseReceiver(JsonReader r, ReceiverDef* d) {
  d->and_hypothesis = r.Bool("and_hypothesis", d->and_hypothesis);
  d->min_burst_fraction = r.Number("min_burst_fraction", d->min_burst_fraction, 0.0, 1.0);
  d->merge_gaps = r.Bool("merge_gaps", d->merge_gaps);
  d->min_gap_s = UsToS(r.Number("min_gap_us", SToUs(d->min_gap_s), 0.0, 1e4));
  d->natural_noise = r.Bool("natural_noise", d->natural_noise);
  d->edge_jitter = r.Bool("edge_jitter", d->edge_jitter);
  d->agc = r.Bool("agc", d->agc);
  r.Finish();
}

void ParseNoise(JsonReader r, NoiseDef* d) {
  d->rise_sigma_rad = DegToRad(r.Number("rise_sigma_deg", RadToDeg(d->rise_sigma_rad), 0.0, 10.0));
  d->fall_sigma_rad = DegToRad(r.Number("fall_sigma_deg", RadToDeg(d->fall_sigma_rad), 0.0, 10.0));
  d->reference_window_rad = DegToRad(r.PositiveNumber("reference_window_deg", RadToDeg(d->reference_window_rad)));
  d->window_exponent = r.Number("window_exponent", d->window_exponent, 0.0, 4.0);
  d->saturation_window_rad =
      DegToRad(r.Number("saturation_window_deg", RadToDeg(d->saturation_window_rad), 0.0, 180.0));
  d->edge_rise_jitter_s = UsToS(r.Number("edge_rise_jitter_us", SToUs(d->edge_rise_jitter_s), 0.0, 100.0));
  d->edge_fall_jitter_s = UsToS(r.Number("edge_fall_jitter_us", SToUs(d->edge_fall_jitter_s), 0.0, 100.0));
  r.Finish();
}

void ParseAgc(JsonReader r, AgcDef* d) {
  d->rise_delay_s = UsToS(r.Number("rise_delay_us", SToUs(d->rise_delay_s), 0.0, 1e4));
  d->fall_delay_s = UsToS(r.Number("fall_delay_us", SToUs(d->fall_delay_s), 0.0, 1e4));
  d->reference_window_rad = DegToRad(r.PositiveNumber("reference_window_deg", RadToDeg(d->reference_window_rad)));
  d->window_exponent = r.Number("window_exponent", d->window_exponent, 0.0, 4.0);
  d->saturation_window_rad =
      DegToRad(r.Number("saturation_window_deg", RadToDeg(d->saturation_window_rad), 0.0, 180.0));
  r.Finish();
}

// sensor.calibration: a file (relative to the scene's folder) or an inline object.
void ParseCalibrationField(JsonReader& r, const std::string& base_dir, SensorDef* d) {
  const nlohmann::json* node = r.Raw("calibration");
  if (node == nullptr) return;
  const std::string where = r.Child("calibration");
  if (node->is_object()) {
    d->calibration = ReadCalibration(JsonReader(*node, where));
    return;
  }
  if (!node->is_string() || node->get<std::string>().empty())
    throw JsonError{where, "a calibration file name or an inline calibration object", JsonReader::Describe(*node)};
  std::filesystem::path file(node->get<std::string>());
  if (file.is_relative() && !base_dir.empty()) file = std::filesystem::path(base_dir) / file;
  const CalibrationLoadResult loaded = LoadCalibration(file.string());
  if (!loaded.ok) throw JsonError{where, "a readable calibration file", loaded.message};
  d->calibration = loaded.calibration;
}

void ParseSensor(JsonReader r, const std::string& base_dir, SensorDef* d) {
  d->timer_hz = r.PositiveNumber("timer_hz", d->timer_hz);
  d->steps_per_turn = r.Integer("steps_per_turn", d->steps_per_turn, 1, 100000000);
  d->bit_s = UsToS(r.PositiveNumber("bit_us", SToUs(d->bit_s)));
  d->code_family_size = r.Integer("code_family_size", d->code_family_size, 1, 9);
  d->separation_bits = r.Number("separation_bits", d->separation_bits, 1.0, 1000.0);
  d->bit_tolerance = r.Number("bit_tolerance", d->bit_tolerance, 0.05, 0.49);
  d->min_code_hits = r.Integer("min_code_hits", d->min_code_hits, 1, 1000);
  d->min_window_bits = r.Number("min_window_bits", d->min_window_bits, 0.0, 1e6);
  d->grid_sigmas = r.Number("grid_sigmas", d->grid_sigmas, 0.0, 1000.0);
  d->lens_area_m2 = Mm2ToM2(r.PositiveNumber("lens_area_mm2", d->lens_area_m2 * 1e6));
  d->threshold_w = r.PositiveNumber("threshold_nw", d->threshold_w * 1e9) * 1e-9;
  d->fov_sigma_rad = DegToRad(r.Number("fov_sigma_deg", RadToDeg(d->fov_sigma_rad), 0.01, 45.0));
  d->zero_reference_rad = DegToRad(r.Number("zero_reference_deg", RadToDeg(d->zero_reference_rad), -360.0, 360.0));
  ParseReceiver(r.Object("receiver"), &d->receiver);
  ParseNoise(r.Object("noise"), &d->noise);
  ParseAgc(r.Object("agc"), &d->agc);
  ParseCalibrationField(r, base_dir, d);
  r.Finish();
  // the timer must tick at least once per bit, or no duration can be measured.
  if (d->bit_s * d->timer_hz < 2.0)
    throw JsonError{r.Child("bit_us"), "a bit lasting at least 2 timer ticks",
                    FormatSignificant(SToUs(d->bit_s)) + " us at " + FormatSignificant(d->timer_hz) + " Hz"};
}

BeaconDef ParseBeacon(JsonReader r, int index, int nc) {
  BeaconDef b;
  b.name = r.String("name", std::string("B").append(std::to_string(index + 1)));
  b.pos_m.x() = r.RequiredNumber("x_m", -1e6, 1e6);
  b.pos_m.y() = r.RequiredNumber("y_m", -1e6, 1e6);
  b.power_w = MwToW(r.PositiveNumber("power_mw", b.power_w * 1e3));
  b.drift_ppm = r.Number("drift_ppm", b.drift_ppm, -1e5, 1e5);
  const nlohmann::json* code = r.Raw("code");
  if (!code) {
    b.code_index = index + 1;
  } else if (code->is_number()) {
    b.code_index = r.Integer("code", 1, 1, nc);
  } else if (code->is_string()) {
    std::string why;
    auto parsed = CodeFromText(code->get<std::string>(), &why);
    if (!parsed) throw JsonError{r.Child("code"), "a code index 1.." + std::to_string(nc) +
                                 ", a named code (Ck, C5, C5b, C5c) or a bit string", JsonReader::Describe(*code)};
    b.code = *parsed;
  } else {
    throw JsonError{r.Child("code"), "a code index 1.." + std::to_string(nc) + " or a bit string",
                    JsonReader::Describe(*code)};
  }
  if (b.code_index > nc)
    throw JsonError{r.Child("code"), "a code index in [1, " + std::to_string(nc) + "] (sensor.code_family_size)",
                    std::to_string(b.code_index)};
  if (b.code_index > 0) b.code = FamilyCode(b.code_index, nc);
  r.Finish();
  return b;
}

// a robot's trajectory: waypoints or segments, speeds and rates within the
// limits of engine/trajectory.h.
void ParseTrajectory(JsonReader r, const RobotDef& robot, TrajectoryDef* d) {
  const double max_rate_deg = RadToDeg(kMaxYawRate_rad_per_s);
  d->turn_rate_rad_per_s = DegToRad(r.Number("turn_rate_deg_s", RadToDeg(d->turn_rate_rad_per_s), 1e-3, max_rate_deg));
  const std::vector<nlohmann::json> waypoints = r.Array("waypoints");
  const std::vector<nlohmann::json> segments = r.Array("segments");
  if (!waypoints.empty() && !segments.empty())
    throw JsonError{r.Child("segments"), "waypoints or segments, not both", "both"};
  for (size_t i = 0; i < waypoints.size(); ++i) {
    JsonReader w(waypoints[i], r.Child("waypoints") + "[" + std::to_string(i) + "]");
    WaypointDef wp;
    wp.pos_m.x() = w.RequiredNumber("x_m", -1e6, 1e6);
    wp.pos_m.y() = w.RequiredNumber("y_m", -1e6, 1e6);
    wp.speed_mps = w.Number("speed_mps", wp.speed_mps, 1e-3, kMaxSpeed_mps);
    wp.has_heading = w.Has("heading_deg");
    wp.heading_rad = DegToRad(w.Number("heading_deg", 0.0, -1e6, 1e6));
    wp.wait_s = w.Number("wait_s", wp.wait_s, 0.0, 1e6);
    w.Finish();
    d->waypoints.push_back(wp);
  }
  for (size_t i = 0; i < segments.size(); ++i) {
    JsonReader g(segments[i], r.Child("segments") + "[" + std::to_string(i) + "]");
    SegmentDef sg;
    sg.duration_s = g.Number("duration_s", sg.duration_s, 1e-6, 1e6);
    sg.speed_mps = g.Number("speed_mps", sg.speed_mps, -kMaxSpeed_mps, kMaxSpeed_mps);
    sg.yaw_rate_rad_per_s = DegToRad(g.Number("yaw_rate_deg_s", 0.0, -max_rate_deg, max_rate_deg));
    g.Finish();
    d->segments.push_back(sg);
  }
  r.Finish();
  // a leg that turns while it drives must not turn faster than the solver allows.
  const double rate = Trajectory(robot.pose, *d).max_yaw_rate_rad_per_s();
  if (rate > kMaxYawRate_rad_per_s * (1.0 + 1e-12))
    throw JsonError{r.Child("waypoints"), "legs turning at most " + FormatSignificant(max_rate_deg) + " deg/s",
                    "a leg turning at " + FormatSignificant(RadToDeg(rate)) + " deg/s"};
}

void ParseOdometry(JsonReader r, OdometryDef* d) {
  d->rate_hz = r.Number("rate_hz", d->rate_hz, 1.0, 1e5);
  d->distance_sigma_m_per_sqrt_m = 1e-3 * r.Number("distance_sigma_mm_per_sqrt_m", 1e3 * d->distance_sigma_m_per_sqrt_m, 0.0, 1e3);
  d->yaw_sigma_rad_per_sqrt_rad = DegToRad(r.Number("yaw_sigma_deg_per_sqrt_rad", RadToDeg(d->yaw_sigma_rad_per_sqrt_rad), 0.0, 90.0));
  d->yaw_sigma_rad_per_sqrt_m = DegToRad(r.Number("yaw_sigma_deg_per_sqrt_m", RadToDeg(d->yaw_sigma_rad_per_sqrt_m), 0.0, 90.0));
  d->scale_error = r.Number("scale_error", d->scale_error, -0.5, 0.5);
  d->yaw_scale_error = r.Number("yaw_scale_error", d->yaw_scale_error, -0.5, 0.5);
  d->slip_rate_hz = r.Number("slip_rate_hz", d->slip_rate_hz, 0.0, 1e3);
  d->slip_distance_sigma_m = 1e-3 * r.Number("slip_distance_mm", 1e3 * d->slip_distance_sigma_m, 0.0, 1e4);
  d->slip_yaw_sigma_rad = DegToRad(r.Number("slip_yaw_deg", RadToDeg(d->slip_yaw_sigma_rad), 0.0, 180.0));
  r.Finish();
}

ReflectorDef ParseReflector(JsonReader r, int index) {
  ReflectorDef d;
  d.name = r.String("name", std::string("M").append(std::to_string(index + 1)));
  d.a_m = {r.RequiredNumber("x1_m", -1e6, 1e6), r.RequiredNumber("y1_m", -1e6, 1e6)};
  d.b_m = {r.RequiredNumber("x2_m", -1e6, 1e6), r.RequiredNumber("y2_m", -1e6, 1e6)};
  d.reflectivity = r.Number("reflectivity", d.reflectivity, 1e-6, 1.0);
  r.Finish();
  if (!((d.b_m - d.a_m).norm() > 1e-9))
    throw JsonError{r.Child("x2_m"), "a segment of non-zero length (x2_m, y2_m differs from x1_m, y1_m)", "one point"};
  return d;
}

IrSourceDef ParseIrSource(JsonReader r, int index) {
  IrSourceDef d;
  d.name = r.String("name", std::string("IR").append(std::to_string(index + 1)));
  d.pos_m = {r.RequiredNumber("x_m", -1e6, 1e6), r.RequiredNumber("y_m", -1e6, 1e6)};
  d.power_w = MwToW(r.PositiveNumber("power_mw", d.power_w * 1e3));
  d.burst_rate_hz = r.Number("burst_rate_hz", d.burst_rate_hz, 1.0, 1e7);
  d.burst_min_s = UsToS(r.Number("burst_min_us", SToUs(d.burst_min_s), 0.1, 1e5));
  d.burst_max_s = UsToS(r.Number("burst_max_us", SToUs(d.burst_max_s), 0.1, 1e5));
  r.Finish();
  if (d.burst_max_s < d.burst_min_s)
    throw JsonError{r.Child("burst_max_us"), "a value >= burst_min_us (" + FormatSignificant(SToUs(d.burst_min_s)) + ")",
                    FormatSignificant(SToUs(d.burst_max_s))};
  return d;
}

void ParseTracking(JsonReader r, TrackingDef* d) {
  d->duration_s = r.Number("duration_s", d->duration_s, 0.0, 1e6);
  d->rotating_rad_per_s = DegToRad(r.Number("rotating_deg_s", RadToDeg(d->rotating_rad_per_s), 0.0, 720.0));
  EkfOptions& e = d->ekf;
  e.gate_sigma = r.Number("ekf_gate_sigma", e.gate_sigma, 1.0, 1000.0);
  e.bearing_sigma_floor_rad = DegToRad(r.Number("bearing_floor_deg", RadToDeg(e.bearing_sigma_floor_rad), 0.0, 10.0));
  e.initial_sigma_m = 1e-3 * r.Number("ekf_initial_sigma_mm", 1e3 * e.initial_sigma_m, 1e-3, 1e5);
  e.initial_heading_sigma_rad = DegToRad(r.Number("ekf_initial_heading_deg", RadToDeg(e.initial_heading_sigma_rad), 1e-4, 180.0));
  e.reset_after = r.Integer("ekf_reset_after", e.reset_after, 1, 1000000);
  r.Finish();
}

RobotDef ParseRobot(JsonReader r, int index) {
  RobotDef robot;
  robot.name = r.String("name", std::string("R").append(std::to_string(index + 1)));
  robot.pose.pos_m.x() = r.RequiredNumber("x_m", -1e6, 1e6);
  robot.pose.pos_m.y() = r.RequiredNumber("y_m", -1e6, 1e6);
  robot.pose.heading_rad = DegToRad(r.Number("heading_deg", 0.0, -1e6, 1e6));
  robot.radius_m = r.Number("radius_m", robot.radius_m, 0.0, 10.0);
  ParseTrajectory(r.Object("trajectory"), robot, &robot.trajectory);
  ParseOdometry(r.Object("odometry"), &robot.odometry);
  r.Finish();
  return robot;
}

void ParseRender(JsonReader r, RenderDef* d) {
  d->snapshot = r.Bool("snapshot", d->snapshot);
  const std::vector<nlohmann::json> layers = r.Array("layers");
  for (size_t i = 0; i < layers.size(); ++i) {
    if (!layers[i].is_string())
      throw JsonError{r.Child("layers") + "[" + std::to_string(i) + "]", "a layer name (a string)",
                      JsonReader::Describe(layers[i])};
    d->layers.push_back(layers[i].get<std::string>());
  }
  d->width_px = r.Integer("width_px", d->width_px, 64, 8192);
  d->height_px = r.Integer("height_px", d->height_px, 64, 8192);
  d->turns = r.Integer("turns", d->turns, 1, 100000);
  d->has_turret = r.Has("turret_deg");
  d->turret_rad = DegToRad(r.Number("turret_deg", RadToDeg(d->turret_rad), -360.0, 360.0));
  d->ellipse_k_sigma = r.Number("ellipse_k_sigma", d->ellipse_k_sigma, 0.1, 10.0);
  if (r.Has("heatmap_range_mm")) {
    const std::vector<nlohmann::json> range = r.Array("heatmap_range_mm");
    const std::string where = r.Child("heatmap_range_mm");
    const char* expected = "[MIN_MM, MAX_MM], two numbers with 0 <= MIN_MM < MAX_MM";
    if (range.size() != 2 || !range[0].is_number() || !range[1].is_number())
      throw JsonError{where, expected, range.size() != 2 ? std::to_string(range.size()) + " items" : "a non-number"};
    d->heatmap_min_mm = range[0].get<double>();
    d->heatmap_max_mm = range[1].get<double>();
    if (!(d->heatmap_min_mm >= 0.0 && d->heatmap_max_mm > d->heatmap_min_mm && std::isfinite(d->heatmap_max_mm)))
      throw JsonError{where, expected, "[" + JsonReader::Describe(range[0]) + ", " + JsonReader::Describe(range[1]) + "]"};
    d->has_heatmap_range = true;
  }
  r.Finish();
}

void ParsePositioning(JsonReader r, bool calibrated, PositioningDef* d) {
  if (calibrated) d->bias_correction = BiasCorrection::kCalibration;
  d->bearing_sigma_rad = DegToRad(r.Number("bearing_sigma_deg", RadToDeg(d->bearing_sigma_rad), 0.0, 10.0));
  d->bearing_variance = r.Enum("bearing_variance", kBearingVarianceModelNames, d->bearing_variance);
  d->bias_correction = r.Enum("bias_correction", kBiasCorrectionNames, d->bias_correction);
  d->grid_m = 1e-3 * r.Number("grid_mm", 1e3 * d->grid_m, 0.1, 1000.0);
  d->threshold_m = 1e-3 * r.Number("threshold_mm", 1e3 * d->threshold_m, 1e-6, 1e6);
  d->singular_sigma_m = 1e-3 * r.Number("singular_mm", 1e3 * d->singular_sigma_m, 1e-3, 1e9);
  d->ellipse_k_sigma = r.Number("ellipse_k_sigma", d->ellipse_k_sigma, 0.1, 10.0);
  d->outlier_gate_sigma = r.Number("outlier_gate_sigma", d->outlier_gate_sigma, 1.0, 1000.0);
  r.Finish();
}

// an array of {"x_m", "y_m"} points.
std::vector<Eigen::Vector2d> ParsePoints(JsonReader& r, const char* key) {
  std::vector<Eigen::Vector2d> points;
  const std::vector<nlohmann::json> items = r.Array(key);
  for (size_t i = 0; i < items.size(); ++i) {
    JsonReader p(items[i], r.Child(key) + "[" + std::to_string(i) + "]");
    const double x = p.RequiredNumber("x_m", -1e6, 1e6);
    const double y = p.RequiredNumber("y_m", -1e6, 1e6);
    p.Finish();
    points.emplace_back(x, y);
  }
  return points;
}

void ParsePlacement(JsonReader r, PlacementDef* d) {
  d->region = r.Enum("region", kPlacementRegionNames, d->region);
  d->band_inner_m = 1e-3 * r.Number("band_inner_mm", 1e3 * d->band_inner_m, 0.0, 1e5);
  d->band_outer_m = 1e-3 * r.Number("band_outer_mm", 1e3 * d->band_outer_m, 0.0, 1e5);
  if (!(d->band_outer_m > d->band_inner_m))
    throw JsonError{r.Child("band_outer_mm"), "a value above band_inner_mm (" + FormatSignificant(1e3 * d->band_inner_m) + ")",
                    FormatSignificant(1e3 * d->band_outer_m)};
  d->polygon_m = ParsePoints(r, "polygon");
  d->candidates_m = ParsePoints(r, "candidates");
  const bool polygon = d->region == PlacementRegion::kPolygon, candidates = d->region == PlacementRegion::kCandidates;
  if (!polygon && !d->polygon_m.empty())
    throw JsonError{r.Child("polygon"), "no polygon unless region is \"polygon\"", "a polygon with region \"" + std::string(ToString(d->region)) + "\""};
  if (!candidates && !d->candidates_m.empty())
    throw JsonError{r.Child("candidates"), "no candidates unless region is \"candidates\"",
                    "candidates with region \"" + std::string(ToString(d->region)) + "\""};
  if (polygon && d->polygon_m.size() < 3)
    throw JsonError{r.Child("polygon"), "a polygon of at least 3 points", std::to_string(d->polygon_m.size()) + " points"};
  if (polygon && !PolygonIsSimple(d->polygon_m))
    throw JsonError{r.Child("polygon"), "a simple polygon (edges meeting only at shared corners)", "crossing or touching edges"};
  if (polygon && !(std::abs(PolygonArea(d->polygon_m)) > 1e-12))
    throw JsonError{r.Child("polygon"), "a polygon with an area > 0", "an empty polygon"};
  if (candidates && d->candidates_m.empty())
    throw JsonError{r.Child("candidates"), "at least one candidate spot", "none"};
  d->beacons = r.Integer("beacons", d->beacons, 0, 16);
  if (d->beacons != 0 && d->beacons < 3)
    throw JsonError{r.Child("beacons"), "0 (the scene's count) or 3 to 16 beacons", std::to_string(d->beacons)};
  d->objective = r.Enum("objective", kPlacementObjectiveNames, d->objective);
  d->search_grid_m = 1e-3 * r.Number("search_grid_mm", 1e3 * d->search_grid_m, 5.0, 1000.0);
  d->collision_margin_rad = DegToRad(r.Number("collision_margin_deg", RadToDeg(d->collision_margin_rad), 0.0, 10.0));
  r.Finish();
}

void ParseTop(const nlohmann::json& doc, const std::string& base_dir, SceneDef* s) {
  JsonReader r(doc, "");
  s->name = r.String("name", s->name);
  s->description = r.String("description", s->description);
  const double seed = r.Number("seed", 1.0, 0.0, 9007199254740992.0);
  s->seed = static_cast<uint64_t>(seed);
  JsonReader table = r.Object("table");
  s->table.width_m = table.Number("width_m", s->table.width_m, kMinTable_m, kMaxTable_m);
  s->table.height_m = table.Number("height_m", s->table.height_m, kMinTable_m, kMaxTable_m);
  table.Finish();
  ParseSensor(r.Object("sensor"), base_dir, &s->sensor);

  const std::vector<nlohmann::json> beacons = r.Array("beacons");
  if (!r.Has("beacons")) throw JsonError{"beacons", "an array of beacons (required field)", "nothing"};
  if (beacons.empty()) throw JsonError{"beacons", "at least one beacon", "an empty array"};
  if (beacons.size() > kMaxBeacons)
    throw JsonError{"beacons", "at most " + std::to_string(kMaxBeacons) + " beacons",
                    std::to_string(beacons.size())};
  for (size_t i = 0; i < beacons.size(); ++i) {
    const std::string path = "beacons[" + std::to_string(i) + "]";
    s->beacons.push_back(ParseBeacon(JsonReader(beacons[i], path), static_cast<int>(i), s->sensor.code_family_size));
  }
  // codes must be told apart in a loop: no two beacons with one code or a rotation of it.
  for (size_t i = 0; i < s->beacons.size(); ++i) {
    const Code& ci = s->beacons[i].code;
    for (size_t j = 0; j < i; ++j) {
      if (SameInLoop(s->beacons[j].code, ci))
        throw JsonError{"beacons[" + std::to_string(i) + "].code",
                        "a code that no other beacon emits in a loop (beacons[" + std::to_string(j) + "] has " +
                            BitString(s->beacons[j].code) + ")",
                        BitString(ci)};
    }
  }
  const std::vector<nlohmann::json> robots = r.Array("robots");
  if (robots.size() > kMaxRobots)
    throw JsonError{"robots", "at most " + std::to_string(kMaxRobots) + " robots", std::to_string(robots.size())};
  for (size_t i = 0; i < robots.size(); ++i) {
    const std::string path = "robots[" + std::to_string(i) + "]";
    s->robots.push_back(ParseRobot(JsonReader(robots[i], path), static_cast<int>(i)));
  }
  ParseRender(r.Object("render"), &s->render);
  ParsePositioning(r.Object("positioning"), !s->sensor.calibration.empty(), &s->positioning);
  if (s->positioning.bias_correction == BiasCorrection::kCalibration) {
    if (s->sensor.calibration.empty())
      throw JsonError{"positioning.bias_correction", "\"model\" or \"none\" unless sensor.calibration names a calibration",
                      "\"calibration\" without one"};
    for (size_t i = 0; i < s->beacons.size(); ++i)
      if (s->sensor.calibration.Find(s->beacons[i].code) == nullptr)
        throw JsonError{"sensor.calibration", "a table for every beacon's code (beacons[" + std::to_string(i) + "] has " +
                                                  CodeLabel(s->beacons[i]) + ")",
                        "none for " + BitString(s->beacons[i].code)};
  }
  ParsePlacement(r.Object("placement"), &s->placement);
  // the map and search grids over this table stay within kMaxGridCells.
  std::string why;
  if (!GridFits(s->table.width_m, s->table.height_m, s->positioning.grid_m, &why))
    throw JsonError{"positioning.grid_mm", "a grid of at most " + std::to_string(kMaxGridCells) + " cells", why};
  if (!GridFits(s->table.width_m, s->table.height_m, s->placement.search_grid_m, &why))
    throw JsonError{"placement.search_grid_mm", "a grid of at most " + std::to_string(kMaxGridCells) + " cells", why};
  const std::vector<nlohmann::json> reflectors = r.Array("reflectors");
  for (size_t i = 0; i < reflectors.size(); ++i)
    s->reflectors.push_back(ParseReflector(JsonReader(reflectors[i], "reflectors[" + std::to_string(i) + "]"), static_cast<int>(i)));
  const std::vector<nlohmann::json> sources = r.Array("ir_sources");
  for (size_t i = 0; i < sources.size(); ++i)
    s->ir_sources.push_back(ParseIrSource(JsonReader(sources[i], "ir_sources[" + std::to_string(i) + "]"), static_cast<int>(i)));
  ParseTracking(r.Object("tracking"), &s->tracking);
  r.Finish();
}

// a number converted at the edge, rounded to 12 significant digits so that unit
// conversions do not leave 113.09999999999998 in a file.
double Clean(double v) { return RoundSignificant(v, 12); }

nlohmann::ordered_json TrajectoryToJson(const TrajectoryDef& t) {
  nlohmann::ordered_json j;
  j["turn_rate_deg_s"] = Clean(RadToDeg(t.turn_rate_rad_per_s));
  if (!t.waypoints.empty()) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const WaypointDef& w : t.waypoints) {
      nlohmann::ordered_json jw = {{"x_m", w.pos_m.x()}, {"y_m", w.pos_m.y()}, {"speed_mps", w.speed_mps}};
      if (w.has_heading) jw["heading_deg"] = Clean(RadToDeg(w.heading_rad));
      jw["wait_s"] = w.wait_s;
      a.push_back(jw);
    }
    j["waypoints"] = a;
  }
  if (!t.segments.empty()) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const SegmentDef& g : t.segments)
      a.push_back({{"duration_s", g.duration_s}, {"speed_mps", g.speed_mps},
                   {"yaw_rate_deg_s", Clean(RadToDeg(g.yaw_rate_rad_per_s))}});
    j["segments"] = a;
  }
  return j;
}

// reflectors and IR sources (when there are any) and the tracking section.
void MotionToJson(const SceneDef& s, nlohmann::ordered_json* j) {
  if (!s.reflectors.empty()) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const ReflectorDef& m : s.reflectors)
      a.push_back({{"name", m.name}, {"x1_m", m.a_m.x()}, {"y1_m", m.a_m.y()}, {"x2_m", m.b_m.x()},
                   {"y2_m", m.b_m.y()}, {"reflectivity", m.reflectivity}});
    (*j)["reflectors"] = a;
  }
  if (!s.ir_sources.empty()) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const IrSourceDef& k : s.ir_sources)
      a.push_back({{"name", k.name}, {"x_m", k.pos_m.x()}, {"y_m", k.pos_m.y()}, {"power_mw", Clean(k.power_w * 1e3)},
                   {"burst_rate_hz", k.burst_rate_hz}, {"burst_min_us", Clean(SToUs(k.burst_min_s))},
                   {"burst_max_us", Clean(SToUs(k.burst_max_s))}});
    (*j)["ir_sources"] = a;
  }
  const TrackingDef& t = s.tracking;
  (*j)["tracking"] = {{"duration_s", t.duration_s},
                      {"rotating_deg_s", Clean(RadToDeg(t.rotating_rad_per_s))},
                      {"ekf_gate_sigma", t.ekf.gate_sigma},
                      {"bearing_floor_deg", Clean(RadToDeg(t.ekf.bearing_sigma_floor_rad))},
                      {"ekf_initial_sigma_mm", Clean(1e3 * t.ekf.initial_sigma_m)},
                      {"ekf_initial_heading_deg", Clean(RadToDeg(t.ekf.initial_heading_sigma_rad))},
                      {"ekf_reset_after", t.ekf.reset_after}};
}

}  // namespace

std::string CodeLabel(const BeaconDef& beacon) {
  return beacon.code_index > 0 ? "C" + std::to_string(beacon.code_index) : beacon.code.name;
}

SceneDef DefaultScene() {
  SceneDef s = DefaultSceneNoBeacons();
  const double out = 0.062;  // beacon centre outside the table border
  const Eigen::Vector2d spots[3] = {{-out, -out}, {-out, 2.0 + out}, {3.0 + out, 1.0}};
  for (int i = 0; i < 3; ++i) {
    BeaconDef b;
    b.name = std::string("B").append(std::to_string(i + 1));
    b.pos_m = spots[i];
    b.code_index = i + 1;
    b.code = FamilyCode(i + 1, s.sensor.code_family_size);
    s.beacons.push_back(b);
  }
  RobotDef robot;
  robot.name = "R1";
  robot.pose.pos_m = {1.0, 0.7};
  robot.pose.heading_rad = DegToRad(30.0);
  s.robots.push_back(robot);
  return s;
}

SceneLoadResult ParseScene(std::string_view json_text, std::string_view source) {
  SceneLoadResult result;
  const std::string src(source);
  result.ok = ReadJsonDocument(json_text, src, [&](const nlohmann::json& doc) {
    SceneDef scene = DefaultSceneNoBeacons();
    const auto slash = src.find_last_of('/');
    std::string stem = slash == std::string::npos ? src : src.substr(slash + 1);
    if (stem.size() > 5 && stem.ends_with(".json")) stem.resize(stem.size() - 5);
    scene.name = stem;
    scene.description.clear();
    ParseTop(doc, std::filesystem::path(src).parent_path().string(), &scene);
    result.scene = std::move(scene);
  }, &result.message);
  return result;
}

SceneLoadResult LoadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    SceneLoadResult r;
    r.message = path + ": cannot read the scene file";
    return r;
  }
  // a scene is a few kB; anything huge is refused before it is read.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > static_cast<std::streamoff>(kMaxSceneFileBytes)) {
    SceneLoadResult r;
    r.message = path + ": expected a scene file of at most " + std::to_string(kMaxSceneFileBytes >> 20) +
                " MiB, found " + std::to_string(size >> 20) + " MiB";
    return r;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseScene(text.str(), path);
}

std::string SceneToJson(const SceneDef& s) {
  nlohmann::ordered_json j;
  j["name"] = s.name;
  j["description"] = s.description;
  j["seed"] = s.seed;
  j["table"] = {{"width_m", s.table.width_m}, {"height_m", s.table.height_m}};
  const SensorDef& d = s.sensor;
  nlohmann::ordered_json sensor;
  sensor["timer_hz"] = d.timer_hz;
  sensor["steps_per_turn"] = d.steps_per_turn;
  sensor["bit_us"] = Clean(SToUs(d.bit_s));
  sensor["code_family_size"] = d.code_family_size;
  sensor["separation_bits"] = d.separation_bits;
  sensor["bit_tolerance"] = d.bit_tolerance;
  sensor["min_code_hits"] = d.min_code_hits;
  sensor["min_window_bits"] = d.min_window_bits;
  sensor["grid_sigmas"] = d.grid_sigmas;
  sensor["lens_area_mm2"] = Clean(d.lens_area_m2 * 1e6);
  sensor["threshold_nw"] = Clean(d.threshold_w * 1e9);
  sensor["fov_sigma_deg"] = Clean(RadToDeg(d.fov_sigma_rad));
  sensor["zero_reference_deg"] = Clean(RadToDeg(d.zero_reference_rad));
  sensor["receiver"] = {{"and_hypothesis", d.receiver.and_hypothesis},
                        {"min_burst_fraction", d.receiver.min_burst_fraction},
                        {"merge_gaps", d.receiver.merge_gaps},
                        {"min_gap_us", Clean(SToUs(d.receiver.min_gap_s))},
                        {"natural_noise", d.receiver.natural_noise},
                        {"edge_jitter", d.receiver.edge_jitter},
                        {"agc", d.receiver.agc}};
  sensor["noise"] = {{"rise_sigma_deg", Clean(RadToDeg(d.noise.rise_sigma_rad))},
                     {"fall_sigma_deg", Clean(RadToDeg(d.noise.fall_sigma_rad))},
                     {"reference_window_deg", Clean(RadToDeg(d.noise.reference_window_rad))},
                     {"window_exponent", d.noise.window_exponent},
                     {"saturation_window_deg", Clean(RadToDeg(d.noise.saturation_window_rad))},
                     {"edge_rise_jitter_us", Clean(SToUs(d.noise.edge_rise_jitter_s))},
                     {"edge_fall_jitter_us", Clean(SToUs(d.noise.edge_fall_jitter_s))}};
  sensor["agc"] = {{"rise_delay_us", Clean(SToUs(d.agc.rise_delay_s))},
                   {"fall_delay_us", Clean(SToUs(d.agc.fall_delay_s))},
                   {"reference_window_deg", Clean(RadToDeg(d.agc.reference_window_rad))},
                   {"window_exponent", d.agc.window_exponent},
                   {"saturation_window_deg", Clean(RadToDeg(d.agc.saturation_window_rad))}};
  if (!d.calibration.empty()) sensor["calibration"] = nlohmann::ordered_json::parse(CalibrationToJson(d.calibration));
  j["sensor"] = sensor;
  nlohmann::ordered_json beacons = nlohmann::ordered_json::array();
  for (const BeaconDef& b : s.beacons) {
    nlohmann::ordered_json jb;
    jb["name"] = b.name;
    jb["x_m"] = b.pos_m.x();
    jb["y_m"] = b.pos_m.y();
    if (b.code_index > 0) jb["code"] = b.code_index;
    else jb["code"] = BitString(b.code);
    jb["power_mw"] = Clean(b.power_w * 1e3);
    jb["drift_ppm"] = b.drift_ppm;
    beacons.push_back(jb);
  }
  j["beacons"] = beacons;
  nlohmann::ordered_json robots = nlohmann::ordered_json::array();
  for (const RobotDef& r : s.robots) {
    nlohmann::ordered_json jr = {{"name", r.name},
                                 {"x_m", r.pose.pos_m.x()},
                                 {"y_m", r.pose.pos_m.y()},
                                 {"heading_deg", Clean(RadToDeg(r.pose.heading_rad))},
                                 {"radius_m", r.radius_m}};
    if (!r.trajectory.empty()) jr["trajectory"] = TrajectoryToJson(r.trajectory);
    const OdometryDef& o = r.odometry;
    jr["odometry"] = {{"rate_hz", o.rate_hz},
                      {"distance_sigma_mm_per_sqrt_m", Clean(1e3 * o.distance_sigma_m_per_sqrt_m)},
                      {"yaw_sigma_deg_per_sqrt_rad", Clean(RadToDeg(o.yaw_sigma_rad_per_sqrt_rad))},
                      {"yaw_sigma_deg_per_sqrt_m", Clean(RadToDeg(o.yaw_sigma_rad_per_sqrt_m))},
                      {"scale_error", o.scale_error},
                      {"yaw_scale_error", o.yaw_scale_error},
                      {"slip_rate_hz", o.slip_rate_hz},
                      {"slip_distance_mm", Clean(1e3 * o.slip_distance_sigma_m)},
                      {"slip_yaw_deg", Clean(RadToDeg(o.slip_yaw_sigma_rad))}};
    robots.push_back(jr);
  }
  j["robots"] = robots;
  const RenderDef& rd = s.render;
  nlohmann::ordered_json render;
  render["snapshot"] = rd.snapshot;
  render["layers"] = rd.layers;
  render["width_px"] = rd.width_px;
  render["height_px"] = rd.height_px;
  render["turns"] = rd.turns;
  if (rd.has_turret) render["turret_deg"] = Clean(RadToDeg(rd.turret_rad));
  render["ellipse_k_sigma"] = rd.ellipse_k_sigma;
  if (rd.has_heatmap_range) render["heatmap_range_mm"] = {rd.heatmap_min_mm, rd.heatmap_max_mm};
  j["render"] = render;
  const PositioningDef& pd = s.positioning;
  j["positioning"] = {{"bearing_sigma_deg", Clean(RadToDeg(pd.bearing_sigma_rad))},
                      {"bearing_variance", ToString(pd.bearing_variance)},
                      {"bias_correction", ToString(pd.bias_correction)},
                      {"grid_mm", Clean(1e3 * pd.grid_m)},
                      {"threshold_mm", Clean(1e3 * pd.threshold_m)},
                      {"singular_mm", Clean(1e3 * pd.singular_sigma_m)},
                      {"ellipse_k_sigma", pd.ellipse_k_sigma},
                      {"outlier_gate_sigma", pd.outlier_gate_sigma}};
  const PlacementDef& pl = s.placement;
  nlohmann::ordered_json placement;
  placement["region"] = ToString(pl.region);
  placement["band_inner_mm"] = Clean(1e3 * pl.band_inner_m);
  placement["band_outer_mm"] = Clean(1e3 * pl.band_outer_m);
  auto points = [](const std::vector<Eigen::Vector2d>& v) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const Eigen::Vector2d& p : v) a.push_back({{"x_m", p.x()}, {"y_m", p.y()}});
    return a;
  };
  if (pl.region == PlacementRegion::kPolygon) placement["polygon"] = points(pl.polygon_m);
  if (pl.region == PlacementRegion::kCandidates) placement["candidates"] = points(pl.candidates_m);
  placement["beacons"] = pl.beacons;
  placement["objective"] = ToString(pl.objective);
  placement["search_grid_mm"] = Clean(1e3 * pl.search_grid_m);
  placement["collision_margin_deg"] = Clean(RadToDeg(pl.collision_margin_rad));
  j["placement"] = placement;
  MotionToJson(s, &j);
  return j.dump(2) + "\n";
}

}  // namespace beams
