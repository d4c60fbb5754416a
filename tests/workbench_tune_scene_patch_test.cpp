// workbench/tune/scene_patch.cpp: saving a tuned scene by patching its file in place.
#include "workbench/tune/scene_patch.h"

#include <gtest/gtest.h>

#include "engine/onboard/units.h"
#include "tests/cli_runner.h"

namespace beams::tune {
namespace {

TEST(TuneScenePatch, ShortestNumbers) {
  EXPECT_EQ(JsonNumber(1.5003), "1.5003");
  EXPECT_EQ(JsonNumber(100.0), "100");
  EXPECT_EQ(JsonNumber(-0.06), "-0.06");
  EXPECT_EQ(JsonNumber(0.1 + 0.2), "0.3");
  EXPECT_EQ(JsonNumber(RadToDeg(DegToRad(45.2))), "45.2");
  EXPECT_EQ(JsonNumber(1.5453125), "1.5453125");
}

TEST(TuneScenePatch, ReplacesAValueAndNothingElse) {
  const std::string text =
      "{\n"
      "  // the beacons\n"
      "  \"beacons\": [\n"
      "    {\"name\": \"B1\", \"x_m\": -0.062,   \"y_m\": -0.062},  /* corner */\n"
      "    {\"name\": \"B2\", \"x_m\": -0.062, \"y_m\": 2.062}\n"
      "  ]\n"
      "}\n";
  std::string out, why;
  ASSERT_TRUE(PatchJsonText(text, {{{"beacons", "1", "x_m"}, "1.5"}, {{"beacons", "0", "y_m"}, "-0.07"}}, &out, &why)) << why;
  const std::string expected =
      "{\n"
      "  // the beacons\n"
      "  \"beacons\": [\n"
      "    {\"name\": \"B1\", \"x_m\": -0.062,   \"y_m\": -0.07},  /* corner */\n"
      "    {\"name\": \"B2\", \"x_m\": 1.5, \"y_m\": 2.062}\n"
      "  ]\n"
      "}\n";
  EXPECT_EQ(out, expected);
}

TEST(TuneScenePatch, AddsMissingMembersInTheObjectsStyle) {
  const std::string text =
      "{\n"
      "  \"name\": \"t\",\n"
      "  \"beacons\": [{\"x_m\": 1, \"y_m\": 2}, {}]\n"
      "}\n";
  std::string out, why;
  ASSERT_TRUE(PatchJsonText(text,
                            {{{"beacons", "0", "power_mw"}, "80"},
                             {{"beacons", "0", "code"}, "3"},
                             {{"beacons", "1", "x_m"}, "0.5"},
                             {{"sensor", "lens_area_mm2"}, "150"}},
                            &out, &why))
      << why;
  const std::string expected =
      "{\n"
      "  \"name\": \"t\",\n"
      "  \"beacons\": [{\"x_m\": 1, \"y_m\": 2, \"power_mw\": 80, \"code\": 3}, {\"x_m\": 0.5}],\n"
      "  \"sensor\": {\"lens_area_mm2\": 150}\n"
      "}\n";
  EXPECT_EQ(out, expected);
}

TEST(TuneScenePatch, RefusesPathsThroughNonObjects) {
  std::string out, why;
  EXPECT_FALSE(PatchJsonText("{\"beacons\": [{}]}", {{{"beacons", "3", "x_m"}, "1"}}, &out, &why));
  EXPECT_FALSE(PatchJsonText("{\"name\": 3}", {{{"name", "x"}, "1"}}, &out, &why));
  EXPECT_FALSE(PatchJsonText("{\"a\": 1} trailing", {}, &out, &why));
  EXPECT_NE(why.find("text after the root value"), std::string::npos) << why;
  EXPECT_FALSE(PatchJsonText("{\"a\": \"open", {}, &out, &why));
}

TEST(TuneScenePatch, EditsListOnlyTheTunedFieldsThatChanged) {
  const SceneDef before = DefaultScene();
  SceneDef after = before;
  EXPECT_TRUE(TuneEdits(before, after).empty());
  after.beacons[1].pos_m.x() = 1.25;
  after.beacons[2].power_w = 0.08;
  after.robots[0].pose.heading_rad = DegToRad(45.0);
  after.sensor.lens_area_m2 = 150e-6;
  const std::vector<FieldEdit> e = TuneEdits(before, after);
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0].path, (std::vector<std::string>{"beacons", "1", "x_m"}));
  EXPECT_EQ(e[0].value_json, "1.25");
  EXPECT_EQ(e[1].path, (std::vector<std::string>{"beacons", "2", "power_mw"}));
  EXPECT_EQ(e[1].value_json, "80");
  EXPECT_EQ(e[2].path, (std::vector<std::string>{"robots", "0", "heading_deg"}));
  EXPECT_EQ(e[2].value_json, "45");
  EXPECT_EQ(e[3].path, (std::vector<std::string>{"sensor", "lens_area_mm2"}));
  EXPECT_EQ(e[3].value_json, "150");
}

