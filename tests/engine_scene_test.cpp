// scene.h: defaults, the default scene file, and one clear message per bad input.
#include "engine/scene.h"

#include <gtest/gtest.h>

#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kTolerance = 1e-12;

const char* kMinimal = R"({"beacons": [{"x_m": 0, "y_m": 0}, {"x_m": 1, "y_m": 0}, {"x_m": 0, "y_m": 1}]})";

// the message for a scene that must be refused.
std::string Refusal(const std::string& json) {
  const SceneLoadResult r = ParseScene(json, "bad.json");
  EXPECT_FALSE(r.ok) << json;
  return r.message;
}

std::string WithBeacon(const std::string& fields) {
  return R"({"beacons": [{"x_m": 0, "y_m": 0}, {)" + fields + "}]}";
}

TEST(Scene, DefaultsAreThePapers) {
  const SceneLoadResult r = ParseScene(kMinimal, "minimal.json");
  ASSERT_TRUE(r.ok) << r.message;
  const SceneDef& s = r.scene;
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.sensor.timer_hz, 625000.0);
  EXPECT_EQ(s.sensor.steps_per_turn, 62400);
  EXPECT_NEAR(s.sensor.bit_s, 30.8e-6, kTolerance);
  EXPECT_EQ(s.sensor.code_family_size, 5);
  EXPECT_EQ(s.sensor.separation_bits, 4.0);
  EXPECT_NEAR(s.sensor.receiver.min_burst_fraction, 0.56, kTolerance);
  EXPECT_NEAR(s.sensor.receiver.min_gap_s, 26e-6, kTolerance);
  ASSERT_EQ(s.beacons.size(), 3u);
  // beacons take codes 1, 2, 3 in order by default.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(s.beacons[i].code_index, i + 1);
  EXPECT_EQ(BitString(s.beacons[0].code), "101111111110");
  EXPECT_NEAR(s.beacons[0].power_w, 0.1, kTolerance);
}

TEST(Scene, TheEurobotFileMatchesTheBuiltInDefault) {
  const SceneLoadResult r = LoadScene(std::string(BEAMS_SOURCE_DIR) + "/scenes/eurobot.json");
  ASSERT_TRUE(r.ok) << r.message;
  const SceneDef d = DefaultScene();
  ASSERT_EQ(r.scene.beacons.size(), d.beacons.size());
  for (size_t i = 0; i < d.beacons.size(); ++i) {
    EXPECT_NEAR((r.scene.beacons[i].pos_m - d.beacons[i].pos_m).norm(), 0.0, kTolerance);
    EXPECT_EQ(r.scene.beacons[i].code.bits, d.beacons[i].code.bits);
  }
  // two corners of the short side x = 0, the middle of the side x = 3, all outside the table.
  EXPECT_LT(d.beacons[0].pos_m.x(), 0.0);
  EXPECT_LT(d.beacons[0].pos_m.y(), 0.0);
  EXPECT_GT(d.beacons[1].pos_m.y(), 2.0);
  EXPECT_GT(d.beacons[2].pos_m.x(), 3.0);
  EXPECT_NEAR(d.beacons[2].pos_m.y(), 1.0, kTolerance);
}

