#include "workbench/watch.h"

#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "workbench/cli_common.h"

namespace beams::cli {

namespace {

// what tells that the file changed; all zero when it is missing.
struct Stamp {
  long long size = 0, mtime_ns = 0, inode = 0;
  bool operator==(const Stamp&) const = default;
};

Stamp Look(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return {static_cast<long long>(st.st_size), static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec,
          static_cast<long long>(st.st_ino)};
}

}  // namespace

int WatchFile(const std::string& path, const std::function<int()>& once) {
  Stamp seen = Look(path);
  RunReportingErrors(once);
  std::fprintf(stderr, "beams: watching %s for changes (Ctrl-C stops)\n", path.c_str());
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(kWatchPollMs));
    const Stamp now = Look(path);
    if (now == seen) continue;
    // an editor may still be writing: wait until the file holds still for one poll.
    std::this_thread::sleep_for(std::chrono::milliseconds(kWatchPollMs));
    const Stamp settled = Look(path);
    if (!(settled == now)) continue;
    seen = settled;
    if (settled == Stamp{}) {
      std::fprintf(stderr, "beams: %s is gone; still watching\n", path.c_str());
      continue;
    }
    RunReportingErrors(once);
    std::fflush(stdout);
  }
}

}  // namespace beams::cli
