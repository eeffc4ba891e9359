// Files a user names (clouds, images, CSV logs) are checked before they are opened: a directory,
// a device behind a symlink (/dev/zero never ends) or a file larger than anything a reader is
// built for would otherwise hang the reader or take all memory.
#pragma once

#include <cstdint>
#include <string>

namespace cleanmap {

inline constexpr uintmax_t kMaxFrameFileBytes = uintmax_t{512} << 20;  // one cloud or image
inline constexpr uintmax_t kMaxTableFileBytes = uintmax_t{2} << 30;    // one CSV log

// Throws InvalidInput unless `path` is (or links to) a regular file of at most `max_bytes`;
// returns its size.
uintmax_t RequireInputFile(const std::string& path, uintmax_t max_bytes);

}  // namespace cleanmap
