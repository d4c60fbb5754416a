// What one scene image shows, as engine values (docs/design.md "Rendering": the scene layer
// has no physics of its own). BuildSceneFrame runs the engine: RobotRun turns per robot
// (sweep + decoder, engine/simulate.h), a pose estimate per turn from its accepted bearings
// (the Monte Carlo scatter, engine/pose.h), the predicted k-sigma error ellipse at the true
// pose, and the precision map over the table (engine/precision_map.h). The layers only
// draw these values.
#pragma once

#include <string>
#include <vector>

#include "engine/pose.h"
#include "engine/precision_map.h"
#include "engine/scene.h"
#include "engine/simulate.h"
#include "workbench/render/motion_layers.h"

namespace beams::render {

struct FrameOptions {
  int turns = 20;                // simulated turns per robot
  bool estimates = true;         // a pose estimate per turn (scatter) and the ellipse
  bool precision_map = false;    // the heatmap (the costliest part)
  double ellipse_k_sigma = 3.0;  // drawn ellipses, in sigmas

  bool Validate(std::string* why) const;
};

struct RobotFrame {
  int robot = 0;
  std::vector<TurnRecord> turns;       // turn 0..turns-1 at the robot's pose
  std::vector<PoseEstimate> estimates;  // one per turn with >= 3 accepted bearings
  int failed_estimates = 0;             // turns whose bearings gave no fix
  bool has_ellipse = false;             // the predicted ellipse at the true pose
  ErrorEllipse ellipse;                 // k-sigma, FrameOptions::ellipse_k_sigma
  PoseStatus predicted_status = PoseStatus::kOk;
  std::vector<BeaconView> views;        // every beacon as seen from the true pose
};

struct SceneFrame {
  SceneDef scene;
  FrameOptions options;
  std::vector<RobotFrame> robots;  // one per scene robot
  bool has_map = false;
  PrecisionMap map;
  MotionOverlay motion;  // the motion layers' data (motion_layers.h), set by the caller
};

// run the engine for the image; the scene's seed drives every random draw.
SceneFrame BuildSceneFrame(const SceneDef& scene, const FrameOptions& options);

// the frame options a scene's "render" section asks for.
FrameOptions FrameOptionsFrom(const SceneDef& scene);

}  // namespace beams::render
