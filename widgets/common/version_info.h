#pragma once
// Versions of the libraries the studio is built on, for Help > About.
#include <QString>

namespace mavrisk::widgets {

struct LibraryVersions {
    QString studio, qt, vtk, cgal, nlopt, eigen;
};
LibraryVersions libraryVersions();
// One HTML paragraph per library, for the About box.
QString aboutHtml();

}  // namespace mavrisk::widgets
