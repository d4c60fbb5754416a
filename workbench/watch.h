// Watch mode: run a command again whenever a file changes, for tuning a
// scene with an editor and an image viewer (`beams render SCENE -o out.png --watch`). The
// file is polled (size, modification time, inode: editors that save by renaming are seen
// too); a run that fails with bad input prints its message and the watch goes on;
// Ctrl-C stops it (workbench/cli_common.h's interrupt handler).
#pragma once

#include <functional>
#include <string>

namespace beams::cli {

// how often the file is looked at.
inline constexpr int kWatchPollMs = 200;

// run `once` now and after every change of `path`, until interrupted (it never returns).
int WatchFile(const std::string& path, const std::function<int()>& once);

}  // namespace beams::cli
