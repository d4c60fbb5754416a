#include "workbench/tune/session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "engine/placement.h"
#include "engine/onboard/units.h"
#include "workbench/render/image.h"
#include "workbench/tune/scene_patch.h"

namespace beams::tune {

namespace {

using Eigen::Vector2d;

Vector2d NearestOnSegment(const Vector2d& a, const Vector2d& b, const Vector2d& p) {
  const Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return a + t * d;
}

// the band between the table grown by `inner` and by `outer` (Chebyshev distance to the
// border in [inner, outer], outside the table).
Vector2d NearestInBand(const TableDef& t, double inner, double outer, const Vector2d& p) {
  Vector2d q(std::clamp(p.x(), -outer, t.width_m + outer), std::clamp(p.y(), -outer, t.height_m + outer));
  const bool inside_inner = q.x() > -inner && q.x() < t.width_m + inner && q.y() > -inner && q.y() < t.height_m + inner;
  if (!inside_inner) return q;
  // to the nearest side of the inner rectangle.
  const double to_left = q.x() + inner, to_right = t.width_m + inner - q.x();
  const double to_bottom = q.y() + inner, to_top = t.height_m + inner - q.y();
  const double m = std::min({to_left, to_right, to_bottom, to_top});
  if (m == to_left) q.x() = -inner;
  else if (m == to_right) q.x() = t.width_m + inner;
  else if (m == to_bottom) q.y() = -inner;
  else q.y() = t.height_m + inner;
  return q;
}

// v rounded to 1 / per_unit (division last: 45.2, not 45.200000000000003).
double RoundTo(double v, double per_unit) { return std::round(v * per_unit) / per_unit; }

bool ReadFile(const std::string& path, std::string* text, std::string* why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return *why = path + ": cannot be read", false;
  std::ostringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

Vector2d NearestAllowed(const SceneDef& scene, const Vector2d& p) {
  const PlacementDef& d = scene.placement;
  switch (d.region) {
    case PlacementRegion::kBand: return NearestInBand(scene.table, d.band_inner_m, d.band_outer_m, p);
    case PlacementRegion::kPolygon: {
      if (d.polygon_m.size() < 3 || PointInPolygon(d.polygon_m, p)) return p;
      Vector2d best = p;
      double best_d = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < d.polygon_m.size(); ++k) {
        const Vector2d q = NearestOnSegment(d.polygon_m[k], d.polygon_m[(k + 1) % d.polygon_m.size()], p);
        if ((q - p).norm() < best_d) best_d = (q - p).norm(), best = q;
      }
      return best;
    }
    case PlacementRegion::kCandidates: {
      Vector2d best = p;
      double best_d = std::numeric_limits<double>::infinity();
      for (const Vector2d& c : d.candidates_m)
        if ((c - p).norm() < best_d) best_d = (c - p).norm(), best = c;
      return best;
    }
  }
  return p;
}

Vector2d NearestOnTable(const SceneDef& scene, int robot, const Vector2d& p) {
  const double r = scene.robots[static_cast<size_t>(robot)].radius_m;
  const TableDef& t = scene.table;
  auto clamp = [&](double v, double len) { return 2.0 * r >= len ? 0.5 * len : std::clamp(v, r, len - r); };
  return {clamp(p.x(), t.width_m), clamp(p.y(), t.height_m)};
}

bool Session::Load(const std::string& path, std::string* why) {
  std::string text;
  return ReadFile(path, &text, why) && LoadText(text, path, why);
}

bool Session::LoadText(const std::string& text, const std::string& path, std::string* why) {
  const SceneLoadResult r = ParseScene(text, path);
  if (!r.ok) return *why = r.message, false;
  if (r.scene.beacons.empty()) return *why = path + ": beacons: expected at least one beacon to tune, found none", false;
  path_ = path;
  if (save_path_.empty()) save_path_ = path;
  loaded_ = saved_ = scene_ = r.scene;
  saved_text_ = text;
  saved_text_path_ = path;
  selected_ = 0;
  touched_ = kTouchedAll;
  undo_.clear();
  redo_.clear();
  return true;
}

void Session::Select(int beacon) {
  selected_ = std::clamp(beacon, 0, static_cast<int>(scene_.beacons.size()) - 1);
}

void Session::Begin(const std::string& label) {
  if (group_depth_++ == 0) group_ = {label, scene_};
}

void Session::End() {
  if (group_depth_ == 0 || --group_depth_ > 0) return;
  if (!TuneEdits(group_.before, scene_).empty()) {
    undo_.push_back(std::move(group_));
    redo_.clear();
  }
}

void Session::Apply(unsigned touched) { touched_ |= touched; }

Vector2d Session::MoveBeacon(int beacon, const Vector2d& p_m) {
  const Vector2d exact = NearestAllowed(scene_, p_m);
  Vector2d q(RoundTo(exact.x(), 1.0 / kPositionStepM), RoundTo(exact.y(), 1.0 / kPositionStepM));
  if (!InRegion(scene_, scene_.placement, q)) q = exact;
  BeaconDef& b = scene_.beacons[static_cast<size_t>(beacon)];
  if (b.pos_m == q) return q;
  const bool grouped = in_group();
  if (!grouped) Begin("move " + b.name);
  b.pos_m = q;
  Apply(kTouchedBeacons);
  if (!grouped) End();
  return q;
}

Vector2d Session::MoveRobot(int robot, const Vector2d& p_m) {
  const Vector2d exact = NearestOnTable(scene_, robot, p_m);
  const Vector2d rounded(RoundTo(exact.x(), 1.0 / kPositionStepM), RoundTo(exact.y(), 1.0 / kPositionStepM));
  const Vector2d q = NearestOnTable(scene_, robot, rounded);
  RobotDef& r = scene_.robots[static_cast<size_t>(robot)];
  if (r.pose.pos_m == q) return q;
  const bool grouped = in_group();
  if (!grouped) Begin("move " + r.name);
  r.pose.pos_m = q;
  Apply(kTouchedRobots);
  if (!grouped) End();
  return q;
}

double Session::TurnRobot(int robot, double heading_rad) {
  double deg = RoundTo(RadToDeg(WrapPi(heading_rad)), 1.0 / kHeadingStepDeg);
  if (deg >= 180.0) deg -= 360.0;
  const double h = DegToRad(deg);
  RobotDef& r = scene_.robots[static_cast<size_t>(robot)];
  if (r.pose.heading_rad == h) return h;
  const bool grouped = in_group();
  if (!grouped) Begin("turn " + r.name);
  r.pose.heading_rad = h;
  Apply(kTouchedRobots);
  if (!grouped) End();
  return h;
}

int Session::CodeOwner(int beacon, int code_index) const {
  const Code code = FamilyCode(code_index, scene_.sensor.code_family_size);
  for (size_t k = 0; k < scene_.beacons.size(); ++k)
    if (static_cast<int>(k) != beacon && SameInLoop(scene_.beacons[k].code, code)) return static_cast<int>(k);
  return -1;
}

int Session::SetCode(int beacon, int code_index) {
  const int nc = scene_.sensor.code_family_size;
  const int i = std::clamp(code_index, 1, nc);
  BeaconDef& b = scene_.beacons[static_cast<size_t>(beacon)];
  if (b.code_index == i || CodeOwner(beacon, i) >= 0) return b.code_index;
  const bool grouped = in_group();
  if (!grouped) Begin("code of " + b.name);
  b.code_index = i;
  b.code = FamilyCode(i, nc);
  Apply(kTouchedOptics);
  if (!grouped) End();
  return i;
}

double Session::SetPower(int beacon, double power_w) {
  const double p = std::clamp(RoundTo(power_w, 1e4), kMinPowerW, kMaxPowerW);
  BeaconDef& b = scene_.beacons[static_cast<size_t>(beacon)];
  if (b.power_w == p) return p;
  const bool grouped = in_group();
  if (!grouped) Begin("power of " + b.name);
  b.power_w = p;
  Apply(kTouchedOptics);
  if (!grouped) End();
  return p;
}

double Session::SetLens(double lens_area_m2) {
  const double s = std::clamp(RoundTo(lens_area_m2, 1e7), kMinLensM2, kMaxLensM2);
  if (scene_.sensor.lens_area_m2 == s) return s;
  const bool grouped = in_group();
  if (!grouped) Begin("lens area");
  scene_.sensor.lens_area_m2 = s;
  Apply(kTouchedOptics);
  if (!grouped) End();
  return s;
}

void Session::PlaceBeacons(const std::vector<Vector2d>& beacons_m) {
  const bool grouped = in_group();
  if (!grouped) Begin("place beacons");
  for (size_t b = 0; b < beacons_m.size() && b < scene_.beacons.size(); ++b) scene_.beacons[b].pos_m = beacons_m[b];
  Apply(kTouchedBeacons);
  if (!grouped) End();
}

void Session::Restore(const SceneDef& scene) {
  unsigned touched = kTouchedNone;
  for (const FieldEdit& e : TuneEdits(scene_, scene))
    touched |= e.path[0] == "robots" ? kTouchedRobots
               : e.path[0] == "sensor" || e.path.back() == "code" || e.path.back() == "power_mw" ? kTouchedOptics
                                                                                                 : kTouchedBeacons;
  scene_ = scene;
  Apply(touched);
}

bool Session::Undo() {
  if (undo_.empty() || in_group()) return false;
  Step s = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back({s.label, scene_});
  Restore(s.before);
  return true;
}

bool Session::Redo() {
  if (redo_.empty() || in_group()) return false;
  Step s = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back({s.label, scene_});
  Restore(s.before);
  return true;
}

void Session::Reset() {
  if (in_group() || TuneEdits(scene_, loaded_).empty()) return;
  undo_.push_back({"reset", scene_});
  redo_.clear();
  Restore(loaded_);
}

bool Session::dirty() const { return !TuneEdits(saved_, scene_).empty(); }

unsigned Session::TakeTouched() {
  const unsigned t = touched_;
  touched_ = kTouchedNone;
  return t;
}

bool Session::Save(std::string* message) {
  SaveText out;
  std::string why;
  if (!SceneSaveText(saved_text_, saved_, scene_, save_path_, &out, &why, saved_text_path_)) return *message = why, false;
  if (!render::WriteBytesAtomically(save_path_, out.text, &why)) return *message = why, false;
  saved_ = scene_;
  saved_text_ = out.text;
  saved_text_path_ = save_path_;
  *message = "saved " + BaseName(save_path_) + save_note_ + (out.kept_layout ? "" : " (" + out.note + ")");
  return true;
}

std::string Session::RecoveryPath() const {
  std::string stem = save_path_;
  if (stem.size() > 5 && stem.ends_with(".json")) stem.resize(stem.size() - 5);
  return stem + ".recovery.json";
}

std::string Session::FallbackRecoveryPath() const {
  const std::filesystem::path name = std::filesystem::path(RecoveryPath()).filename();
  return (std::filesystem::path(path_).parent_path() / name).string();
}

bool Session::WriteRecovery(std::string* message) {
  SaveText out;
  std::string why, note;
  const std::string first = RecoveryPath();
  if (!SceneSaveText(saved_text_, saved_, scene_, first, &out, &why, saved_text_path_)) {
    out.text = SceneToJson(scene_);
    note = " (written field by field: " + why + ")";
  }
  std::string path = first;
  if (!render::WriteBytesAtomically(path, out.text, &why)) {
    const std::string first_why = why;
    path = FallbackRecoveryPath();
    if (path == first || !render::WriteBytesAtomically(path, out.text, &why))
      return *message = "the unsaved changes could not be kept: " + first_why, false;
  }
  recovery_written_ = path;
  *message = "unsaved changes kept in " + path + " (load it with beams tune, or move it over " + save_path_ + ")" + note;
  return true;
}

}  // namespace beams::tune
