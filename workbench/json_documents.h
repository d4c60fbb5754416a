// The JSON documents of `beams locate` and `beams track` (--format json), as text, for the
// commands and for the Python module (python/beams_module.cpp), which hands them out as
// dicts: one writer, the same numbers everywhere. Full precision, null when a value does
// not exist (engine/number_format.h FormatJson).
#pragma once

#include <string>

#include "engine/pose.h"
#include "engine/simulate.h"
#include "engine/track.h"

namespace beams::cli {

// one JSON Lines record of `beams locate`: a robot's turn, its estimate against the truth
// (`bearings`: the turn's accepted bearings), no newline.
std::string LocateJson(const SceneDef& scene, const TurnRecord& rec, const PoseEstimate& e, int bearings);

// the whole `beams track --format json` document: per-turn records, per-robot and overall
// summaries, with a final newline.
std::string TrackJson(const SceneDef& scene, const TrackResult& r);

}  // namespace beams::cli
