// The onboard headers stand alone: this file is compiled with only engine/onboard/ and Eigen
// on its include path (tests/CMakeLists.txt), the way a robot's own build sees the installed
// <beams/onboard/...> headers, and uses one thing of each.
#include <gtest/gtest.h>

#include <sstream>

#include "calibration.h"
#include "capture.h"
#include "code.h"
#include "decoder.h"
#include "ekf.h"
#include "geometry.h"
#include "least_squares.h"
#include "total.h"
#include "units.h"

namespace beams {
namespace {

TEST(OnboardHeaders, EachHeaderIsUsableAlone) {
  std::istringstream capture("tick,level\n10,1\n30,0\n");
  CaptureReader reader(capture, "inline");
  Edge edge;
  ASSERT_TRUE(reader.Next(&edge));
  EXPECT_EQ(edge, (Edge{10, 1}));
  DecoderDef def;
  def.codes = CodeFamily(3);
  std::string why;
  EXPECT_TRUE(def.Validate(&why)) << why;
  EXPECT_EQ(Compose(Pose2{}, Eigen::Vector3d(1.0, 0.0, 0.0)).pos_m.x(), 1.0);
  EXPECT_TRUE(EkfOptions{}.Validate(&why)) << why;
  EXPECT_TRUE(PoseOptions{}.Validate(&why)) << why;
  EXPECT_EQ(Total({Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0)}, {0.0, 1.0, 2.0}).status,
            TotalStatus::kCoincidentBeacons);
  EXPECT_EQ(RadToDeg(kPi), 180.0);
  EXPECT_EQ(Correct(Calibration{}, Code{"C1", {1, 0}}, 0.1).status, CorrectionStatus::kUnknownCode);
}

}  // namespace
}  // namespace beams
