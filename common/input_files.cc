#include "common/input_files.h"

#include <filesystem>

#include "common/errors.h"

namespace cleanmap {

uintmax_t RequireInputFile(const std::string& path, uintmax_t max_bytes) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);  // follows symlinks
  if (error || !std::filesystem::exists(status)) {
    throw InvalidInput(path + ": cannot open the file (it does not exist)");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InvalidInput(path + ": not a regular file (a folder or a device)");
  }
  const uintmax_t size = std::filesystem::file_size(path, error);
  if (error) throw InvalidInput(path + ": cannot open the file (" + error.message() + ")");
  if (size > max_bytes) {
    throw InvalidInput(path + ": " + std::to_string(size) + " bytes; at most " +
                       std::to_string(max_bytes) + " are read");
  }
  return size;
}

}  // namespace cleanmap
