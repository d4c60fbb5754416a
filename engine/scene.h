// The scene description (docs/design.md "The model"): table, beacons, sensor, robots, seed.
// Plain value structs with documented defaults, the paper's values (sections IV-B, IV-D,
// V-A/B, VII); this is the description (like mjModel), never the state of a run.
// The JSON format is documented field by field in docs/scene-format.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/enum_names.h"
#include "engine/motion_def.h"
#include "engine/onboard/calibration.h"
#include "engine/onboard/code.h"
#include "engine/onboard/geometry.h"
#include "engine/onboard/units.h"

namespace beams {

struct TableDef {
  double width_m = 3.0;   // along x (EUROBOT: 3 m)
  double height_m = 2.0;  // along y (EUROBOT: 2 m)
};

struct BeaconDef {
  std::string name;                      // "B1" ... by default
  Eigen::Vector2d pos_m{0.0, 0.0};       // table frame
  int code_index = 0;                    // 1..Nc in the family C_i, or 0 for a user code
  Code code;                             // the emitted code
  double power_w = 0.1;                  // LED power Pe (100 mW)
  double drift_ppm = 0.0;                // beacon clock error: bit duration * (1 + ppm 1e-6)
};

// the beacon's code as people name it: "C3" for a family code, else the code's own name.
std::string CodeLabel(const BeaconDef& beacon);

// which receiver effects are on (each switchable, section VII-E).
struct ReceiverDef {
  bool and_hypothesis = true;      // bursts shorter than min_burst_fraction * bit are not seen
  double min_burst_fraction = 0.56;
  bool merge_gaps = true;          // gaps shorter than min_gap_s are not seen
  double min_gap_s = 26e-6;        // TSOP7000 minimum gap (IV-D)
  bool natural_noise = true;       // jitter of the window edges (threshold crossings)
  bool edge_jitter = true;         // jitter of every edge inside a window
  bool agc = true;                 // AGC-dependent delays of the first and last edge

  // every effect off: the receiver output is the AND of the emission and the window
  // (section VI-A), the one the closed forms of section VI describe.
  static ReceiverDef Ideal() {
    ReceiverDef r;
    r.and_hypothesis = r.merge_gaps = r.natural_noise = r.edge_jitter = r.agc = false;
    return r;
  }
  bool ideal() const { return !and_hypothesis && !merge_gaps && !natural_noise && !edge_jitter && !agc; }
};

// natural noise: the threshold crossings at the window edges move; the rising one more
// (section VII-E). Sigma scales as (reference_window / max(window, saturation_window))^
// window_exponent: below the saturation window the AGC is at its highest gain and the
// jitter stops growing (docs/model.md "A physical range limit").
// Calibrated on Ck alone (docs/validation.md): std(Phi_b) = 0.0627 deg (var 3.93e-3 deg^2,
// Table II) at the smallest window of the paper's protocol (4 mW at 1 m, 3.29 deg) and
// 0.023 deg at the largest (150 mW, 8.37 deg), section VIII; rise:fall sigma kept at 2:1.
struct NoiseDef {
  double rise_sigma_rad = 0.150 * 3.14159265358979323846 / 180.0;
  double fall_sigma_rad = 0.0752 * 3.14159265358979323846 / 180.0;
  double reference_window_rad = 2.5 * 3.14159265358979323846 / 180.0;
  double window_exponent = 1.07;
  double saturation_window_rad = 3.29 * 3.14159265358979323846 / 180.0;
  double edge_rise_jitter_s = 0.6e-6;  // every interior rising edge
  double edge_fall_jitter_s = 0.3e-6;  // every interior falling edge
};

// AGC: the first and last edges of a window come late; delays scale as
// (reference_window / max(window, saturation_window))^window_exponent (section VII-F): the
// gain, and with it the delay, is bounded (docs/model.md "A physical range limit"). Calibrated on Ck alone
// (docs/validation.md): equal delays keep Ck's Phi_w unbiased (Table II) and make the bias
// of Phi_b vary by 0.23 deg over the paper's windows (3.29-8.37 deg, VII-F).
struct AgcDef {
  double rise_delay_s = 138e-6;
  double fall_delay_s = 138e-6;
  double reference_window_rad = 2.5 * 3.14159265358979323846 / 180.0;
  double window_exponent = 1.0;
  double saturation_window_rad = 3.29 * 3.14159265358979323846 / 180.0;
};

struct SensorDef {
  double timer_hz = 625000.0;         // common timer (IV-B)
  int steps_per_turn = 62400;         // virtual steps = timer ticks per turn (IV-B)
  double bit_s = 30.8e-6;             // bit duration Tb (IV-D)
  int code_family_size = 5;           // Nc of C_i = [1^i 0 1^(2Nc-i) 0] (eq. 6)
  double separation_bits = 4.0;       // decoder timeout between beacons, in bits (IV-D)
  double bit_tolerance = 0.4;         // a duration within +-tol bits of n bits is n bits
  int min_code_hits = 1;              // complete code patterns needed to accept a window
  double min_window_bits = 3.0;       // a window (Phi_w) shorter than this is refused (narrow)
  double grid_sigmas = 5.0;           // interior edges off the bit grid by more edge-jitter sigmas
                                      // (plus a tick) are refused (off_grid); 0: off
  double lens_area_m2 = 113.1e-6;     // 12 mm lens: pi * 6^2 mm^2 (V-B)
  double threshold_w = 18.6e-9;       // receiver power threshold P_th (eq. 4)
  double fov_sigma_rad = 1.43 * 3.14159265358979323846 / 180.0;  // width of P_IR(phi)
  double zero_reference_rad = 0.0;    // turret angle at the optical switch, robot frame
  ReceiverDef receiver;
  NoiseDef noise;
  AgcDef agc;
  // the bias calibration of this receiver (sensor.calibration: a file relative to the scene
  // or inline; engine/onboard/calibration.h); empty when the scene names none.
  Calibration calibration;

