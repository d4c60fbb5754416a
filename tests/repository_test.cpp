// the repository's own rules, checked on its files (docs/design.md "Layout"): the include
// graph points one way (workbench, python -> engine -> engine/onboard) and has no cycle,
// engine/ names no graphics or CLI header, engine/onboard/ nothing but the standard library,
// Eigen and itself, and no file points outside the tree (a sibling folder, a tracker's
// issue numbers).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = BEAMS_SOURCE_DIR;

// the folders of code, each with the folders its quoted includes may reach (its own always).
const std::map<std::string, std::vector<std::string>> kMayInclude = {
    {"engine/onboard", {}},
    {"engine", {"engine/onboard"}},
    {"workbench/render", {"engine", "engine/onboard"}},
    {"workbench/tune", {"engine", "engine/onboard", "workbench/render"}},
    {"workbench/drawing",
     {"engine", "engine/onboard", "workbench", "workbench/render", "workbench/tune"}},
    {"workbench", {"engine", "engine/onboard", "workbench/drawing", "workbench/render"}},
    {"python", {"engine", "engine/onboard", "workbench", "workbench/drawing"}},
};

struct Include {
  std::string target;  // the file included, relative to the root
  bool angled = false;
  int line = 0;
};

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool IsBuildOutput(const fs::path& relative) {
  const std::string first = relative.begin()->string();
  return first.rfind("build", 0) == 0 || first == ".git" || first == "Testing";
}

