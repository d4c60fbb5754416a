// json_reader.h: typed fields with defaults and inclusive ranges, the JSON path of every
// field, and one JsonError (path, expected, found) for a wrong type, a value out of range
// and an unknown key (with its did-you-mean hint).
#include "engine/json_reader.h"

#include <gtest/gtest.h>

#include <cmath>

namespace beams {
namespace {

// the error a reader call throws (a test failure if it throws none).
template <typename F>
JsonError ErrorOf(F&& f) {
  try {
    f();
  } catch (const JsonError& e) {
    return e;
  }
  ADD_FAILURE() << "no JsonError";
  return {};
}

const nlohmann::json kDoc = nlohmann::json::parse(
    R"({"a": 2.5, "n": 3, "b": false, "s": "x", "o": {"k": 1}, "arr": [1, 2], "pos": 4, "neg": -1})");

TEST(JsonReader, TypedFieldsDefaultsAndPaths) {
  JsonReader r(kDoc, "scene");
  EXPECT_EQ(r.Number("a", 0.0, 0.0, 10.0), 2.5);
  EXPECT_EQ(r.Number("missing", 7.0, 0.0, 10.0), 7.0);
  EXPECT_EQ(r.Integer("n", 0, 0, 5), 3);
  EXPECT_FALSE(r.Bool("b", true));
  EXPECT_EQ(r.String("s", "default"), "x");
  EXPECT_EQ(r.PositiveNumber("pos", 1.0), 4.0);
  EXPECT_EQ(r.Array("arr").size(), 2u);
  EXPECT_TRUE(r.Array("none").empty());
  JsonReader o = r.Object("o");
  EXPECT_EQ(o.path(), "scene.o");
  EXPECT_EQ(o.Number("k", 0.0, 1.0, 1.0), 1.0);  // ranges are inclusive
  EXPECT_EQ(r.Object("absent").path(), "scene.absent");
  EXPECT_TRUE(r.Has("a"));
  EXPECT_FALSE(r.Has("missing"));
  EXPECT_EQ(JsonReader(kDoc, "").Child("a"), "a");
  EXPECT_EQ(r.Child("a"), "scene.a");
}

TEST(JsonReader, WrongTypesAndRangesNameThePathTheExpectationAndTheValue) {
  JsonReader r(kDoc, "scene");
  JsonError e = ErrorOf([&] { (void)r.Number("s", 0.0, 0.0, 10.0); });
  EXPECT_EQ(e.path, "scene.s");
  EXPECT_EQ(e.expected, "a number in [0, 10]");
  EXPECT_EQ(e.found, "the string \"x\"");
  e = ErrorOf([&] { (void)r.Number("a", 0.0, 3.0, 10.0); });
  EXPECT_EQ(e.expected, "a number in [3, 10]");
  EXPECT_EQ(e.found, "2.5");
  e = ErrorOf([&] { (void)r.Number("a", 0.0, 3.0, INFINITY); });
  EXPECT_EQ(e.expected, "a number >= 3");
  e = ErrorOf([&] { (void)r.Number("a", 0.0, -INFINITY, 1.0); });
  EXPECT_EQ(e.expected, "a number <= 1");
  e = ErrorOf([&] { (void)r.PositiveNumber("neg", 1.0); });
  EXPECT_EQ(e.path, "scene.neg");
  EXPECT_EQ(e.found, "-1");
  e = ErrorOf([&] { (void)r.Bool("n", false); });
  EXPECT_EQ(e.found, "3");
  e = ErrorOf([&] { (void)r.Object("arr"); });
  EXPECT_EQ(e.path, "scene.arr");
  EXPECT_EQ(e.found, "an array");
  EXPECT_EQ(JsonReader::Describe(nlohmann::json()), "null");
  EXPECT_EQ(JsonReader::Describe(nlohmann::json::object()), "an object");
  EXPECT_EQ(JsonReader::Describe(true), "true");
}

TEST(JsonReader, FinishRefusesTheFirstKeyNeverAskedForWithAHint) {
  const nlohmann::json doc = nlohmann::json::parse(R"({"power_mw": 1, "powr_mw": 2})");
  JsonReader r(doc, "beacons[2]");
  (void)r.Number("power_mw", 0.0, 0.0, 10.0);
  const JsonError e = ErrorOf([&] { (void)r.Finish(); });
  EXPECT_EQ(e.path, "beacons[2].powr_mw");
  EXPECT_EQ(e.expected, "a known field (did you mean \"power_mw\"?)");
  EXPECT_EQ(e.found, "unknown field \"powr_mw\"");
  (void)r.Raw("powr_mw");
  EXPECT_NO_THROW(r.Finish());
}

}  // namespace
}  // namespace beams
