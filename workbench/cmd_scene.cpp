// `beams scene check SCENE`: the checks of engine/scene_check.h (docs/scene-format.md
// "Checks"), one line per warning on stdout; exit 0 clean, 1 with warnings, 2 bad input.
#include "engine/scene_check.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"

namespace beams::cli {

namespace {

int RunSceneCheck(const std::string& path) {
  const SceneLoadResult r = LoadScene(path);
  if (!r.ok) throw InputError(r.message);
  const std::vector<SceneWarning> warnings = CheckScene(r.scene);
  std::string out;
  for (const SceneWarning& w : warnings) out += WarningLine(path, w) + "\n";
  if (warnings.empty()) out = path + ": no warnings\n";
  WriteStdout(out);
  return warnings.empty() ? kExitOk : kExitFailure;
}

}  // namespace

void RegisterScene(CLI::App& app) {
  AddCommand(app, "scene", "look at a scene file: `scene check SCENE` lints it (exit 0 clean, 1 warnings, 2 bad input)",
             [](CLI::App* cmd) {
               cmd->require_subcommand(1);
               auto path = std::make_shared<std::string>();
               CLI::App* check = cmd->add_subcommand(
                   "check", "units off by 1000, objects off the table, beacons out of range, windows that merge");
               check->add_option("scene", *path, "scene file (JSON, see docs/scene-format.md)")->required();
               return [path] { return RunSceneCheck(*path); };
             });
}

}  // namespace beams::cli
