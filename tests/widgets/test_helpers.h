#pragma once
// Shared helpers of the widget tests.
#include <QStandardPaths>
#include <QString>
#include <QTest>

#include "widgets/document.h"

namespace mavrisk::widgets::testing {

inline QString projectPath(const char* file) {
    return QStringLiteral(MAVRISK_SOURCE_DIR "/projects/") + QLatin1String(file);
}
inline QString dataPath(const char* file) {
    return QStringLiteral(MAVRISK_SOURCE_DIR "/tests/widgets/data/") + QLatin1String(file);
}

// The analysis runs in a background job; the tests wait for it through the event loop.
inline bool waitForAnalysis(Document& doc, int timeout_ms = 20000) {
    return QTest::qWaitFor([&] { return doc.analysisIsCurrent(); }, timeout_ms);
}

}  // namespace mavrisk::widgets::testing
