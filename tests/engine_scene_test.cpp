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

TEST(Scene, RoundTripsThroughJson) {
  SceneDef s = DefaultScene();
  s.beacons[1].drift_ppm = 12.5;
  s.beacons[2].code = *NamedCode("C5b");
  s.beacons[2].code_index = 0;
  s.sensor.receiver.agc = false;
  const SceneLoadResult r = ParseScene(SceneToJson(s), "round.json");
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(SceneToJson(r.scene), SceneToJson(s));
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