TEST(TuneScenePatch, SavesTheEurobotSceneChangingOneLine) {
  const std::string path = testing::SourcePath("scenes/eurobot.json");
  const std::string text = testing::ReadText(path);
  const SceneLoadResult loaded = ParseScene(text, path);
  ASSERT_TRUE(loaded.ok) << loaded.message;
  SceneDef after = loaded.scene;
  after.beacons[1].pos_m = {1.5, 2.08};
  SaveText out;
  std::string why;
  const std::string target = testing::SourcePath("scenes/tune.json");  // same folder: nothing else moves
  ASSERT_TRUE(SceneSaveText(text, loaded.scene, after, target, &out, &why, path)) << why;
  EXPECT_TRUE(out.kept_layout);
  const std::vector<std::string> a = testing::Lines(text), b = testing::Lines(out.text);
  ASSERT_EQ(a.size(), b.size());
  int differing = 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) {
      ++differing;
      EXPECT_NE(b[i].find("\"name\": \"B2\", \"x_m\": 1.5, \"y_m\": 2.08,"), std::string::npos) << b[i];
    }
  EXPECT_EQ(differing, 1);
  const SceneLoadResult again = ParseScene(out.text, target);
  ASSERT_TRUE(again.ok) << again.message;
  EXPECT_EQ(again.scene.beacons[1].pos_m, Eigen::Vector2d(1.5, 2.08));
  // saved to another folder, the relative calibration names the same file from there.
  SaveText moved;
  ASSERT_TRUE(SceneSaveText(text, loaded.scene, after, testing::SourcePath("tune.json"), &moved, &why, path)) << why;
  EXPECT_NE(moved.text.find("\"calibration\": \"scenes/calibration/default_receiver.json\""), std::string::npos);
  EXPECT_TRUE(ParseScene(moved.text, testing::SourcePath("tune.json")).ok);
}

TEST(TuneScenePatch, FallsBackToOrderedJsonAndSaysWhatWasLost) {
  // a key spelt with an escape cannot be matched in place: the document is rewritten.
  const std::string text =
      "{\"name\": \"t\", // a comment\n"
      " \"beacons\": [{\"x\\u005fm\": 0, \"y_m\": -0.05, \"code\": 1}, {\"x_m\": 3.05, \"y_m\": 1, \"code\": 2},\n"
      "               {\"x_m\": -0.05, \"y_m\": 2.05, \"code\": 3}]}\n";
  const SceneLoadResult loaded = ParseScene(text, "t.json");
  ASSERT_TRUE(loaded.ok) << loaded.message;
  SceneDef after = loaded.scene;
  after.beacons[0].pos_m.x() = 1.0;
  SaveText out;
  std::string why;
  ASSERT_TRUE(SceneSaveText(text, loaded.scene, after, "t.json", &out, &why)) << why;
  EXPECT_FALSE(out.kept_layout);
  EXPECT_NE(out.note.find("comments were dropped"), std::string::npos) << out.note;
  const SceneLoadResult again = ParseScene(out.text, "t.json");
  ASSERT_TRUE(again.ok) << again.message;
  EXPECT_DOUBLE_EQ(again.scene.beacons[0].pos_m.x(), 1.0);
  // key order kept: name first, then beacons.
  EXPECT_LT(out.text.find("\"name\""), out.text.find("\"beacons\""));
}

}  // namespace
}  // namespace beams::tune