// every file under the root that is not build output, relative to the root.
std::vector<fs::path> TreeFiles() {
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(kRoot); it != fs::recursive_directory_iterator();
       ++it) {
    const fs::path relative = fs::relative(it->path(), kRoot);
    if (it->is_directory() && IsBuildOutput(relative)) {
      it.disable_recursion_pending();
    } else if (it->is_regular_file()) {
      files.push_back(relative);
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool IsCode(const fs::path& file) {
  const std::string ext = file.extension().string();
  return ext == ".h" || ext == ".cpp" || ext == ".c";
}

bool IsText(const fs::path& file) {
  static const std::set<std::string> kExtensions = {".h",   ".cpp",  ".c",   ".md",    ".txt",
                                                    ".json", ".sh",  ".py",  ".cmake", ".in",
                                                    ".csv",  ".supp", ".map", ".list",  ".html"};
  const std::string name = file.filename().string();
  return kExtensions.count(file.extension().string()) > 0 || name == "Makefile" ||
         name == "run" || name == "install-deps" || name == "run-fuzzers" ||
         name == "snapshots-update" || name == ".gitignore";
}

// the folder of a code file, as named in kMayInclude ("" when it is in none).
std::string FolderOf(const fs::path& file) {
  const std::string folder = file.parent_path().generic_string();
  return kMayInclude.count(folder) ? folder : "";
}

std::vector<Include> IncludesOf(const fs::path& file) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*([<"])([^">]+)[">])");
  std::vector<Include> includes;
  std::istringstream text(ReadText(kRoot / file));
  std::string line;
  for (int number = 1; std::getline(text, line); ++number) {
    std::smatch match;
    if (!std::regex_search(line, match, kInclude)) continue;
    Include include{match[2].str(), match[1].str() == "<", number};
    if (!include.angled && include.target.find('/') == std::string::npos) {
      // a bare name is next to the file, or in engine/onboard/ (which the onboard header
      // check compiles with as its only include folder).
      const fs::path beside = file.parent_path() / include.target;
      include.target = (fs::exists(kRoot / beside) ? beside : "engine/onboard" / fs::path(include.target))
                           .generic_string();
    }
    includes.push_back(include);
  }
  return includes;
}

std::vector<fs::path> CodeFiles() {
  std::vector<fs::path> code;
  for (const fs::path& file : TreeFiles()) {
    if (IsCode(file)) code.push_back(file);
  }
  return code;
}

TEST(Repository, SeesItsOwnTree) {
  // the checks below would pass vacuously on a wrong root.
  const std::vector<fs::path> code = CodeFiles();
  EXPECT_GT(code.size(), 100u);
  EXPECT_TRUE(fs::exists(kRoot / "engine/onboard/total.h"));
  EXPECT_TRUE(fs::exists(kRoot / "docs/design.md"));
}

TEST(Repository, QuotedIncludesPointOneWayAndExist) {
  int checked = 0;
  for (const fs::path& file : CodeFiles()) {
    const std::string folder = FolderOf(file);
    for (const Include& include : IncludesOf(file)) {
      if (include.angled) continue;
      ++checked;
      const std::string where = file.generic_string() + ":" + std::to_string(include.line);
      EXPECT_TRUE(fs::exists(kRoot / include.target))
          << where << " includes \"" << include.target << "\", which is not in the tree";
      if (folder.empty()) continue;  // tests, bench, examples may use anything
      const std::string target_folder = fs::path(include.target).parent_path().generic_string();
      const std::vector<std::string>& allowed = kMayInclude.at(folder);
      EXPECT_TRUE(target_folder == folder ||
                  std::find(allowed.begin(), allowed.end(), target_folder) != allowed.end())
          << where << ": " << folder << "/ may not include " << include.target
          << " (docs/design.md \"Layout\": the graph points one way)";
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(Repository, EngineNamesNoGraphicsOrCliHeader) {
  static const std::regex kForbidden(R"(^(vtk|SDL|GL/|CLI/|fmt/|nlohmann/|workbench/))");
  int checked = 0;
  for (const fs::path& file : CodeFiles()) {
    const std::string folder = FolderOf(file);
    if (folder != "engine" && folder != "engine/onboard") continue;
    for (const Include& include : IncludesOf(file)) {
      ++checked;
      const std::string where = file.generic_string() + ":" + std::to_string(include.line);
      if (folder == "engine") {
        // the scene reader is the one engine part that reads JSON.
        if (include.target.rfind("nlohmann/", 0) == 0) continue;
        EXPECT_FALSE(std::regex_search(include.target, kForbidden))
            << where << ": engine/ includes " << include.target;
      } else if (include.angled) {
        // onboard: the standard library (no folder, no extension) or Eigen.
        const bool standard = include.target.find('/') == std::string::npos &&
                              include.target.find('.') == std::string::npos;
        EXPECT_TRUE(standard || include.target.rfind("Eigen/", 0) == 0)
            << where << ": engine/onboard/ includes <" << include.target
            << ">; it may use only the C++ standard library and Eigen";
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(Repository, IncludeGraphHasNoCycle) {
  std::map<std::string, std::vector<std::string>> graph;
  for (const fs::path& file : CodeFiles()) {
    std::vector<std::string>& edges = graph[file.generic_string()];
    for (const Include& include : IncludesOf(file)) {
      if (!include.angled) edges.push_back(include.target);
    }
  }
  // depth-first search, colouring files grey while on the stack.
  enum class Colour { kWhite, kGrey, kBlack };
  std::map<std::string, Colour> colour;
  std::vector<std::string> stack;
  std::vector<std::string> cycle;
  std::function<void(const std::string&)> visit = [&](const std::string& node) {
    colour[node] = Colour::kGrey;
    stack.push_back(node);
    for (const std::string& next : graph[node]) {
      if (!cycle.empty()) return;
      if (colour[next] == Colour::kGrey) {
        cycle.assign(std::find(stack.begin(), stack.end(), next), stack.end());
        cycle.push_back(next);
        return;
      }
      if (colour[next] == Colour::kWhite) visit(next);
    }
    stack.pop_back();
    colour[node] = Colour::kBlack;
  };
  for (const auto& [node, edges] : graph) {
    if (colour[node] == Colour::kWhite && cycle.empty()) visit(node);
  }
  std::string path;
  for (const std::string& node : cycle) path += (path.empty() ? "" : " -> ") + node;
  EXPECT_TRUE(cycle.empty()) << "include cycle: " << path;
}

TEST(Repository, NoFilePointsOutsideTheTree) {
  // spelled in pieces so that this file does not match itself.
  const std::regex sibling(std::string(R"(\.\./sha)") + "red");
  const std::regex tracker(std::string(R"(\b[Ii]ss)") + R"(ue\s*#?\s*[0-9]+)");
  const std::regex old_design(std::string("DESI") + R"(GN\.md)");
  int checked = 0;
  for (const fs::path& file : TreeFiles()) {
    if (!IsText(file)) continue;
    ++checked;
    std::istringstream text(ReadText(kRoot / file));
    std::string line;
    for (int number = 1; std::getline(text, line); ++number) {
      const bool outside = std::regex_search(line, sibling) || std::regex_search(line, tracker) ||
                           std::regex_search(line, old_design);
      EXPECT_FALSE(outside) << file.generic_string() << ":" << number
                            << " points outside the repository: " << line;
    }
  }
  EXPECT_GT(checked, 150);
}

}  // namespace
