#pragma once
// The content of a project report, independent of its format: numbered sections, tables (with the
// number behind every cell, for CSV and JSON) and captioned figures with units. Sections: airframe,
// fault table, admissible sets, planner comparison, paths and fault readiness, simulation,
// fault campaign, contingency, comparison with the paper, data files. Formats: report_html.h, report_pdf.h,
// report_tables.h.
#include <QColor>
#include <QImage>
#include <QString>
#include <QStringList>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/faults.h"

namespace mavrisk {
class ProgressSink;
struct Project;
namespace planning {
struct StoredDesign;
struct PlannerRun;
}  // namespace planning
namespace campaign {
struct StoredCampaign;
}
}  // namespace mavrisk

namespace mavrisk::studio {
struct SimulationRun;
}  // namespace mavrisk::studio

namespace mavrisk::report {

struct ReportOptions {
    // "pdf" or "html"; empty: by the path's suffix (needed for "-", standard output, and for
    // streams without one, such as /dev/stdout).
    QString format;
    // Non-empty: one CSV and one JSON file per table are written into this directory (created),
    // plus the engine's own exports (fault_table.json/.csv, design.json, design_samples.csv).
    QString tablesDirectory;
    // Faults of the admissible-set pictures; empty: the worst single fault by margin plus the
    // stored design's modes of interest (at most kMaxSetFaults in all).
    std::vector<FaultCase> setFaults;
    // VTK pictures (paths) need a GL context (an X server); false: they are left out with a note.
    bool glFigures = true;
    // Said in the planner section, e.g. "computed for this report by mavrisk report".
    QString designNote;
    // Said when the project has no design (the studio: "not run"; the CLI: "--no-plan").
    QString noDesignNote;
    // Pictures drawn beforehand on the GUI thread (renderReportPictures): VTK needs its GL context
    // and Qt Charts its graphics items there. When they are given, the rest of the report (the
    // analyses, the painted figures, the PDF or HTML) can be built on a worker thread.
    std::optional<QImage> pathPicture;        // the 3D path picture of the paths section
    std::optional<QImage> simulationPicture;  // the simulation plots
    std::optional<QImage> windPicture;        // the stored campaign's survival against wind speed
    // Campaigns compared in the contingency section beside the project's stored one (a project
    // keeps its last campaign only): survival with and without contingency, a row per plan each.
    std::vector<std::shared_ptr<const campaign::StoredCampaign>> comparedCampaigns;
    // Progress (fraction, the section being built) and Cancel (CancelledError between steps and
    // inside the fault analysis); null: none.
    ProgressSink* progress = nullptr;
};
constexpr int kMaxSetFaults = 4;

struct ReportCell {
    QString text;                 // as shown
    std::optional<double> value;  // the number behind it (CSV/JSON get full precision)
    QColor background;            // invalid: none
};

struct ReportTable {
    QString id;           // file stem of its CSV/JSON ("fault_summary")
    QString caption;      // without the "Table N." prefix
    QStringList columns;  // with units: "T_min [s]"
    std::vector<std::vector<ReportCell>> rows;
    int number = 0;
};

struct ReportFigure {
    QString id;
    QString caption;  // without the "Figure N." prefix; names the units
    QImage image;
    int widthPercent = 100;  // of the text width
    int number = 0;
};

struct ReportBlock {
    enum class Kind { Heading, Subheading, Html, Table, Figure };
    Kind kind = Kind::Html;
    QString html;   // heading text or an HTML fragment
    int index = 0;  // into tables / figures
};

struct ReportContent {
    QString title, projectName, date, version;
    std::vector<ReportBlock> blocks;
    std::vector<ReportTable> tables;
    std::vector<ReportFigure> figures;
    QStringList summary;  // the findings on the title page, one HTML line each
    // Engine exports written with the tables: file name -> text.
    std::vector<std::pair<QString, std::string>> extraFiles;
};

// The section headings, in order (every report has all of them; absent parts say why).
QStringList reportSectionHeadings();

ReportContent buildProjectReport(const Project& project, const studio::SimulationRun* simulation,
                                 const ReportOptions& options = {});

// The GUI-thread part of a report: draws into `options` the pictures that need GL (the 3D path
// picture; when there is no display, glFigures is set false and the report says so) or Qt Charts
// (the simulation plots). Fast: two pictures, no analysis.
void renderReportPictures(const Project& project, const studio::SimulationRun* simulation, ReportOptions& options);

}  // namespace mavrisk::report
