#pragma once

#include <QtTest>

// Under ASan + UBSan (5-15x slower) a test function that repeats a code path already run under the
// sanitizers, to check numbers rather than memory, skips itself and is left to the release run.
#if defined(__SANITIZE_ADDRESS__)
#define MAVRISK_RELEASE_RUN_ONLY(why) QSKIP("left to the release run under the sanitizers: " why)
#else
#define MAVRISK_RELEASE_RUN_ONLY(why) \
    do {                              \
    } while (false)
#endif
