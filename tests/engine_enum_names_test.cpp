// enum_names.h: a name read back into its enum, the list a message shows, the hint.
#include "engine/enum_names.h"

#include <gtest/gtest.h>

#include "engine/scene.h"

namespace beams {
namespace {

enum class Colour { kRed, kGreen, kBlue };
constexpr NamedValue<Colour> kColourNames[] = {{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}};

TEST(EnumNames, NameAndValueRoundTrip) {
  for (const NamedValue<Colour>& v : kColourNames) {
    EXPECT_STREQ(NameOf(v.value, kColourNames), v.name);
    EXPECT_EQ(ValueOf(v.name, kColourNames, nullptr), v.value);
  }
}

TEST(EnumNames, AnUnknownNameListsTheChoicesAndAHint) {
  std::string expected;
  EXPECT_EQ(ValueOf("gren", kColourNames, &expected), std::nullopt);
  EXPECT_EQ(expected, "\"red\", \"green\" or \"blue\" (did you mean \"green\"?)");
  EXPECT_EQ(ValueOf("purple", kColourNames, &expected), std::nullopt);
  EXPECT_EQ(expected, "\"red\", \"green\" or \"blue\"");
}

TEST(EnumNames, QuotedListAndDidYouMean) {
  EXPECT_EQ(QuotedList({}), "");
  EXPECT_EQ(QuotedList({"a"}), "\"a\"");
  EXPECT_EQ(QuotedList({"a", "b"}), "\"a\" or \"b\"");
  EXPECT_EQ(DidYouMean("p59", {"max", "p95", "mean"}), "p95");
  EXPECT_EQ(DidYouMean("zzzzzz", {"max", "p95", "mean"}), "");
}

TEST(EnumNames, TheScenesEnumsHaveOneTableEach) {
  EXPECT_STREQ(ToString(PlacementObjective::kP95), "p95");
  EXPECT_STREQ(ToString(PlacementRegion::kCandidates), "candidates");
  EXPECT_STREQ(ToString(BearingVarianceModel::kExact), "exact");
  EXPECT_EQ(ValueOf("mean", kPlacementObjectiveNames, nullptr), PlacementObjective::kMean);
}

}  // namespace
}  // namespace beams
