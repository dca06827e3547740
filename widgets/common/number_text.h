#pragma once
// Numbers as every view shows them: the engine's formats (core/base/table.h) as QString, so a table,
// a caption and the report print a value alike (never "-0.000", no rounding noise).
#include <QString>

#include "core/base/table.h"

namespace mavrisk::widgets {

inline QString fixedNumber(double value, int decimals) { return QString::fromStdString(fixedText(value, decimals)); }
inline QString generalNumber(double value, int significantDigits = 4) {
    return QString::fromStdString(generalText(value, significantDigits));
}
inline QString measuredNumber(double value, double tolerance, int decimals = 4) {
    return QString::fromStdString(measuredText(value, tolerance, decimals));
}

}  // namespace mavrisk::widgets
