#pragma once
// Project reports: the content built once (report_content.h), written as HTML or PDF by the path's
// suffix, with the tables as CSV and JSON files beside it.
#include <QString>

#include "report/report_content.h"
#include "report/report_html.h"
#include "report/report_pdf.h"
#include "report/report_tables.h"

namespace mavrisk::report {

// The format is options.format, else the suffix (.html / .htm or .pdf). Returns an empty string on success, else
// the message naming the path (nothing is left half-written: files are replaced atomically).
// This overload is the studio's: the tables go into "<report name>-tables/" beside the report.
QString writeProjectReport(const Project& project, const studio::SimulationRun* simulation, const QString& path);
// Throws CancelledError when options.progress is cancelled (nothing is written then).
QString writeProjectReport(const Project& project, const studio::SimulationRun* simulation, const QString& path,
                           const ReportOptions& options);
// The checks writeProjectReport makes before any work (format given or by suffix, folder exists):
// an empty string, or the message.
QString checkReportPath(const QString& path, const QString& format = {});
// Where the studio writes a report's tables: "<report name>-tables/" beside it.
QString studioTablesDirectory(const QString& path);

}  // namespace mavrisk::report
