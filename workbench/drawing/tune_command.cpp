// `beams tune` in the drawing module (drawing.h; docs/workbench.md). In a desktop session a
// window (workbench/tune/sdl_window.h) shows the off-screen frames; without one,
// --headless --script FILE replays a script through the same interactor and widgets.
// Closing with unsaved changes keeps a recovery copy next to the scene.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "workbench/cli_common.h"
#include "workbench/drawing/commands.h"
#include "workbench/tune/headless.h"
#include "workbench/tune/sdl_window.h"
#include "workbench/tune/tune_view.h"

namespace beams::cli {

static_assert(kTuneMinWidthPx == tune::kMinWindowWidthPx && kTuneMinHeightPx == tune::kMinWindowHeightPx &&
                  kTuneMaxPx == tune::kMaxTuneWindowPx,
              "the command line and the view accept the same window sizes");

namespace {

constexpr const char* kHowHeadless =
    "run it headless instead: beams tune SCENE --headless --script FILE [-o DIR] (the script language is in "
    "docs/workbench.md)";

tune::Script ReadScript(const std::string& path, const SceneDef& scene) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": the script cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  tune::Script script = tune::ParseScript(text.str(), path);
  if (!script.ok) throw InputError(script.message);
  tune::ScriptScene names;
  for (const BeaconDef& b : scene.beacons) names.beacons.push_back(b.name);
  for (const RobotDef& r : scene.robots) names.robots.push_back(r.name);
  names.code_family_size = scene.sensor.code_family_size;
  if (!tune::ResolveScript(names, path, &script)) throw InputError(script.message);
  return script;
}

// a scene of the project's own scenes/ folder (docs and snapshot fixtures): its folder is
// named scenes and sits next to docs/scene-format.md.
bool ShippedScene(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(fs::path(path), ec).parent_path();
  return !ec && dir.filename() == "scenes" && fs::is_regular_file(dir.parent_path() / "docs" / "scene-format.md", ec);
}

// the end of a session: unsaved changes go to the recovery copy.
void KeepUnsaved(tune::Session& session) {
  if (!session.dirty()) return;
  std::string message;
  if (!session.WriteRecovery(&message)) throw RuntimeFailure(message);
  std::printf("beams tune: %s\n", message.c_str());
}

}  // namespace

int RunTune(const TuneCommand& opt) {
  tune::Session session;
  std::string why;
  if (!session.Load(opt.scene_path, &why)) throw InputError(why);
  WarnAboutScene(session.scene(), opt.scene_path);
  tune::ViewOptions vo;
  vo.width_px = opt.width_px;
  vo.height_px = opt.height_px;
  if (!opt.headless && !opt.script_path.empty()) throw InputError("--script replays only with --headless");
  if (opt.headless && opt.script_path.empty()) throw InputError("--headless needs --script FILE (see docs/workbench.md)");
  if (!opt.headless && !tune::HaveDisplay(&why)) throw InputError(why + "; " + kHowHeadless);
  // an unreachable display is found before any work.
  if (!opt.headless && !tune::OpenDisplay(&why)) throw InputError(why + "; " + kHowHeadless);
  // where frames and saves go: -o DIR (checked before any work), else next to the scene.
  const std::string dir = opt.out_dir.empty() ? "." : opt.out_dir;
  if (!opt.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir)) throw InputError("-o " + dir + ": not a folder that can be created");
  }
  vo.png_dir = dir;
  const std::filesystem::path file = std::filesystem::path(opt.scene_path).filename();
  std::string copy_note;
  if (!opt.save_as.empty()) {
    session.set_save_path(opt.save_as);
  } else if (!opt.out_dir.empty()) {
    session.set_save_path((std::filesystem::path(dir) / file).string());
  } else if (ShippedScene(opt.scene_path)) {
    // a shipped scene is never saved over: s writes a copy in the current folder.
    session.set_save_path((std::filesystem::path(".") / (file.stem().string() + "-tuned.json")).string());
    copy_note = " (a copy: " + opt.scene_path + " is a shipped scene and stays as it is)";
    session.set_save_note(copy_note);
  }

  tune::Script script;
  if (opt.headless) script = ReadScript(opt.script_path, session.scene());
  tune::TuneView view(&session, vo);
  if (!view.Init(&why)) throw RuntimeFailure("tune: " + why);
  std::printf("beams tune: %s, %d beacons; saves go to %s%s; view %.1f px/m (1 px = %.2f mm)\n", session.scene().name.c_str(),
              static_cast<int>(session.scene().beacons.size()), session.save_path().c_str(), copy_note.c_str(), view.px_per_m(),
              1e3 / view.px_per_m());
  if (opt.headless) {
    // Ctrl-C stops between two lines: the unsaved changes are kept, exit 130.
    const CatchInterrupt interrupt;
    tune::ReplayResult r = tune::ReplayScript(view, script, opt.script_path, dir, stdout, [] { return Interrupted(); });
    if (!r.ok) throw RuntimeFailure(r.error);
    KeepUnsaved(session);
    return r.interrupted ? ReportInterrupted(std::to_string(r.lines_done) + " script lines done") : kExitOk;
  }
  view.on_message = [](const std::string& m) { std::printf("beams tune: %s\n", m.c_str()); };
  std::fflush(stdout);
  if (!copy_note.empty()) view.Say("saves go to " + session.save_path() + copy_note);
  const tune::WindowEnd end = tune::RunWindow(view, "beams tune - " + session.scene().name, &why);
  KeepUnsaved(session);
  if (end == tune::WindowEnd::kFailed) throw InputError(why + "; " + kHowHeadless);
  return end == tune::WindowEnd::kInterrupted ? ReportInterrupted("the window was closed") : kExitOk;
}

}  // namespace beams::cli
