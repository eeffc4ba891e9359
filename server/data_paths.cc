#include "server/data_paths.h"

#include <system_error>

namespace cleanmap::server {

namespace fs = std::filesystem;

fs::path DataRoot() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path installed = exe.parent_path().parent_path() / CLEANMAP_INSTALL_DATADIR;
    if (fs::is_directory(installed / "data", error)) return installed;
  }
  return CLEANMAP_SOURCE_DIR;
}

std::string ShippedPath(const std::string& path) {
  const fs::path p(path);
  if (path.empty() || p.is_absolute()) return path;
  return (DataRoot() / p).string();
}

}  // namespace cleanmap::server
