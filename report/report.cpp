#include "report/report.h"

#include <QDir>
#include <QFileInfo>
#include <exception>

#include "core/base/errors.h"
#include "core/base/output_files.h"

namespace mavrisk::report {

namespace {

enum class Format { Html, Pdf, Unknown };
Format formatOf(const QString& path, const QString& given = {}) {
    if (!given.isEmpty()) {
        if (given == QLatin1String("html")) return Format::Html;
        if (given == QLatin1String("pdf")) return Format::Pdf;
        return Format::Unknown;
    }
    const QString suffix = QFileInfo(path).suffix().toLower();
    if (suffix == QLatin1String("html") || suffix == QLatin1String("htm")) return Format::Html;
    if (suffix == QLatin1String("pdf")) return Format::Pdf;
    return Format::Unknown;
}

QString unknownFormatMessage(const QString& path, const QString& given = {}) {
    if (!given.isEmpty()) return QStringLiteral("%1: unknown report format '%2' (pdf or html)").arg(path, given);
    if (path == QLatin1String("-") || isStreamTarget(path.toStdString()))
        return QStringLiteral("%1: a stream has no suffix to tell the report format; give the format (pdf or html)")
            .arg(path);
    return QStringLiteral("%1: unknown report format '%2' (the name must end in .pdf, .html or .htm)")
        .arg(path, QFileInfo(path).suffix().isEmpty() ? QStringLiteral("no suffix")
                                                      : QStringLiteral(".") + QFileInfo(path).suffix());
}
}  // namespace

QString writeProjectReport(const Project& project, const studio::SimulationRun* simulation, const QString& path,
                           const ReportOptions& options) {
    const Format format = formatOf(path, options.format);
    if (format == Format::Unknown) return unknownFormatMessage(path, options.format);
    const QFileInfo target(path);
    if (!isStreamTarget(path.toStdString()) && !target.absoluteDir().exists())
        return QStringLiteral("%1: the folder %2 does not exist").arg(path, target.absolutePath());
    ReportContent content;
    try {
        content = buildProjectReport(project, simulation, options);
    } catch (const CancelledError&) {
        throw;  // the caller's job was cancelled: no message, nothing written
    } catch (const std::exception& e) {
        return QStringLiteral("%1: the report could not be made: %2").arg(path, QString::fromStdString(e.what()));
    }
    QString error = format == Format::Pdf ? writeReportPdf(content, path) : writeReportHtml(content, path);
    if (!error.isEmpty()) return error;
    if (!options.tablesDirectory.isEmpty()) error = writeReportTables(content, options.tablesDirectory);
    return error;
}

QString checkReportPath(const QString& path, const QString& format) {
    if (formatOf(path, format) == Format::Unknown) return unknownFormatMessage(path, format);
    const QFileInfo target(path);
    if (!isStreamTarget(path.toStdString()) && !target.absoluteDir().exists())
        return QStringLiteral("%1: the folder %2 does not exist").arg(path, target.absolutePath());
    return {};
}

QString studioTablesDirectory(const QString& path) {
    const QFileInfo info(path);
    return formatOf(path) == Format::Unknown
               ? QString()
               : info.absoluteDir().filePath(info.completeBaseName() + QStringLiteral("-tables"));
}

QString writeProjectReport(const Project& project, const studio::SimulationRun* simulation, const QString& path) {
    ReportOptions options;
    options.tablesDirectory = studioTablesDirectory(path);
    return writeProjectReport(project, simulation, path, options);
}

}  // namespace mavrisk::report
