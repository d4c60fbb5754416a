// grid.h: cell counts and the grid limit, on hand-counted tables.
#include "engine/grid.h"

#include <gtest/gtest.h>

namespace beams {
namespace {

TEST(Grid, CellsCoverTheLengthWithoutASliverCell) {
  EXPECT_EQ(GridCellsAlong(3.0, 0.01), 300.0);   // exact multiple: no extra cell from rounding
  EXPECT_EQ(GridCellsAlong(3.0, 0.007), 429.0);  // 428.57 -> 429
  EXPECT_EQ(GridCellsAlong(0.001, 1.0), 1.0);    // at least one
}

TEST(Grid, TheLimitIsOnTheProductAndSaysWhy) {
  std::string why;
  // 1 mm over EUROBOT: 3000 x 2000 = 6e6 cells, under 1e7.
  EXPECT_TRUE(GridFits(3.0, 2.0, 0.001, &why));
  // 0.5 mm: 6000 x 4000 = 2.4e7.
  EXPECT_FALSE(GridFits(3.0, 2.0, 0.0005, &why));
  EXPECT_NE(why.find("6000 x 4000"), std::string::npos) << why;
  // a 1e6 x 1e6 map (1 km at 1 mm): refused without overflow.
  EXPECT_FALSE(GridFits(1000.0, 1000.0, 0.001, &why));
  EXPECT_NE(why.find("1000000 x 1000000"), std::string::npos) << why;
}

}  // namespace
}  // namespace beams
