// The motion layers of a scene image: every robot's true trajectory and the
// estimated ones of the three positioning methods (engine/track.h) up to the frame's
// instant, the occlusion shadows the robots' footprints cast, and the light paths of the
// ghost beacons a shiny segment shows (engine/sweep.h). The data is engine values
// (MotionOverlay, in the SceneFrame); the drawing is VTK through draw.h's View.
#pragma once

#include <memory>
#include <vector>

#include "engine/scene.h"
#include "engine/track.h"

namespace beams::render {

class View;

// what the motion layers draw: the track of the whole run and the instant of the frame.
struct MotionOverlay {
  std::shared_ptr<const TrackResult> track;  // null: nothing to draw
  double time_s = 0.0;
  bool has() const { return track != nullptr; }
};

// one legend line of the motion layers (kinds in the order of the scene legend's).
struct MotionLegend {
  enum Kind { kLine, kDashed, kFill, kSquare, kDot } kind;
  double r, g, b;
  const char* text;
};
std::vector<MotionLegend> MotionLegendEntries(bool trajectories, bool shadows, bool ghosts);

// the scene with every robot moved to its trajectory's pose at `time_s` (the other layers
// then draw the robots, windows and rays of that instant).
SceneDef SceneAtInstant(const SceneDef& scene, double time_s);

// the track of the whole run, for the motion layers (engine/track.h Track with every turn).
std::shared_ptr<const TrackResult> TrackForImages(const SceneDef& scene);

// true paths (solid) and estimated ones: raw (squares), compensated (line), EKF (line).
void DrawTrajectories(View& v, const SceneDef& scene, const MotionOverlay& motion, double scale, double z);
// the wedge behind each robot's footprint as seen from every other robot, and the beacon
// lines of sight that a footprint blocks at the frame's instant (dashed).
void DrawShadows(View& v, const SceneDef& scene, const MotionOverlay& motion, double scale, double z);
// each ghost's light path (robot -> reflector -> beacon) and its apparent ray; red when the
// decoder took it for the beacon in the frame's turn, grey otherwise.
void DrawGhostRays(View& v, const SceneDef& scene, const MotionOverlay& motion, double scale, double z);

}  // namespace beams::render
