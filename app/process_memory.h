#pragma once
// How the process's allocator treats freed memory: set once at start by each executable.

namespace mavrisk::app {

// Keeps freed memory in the process for reuse instead of returning it to the system at each free.
// The planners' dense products allocate and free blocks of a few MB thousands of times (Eigen's GEMM
// buffers): returned each time, every reuse paid a first-touch page fault per 4 kB page (1.8
// million faults, an eighth of the exact design's CPU time). glibc only; elsewhere nothing.
void keepFreedMemoryForReuse();

}  // namespace mavrisk::app
