// The interaction model of `beams tune`: the scene being edited, the
// selected beacon, an undo/redo stack of edit groups, the dirty flag, and every edit a
// person can make — move a beacon (kept inside the allowed region of the placement
// section, engine/placement.h), move and turn a robot (kept on the table), change a
// beacon's code and LED power, the lens area (paper section V-B: range d ∝ sqrt(S Pe)) —
// plus save (the file patched in place, workbench/tune/scene_patch.h, written atomically)
// and the recovery copy kept when the window closes with unsaved changes. No VTK here:
// the view (workbench/tune/tune_view.h) turns widget and key events into these calls.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/scene.h"

namespace beams::tune {

// what changed since the last look (drives the incremental recompute).
enum Touched : unsigned {
  kTouchedNone = 0,
  kTouchedBeacons = 1,  // a beacon moved
  kTouchedRobots = 2,   // a robot moved or turned
  kTouchedOptics = 4,   // a code, an LED power or the lens changed
  kTouchedAll = 7,
};

// limits of the edits (values outside are clamped).
inline constexpr double kMinPowerW = 1e-3;      // 1 mW
inline constexpr double kMaxPowerW = 1.0;       // 1000 mW
inline constexpr double kMinLensM2 = 1e-6;      // 1 mm2
inline constexpr double kMaxLensM2 = 5000e-6;   // 5000 mm2 (an 80 mm lens)
// positions and headings are rounded so saved files stay readable.
inline constexpr double kPositionStepM = 1e-4;  // 0.1 mm
inline constexpr double kHeadingStepDeg = 0.1;

// the nearest point of the scene's allowed region (placement section: band, polygon or
// candidate spots) to p.
Eigen::Vector2d NearestAllowed(const SceneDef& scene, const Eigen::Vector2d& p);
// the nearest robot centre to p that keeps robot r's footprint on the table.
Eigen::Vector2d NearestOnTable(const SceneDef& scene, int robot, const Eigen::Vector2d& p);

class Session {
 public:
  // read and parse a scene file; false and *why (the loader's message) on failure.
  bool Load(const std::string& path, std::string* why);
  // the same from text already read (`path` is where it came from and where it saves).
  bool LoadText(const std::string& text, const std::string& path, std::string* why);

  const SceneDef& scene() const { return scene_; }
  const SceneDef& loaded() const { return loaded_; }
  const std::string& path() const { return path_; }
  // where save writes (default: the scene file itself).
  const std::string& save_path() const { return save_path_; }
  void set_save_path(const std::string& path) { save_path_ = path; }
  // added to the message of every save ("(a copy: the shipped scene is left as it is)").
  void set_save_note(const std::string& note) { save_note_ = note; }

  int selected() const { return selected_; }
  void Select(int beacon);  // clamped to the beacons

  // edits between Begin and End form one undo step (a drag, an animation); an edit
  // outside a group is a step of its own. Steps that change nothing are not kept.
  void Begin(const std::string& label);
  void End();
  bool in_group() const { return group_depth_ > 0; }

  // the edits; each keeps its value within the limits and returns what it stored.
  Eigen::Vector2d MoveBeacon(int beacon, const Eigen::Vector2d& p_m);
  Eigen::Vector2d MoveRobot(int robot, const Eigen::Vector2d& p_m);
  double TurnRobot(int robot, double heading_rad);
  // 1..Nc of the family; a code another beacon emits is refused (the scene would not
  // load: codes must be told apart in a loop), the current one is kept and returned.
  int SetCode(int beacon, int code_index);
  // the beacon that emits family code `code_index` in a loop, or -1 (`beacon` left out).
  int CodeOwner(int beacon, int code_index) const;
  double SetPower(int beacon, double power_w);
  double SetLens(double lens_area_m2);
  // every beacon at once, unconstrained (the optimizer's answer, its animation).
  void PlaceBeacons(const std::vector<Eigen::Vector2d>& beacons_m);

  bool Undo();
  bool Redo();
  // back to the scene as loaded (one undo step).
  void Reset();
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  // "move B2", "power of B1", ... of the step Undo / Redo would take back.
  std::string undo_label() const { return undo_.empty() ? "" : undo_.back().label; }
  std::string redo_label() const { return redo_.empty() ? "" : redo_.back().label; }

  // unsaved changes (the scene differs from the last saved or loaded one).
  bool dirty() const;
  // what changed since the last call.
  unsigned TakeTouched();

  // write the scene to save_path() atomically (the file patched in place); false and
  // *message on failure, else *message says what was written (and what the fallback lost).
  bool Save(std::string* message);
  // "<save path without .json>.recovery.json".
  std::string RecoveryPath() const;
  // the same name next to the scene file, where the recovery goes when the save path's
  // folder cannot be written.
  std::string FallbackRecoveryPath() const;
  // the unsaved scene to RecoveryPath() (else FallbackRecoveryPath()), atomically: the file
  // patched like Save, or, if the scene would not load back, every field (SceneToJson) so
  // that nothing is lost; *message names the file.
  bool WriteRecovery(std::string* message);
  // where the last WriteRecovery wrote (empty before).
  const std::string& recovery_written() const { return recovery_written_; }

 private:
  struct Step {
    std::string label;
    SceneDef before;
  };
  void Apply(unsigned touched);  // an edit happened
  void Restore(const SceneDef& scene);

  std::string path_, save_path_, save_note_, recovery_written_;
  SceneDef loaded_;       // as loaded (reset)
  SceneDef saved_;        // as last written (dirty flag, the text below holds it)
  std::string saved_text_;
  std::string saved_text_path_;  // where saved_text_ is (its relative calibration is from there)
  SceneDef scene_;
  int selected_ = 0;
  unsigned touched_ = kTouchedAll;
  int group_depth_ = 0;
  Step group_;
  std::vector<Step> undo_, redo_;
};

}  // namespace beams::tune
