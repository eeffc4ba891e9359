// The layering rule of docs/layering.md, checked on every source file: a library folder includes
// only itself and the folders below it. `ctest -R Layering -V` prints the include graph.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace cleanmap {
namespace {

namespace fs = std::filesystem;

// Top-level folder -> the folders it may include. Bottom first.
const std::map<std::string, std::set<std::string>>& MayInclude() {
  static const std::set<std::string> base = {"common", "geometry"};
  static const auto with = [](std::set<std::string> s, std::initializer_list<std::string> more) {
    s.insert(more);
    return s;
  };
  static const std::map<std::string, std::set<std::string>> rules = {
      {"common", {}},
      {"geometry", {"common"}},
      {"perception", base},
      {"maps", base},
      {"mapstore", with(base, {"maps"})},
      {"planning", with(base, {"maps", "mapstore"})},
      {"missionlog", with(base, {"perception", "maps", "mapstore"})},
      {"sim", with(base, {"perception", "maps", "mapstore", "missionlog"})},
      {"recordings", with(base, {"perception", "maps", "mapstore", "missionlog"})},
      {"pipeline", with(base, {"perception", "maps", "mapstore", "planning", "missionlog"})},
      {"api", with(base, {"perception", "maps", "mapstore", "planning", "missionlog", "pipeline"})},
      {"server", with(base, {"perception", "maps", "mapstore", "planning", "missionlog", "sim",
                             "recordings", "pipeline", "api"})},
  };
  return rules;
}

// Folders that hold no library: tests, benchmarks and fuzzers may include anything.
const std::set<std::string> kNotLibraries = {"tests", "bench",          "fuzz",    "web",
                                             "docs",  "data",           "scripts", "cmake",
                                             "build", "build-sanitize", "demo",    "node_modules"};

// `#include "folder/..."` -> "folder"; "" for any other line.
std::string IncludedFolder(const std::string& line) {
  size_t k = line.find_first_not_of(" \t");
  if (k == std::string::npos || line[k] != '#') return "";
  k = line.find_first_not_of(" \t", k + 1);
  if (k == std::string::npos || line.compare(k, 7, "include") != 0) return "";
  k = line.find_first_not_of(" \t", k + 7);
  if (k == std::string::npos || line[k] != '"') return "";
  const size_t slash = line.find('/', k + 1), quote = line.find('"', k + 1);
  if (slash == std::string::npos || slash > quote) return "";
  return line.substr(k + 1, slash - k - 1);
}

bool IsSource(const fs::path& p) {
  const auto ext = p.extension().string();
  return ext == ".h" || ext == ".cc" || ext == ".cc.in";
}

TEST(LayeringTest, LibrariesIncludeOnlyTheFoldersBelowThem) {
  const fs::path root = fs::current_path();
  ASSERT_TRUE(fs::exists(root / "CMakeLists.txt")) << "run from the project root";
  std::map<std::pair<std::string, std::string>, int> edges;
  int files = 0;
  for (const auto& top : fs::directory_iterator(root)) {
    const std::string folder = top.path().filename().string();
    if (!top.is_directory() || folder[0] == '.' || kNotLibraries.count(folder) ||
        folder.rfind("build", 0) == 0) {
      continue;
    }
    const auto rule = MayInclude().find(folder);
    bool has_sources = false;
    for (const auto& entry : fs::recursive_directory_iterator(top.path())) {
      if (!entry.is_regular_file() || !IsSource(entry.path())) continue;
      has_sources = true;
      ++files;
      const bool is_test = entry.path().stem().string().ends_with("_test");
      std::ifstream in(entry.path());
      std::string line;
      int number = 0;
      while (std::getline(in, line)) {
        ++number;
        const std::string target = IncludedFolder(line);
        if (target.empty()) continue;
        if (target == folder || (is_test && target == "tests")) continue;
        ++edges[{folder, target}];
        if (rule == MayInclude().end()) continue;
        EXPECT_TRUE(rule->second.count(target))
            << fs::relative(entry.path(), root).string() << ":" << number << ": " << folder
            << "/ may not include " << target << "/ (docs/layering.md)";
      }
    }
    EXPECT_TRUE(!has_sources || rule != MayInclude().end())
        << folder << "/ holds sources but has no place in the layering (docs/layering.md)";
  }
  EXPECT_GT(files, 100);
  std::cout << "include graph (folder -> folder: #includes):\n";
  for (const auto& [edge, count] : edges) {
    std::cout << "  " << edge.first << " -> " << edge.second << ": " << count << "\n";
  }
}

// A header whose leading comment says "<folder>-internal." is its folder's own business (e.g. the
// map store's repositories, which assume MapStore's lock and transaction): only files of that
// folder may include it.
TEST(LayeringTest, InternalHeadersAreIncludedOnlyInTheirFolder) {
  const fs::path root = fs::current_path();
  ASSERT_TRUE(fs::exists(root / "CMakeLists.txt")) << "run from the project root";
  std::set<std::string> internal;  // "mapstore/site_repository.h"
  std::vector<fs::path> sources;
  for (const auto& top : fs::directory_iterator(root)) {
    const std::string folder = top.path().filename().string();
    if (!top.is_directory() || folder[0] == '.' || folder.rfind("build", 0) == 0 ||
        folder == "node_modules") {
      continue;
    }
    for (const auto& entry : fs::recursive_directory_iterator(top.path())) {
      if (!entry.is_regular_file() || !IsSource(entry.path())) continue;
      sources.push_back(entry.path());
      if (entry.path().extension() != ".h") continue;
      std::ifstream in(entry.path());
      std::string line;
      while (std::getline(in, line) && line.rfind("//", 0) == 0) {
        if (line.find(folder + "-internal.") != std::string::npos) {
          internal.insert(fs::relative(entry.path(), root).generic_string());
        }
      }
    }
  }
  EXPECT_GE(internal.size(), 9u) << "the map store's repositories are marked internal";
  for (const auto& path : sources) {
    const std::string folder = fs::relative(path, root).begin()->string();
    std::ifstream in(path);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      const size_t open = line.find("#include \""), close = line.rfind('"');
      if (open == std::string::npos || close <= open + 10) continue;
      const std::string header = line.substr(open + 10, close - open - 10);
      if (!internal.count(header)) continue;
      EXPECT_EQ(header.substr(0, header.find('/')), folder)
          << fs::relative(path, root).string() << ":" << number << " includes " << header
          << ", which is internal to its folder";
    }
  }
}

}  // namespace
}  // namespace cleanmap
