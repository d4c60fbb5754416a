// `beams render`: one scene to a PNG on the off-screen path (docs/rendering.md), written
// atomically, or with --compare two placements and their difference; the scene's "render"
// section gives the defaults, options override them. The options are parsed here; the
// drawing runs in the drawing module (drawing/drawing.h).
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/drawing/drawing.h"
#include "workbench/render/layers.h"
#include "workbench/watch.h"

namespace beams::cli {

void RegisterRender(CLI::App& app) {
  AddCommand(app, "render", "render a scene to a PNG image, off-screen (no display needed)", [](CLI::App* cmd) {
    auto opt = std::make_shared<RenderCommand>();
    auto watch = std::make_shared<bool>(false);
    cmd->add_option("scene", opt->scene_path, "scene file (JSON, see docs/scene-format.md)")->required();
    cmd->add_option("-o,--output", opt->out_path, "output PNG file (written atomically); or --frames DIR");
    cmd->add_option("--size", opt->size, "image size WIDTHxHEIGHT in pixels (default: the scene's, else 1600x1100)");
    std::string names;
    for (const std::string& n : render::LayerNames()) names += (names.empty() ? "" : ", ") + n;
    cmd->add_option("--layers", opt->layers,
                    "layers to draw, comma-separated: " + names +
                        ", all, none; +name adds to the scene's set, -name removes (write --layers=-fov)")
        ->delimiter(',');
    cmd->add_option("--turns", opt->turns, "turns simulated for windows, rays and the Monte Carlo scatter")
        ->check(CLI::Range(1, 100000));
    cmd->add_option("--seed", opt->seed, "random seed (overrides the scene's seed)");
    cmd->add_flag("--watch", *watch, "render again whenever the scene file changes (Ctrl-C stops)");
    cmd->add_option("--time", opt->time_s, "scene time drawn, s (robots on trajectories; default: the end of the run)")
        ->check(CLI::Range(0.0, 1e5));
    cmd->add_option("--frames", opt->frames_dir, "write a numbered frame sequence of the run to this folder");
    cmd->add_option("--heatmap-range", opt->heatmap_range,
                    "fixed heatmap colour scale MIN_MM,MAX_MM (default: the scene's render.heatmap_range_mm, else "
                    "each map's own); log when MIN_MM > 0 and MAX_MM > 20 MIN_MM");
    cmd->add_flag("--transparent", opt->transparent, "leave the background transparent (default: opaque)");
    cmd->add_option("--compare", opt->compare_path,
                    "a second scene B: draw the precision maps of both side by side on one colour scale (the scene's "
                    "or --heatmap-range, else chosen from both) and their difference B - A");
    cmd->add_option("--fps", opt->fps, "frames per second of scene time for --frames (default 2)")->check(CLI::Range(0.01, 100.0));
    return [opt, watch] {
      const auto once = [opt] { return Drawing().render(*opt); };
      return *watch ? WatchFile(opt->scene_path, once) : once();
    };
  });
}

}  // namespace beams::cli