// a scene with a non-default value in every section, written by hand; every value is
// checked in SI after reading it, and again after writing the scene out and reading that
// back (a field the writer forgot would come back at its default).
const char* kEveryField = R"({"name": "every", "description": "one line", "seed": 42,
  "table": {"width_m": 2.5, "height_m": 1.5},
  "sensor": {"timer_hz": 500000, "steps_per_turn": 50000, "bit_us": 40, "code_family_size": 6,
    "separation_bits": 5, "bit_tolerance": 0.3, "min_code_hits": 2, "grid_sigmas": 3.5, "lens_area_mm2": 100,
    "threshold_nw": 20, "fov_sigma_deg": 1.5, "zero_reference_deg": 10,
    "receiver": {"and_hypothesis": false, "min_burst_fraction": 0.5, "merge_gaps": false, "min_gap_us": 20,
                 "natural_noise": false, "edge_jitter": false, "agc": false},
    "noise": {"rise_sigma_deg": 0.2, "fall_sigma_deg": 0.1, "reference_window_deg": 3, "window_exponent": 1.5,
              "edge_rise_jitter_us": 0.8, "edge_fall_jitter_us": 0.4},
    "agc": {"rise_delay_us": 100, "fall_delay_us": 120, "reference_window_deg": 4, "window_exponent": 0.5}},
  "beacons": [{"name": "A", "x_m": -0.1, "y_m": -0.1, "code": 1, "power_mw": 50, "drift_ppm": 12.5},
              {"name": "B", "x_m": -0.1, "y_m": 1.6, "code": 2},
              {"name": "C", "x_m": 2.6, "y_m": 0.75, "code": "C5b"}],
  "robots": [{"name": "r", "x_m": 1, "y_m": 0.5, "heading_deg": 30, "radius_m": 0.2,
              "odometry": {"rate_hz": 50, "distance_sigma_mm_per_sqrt_m": 4, "yaw_sigma_deg_per_sqrt_rad": 1,
                           "yaw_sigma_deg_per_sqrt_m": 0.5, "scale_error": 0.01, "yaw_scale_error": -0.02,
                           "slip_rate_hz": 0.5, "slip_distance_mm": 20, "slip_yaw_deg": 3}}],
  "reflectors": [{"name": "edge", "x1_m": 0, "y1_m": 0, "x2_m": 2.5, "y2_m": 0, "reflectivity": 0.4}],
  "ir_sources": [{"name": "lamp", "x_m": 2.6, "y_m": -0.1, "power_mw": 30, "burst_rate_hz": 10000,
                  "burst_min_us": 20, "burst_max_us": 150}],
  "tracking": {"duration_s": 12, "rotating_deg_s": 45, "bearing_floor_deg": 0.2, "ekf_gate_sigma": 5,
               "ekf_initial_sigma_mm": 15, "ekf_initial_heading_deg": 2, "ekf_reset_after": 4}})";

