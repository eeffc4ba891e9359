// How the process's heap treats large blocks. Every floor frame allocates the same few MiB of
// images and features and frees them; by default glibc serves blocks over 128 KiB (its dynamic
// threshold grows only so far) with fresh mmaps and returns freed heap tops to the kernel, so each
// frame pays the page faults of zero-filling that memory again: measured, more than the dirt
// detection itself (floor_bench: 27 ms a frame, 9 ms with this). Keeping freed blocks for reuse
// costs at most the trim threshold of resident memory.
#pragma once

namespace cleanmap {

// Call once at start-up, before threads start.
void KeepFreedMemoryForReuse();

}  // namespace cleanmap
