// `beams`: the command-line workbench for BeAMS (see README.md and docs/).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/progress.h"

int main(int argc, char** argv) {
  using namespace beams::cli;
  CLI::App app{"beams: simulate, decode, position and render the BeAMS beacon angle sensor"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "beams 0.1.0");
  // --quiet is accepted before or after the subcommand (fallthrough, set before they exist).
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "no progress and no warnings on stderr (long commands show progress after 2 s)");
  app.fallthrough();
  RegisterSimulate(app);
  RegisterDecode(app);
  RegisterStudy(app);
  RegisterCalibrate(app);
  RegisterCodes(app);
  RegisterRender(app);
  RegisterScene(app);
  RegisterSnapshot(app);
  RegisterTriangulate(app);
  RegisterLocate(app);
  RegisterMap(app);
  RegisterOptimize(app);
  RegisterTrack(app);
  RegisterTune(app);
  InstallInterruptHandler();
  // what is still buffered for stdout must reach it too: a full disk is exit code 1.
  auto finish = [](int code) {
    std::string why;
    if (FlushStdout(&why)) return code;
    std::fprintf(stderr, "beams: %s\n", why.c_str());
    return code == kExitOk ? kExitFailure : code;
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return finish(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return finish(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return finish(app.exit(e));
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  SetQuiet(quiet);
  return finish(RunReportingErrors([&app] { return RunSelected(app); }));
}
