#include "app/process_memory.h"

#include <cstdlib>  // defines __GLIBC__ where it applies

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace mavrisk::app {

void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
    // Blocks up to 32 MB (glibc's largest threshold) from the heap, never a private mapping; the heap
    // trimmed only when 512 MB at its top are free.
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
#endif
}

}  // namespace mavrisk::app
