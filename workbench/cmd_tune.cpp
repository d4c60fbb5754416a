// `beams tune`: tune beacon placement live (docs/workbench.md). The options are parsed
// here; the window, the headless replay and the session run in the drawing module
// (drawing/drawing.h, drawing/tune_command.cpp).
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/drawing/drawing.h"

namespace beams::cli {

void RegisterTune(CLI::App& app) {
  AddCommand(app, "tune", "tune beacon placement live in a window, or replay a script headless (docs/workbench.md)",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<TuneCommand>();
               cmd->add_option("scene", opt->scene_path, "scene file (JSON, see docs/scene-format.md)")->required();
               cmd->add_flag("--headless", opt->headless, "no window: replay --script through the same interactor");
               cmd->add_option("--script", opt->script_path, "the interactions to replay (docs/workbench.md \"Script\")");
               cmd->add_option("-o,--output", opt->out_dir,
                               "folder for snapshots, PNGs and the saved scene (default: PNGs here, saves over SCENE, or to a copy here if SCENE is a shipped scene)");
               cmd->add_option("--save-as", opt->save_as, "where 's' saves (default: SCENE, or DIR/SCENE with -o)");
               cmd->add_option("--width", opt->width_px, "window width in pixels")->check(CLI::Range(kTuneMinWidthPx, kTuneMaxPx));
               cmd->add_option("--height", opt->height_px, "window height in pixels")->check(CLI::Range(kTuneMinHeightPx, kTuneMaxPx));
               return [opt] { return Drawing().tune(*opt); };
             });
}

}  // namespace beams::cli
