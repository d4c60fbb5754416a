// `beams`: the command-line workbench for BeAMS (see README.md and docs/).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "workbench/cli_common.h"
#include "workbench/commands.h"

int main(int argc, char** argv) {
  using namespace beams::cli;
  CLI::App app{"beams: simulate, decode, position and render the BeAMS beacon angle sensor"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "beams 0.1.0");
  RegisterSimulate(app);
  RegisterDecode(app);
  RegisterStudy(app);
  RegisterCodes(app);
  RegisterRender(app);
  RegisterSnapshot(app);
  RegisterTriangulate(app);
  RegisterLocate(app);
  RegisterMap(app);
  RegisterOptimize(app);
  RegisterTrack(app);
  RegisterTune(app);
  InstallInterruptHandler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  return RunReportingErrors([&app] { return RunSelected(app); });
}