  // turret angular speed omega = 2 pi timer_hz / steps_per_turn (10.016 turn/s).
  double omega_rad_per_s() const { return 6.283185307179586476925 * timer_hz / steps_per_turn; }
  double turn_s() const { return steps_per_turn / timer_hz; }
  double tick_s() const { return 1.0 / timer_hz; }
};

struct RobotDef {
  std::string name;
  Pose2 pose;
  double radius_m = 0.15;  // footprint, for drawing and line of sight
  TrajectoryDef trajectory;  // motion from `pose` (engine/trajectory.h); empty: standing
  OdometryDef odometry;      // its wheel odometry (engine/odometry.h)
};

// the model of the code part of a bearing's variance (positioning.bearing_variance,
// engine/statistics.h BearingVariance_rad2); the natural noise is added to either.
enum class BearingVarianceModel {
  kAuto,   // kExact unless the receiver is ideal (ReceiverDef::ideal), then kBound
  kBound,  // p0 phi0^2 / 6 (eq. 22): every burst seen, any window
  kExact,  // the phase average at the beacon's window under the scene's receiver (AND
           // hypothesis), over the spread of the window by the natural noise
};
inline constexpr NamedValue<BearingVarianceModel> kBearingVarianceModelNames[] = {
    {BearingVarianceModel::kAuto, "auto"}, {BearingVarianceModel::kBound, "bound"}, {BearingVarianceModel::kExact, "exact"}};
inline const char* ToString(BearingVarianceModel model) { return NameOf(model, kBearingVarianceModelNames); }

// what is done with the bias of each bearing before the fit (positioning.bias_correction,
// engine/pose.h). Whatever bias is left enters the covariance as a systematic term.
enum class BiasCorrection {
  kModel,        // subtract the receiver model's bias at the distance from a first fit
  kNone,         // keep it: the whole bias is systematic
  kCalibration,  // subtract the calibration's bias at the measured window (sensor.calibration);
                 // the default when the scene names a calibration
};
inline constexpr NamedValue<BiasCorrection> kBiasCorrectionNames[] = {
    {BiasCorrection::kModel, "model"}, {BiasCorrection::kNone, "none"}, {BiasCorrection::kCalibration, "calibration"}};
inline const char* ToString(BiasCorrection c) { return NameOf(c, kBiasCorrectionNames); }

// how positions are predicted and estimated (the "positioning" section, engine/pose.h and
// engine/precision_map.h).
struct PositioningDef {
  double bearing_sigma_rad = 0.0;  // > 0: one sigma for every bearing instead of the model
  BearingVarianceModel bearing_variance = BearingVarianceModel::kAuto;
  BiasCorrection bias_correction = BiasCorrection::kModel;
  double grid_m = 0.01;            // precision map cell
  double threshold_m = 0.005;      // precision map summary: share under this 1-sigma axis
  double singular_sigma_m = 1.0;   // a 1-sigma semi-major axis above this is flagged singular
  double ellipse_k_sigma = 1.0;    // reported error ellipses, in sigmas
  double outlier_gate_sigma = 5.0; // a bearing off by more sigmas than this is rejected
};

enum class PlacementRegion { kBand, kPolygon, kCandidates };
enum class PlacementObjective { kMax, kP95, kMean };
inline constexpr NamedValue<PlacementRegion> kPlacementRegionNames[] = {
    {PlacementRegion::kBand, "band"}, {PlacementRegion::kPolygon, "polygon"}, {PlacementRegion::kCandidates, "candidates"}};
inline constexpr NamedValue<PlacementObjective> kPlacementObjectiveNames[] = {
    {PlacementObjective::kMax, "max"}, {PlacementObjective::kP95, "p95"}, {PlacementObjective::kMean, "mean"}};
inline const char* ToString(PlacementRegion region) { return NameOf(region, kPlacementRegionNames); }
inline const char* ToString(PlacementObjective objective) { return NameOf(objective, kPlacementObjectiveNames); }

// the bearing gap the optimiser keeps beyond the collision limit by default: about ten
// sigmas of a window edge (docs/positioning.md "Placement optimiser").
inline constexpr double kDefaultCollisionMargin_rad = DegToRad(1.0);

// where beacons may go and what to minimise (the "placement" section, engine/placement.h).
struct PlacementDef {
  PlacementRegion region = PlacementRegion::kBand;
  double band_inner_m = 0.022;  // band: points outside the table whose Chebyshev distance
  double band_outer_m = 0.102;  //   to its border is in [inner, outer] (EUROBOT supports)
  std::vector<Eigen::Vector2d> polygon_m;     // kPolygon: a simple polygon, table frame
  std::vector<Eigen::Vector2d> candidates_m;  // kCandidates: the allowed spots
  int beacons = 0;                            // 0: as many as the scene has
  PlacementObjective objective = PlacementObjective::kP95;
  double search_grid_m = 0.05;  // map cell while searching (the result is re-checked finely)
  double collision_margin_rad = kDefaultCollisionMargin_rad;  // bearing gap kept beyond the collision limit (noise room)
};

// how the scene is drawn (the "render" section, workbench/render/ and docs/rendering.md):
// plain data, read by `beams render` and the snapshot suite; the engine ignores it.
struct RenderDef {
  bool snapshot = false;            // rendered and compared by the snapshot suite
  std::vector<std::string> layers;  // layer names, "+name"/"-name" edits the default set
  int width_px = 1600;              // image size
  int height_px = 1100;
  int turns = 20;                   // turns simulated for windows, rays and Monte Carlo
  bool has_turret = false;          // draw the field-of-view cone at turret_rad ...
  double turret_rad = 0.0;          // ... robot frame; else at the first beacon in range
  double ellipse_k_sigma = 3.0;     // drawn ellipses, in sigmas
  bool has_heatmap_range = false;   // a fixed heatmap colour scale, mm ...
  double heatmap_min_mm = 0.0;      // ... 0 <= min < max
  double heatmap_max_mm = 0.0;
};

struct SceneDef {
  std::string name;         // from the file name unless given
  std::string description;  // one line, shown in captions
  uint64_t seed = 1;
  TableDef table;
  SensorDef sensor;
  std::vector<BeaconDef> beacons;
  std::vector<RobotDef> robots;
  PositioningDef positioning;
  PlacementDef placement;
  RenderDef render;
  std::vector<ReflectorDef> reflectors;  // shiny segments: ghost beacons (engine/sweep.h)
  std::vector<IrSourceDef> ir_sources;   // ambient IR: random bursts (engine/sweep.h)
  TrackingDef tracking;                  // `beams track` (engine/track.h)
};

// the EUROBOT default (docs/design.md): 3 m x 2 m table, beacons just outside the table at the
// two corners of the short side x = 0 and the middle of the short side x = 3, one robot.
SceneDef DefaultScene();

// limits that keep every command in bounded memory and time (refused with a message).
inline constexpr size_t kMaxSceneFileBytes = size_t{64} << 20;
inline constexpr size_t kMaxBeacons = 1000;
inline constexpr size_t kMaxRobots = 1000;

struct SceneLoadResult {
  bool ok = false;
  SceneDef scene;
  std::string message;  // "FILE: JSON.PATH: expected ..., found ..." when !ok
};

// parse a scene from JSON text; `source` names the file in messages.
SceneLoadResult ParseScene(std::string_view json_text, std::string_view source);

// read and parse a scene file.
SceneLoadResult LoadScene(const std::string& path);

// the scene as JSON text (every field, defaults included), loadable by ParseScene.
std::string SceneToJson(const SceneDef& scene);

}  // namespace beams