void ExpectEveryField(const SceneDef& s) {
  EXPECT_EQ(s.name, "every");
  EXPECT_EQ(s.description, "one line");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_NEAR(s.table.width_m, 2.5, kTolerance);
  EXPECT_NEAR(s.table.height_m, 1.5, kTolerance);
  const SensorDef& n = s.sensor;
  EXPECT_EQ(n.timer_hz, 500000.0);
  EXPECT_EQ(n.steps_per_turn, 50000);
  EXPECT_NEAR(n.bit_s, 40e-6, kTolerance);
  EXPECT_EQ(n.code_family_size, 6);
  EXPECT_EQ(n.separation_bits, 5.0);
  EXPECT_NEAR(n.bit_tolerance, 0.3, kTolerance);
  EXPECT_EQ(n.min_code_hits, 2);
  EXPECT_EQ(n.grid_sigmas, 3.5);
  EXPECT_FALSE(n.receiver.and_hypothesis);
  EXPECT_NEAR(n.receiver.min_burst_fraction, 0.5, kTolerance);
  EXPECT_FALSE(n.receiver.merge_gaps);
  EXPECT_NEAR(n.receiver.min_gap_s, 20e-6, kTolerance);
  EXPECT_FALSE(n.receiver.natural_noise);
  EXPECT_FALSE(n.receiver.edge_jitter);
  EXPECT_FALSE(n.receiver.agc);
  EXPECT_NEAR(n.noise.rise_sigma_rad, DegToRad(0.2), kTolerance);
  EXPECT_NEAR(n.noise.fall_sigma_rad, DegToRad(0.1), kTolerance);
  EXPECT_NEAR(n.noise.reference_window_rad, DegToRad(3.0), kTolerance);
  EXPECT_NEAR(n.noise.window_exponent, 1.5, kTolerance);
  EXPECT_NEAR(n.noise.edge_rise_jitter_s, 0.8e-6, kTolerance);
  EXPECT_NEAR(n.noise.edge_fall_jitter_s, 0.4e-6, kTolerance);
  EXPECT_NEAR(n.agc.rise_delay_s, 100e-6, kTolerance);
  EXPECT_NEAR(n.agc.fall_delay_s, 120e-6, kTolerance);
  EXPECT_NEAR(n.agc.reference_window_rad, DegToRad(4.0), kTolerance);
  EXPECT_NEAR(n.agc.window_exponent, 0.5, kTolerance);
  ASSERT_EQ(s.beacons.size(), 3u);
  EXPECT_EQ(s.beacons[0].name, "A");
  EXPECT_NEAR(s.beacons[0].power_w, 0.05, kTolerance);
  EXPECT_NEAR(s.beacons[0].drift_ppm, 12.5, kTolerance);
  EXPECT_NEAR(s.beacons[1].drift_ppm, 0.0, kTolerance);
  EXPECT_NEAR((s.beacons[2].pos_m - Eigen::Vector2d(2.6, 0.75)).norm(), 0.0, kTolerance);
  EXPECT_EQ(s.beacons[2].code_index, 0);
  EXPECT_EQ(BitString(s.beacons[2].code), BitString(*NamedCode("C5b")));
  ASSERT_EQ(s.robots.size(), 1u);
  const RobotDef& r = s.robots[0];
  EXPECT_NEAR(r.pose.heading_rad, DegToRad(30.0), kTolerance);
  EXPECT_NEAR(r.radius_m, 0.2, kTolerance);
  const OdometryDef& o = r.odometry;
  EXPECT_NEAR(o.rate_hz, 50.0, kTolerance);
  EXPECT_NEAR(o.distance_sigma_m_per_sqrt_m, 0.004, kTolerance);
  EXPECT_NEAR(o.yaw_sigma_rad_per_sqrt_rad, DegToRad(1.0), kTolerance);
  EXPECT_NEAR(o.yaw_sigma_rad_per_sqrt_m, DegToRad(0.5), kTolerance);
  EXPECT_NEAR(o.scale_error, 0.01, kTolerance);
  EXPECT_NEAR(o.yaw_scale_error, -0.02, kTolerance);
  EXPECT_NEAR(o.slip_rate_hz, 0.5, kTolerance);
  EXPECT_NEAR(o.slip_distance_sigma_m, 0.02, kTolerance);
  EXPECT_NEAR(o.slip_yaw_sigma_rad, DegToRad(3.0), kTolerance);
  ASSERT_EQ(s.reflectors.size(), 1u);
  EXPECT_EQ(s.reflectors[0].name, "edge");
  EXPECT_NEAR((s.reflectors[0].b_m - Eigen::Vector2d(2.5, 0.0)).norm(), 0.0, kTolerance);
  EXPECT_NEAR(s.reflectors[0].reflectivity, 0.4, kTolerance);
  ASSERT_EQ(s.ir_sources.size(), 1u);
  const IrSourceDef& ir = s.ir_sources[0];
  EXPECT_EQ(ir.name, "lamp");
  EXPECT_NEAR((ir.pos_m - Eigen::Vector2d(2.6, -0.1)).norm(), 0.0, kTolerance);
  EXPECT_NEAR(ir.power_w, 0.03, kTolerance);
  EXPECT_NEAR(ir.burst_rate_hz, 10000.0, kTolerance);
  EXPECT_NEAR(ir.burst_min_s, 20e-6, kTolerance);
  EXPECT_NEAR(ir.burst_max_s, 150e-6, kTolerance);
  const TrackingDef& t = s.tracking;
  EXPECT_NEAR(t.duration_s, 12.0, kTolerance);
  EXPECT_NEAR(t.rotating_rad_per_s, DegToRad(45.0), kTolerance);
  EXPECT_NEAR(t.ekf.bearing_sigma_floor_rad, DegToRad(0.2), kTolerance);
  EXPECT_EQ(t.ekf.gate_sigma, 5.0);
  EXPECT_NEAR(t.ekf.initial_sigma_m, 0.015, kTolerance);
  EXPECT_NEAR(t.ekf.initial_heading_sigma_rad, DegToRad(2.0), kTolerance);
  EXPECT_EQ(t.ekf.reset_after, 4);
}

TEST(Scene, EveryNonDefaultFieldIsReadInSiAndSurvivesAWriteAndARead) {
  const SceneLoadResult r = ParseScene(kEveryField, "every.json");
  ASSERT_TRUE(r.ok) << r.message;
  {
    SCOPED_TRACE("as read");
    ExpectEveryField(r.scene);
  }
  const std::string written = SceneToJson(r.scene);
  const SceneLoadResult back = ParseScene(written, "every.json");
  ASSERT_TRUE(back.ok) << back.message << "\n" << written;
  {
    SCOPED_TRACE("written and read back");
    ExpectEveryField(back.scene);
  }
  // writing is idempotent.
  EXPECT_EQ(SceneToJson(back.scene), written);
}

