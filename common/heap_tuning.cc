#include "common/heap_tuning.h"

#include <malloc.h>

namespace cleanmap {

void KeepFreedMemoryForReuse() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // blocks under 32 MiB come from the heap
  mallopt(M_TRIM_THRESHOLD, 64 << 20);  // and up to 64 MiB freed at its top stays there
}

}  // namespace cleanmap
