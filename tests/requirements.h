#pragma once

#include <QtTest>

// A test that needs something of its machine (an X server for GL views, a command-line tool) skips
// itself without it, unless MAVRISK_REQUIRE_ENVIRONMENT=1 says the run must have everything: then
// it fails, so a CI run without Xvfb or poppler-utils cannot pass with those tests left out
// (`./bootstrap.sh test` sets it).
namespace test_requirements {
inline bool required() { return qEnvironmentVariable("MAVRISK_REQUIRE_ENVIRONMENT") == QLatin1String("1"); }
}  // namespace test_requirements

#define MAVRISK_SKIP_WITHOUT(condition, why)                                                \
    do {                                                                                    \
        if (!(condition)) {                                                                 \
            if (test_requirements::required())                                              \
                QFAIL("MAVRISK_REQUIRE_ENVIRONMENT=1 but this test cannot run here: " why); \
            QSKIP(why);                                                                     \
        }                                                                                   \
    } while (false)