TEST(Scene, RenderSectionIsReadStrictlyAndRoundTrips) {
  const std::string json = std::string(R"({"beacons": [{"x_m": 0, "y_m": 0}, {"x_m": 1, "y_m": 0}, {"x_m": 0, "y_m": 1}],
    "render": {"snapshot": true, "layers": ["+heatmap", "-fov"], "width_px": 800, "height_px": 600,
               "turns": 7, "turret_deg": 90, "ellipse_k_sigma": 2}})");
  const SceneLoadResult r = ParseScene(json, "render.json");
  ASSERT_TRUE(r.ok) << r.message;
  const RenderDef& d = r.scene.render;
  EXPECT_TRUE(d.snapshot);
  EXPECT_EQ(d.layers, (std::vector<std::string>{"+heatmap", "-fov"}));
  EXPECT_EQ(d.width_px, 800);
  EXPECT_EQ(d.height_px, 600);
  EXPECT_EQ(d.turns, 7);
  EXPECT_TRUE(d.has_turret);
  EXPECT_NEAR(d.turret_rad, kPi / 2, kTolerance);
  EXPECT_EQ(d.ellipse_k_sigma, 2.0);
  const SceneLoadResult back = ParseScene(SceneToJson(r.scene), "back.json");
  ASSERT_TRUE(back.ok) << back.message;
  EXPECT_EQ(SceneToJson(back.scene), SceneToJson(r.scene));
  // defaults: no snapshot, no turret angle.
  const SceneLoadResult plain = ParseScene(kMinimal, "minimal.json");
  EXPECT_FALSE(plain.scene.render.snapshot);
  EXPECT_FALSE(plain.scene.render.has_turret);
  EXPECT_NE(Refusal(R"({"beacons": [{"x_m": 0, "y_m": 0}], "render": {"snapshots": true}})").find("render.snapshots"),
            std::string::npos);
  EXPECT_NE(Refusal(R"({"beacons": [{"x_m": 0, "y_m": 0}], "render": {"layers": [3]}})").find("render.layers[0]"),
            std::string::npos);
  EXPECT_NE(Refusal(R"({"beacons": [{"x_m": 0, "y_m": 0}], "render": {"width_px": 10}})").find("render.width_px"),
            std::string::npos);
}

TEST(Scene, BearingVarianceModelIsReadStrictlyAndRoundTrips) {
  const SceneLoadResult plain = ParseScene(kMinimal, "minimal.json");
  ASSERT_TRUE(plain.ok) << plain.message;
  EXPECT_EQ(plain.scene.positioning.bearing_variance, BearingVarianceModel::kAuto);
  EXPECT_EQ(plain.scene.positioning.bias_correction, BiasCorrection::kModel);
  const SceneLoadResult r = ParseScene(
      R"({"beacons": [{"x_m": 0, "y_m": 0}], "positioning": {"bearing_variance": "exact", "bias_correction": "none"}})",
      "exact.json");
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.scene.positioning.bearing_variance, BearingVarianceModel::kExact);
  const SceneLoadResult back = ParseScene(SceneToJson(r.scene), "back.json");
  ASSERT_TRUE(back.ok) << back.message;
  EXPECT_EQ(back.scene.positioning.bearing_variance, BearingVarianceModel::kExact);
  EXPECT_EQ(back.scene.positioning.bias_correction, BiasCorrection::kNone);
  const std::string m = Refusal(R"({"beacons": [{"x_m": 0, "y_m": 0}], "positioning": {"bearing_variance": "exakt"}})");
  EXPECT_NE(m.find(R"(bad.json: positioning.bearing_variance: expected "auto", "bound" or "exact" (did you mean "exact"?), found "exakt")"),
            std::string::npos) << m;
  EXPECT_NE(Refusal(R"({"beacons": [{"x_m": 0, "y_m": 0}], "positioning": {"bearing_variance": 1}})")
                .find("positioning.bearing_variance"),
            std::string::npos);
}

