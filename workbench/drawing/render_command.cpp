// `beams render` in the drawing module (drawing.h): one scene to a PNG on the off-screen
// path (docs/rendering.md), written atomically, or a numbered frame sequence of a run; the
// scene's "render" section gives the defaults, options override them.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <cstdlib>
#include <regex>

#include <fmt/format.h>

#include "workbench/cli_common.h"
#include "workbench/drawing/commands.h"
#include "engine/number_format.h"
#include "workbench/render/compare_render.h"
#include "workbench/render/image.h"
#include "workbench/render/offscreen.h"
#include "workbench/render/motion_layers.h"
#include "workbench/render/scene_frame.h"
#include "workbench/render/scene_render.h"

namespace beams::cli {

namespace {

// "1600x1100" -> (1600, 1100), or InputError.
void ParseSize(const std::string& text, int* w, int* h) {
  static const std::regex kSize(R"(^\s*([0-9]{1,5})\s*[xX]\s*([0-9]{1,5})\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, kSize))
    throw InputError("--size: expected WIDTHxHEIGHT in pixels (e.g. 1600x1100), found \"" + text + "\"");
  *w = std::stoi(m[1]);
  *h = std::stoi(m[2]);
}

// "2,20" -> a fixed heatmap range, or InputError.
render::HeatmapRange ParseHeatmapRange(const std::string& text) {
  static const std::regex kRange(R"(^\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*$)");
  std::smatch m;
  render::HeatmapRange r;
  std::string why;
  if (std::regex_match(text, m, kRange)) {
    char* end0 = nullptr;
    char* end1 = nullptr;
    const std::string a = m[1], b = m[2];
    r.min_mm = std::strtod(a.c_str(), &end0);
    r.max_mm = std::strtod(b.c_str(), &end1);
    r.set = *end0 == '\0' && *end1 == '\0';
    if (r.set && r.Validate(&why)) return r;
  }
  throw InputError("--heatmap-range: expected MIN_MM,MAX_MM with 0 <= MIN_MM < MAX_MM (e.g. 0,20), found \"" + text + "\"");
}

// the most frames one --frames run writes.
constexpr int kMaxFrames = 100000;

// the frames of a run: frame_00000.png ... one every 1/fps s of scene time.
int RenderFrames(const RenderCommand& opt, const SceneDef& scene, const render::RenderOptions& ro,
                 const render::FrameOptions& fo, const std::shared_ptr<const TrackResult>& track) {
  if (!track) throw InputError("--frames: expected a scene whose robots have trajectories, found none in " + opt.scene_path);
  // frame_00000 .. frame_99999: the names sort in time order.
  const double frames = std::floor(track->duration_s * opt.fps + 1e-9) + 1.0;
  if (frames > kMaxFrames)
    throw InputError(fmt::format("--fps: expected at most {} frames, found {:.0f} ({} s of run at {} frames per second)",
                                 kMaxFrames, frames, track->duration_s, opt.fps));
  std::error_code ec;
  std::filesystem::create_directories(opt.frames_dir, ec);
  if (ec || !std::filesystem::is_directory(opt.frames_dir))
    throw InputError("--frames: expected a folder that can be created, found \"" + opt.frames_dir + "\"");
  const int count = static_cast<int>(frames);
  render::SceneRenderer renderer;
  std::string why;
  for (int k = 0; k < count; ++k) {
    const double t = k / opt.fps;
    render::SceneFrame frame = render::BuildSceneFrame(render::SceneAtInstant(scene, t), fo);
    frame.motion = render::MotionOverlay{track, t};
    render::RgbaImage image;
    if (!renderer.Render(frame, ro, &image, &why)) throw RuntimeFailure("render: " + why);
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%05d.png", k);
    WriteFileAtomically(opt.frames_dir + name, render::EncodePng(image));
    SetProgress("beams render: " + std::to_string(k + 1) + " of " + std::to_string(count) + " frames written");
  }
  std::printf("beams render: wrote %d frames to %s (%dx%d, %g frames per scene second, seed %llu)\n", count,
              opt.frames_dir.c_str(), ro.width_px, ro.height_px, opt.fps, static_cast<unsigned long long>(scene.seed));
  return kExitOk;
}

// a scene and what its command asks of it: the image options, the frame options and the
// tracked run of robots on trajectories (null when none moves).
struct Prepared {
  SceneDef scene;
  render::RenderOptions ro;
  render::FrameOptions fo;
  std::shared_ptr<const TrackResult> track;
};

// the image options of a scene and the command's overrides, or InputError.
render::RenderOptions ImageOptions(const RenderCommand& opt, const SceneDef& scene) {
  render::RenderOptions ro;
  std::string why;
  if (!render::RenderOptionsFrom(scene, &ro, &why)) throw InputError(opt.scene_path + ": render.layers: " + why);
  if (!opt.size.empty()) ParseSize(opt.size, &ro.width_px, &ro.height_px);
  if (!opt.heatmap_range.empty()) ro.heatmap_range = ParseHeatmapRange(opt.heatmap_range);
  ro.transparent = opt.transparent;
  if (!opt.layers.empty() && !render::ParseLayers(opt.layers, ro.layers, &ro.layers, &why))
    throw InputError("--layers: " + why);
  if (!ro.Validate(&why)) throw InputError((opt.size.empty() ? opt.scene_path + ": render." : std::string("--")) + why);
  return ro;
}

Prepared Prepare(const RenderCommand& opt) {
  Prepared p;
  p.scene = LoadSceneOrThrow(opt.scene_path);
  if (opt.seed) p.scene.seed = *opt.seed;
  p.ro = ImageOptions(opt, p.scene);
  p.fo = render::FrameOptionsFrom(p.scene);
  if (opt.turns) p.fo.turns = *opt.turns;
  p.fo.precision_map = p.ro.layers.has(render::Layer::kHeatmap);
  p.fo.estimates = p.ro.layers.has(render::Layer::kEllipses);
  std::string why;
  if (!p.fo.Validate(&why)) throw InputError("--" + why);
  // robots on trajectories: the run is tracked once, each image shows one instant.
  bool moving = false;
  for (const RobotDef& r : p.scene.robots) moving = moving || !r.trajectory.empty();
  if (moving) p.track = render::TrackForImages(p.scene);
  return p;
}

// the one image of a prepared scene, at --time (default: the end of the run).
render::RgbaImage DrawImage(const RenderCommand& opt, const Prepared& p) {
  const double t = opt.time_s ? *opt.time_s : (p.track ? p.track->duration_s : 0.0);
  render::SceneFrame frame = render::BuildSceneFrame(p.track ? render::SceneAtInstant(p.scene, t) : p.scene, p.fo);
  frame.motion = render::MotionOverlay{p.track, t};
  render::SceneRenderer renderer;
  render::RgbaImage image;
  render::RenderStats stats;
  std::string why;
  if (!renderer.Render(frame, p.ro, &image, &why, &stats)) throw RuntimeFailure("render: " + why);
  if (!stats.layout_note.empty() && !opt.quiet) std::fprintf(stderr, "beams render: %s\n", stats.layout_note.c_str());
  return image;
}

// the file name of a path, for titles.
std::string FileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// --compare: the precision maps of two scenes on one scale and their difference
// (workbench/render/compare_render.h).
int RenderCompare(const RenderCommand& opt) {
  if (!opt.frames_dir.empty() || !opt.layers.empty() || opt.time_s)
    throw InputError("--compare: draws the precision maps of two scenes; --frames, --layers and --time do not apply");
  if (opt.out_path.empty()) throw InputError("render --compare: expected -o FILE.png, found none");
  SceneDef a = LoadSceneOrThrow(opt.scene_path);
  SceneDef b = LoadSceneOrThrow(opt.compare_path);
  const render::RenderOptions ro = ImageOptions(opt, a);
  AtomicFile out(opt.out_path);
  // only the maps are drawn: one turn per robot, no estimates.
  auto frame_of = [](const SceneDef& s) {
    render::FrameOptions fo = render::FrameOptionsFrom(s);
    fo.turns = 1;
    fo.estimates = false;
    fo.precision_map = true;
    return render::BuildSceneFrame(s, fo);
  };
  SetProgress("beams render: computing the precision map of " + opt.scene_path);
  const render::SceneFrame fa = frame_of(a);
  SetProgress("beams render: computing the precision map of " + opt.compare_path);
  const render::SceneFrame fb = frame_of(b);
  render::DifferenceMap diff;
  std::string why;
  if (!render::DifferenceOf(fa.map, fb.map, &diff, &why))
    throw InputError("--compare: " + opt.compare_path + " against " + opt.scene_path + ": " + why);
  render::RgbaImage image;
  render::ComparisonStats stats;
  if (!render::RenderComparison(fa, fb, FileName(opt.scene_path), FileName(opt.compare_path), ro, &image, &why, &stats))
    throw RuntimeFailure("render: " + why);
  const std::string png = render::EncodePng(image);
  out.stream().write(png.data(), static_cast<std::streamsize>(png.size()));
  out.Commit();
  if (!opt.quiet)
    std::printf("beams render: wrote %s (%dx%d; A %s, B %s on one scale %s-%s mm; B - A within +-%s mm)\n",
                opt.out_path.c_str(), image.width, image.height, opt.scene_path.c_str(), opt.compare_path.c_str(),
                FormatPrintf("%g", stats.scale.lo_mm).c_str(), FormatPrintf("%g", stats.scale.hi_mm).c_str(),
                FormatPrintf("%g", stats.difference_limit_mm).c_str());
  return kExitOk;
}

}  // namespace

int RunRender(const RenderCommand& opt) {
  if (!opt.compare_path.empty()) return RenderCompare(opt);
  const Prepared p = Prepare(opt);
  if (!opt.frames_dir.empty()) return RenderFrames(opt, p.scene, p.ro, p.fo, p.track);
  if (opt.out_path.empty()) throw InputError("render: expected -o FILE.png or --frames DIR, found neither");
  // the output folder is checked before any work.
  AtomicFile out(opt.out_path);
  const render::RgbaImage image = DrawImage(opt, p);
  const std::string png = render::EncodePng(image);
  out.stream().write(png.data(), static_cast<std::streamsize>(png.size()));
  out.Commit();
  if (!opt.quiet)
    std::printf("beams render: wrote %s (%dx%d, seed %llu, %d turns)\n", opt.out_path.c_str(), image.width, image.height,
                static_cast<unsigned long long>(p.scene.seed), p.fo.turns);
  return kExitOk;
}

void RenderImage(const RenderCommand& opt, render::RgbaImage* image) { *image = DrawImage(opt, Prepare(opt)); }

int RenderPng(const RenderCommand& opt, std::string* png) {
  *png = render::EncodePng(DrawImage(opt, Prepare(opt)));
  return kExitOk;
}

std::string RendererVersionsOrThrow() {
  std::string text, why;
  if (!render::RendererVersions(&text, &why)) throw RuntimeFailure("render: " + why);
  return text;
}

}  // namespace beams::cli
