// A robot's positioning loop on the onboard library alone (docs/design.md "Using the
// onboard library"): read the receiver's edges from a capture file, or from standard input
// as they arrive ("-"), decode every window with the firmware's logic, and print the pose of
// each turn in which three or more beacons were decoded:
//
//   turn,x_m,y_m,heading_deg,bearings
//
// The robot's configuration is compiled in, as firmware has it: the timer, the codes and the
// beacon table of beams' EUROBOT default (scenes/eurobot.json).
#include <beams/onboard/capture.h>
#include <beams/onboard/code.h>
#include <beams/onboard/decoder.h>
#include <beams/onboard/least_squares.h>
#include <beams/onboard/units.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

struct Beacon {
  Eigen::Vector2d pos_m;
  int code;  // C_i of a 5-code family (paper eq. 6)
};
const std::vector<Beacon> kBeacons = {{{-0.062, -0.062}, 1}, {{-0.062, 2.062}, 2}, {{3.062, 1.0}, 3}};
// one bearing's sigma for the fit: the paper's measured precision (section VII-F).
constexpr double kBearingSigmaDeg = 0.074;

// the pose of one turn from its accepted detections; false when there is no fix.
bool PrintPose(long long turn, const std::vector<beams::Detection>& detections) {
  std::vector<beams::BearingObservation> observations;
  for (const beams::Detection& d : detections) {
    beams::BearingObservation o;
    o.beacon = d.id;
    o.beacon_m = kBeacons[static_cast<size_t>(d.id)].pos_m;
    o.bearing_rad = d.phi_b_rad;
    o.variance_rad2 = beams::DegToRad(kBearingSigmaDeg) * beams::DegToRad(kBearingSigmaDeg);
    observations.push_back(o);
  }
  const beams::PoseEstimate e = beams::EstimatePose(observations);
  if (!e.ok()) return false;
  std::printf("%lld,%.4f,%.4f,%.3f,%d\n", turn, e.pose.pos_m.x(), e.pose.pos_m.y(),
              beams::RadToDeg(e.pose.heading_rad), e.used);
  std::fflush(stdout);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CAPTURE.csv|-\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1];
  std::ifstream file;
  if (path != "-") {
    file.open(path, std::ios::binary);
    if (!file) {
      std::fprintf(stderr, "%s: cannot read the capture file\n", path.c_str());
      return 2;
    }
  }
  beams::CaptureReader reader(path == "-" ? std::cin : file, path);

  beams::DecoderDef def;  // the timer of section IV-B, 30.8 us bits, 4-bit timeout
  for (const Beacon& b : kBeacons) def.codes.push_back(beams::FamilyCode(b.code, 5));
  std::string why;
  if (!def.Validate(&why)) {
    std::fprintf(stderr, "decoder: %s\n", why.c_str());
    return 2;
  }
  beams::Decoder decoder(def);

  std::printf("turn,x_m,y_m,heading_deg,bearings\n");
  long long turn = -1;
  std::vector<beams::Detection> detections, of_turn;
  auto take = [&] {
    for (const beams::Detection& d : detections) {
      if (d.status != beams::DetectionStatus::kAccepted) continue;
      const long long t = (d.tick_r + d.tick_f) / 2 / def.steps_per_turn;
      if (t != turn && !of_turn.empty()) PrintPose(turn, of_turn);
      if (t != turn) of_turn.clear();
      turn = t;
      of_turn.push_back(d);
    }
    detections.clear();
  };
  beams::Edge edge;
  while (reader.Next(&edge)) {
    decoder.Push(edge, &detections);
    take();
  }
  if (!reader.error().empty()) {
    std::fprintf(stderr, "%s\n", reader.error().c_str());
    return 2;
  }
  decoder.Flush(&detections);
  take();
  if (!of_turn.empty()) PrintPose(turn, of_turn);
  return 0;
}
