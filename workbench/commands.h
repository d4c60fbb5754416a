// The subcommands of `beams`, one registration function per file (cmd_<name>.cpp).
#pragma once

#include <CLI/CLI.hpp>

namespace beams::cli {

void RegisterSimulate(CLI::App& app);
void RegisterDecode(CLI::App& app);
void RegisterStudy(CLI::App& app);
void RegisterCodes(CLI::App& app);
void RegisterRender(CLI::App& app);
void RegisterScene(CLI::App& app);
void RegisterSnapshot(CLI::App& app);
void RegisterTriangulate(CLI::App& app);
void RegisterLocate(CLI::App& app);
void RegisterMap(CLI::App& app);
void RegisterOptimize(CLI::App& app);
void RegisterTrack(CLI::App& app);
void RegisterTune(CLI::App& app);
void RegisterCalibrate(CLI::App& app);

}  // namespace beams::cli