TEST(Scene, TrackingSectionFeedsTheFilterInSi) {
  const SceneLoadResult r = ParseScene(R"({"beacons": [{"x_m": 0, "y_m": 0}], "tracking": {
      "ekf_gate_sigma": 7, "bearing_floor_deg": 0.25, "ekf_initial_sigma_mm": 20,
      "ekf_initial_heading_deg": 2, "ekf_reset_after": 3}})", "tracking.json");
  ASSERT_TRUE(r.ok) << r.message;
  const EkfOptions& e = r.scene.tracking.ekf;
  EXPECT_EQ(e.gate_sigma, 7.0);
  EXPECT_NEAR(e.bearing_sigma_floor_rad, DegToRad(0.25), kTolerance);
  EXPECT_NEAR(e.initial_sigma_m, 0.020, kTolerance);
  EXPECT_NEAR(e.initial_heading_sigma_rad, DegToRad(2.0), kTolerance);
  EXPECT_EQ(e.reset_after, 3);
  // what the scene does not set keeps the filter's own defaults.
  EXPECT_EQ(e.process_sigma_m_per_sqrt_s, EkfOptions{}.process_sigma_m_per_sqrt_s);
  EXPECT_NE(Refusal(R"({"beacons": [{"x_m": 0, "y_m": 0}], "tracking": {"ekf_reset_after": 0}})")
                .find("tracking.ekf_reset_after"),
            std::string::npos);
}

TEST(Scene, UserCodesAndNamedCodes) {
  const SceneLoadResult r =
      ParseScene(R"({"beacons": [{"x_m": 0, "y_m": 0, "code": "111110111110"}, {"x_m": 1, "y_m": 0, "code": "C5b"}]})",
                 "codes.json");
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.scene.beacons[0].code_index, 0);
  EXPECT_EQ(BitString(r.scene.beacons[1].code), "11111001111100");
}

TEST(Scene, CommentsAreAllowed) {
  EXPECT_TRUE(ParseScene("// a comment\n" + std::string(kMinimal), "c.json").ok);
}

TEST(Scene, MalformedJson) {
  const std::string m = Refusal(R"({"beacons": [)");
  EXPECT_NE(m.find("bad.json: malformed JSON"), std::string::npos) << m;
  EXPECT_NE(Refusal(R"({"seed": NaN, "beacons": []})").find("malformed JSON"), std::string::npos);
}

TEST(Scene, UnknownFieldHasADidYouMean) {
  const std::string m = Refusal(WithBeacon(R"("x_m": 1, "y_m": 2, "powr_mw": 5)"));
  EXPECT_NE(m.find("beacons[1].powr_mw"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean \"power_mw\""), std::string::npos) << m;
  const std::string top = Refusal(R"({"sensr": {}, "beacons": [{"x_m": 0, "y_m": 0}]})");
  EXPECT_NE(top.find("did you mean \"sensor\""), std::string::npos) << top;
}

TEST(Scene, MissingRequiredField) {
  const std::string m = Refusal(WithBeacon(R"("x_m": 1)"));
  EXPECT_NE(m.find("beacons[1].y_m: expected a number (required field), found nothing"), std::string::npos) << m;
  EXPECT_NE(Refusal("{}").find("beacons: expected an array of beacons"), std::string::npos);
}

TEST(Scene, WrongTypes) {
  std::string m = Refusal(WithBeacon(R"("x_m": "one", "y_m": 2)"));
  EXPECT_NE(m.find("beacons[1].x_m: expected a number"), std::string::npos) << m;
  EXPECT_NE(m.find("found the string \"one\""), std::string::npos) << m;
  m = Refusal(R"({"beacons": {}})");
  EXPECT_NE(m.find("beacons: expected an array"), std::string::npos) << m;
  m = Refusal(R"({"sensor": {"receiver": {"agc": 1}}, "beacons": [{"x_m": 0, "y_m": 0}]})");
  EXPECT_NE(m.find("sensor.receiver.agc: expected true or false, found 1"), std::string::npos) << m;
}

TEST(Scene, NonFiniteNumbers) {
  // JSON has no NaN or infinity; a number too large for a double is refused by the parser.
  const std::string m = Refusal(WithBeacon(R"("x_m": 1e999, "y_m": 2)"));
  EXPECT_NE(m.find("bad.json: malformed JSON"), std::string::npos) << m;
  EXPECT_NE(m.find("1e999"), std::string::npos) << m;
}

TEST(Scene, NegativePower) {
  const std::string m = Refusal(WithBeacon(R"("x_m": 1, "y_m": 2, "power_mw": -5)"));
  EXPECT_NE(m.find("beacons[1].power_mw: expected a finite number > 0, found -5"), std::string::npos) << m;
}

