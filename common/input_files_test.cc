#include "common/input_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/errors.h"

namespace cleanmap {
namespace {

TEST(InputFilesTest, OnlyRegularFilesWithinTheBoundAreRead) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("input_files_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "folder");
  std::ofstream(dir / "small") << "12345";
  std::filesystem::create_symlink(dir / "small", dir / "link");
  std::filesystem::create_symlink("/dev/zero", dir / "zero");
  EXPECT_EQ(RequireInputFile((dir / "small").string(), 5), 5u);
  EXPECT_EQ(RequireInputFile((dir / "link").string(), 5), 5u);
  EXPECT_THROW(RequireInputFile((dir / "small").string(), 4), InvalidInput);
  EXPECT_THROW(RequireInputFile((dir / "folder").string(), 100), InvalidInput);
  EXPECT_THROW(RequireInputFile((dir / "zero").string(), 100), InvalidInput);
  EXPECT_THROW(RequireInputFile((dir / "missing").string(), 100), InvalidInput);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cleanmap
