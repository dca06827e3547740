#pragma once

#include <QtTest>

// Under ASan + UBSan (5-15x slower) a test function that repeats a code path already run under the
// sanitizers, to check numbers rather than memory, skips itself and is left to the release run.
//
// Decided at run time: the test drivers are compiled once, uninstrumented, and the sanitizer tree
// links the same objects (tests/CMakeLists.txt), so __SANITIZE_ADDRESS__ is never defined in them.
// The sanitizer runtime is linked into every executable of that tree, and with it __asan_init.
extern "C" void __asan_init() __attribute__((weak));

namespace test_sanitizers {
inline bool linkedWithAddressSanitizer() { return &__asan_init != nullptr; }
}  // namespace test_sanitizers

#define MAVRISK_RELEASE_RUN_ONLY(why)                                    \
    do {                                                                 \
        if (test_sanitizers::linkedWithAddressSanitizer())               \
            QSKIP("left to the release run under the sanitizers: " why); \
    } while (false)
