#pragma once
// CSV quoting for the tables the studio and the report export (RFC 4180: a field with a comma, a
// quote or a line break is quoted, quotes doubled).
#include <QString>

namespace mavrisk::widgets {

inline QString csvField(const QString& field) {
    if (!field.contains(QLatin1Char(',')) && !field.contains(QLatin1Char('"')) && !field.contains(QLatin1Char('\n')))
        return field;
    return QLatin1Char('"') + QString(field).replace(QLatin1String("\""), QLatin1String("\"\"")) + QLatin1Char('"');
}

}  // namespace mavrisk::widgets
