// `beams`'s side of the drawing module (drawing.h): find libbeams_draw.so, open it, check
// that it was built with this executable's interface.
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "workbench/cli_common.h"
#include "workbench/drawing/drawing.h"

#ifndef BEAMS_DRAWING_INSTALL_RELDIR
#error "BEAMS_DRAWING_INSTALL_RELDIR: the module's folder relative to the executable's, set by CMake"
#endif

namespace beams::cli {

namespace {

constexpr const char* kModuleFile = "libbeams_draw.so";

// the host's own places (SetDrawingModuleCandidates), empty for `beams`.
std::vector<std::string>& HostCandidates() {
  static std::vector<std::string> paths;
  return paths;
}

// where to look, in order.
std::vector<std::string> Candidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("BEAMS_DRAWING_MODULE"); env && *env) {
    out.push_back(env);
    return out;
  }
  if (!HostCandidates().empty()) return HostCandidates();
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return out;
  const std::filesystem::path dir = exe.parent_path();
  out.push_back((dir / kModuleFile).string());
  out.push_back((dir / BEAMS_DRAWING_INSTALL_RELDIR / kModuleFile).lexically_normal().string());
  return out;
}

const DrawingModule& Open() {
  std::string tried;
  for (const std::string& path : Candidates()) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    // RTLD_LOCAL: VTK, GL and the module's GLX shim stay out of the global scope.
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw RuntimeFailure("the drawing module " + path + " cannot be loaded: " + ::dlerror());
    using Entry = const DrawingModule* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "beams_drawing_module"));
    const DrawingModule* module = entry ? entry() : nullptr;
    bool same = module && module->abi == kDrawingAbi;
    for (size_t k = 0; same && k < 3; ++k) same = module->sizes[k] == kDrawingSizes[k];
    if (!same)
      throw RuntimeFailure("the drawing module " + path +
                           " was built from another version of beams; rebuild or reinstall both together");
    return *module;
  }
  throw RuntimeFailure("this command draws, and the drawing module " + std::string(kModuleFile) +
                       " was not found (looked for " + tried +
                       "); rebuild, reinstall, or point BEAMS_DRAWING_MODULE at the file");
}

}  // namespace

void SetDrawingModuleCandidates(std::vector<std::string> paths) { HostCandidates() = std::move(paths); }

const DrawingModule& Drawing() {
  static const DrawingModule& module = Open();
  return module;
}

}  // namespace beams::cli
