#include "widgets/common/version_info.h"

#include <CGAL/version.h>
#include <nlopt.h>
#include <vtkVersion.h>
#include <Eigen/Core>

namespace mavrisk::widgets {

LibraryVersions libraryVersions() {
    LibraryVersions v;
    v.studio = QStringLiteral(MAVRISK_VERSION);
    v.qt = QString::fromLatin1(qVersion()) + QStringLiteral(" (built with ") + QStringLiteral(QT_VERSION_STR) +
           QLatin1Char(')');
    v.vtk = QString::fromLatin1(vtkVersion::GetVTKVersion());
    v.cgal = QStringLiteral(CGAL_VERSION_STR);
    int major = 0, minor = 0, bugfix = 0;
    nlopt_version(&major, &minor, &bugfix);
    v.nlopt = QStringLiteral("%1.%2.%3").arg(major).arg(minor).arg(bugfix);
    v.eigen = QStringLiteral("%1.%2.%3").arg(EIGEN_WORLD_VERSION).arg(EIGEN_MAJOR_VERSION).arg(EIGEN_MINOR_VERSION);
    return v;
}

QString aboutHtml() {
    const LibraryVersions v = libraryVersions();
    return QStringLiteral(
               "<h3>MAV Risk Studio %1</h3>"
               "<p>Fault-tolerant multirotor design: rotor layouts, fault-dependent controllability and admissible "
               "sets after Osmić, Tahirović, Petrović (Automatika 61:2, 2020), with the corrections listed in "
               "docs/paper-errata.md.</p>"
               "<table><tr><td>Qt</td><td>%2</td></tr><tr><td>VTK</td><td>%3</td></tr>"
               "<tr><td>CGAL</td><td>%4</td></tr><tr><td>NLopt</td><td>%5</td></tr>"
               "<tr><td>Eigen</td><td>%6</td></tr></table>")
        .arg(v.studio, v.qt, v.vtk, v.cgal, v.nlopt, v.eigen);
}

}  // namespace mavrisk::widgets
