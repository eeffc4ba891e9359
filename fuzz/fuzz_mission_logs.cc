// Recorded mission logs (missionlog/mission_log.h) as `cleanmap replay` reads them from a folder:
// mission.json, poses.csv, lidar/index.csv, floor/index.csv and scan2d.csv, then every 2D scan
// row by reference. The input holds the files in that order, split by a line "%%%%"; a missing
// piece is a missing file (all but the first two are optional). Bad logs must throw
// InvalidInput naming the file, never crash or let another exception out.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/errors.h"
#include "missionlog/mission_log.h"

namespace {

namespace fs = std::filesystem;

// One folder per process, on tmpfs where there is one: each input rewrites it.
const fs::path& LogFolder() {
  static const fs::path dir = [] {
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    const fs::path d = base / ("cleanmap-fuzz-log-" + std::to_string(::getpid()));
    fs::create_directories(d / "lidar");
    fs::create_directories(d / "floor");
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(LogFolder(), ec);
    });
    return d;
  }();
  return dir;
}

std::vector<std::string> Pieces(const std::string& text) {
  std::vector<std::string> pieces;
  const std::string separator = "\n%%%%\n";
  size_t start = 0;
  while (pieces.size() < 5) {
    const size_t at = text.find(separator, start);
    if (at == std::string::npos) {
      pieces.push_back(text.substr(start));
      break;
    }
    pieces.push_back(text.substr(start, at - start));
    start = at + separator.size();
  }
  return pieces;
}

void Write(const fs::path& path, const std::string* content) {
  std::error_code ec;
  fs::remove(path, ec);
  if (!content) return;
  std::ofstream out(path, std::ios::binary);
  out << *content;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cleanmap;
  const fs::path& dir = LogFolder();
  const auto pieces = Pieces(std::string(reinterpret_cast<const char*>(data), size));
  const char* files[] = {"mission.json", "poses.csv", "lidar/index.csv", "floor/index.csv",
                         "scan2d.csv"};
  for (size_t k = 0; k < 5; ++k) {
    const bool present = k < pieces.size() && (k < 2 || !pieces[k].empty());
    Write(dir / files[k], present ? &pieces[k] : nullptr);
  }
  try {
    const missionlog::MissionLog log = missionlog::ReadMissionLog(dir);
    missionlog::Scan2dReader scans(log);
    for (const auto& ref : log.scans) {
      try {
        (void)scans.Read(ref);
      } catch (const InvalidInput&) {
      }
    }
  } catch (const InvalidInput&) {
  } catch (const std::exception& e) {
    // The CLI would print this, but without naming the file and what is wrong in it.
    std::fprintf(stderr, "unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
