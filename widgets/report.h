#pragma once
// Project reports: one self-contained HTML file (figures embedded) or a PDF, with the airframe,
// fault table, admissible-set pictures, planner comparison, paths, readiness map and simulation.
#include <QString>

namespace mavrisk {
struct Project;
}

namespace mavrisk::widgets {

struct SimulationRun;

// The format follows the suffix (.html / .htm or .pdf). Returns an empty string on success, else
// the message (nothing is left half-written: the file is replaced atomically).
QString writeProjectReport(const Project& project, const SimulationRun* simulation, const QString& path);

}  // namespace mavrisk::widgets
