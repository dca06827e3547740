#include "widgets/report.h"

#include <QObject>

namespace mavrisk::widgets {

QString writeProjectReport(const Project&, const SimulationRun*, const QString& path) {
    return QObject::tr("%1: reports are not implemented yet").arg(path);
}

}  // namespace mavrisk::widgets
