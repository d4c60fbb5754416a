// Replays every file under the given folders through a fuzz target's entry point, so the
// committed corpora (tests/fuzz/corpus/) and every crash found (tests/fuzz/regressions/)
// run in the normal suite. A folder that is missing, or a corpus folder with no input,
// fails: a renamed or deleted corpus must not pass silently.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [MORE_DIRS...]\n", argv[0]);
    return 1;
  }
  int files = 0;
  for (int a = 1; a < argc; ++a) {
    if (!std::filesystem::is_directory(argv[a])) {
      std::fprintf(stderr, "%s: expected a folder of fuzz inputs, found none\n", argv[a]);
      return 1;
    }
    int here = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(argv[a])) {
      if (!entry.is_regular_file() || entry.path().filename() == ".keep") continue;
      std::ifstream in(entry.path(), std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
      ++here;
    }
    // the first folder is the corpus: it must hold inputs (regressions may be empty).
    if (a == 1 && here == 0) {
      std::fprintf(stderr, "%s: expected fuzz inputs, found an empty folder\n", argv[a]);
      return 1;
    }
    files += here;
  }
  std::printf("replayed %d inputs\n", files);
  return 0;
}