TEST(Scene, CodeIndexOutOfRange) {
  const std::string m = Refusal(WithBeacon(R"("x_m": 1, "y_m": 2, "code": 6)"));
  EXPECT_NE(m.find("beacons[1].code: expected an integer in [1, 5]"), std::string::npos) << m;
  EXPECT_NE(Refusal(WithBeacon(R"("x_m": 1, "y_m": 2, "code": "10201")")).find("beacons[1].code"), std::string::npos);
}

TEST(Scene, TwoBeaconsWithOneCode) {
  const std::string m = Refusal(R"({"beacons": [{"x_m": 0, "y_m": 0, "code": 2}, {"x_m": 1, "y_m": 0, "code": 2}]})");
  EXPECT_NE(m.find("beacons[1].code: expected a code that no other beacon emits"), std::string::npos) << m;
  // a rotation of another beacon's code is the same code in a loop.
  const std::string r = Refusal(R"({"beacons": [{"x_m": 0, "y_m": 0, "code": 2}, {"x_m": 1, "y_m": 0, "code": "011011111111"}]})");
  EXPECT_NE(r.find("beacons[1].code"), std::string::npos) << r;
}

TEST(Scene, NoBeacons) {
  EXPECT_NE(Refusal(R"({"beacons": []})").find("beacons: expected at least one beacon, found an empty array"),
            std::string::npos);
}

TEST(Scene, NonPositiveTimerOrBit) {
  std::string m = Refusal(R"({"sensor": {"timer_hz": 0}, "beacons": [{"x_m": 0, "y_m": 0}]})");
  EXPECT_NE(m.find("sensor.timer_hz: expected a finite number > 0, found 0"), std::string::npos) << m;
  m = Refusal(R"({"sensor": {"bit_us": -3}, "beacons": [{"x_m": 0, "y_m": 0}]})");
  EXPECT_NE(m.find("sensor.bit_us: expected a finite number > 0, found -3"), std::string::npos) << m;
  m = Refusal(R"({"sensor": {"bit_us": 1}, "beacons": [{"x_m": 0, "y_m": 0}]})");
  EXPECT_NE(m.find("sensor.bit_us: expected a bit lasting at least 2 timer ticks"), std::string::npos) << m;
}

TEST(Scene, TooManyBeaconsAreRefusedUpFront) {
  std::string json = R"({"beacons": [)";
  for (size_t i = 0; i <= kMaxBeacons; ++i) json += std::string(i ? "," : "") + R"({"x_m": 0, "y_m": 0})";
  json += "]}";
  const std::string m = Refusal(json);
  EXPECT_NE(m.find("beacons: expected at most 1000 beacons, found 1001"), std::string::npos) << m;
}

TEST(Scene, AbsurdTablesAndGridsAreRefusedUpFront) {
  // a 1e6 m table, and a 0.1 mm map over the 3 m x 2 m table (6e8 cells, 15 GB).
  std::string m = Refusal(R"({"table": {"width_m": 1e6, "height_m": 2}, "beacons": [{"x_m": 0, "y_m": 0}]})");
  EXPECT_NE(m.find("table.width_m: expected a number in [0.1, 1000], found 1e+06"), std::string::npos) << m;
  m = Refusal(R"({"positioning": {"grid_mm": 0.1}, "beacons": [{"x_m": 0, "y_m": 0}]})");
  EXPECT_NE(m.find("positioning.grid_mm: expected a grid of at most 10000000 cells"), std::string::npos) << m;
  EXPECT_NE(m.find("30000 x 20000"), std::string::npos) << m;
  // a 1 km table searched on the default 50 mm grid: 20000 x 40 = 8e5 cells is fine, 5 mm is not.
  m = Refusal(R"({"table": {"width_m": 1000, "height_m": 2}, "placement": {"search_grid_mm": 5},
                  "positioning": {"grid_mm": 1000}, "beacons": [{"x_m": 0, "y_m": 0}]})");
  EXPECT_NE(m.find("placement.search_grid_mm"), std::string::npos) << m;
  EXPECT_TRUE(ParseScene(R"({"positioning": {"grid_mm": 1}, "beacons": [{"x_m": 0, "y_m": 0}]})", "ok.json").ok);
}

TEST(Scene, UnreadableFile) {
  const SceneLoadResult r = LoadScene("/nonexistent/scene.json");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("/nonexistent/scene.json: cannot read"), std::string::npos);
}

}  // namespace
}  // namespace beams
