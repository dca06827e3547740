// Project reports: HTML and PDF for every sample project, through writeProjectReport and through
// `mavrisk report`; the content holds the engine's numbers; PDF pages render (pdftoppm) and carry
// every section heading (pdftotext); bad paths leave no file. GL test: the 3D path picture is
// rendered with VTK under Xvfb.
#include <QDir>
#include <QFile>
#include <QImage>
#include <QLabel>
#include <QProcess>
#include <QProgressBar>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTextDocument>
#include <QTimer>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/main_window.h"
#include "core/analysis/controllability.h"
#include "core/analysis/fault_audit.h"
#include "core/project/design_requests.h"
#include "core/project/project.h"
#include "core/sim/simulation.h"
#include "report/report.h"
#include "report/report_pdf.h"
#include "studio/document.h"
#include "tests/requirements.h"
#include "tests/test_paths.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/common/vtk_view.h"

using namespace test_paths;

using namespace mavrisk;
using namespace mavrisk::app;
using namespace mavrisk::report;
using namespace mavrisk::widgets;

namespace {

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

// Fraction of pixels that are not (nearly) white.
double inkFraction(const QImage& image) {
    if (image.isNull()) return 0;
    const QImage img = image.convertToFormat(QImage::Format_RGB32);
    qint64 ink = 0;
    for (int y = 0; y < img.height(); ++y) {
        const auto* line = reinterpret_cast<const QRgb*>(img.constScanLine(y));
        for (int x = 0; x < img.width(); ++x)
            if (qRed(line[x]) < 200 || qGreen(line[x]) < 200 || qBlue(line[x]) < 200) ++ink;
    }
    return double(ink) / (double(img.width()) * img.height());
}

// pdftoppm every page at low resolution; returns the page images (empty when the tool is missing).
std::vector<QImage> renderPages(const QString& pdf, const QString& prefix) {
    const QString tool = QStandardPaths::findExecutable(QStringLiteral("pdftoppm"));
    if (tool.isEmpty()) return {};
    QProcess p;
    p.start(tool, {QStringLiteral("-r"), QStringLiteral("40"), QStringLiteral("-png"), pdf, prefix});
    if (!p.waitForFinished(60000) || p.exitCode() != 0) return {};
    std::vector<QImage> pages;
    const QFileInfo info(prefix);
    QStringList files =
        QDir(info.absolutePath()).entryList({info.fileName() + QStringLiteral("-*.png")}, QDir::Files, QDir::Name);
    for (const QString& f : files) pages.emplace_back(QDir(info.absolutePath()).filePath(f));
    return pages;
}

QString pdfText(const QString& pdf) {
    const QString tool = QStandardPaths::findExecutable(QStringLiteral("pdftotext"));
    if (tool.isEmpty()) return {};
    QProcess p;
    p.start(tool, {pdf, QStringLiteral("-")});
    if (!p.waitForFinished(60000)) return {};
    // PDF text keeps the fonts' ligatures.
    return QString::fromUtf8(p.readAllStandardOutput())
        .replace(QChar(0xFB01), QLatin1String("fi"))
        .replace(QChar(0xFB02), QLatin1String("fl"));
}

const ReportTable* findTable(const ReportContent& c, const QString& id) {
    for (const ReportTable& t : c.tables)
        if (t.id == id) return &t;
    return nullptr;
}

// The HTML with tags removed (the numbers as a reader sees them).
QString plainText(const QString& html) {
    QTextDocument doc;
    doc.setHtml(html);
    return doc.toPlainText();
}

int runCli(const QStringList& args, QString* output = nullptr, const QProcessEnvironment* env = nullptr) {
    QProcess p;
    if (env) p.setProcessEnvironment(*env);
    p.start(cliExecutable(), args);
    if (!p.waitForFinished(180000)) return -1;
    if (output) *output = QString::fromUtf8(p.readAllStandardOutput() + p.readAllStandardError());
    return p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
}

}  // namespace

class TestReport : public QObject {
    Q_OBJECT
private slots:
    void everyProject_data();
    void everyProject();
    void simulationSection();
    void cliSimulationAndTables();
    void cliWithoutDisplay();
    void cliToStandardOutputAndStreams();
    void badPaths();
    void studioExport();
    void wrenchModel();
};

void TestReport::everyProject_data() {
    QTest::addColumn<QString>("file");
    const QStringList files =
        QDir(sourceTreeFile("/projects")).entryList({QStringLiteral("*.json")}, QDir::Files, QDir::Name);
    QCOMPARE(files.size(), 7);  // the seven bundled projects (an empty glob must not pass)
    for (const QString& f : files) QTest::newRow(qPrintable(f)) << f;
}

void TestReport::everyProject() {
    QFETCH(QString, file);
    const QString path = sourceTreeFile("/projects/") + file;
    Project project = loadProject(path.toStdString());
    // A stored comparison, as the planner panel leaves it in the project.
    project.design =
        std::make_shared<planning::StoredDesign>(runProjectDesign(project, projectDesignSettings(project)));
    QVERIFY(designIsCurrent(project));

    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString stem = QFileInfo(file).completeBaseName();
    ReportOptions options;
    options.tablesDirectory = dir.filePath(QStringLiteral("tables"));

    // --- HTML ---
    const QString html = dir.filePath(stem + QStringLiteral(".html"));
    QCOMPARE(writeProjectReport(project, nullptr, html, options), QString());
    const QString text = QString::fromUtf8(readAll(html));
    for (const QString& h : reportSectionHeadings()) QVERIFY2(text.contains(QStringLiteral("<h2>") + h), qPrintable(h));
    QVERIFY(text.contains(QString::fromStdString(project.airframe.name)));
    QVERIFY(text.contains(QStringLiteral(MAVRISK_VERSION)));
    // Self-contained: every image is a data URI.
    const int images = static_cast<int>(text.count(QStringLiteral("<img ")));
    QVERIFY(images >= 4);
    QCOMPARE(static_cast<int>(text.count(QStringLiteral("src=\"data:image/png;base64,"))), images);

    // The fault summary is the engine's.
    const int rotors = project.airframe.rotorCount();
    const FaultTable table = analyzeFaultTable(project.airframe, enumerateFaultCases(rotors, std::min(2, rotors)));
    const ReportContent content = buildProjectReport(project, nullptr, options);
    // Exact zeros of the actuation matrix print as 0, not as rounding noise (such as 1.104e-22).
    const ReportTable* actuation = findTable(content, QStringLiteral("actuation_matrix"));
    QVERIFY(actuation);
    for (const auto& row : actuation->rows) {
        double largest = 0;
        for (const ReportCell& c : row)
            if (c.value) largest = std::max(largest, std::abs(*c.value));
        for (const ReportCell& c : row)
            if (c.value) {
                QVERIFY2(*c.value == 0 || std::abs(*c.value) > 1e-9 * largest, qPrintable(c.text));
                if (*c.value == 0) QCOMPARE(c.text, QStringLiteral("0"));
            }
    }
    // Once, the readiness table showed 7.55e-15 for a margin of 0, the fault-case tables "-0.0000", and
    // the sets table "–" for the healthy margin. No number cell prints as minus zero or as rounding
    // noise (an exponent below -9: the solvers' tolerances are 1e-6 and coarser).
    static const QRegularExpression minusZero(QStringLiteral(R"(^[-−]0(\.0*)?$)")),
        noise(QStringLiteral(R"(e-(1\d|[2-9]\d|\d{3}))"));
    for (const ReportTable& t : content.tables)
        for (const auto& row : t.rows)
            for (const ReportCell& c : row) {
                if (!c.value) continue;
                QVERIFY2(!minusZero.match(c.text).hasMatch(), qPrintable(t.id + ": " + c.text));
                QVERIFY2(!noise.match(c.text).hasMatch(), qPrintable(t.id + ": " + c.text));
            }
    const ReportTable* setCases = findTable(content, QStringLiteral("set_faults"));
    QVERIFY(setCases);
    const HoverAnalysis healthyHover = analyzeHover(project.airframe, FaultCase{});
    QCOMPARE(setCases->rows.front()[0].text, QStringLiteral("healthy"));
    QVERIFY(setCases->rows.front()[2].value.has_value());
    QCOMPARE(*setCases->rows.front()[2].value, healthyHover.margin);
    QCOMPARE(setCases->rows.front()[2].text, QString::number(healthyHover.margin, 'f', 4));
    const ReportTable* summary = findTable(content, QStringLiteral("fault_summary"));
    QVERIFY(summary);
    QCOMPARE(summary->rows.size(), table.summary.size());
    const QString plain = plainText(text);
    for (std::size_t i = 0; i < table.summary.size(); ++i) {
        const OrderSummary& s = table.summary[i];
        const auto& row = summary->rows[i];
        QCOMPARE(*row[1].value, double(s.cases));
        QCOMPARE(*row[2].value, double(s.controllable));
        QCOMPARE(*row[3].value, s.percent(s.controllable));
        QCOMPARE(*row[4].value, double(s.marginal));
        QCOMPARE(*row[5].value, s.percent(s.marginal));
        QCOMPARE(*row[7].value, s.percent(s.stabilizable));
        QCOMPARE(*row[9].value, s.percent(s.unstable));
        QCOMPARE(*row[11].value, s.percent(s.stabilizable + s.unstable));
        QVERIFY(plain.contains(QString::number(s.percent(s.stabilizable + s.unstable), 'f', 1)));
    }
    const ReportTable* cases = findTable(content, QStringLiteral("fault_table"));
    QVERIFY(cases);
    QCOMPARE(cases->rows.size(), table.cases.size());
    for (std::size_t i = 0; i < table.cases.size(); ++i) {
        QCOMPARE(cases->rows[i][0].text, QString::fromStdString(table.cases[i].fault.name()));
        QCOMPARE(cases->rows[i][2].text, QString::fromLatin1(hoverClassName(table.cases[i].hoverClass)));
        QCOMPARE(*cases->rows[i][3].value, table.cases[i].margin);
        QCOMPARE(cases->rows[i].back().text, QString::fromLatin1(hoverClassName(table.cases[i].paperClass)));
    }
    // The marginal cases with their weak directions, or a sentence saying there are none.
    const ReportTable* weak = findTable(content, QStringLiteral("marginal_cases"));
    std::size_t weakRows = 0;
    for (const HoverAnalysis& h : table.cases)
        if (h.hoverClass == HoverClass::Marginal) weakRows += h.weakDirections.size();
    if (weakRows == 0) {
        QVERIFY(!weak);
        QVERIFY(text.contains(QStringLiteral("No case is marginal")));
    } else {
        QVERIFY(weak);
        QCOMPARE(weak->rows.size(), weakRows);
        QVERIFY(weak->rows.front().back().text.startsWith(QStringLiteral("cannot add")));
    }
    // The pre-flight fault audit is the engine's, case by case.
    FaultAuditSettings auditSettings;
    auditSettings.maxOrder = std::min(2, rotors);
    const FaultAudit audit = auditFaults(project.airframe, auditSettings);
    const ReportTable* auditTable = findTable(content, QStringLiteral("fault_audit"));
    QVERIFY(auditTable);
    QVERIFY(text.contains(QStringLiteral("Pre-flight fault audit")));
    QCOMPARE(auditTable->rows.size(), audit.cases.size());
    for (std::size_t i = 0; i < audit.cases.size(); ++i) {
        const FaultAuditCase& c = audit.cases[i];
        const auto& row = auditTable->rows[i];
        QCOMPARE(row[0].text, QString::fromStdString(c.fault.name()));
        QCOMPARE(*row[2].value, double(c.allocation.rank));
        if (std::isfinite(c.allocation.conditionNumber)) QCOMPARE(*row[3].value, c.allocation.conditionNumber);
        QCOMPARE(row[4].text, c.allocation.nearSingular ? QStringLiteral("yes") : QStringLiteral("no"));
        QCOMPARE(*row[9].value, c.margin);
        QCOMPARE(*row[10].value, 100 * c.hoverThrustRatio);
    }
    const ReportTable* reasons = findTable(content, QStringLiteral("fault_audit_reasons"));
    QVERIFY(reasons);
    QCOMPARE(reasons->rows.size(), audit.cases.size() - 1);
    QCOMPARE(reasons->rows.front()[1].text, QString::fromStdString(audit.cases[1].px4.reason));
    // The stored design's RIP minimum time, in the table and in the text.
    const planning::DesignResult& r = project.design->result;
    QVERIFY(r.rip.tMin_s.has_value());
    const ReportTable* times = findTable(content, QStringLiteral("planner_minimum_times"));
    QVERIFY(times);
    QCOMPARE(times->rows.front()[0].text, QStringLiteral("RIP"));
    QCOMPARE(*times->rows.front()[1].value, *r.rip.tMin_s);
    QVERIFY(plain.contains(QString::number(*r.rip.tMin_s, 'f', 2)));
    const ReportTable* violations = findTable(content, QStringLiteral("planner_violations"));
    QVERIFY(violations);
    QCOMPARE(violations->rows.size(), r.atComparison.size());
    QCOMPARE(violations->rows.front()[4].text, QStringLiteral("%1/%2")
                                                   .arg(r.atComparison.front().violations.front().pairs)
                                                   .arg(r.atComparison.front().violations.front().samples));
    // Paper comparison: every sample project is one of the paper's airframes.
    QVERIFY2(text.contains(QStringLiteral("The airframe is the paper's")), qPrintable(file));
    QVERIFY(text.contains(QStringLiteral("printed cells for this airframe match")));
    // Figures are numbered, captioned and the captions name units.
    for (const ReportFigure& f : content.figures) {
        QVERIFY(text.contains(QStringLiteral("<b>Figure %1.</b>").arg(f.number)));
        // A unit as a word: "[m]", "in N m", "axes in m", "T = 16.90 s".
        static const QRegularExpression unit(QStringLiteral(R"(\[[^\]]+\]|\bin (m|N|N m|s|rad/s)\b|\d s\b)"));
        QVERIFY2(unit.match(f.caption).hasMatch(), qPrintable(f.id + QStringLiteral(": ") + f.caption));
        QVERIFY2(inkFraction(f.image) > 0.01, qPrintable(f.id));
    }
    QVERIFY(!content.figures.empty());
    QCOMPARE(content.figures.front().id, QStringLiteral("airframe_layout"));
    bool has3d = false;
    for (const ReportFigure& f : content.figures) {
        if (f.id != QLatin1String("paths_3d")) continue;
        has3d = true;
        // Its texts are drawn at fixed pixel sizes (the legend's at 12 px): printed at least at 7 pt
        // (once the picture was so wide that they printed at about 6 pt).
        const double printedPx = 12.0 * pdf_page::textWidthPx() * f.widthPercent / 100.0 / f.image.width();
        QVERIFY2(printedPx * 72.0 / pdf_page::kDpi >= 7.0,
                 qPrintable(QStringLiteral("the 3D picture's 12 px text prints at %1 pt").arg(printedPx * 0.75)));
    }
    QVERIFY(has3d);  // GL test: VTK is available

    // Tables as CSV and JSON beside it.
    for (const ReportTable& t : content.tables) {
        const QString csv = QString::fromUtf8(readAll(QDir(options.tablesDirectory).filePath(t.id + ".csv")));
        QVERIFY2(csv.startsWith(t.columns.front()), qPrintable(t.id));
        QCOMPARE(static_cast<std::size_t>(csv.count(QLatin1Char('\n'))), t.rows.size() + 1);
        const auto j =
            nlohmann::json::parse(readAll(QDir(options.tablesDirectory).filePath(t.id + ".json")).toStdString());
        QCOMPARE(j.at("rows").size(), t.rows.size());
        QCOMPARE(j.at("columns").size(), static_cast<std::size_t>(t.columns.size()));
    }
    const auto summaryJson =
        nlohmann::json::parse(readAll(QDir(options.tablesDirectory).filePath("fault_summary.json")).toStdString());
    QCOMPARE(summaryJson["rows"][0][3].get<double>(),
             table.summary.front().percent(table.summary.front().controllable));
    QVERIFY(QFile::exists(QDir(options.tablesDirectory).filePath("engine_fault_table.json")));
    QVERIFY(QFile::exists(QDir(options.tablesDirectory).filePath("engine_fault_audit.json")));
    QVERIFY(QFile::exists(QDir(options.tablesDirectory).filePath("engine_design.json")));

    // --- PDF through the library ---
    const QString pdf = dir.filePath(stem + QStringLiteral(".pdf"));
    QCOMPARE(writeProjectReport(project, nullptr, pdf, ReportOptions{}), QString());
    QVERIFY(readAll(pdf).startsWith("%PDF"));
    const auto pages = renderPages(pdf, dir.filePath(stem + QStringLiteral("-page")));
    MAVRISK_SKIP_WITHOUT(!QStandardPaths::findExecutable(QStringLiteral("pdftoppm")).isEmpty(),
                         "pdftoppm is not installed");
    QVERIFY2(pages.size() >= 8, qPrintable(QString::number(pages.size())));
    for (std::size_t i = 0; i < pages.size(); ++i)
        QVERIFY2(inkFraction(pages[i]) > 0.003, qPrintable(QStringLiteral("page %1 is blank").arg(i + 1)));
    QVERIFY(pages.front().height() > pages.front().width());  // A4 portrait
    QVERIFY(mavrisk::testing::savePicture(pages.front(), QStringLiteral("mavrisk-report-%1-page1.png").arg(stem)));
    MAVRISK_SKIP_WITHOUT(!QStandardPaths::findExecutable(QStringLiteral("pdftotext")).isEmpty(),
                         "pdftotext is not installed");
    const QString pdfWords = pdfText(pdf);
    QVERIFY2(!pdfWords.isEmpty(), "pdftotext found no text in the PDF");
    for (const QString& h : reportSectionHeadings()) QVERIFY2(pdfWords.contains(h), qPrintable(h));
    QVERIFY(pdfWords.contains(QStringLiteral("Page 1 of %1").arg(pages.size())));
    QVERIFY(pdfWords.contains(QString::number(*r.rip.tMin_s, 'f', 2)));

    // --- PDF through the command line (its own design run: the same numbers) ---
    const QString cliPdf = dir.filePath(stem + QStringLiteral("-cli.pdf"));
    QString out;
    QCOMPARE(runCli({QStringLiteral("report"), path, QStringLiteral("-o"), cliPdf}, &out), 0);
    QVERIFY2(readAll(cliPdf).startsWith("%PDF"), qPrintable(out));
    const auto cliPages = renderPages(cliPdf, dir.filePath(stem + QStringLiteral("-cli")));
    QVERIFY(cliPages.size() >= 8);
    QVERIFY(inkFraction(cliPages.front()) > 0.003);
    const QString cliWords = pdfText(cliPdf);
    if (!cliWords.isEmpty()) {
        for (const QString& h : reportSectionHeadings()) QVERIFY2(cliWords.contains(h), qPrintable(h));
        QVERIFY(cliWords.contains(QString::number(*r.rip.tMin_s, 'f', 2)));
        QVERIFY(cliWords.contains(QStringLiteral("Computed for this report")));
    }
}

void TestReport::simulationSection() {
    Project project = loadProject(testing::projectPath("octo-ppnnppnn.json").toStdString());
    project.design =
        std::make_shared<planning::StoredDesign>(runProjectDesign(project, projectDesignSettings(project)));
    const planning::PlannerRun* rsp = planning::findComparisonRun(project.design->result, "RSP");
    QVERIFY(rsp && rsp->plan.trajectory);
    const std::optional<WorstFault> worst = worstFault(*project.design, *rsp);
    QVERIFY(worst.has_value());
    QCOMPARE(worst->fault.fault.order(), 1);
    studio::SimulationRun run;
    run.planner = QStringLiteral("RSP");
    sim::SimulationSettings settings;
    settings.faults.push_back({worst->fault.time_s, worst->fault.fault.faults.front().rotor, 0.0});
    run.faults = settings.faults;
    run.result = sim::runSimulation(project.airframe, *rsp->plan.trajectory, settings);

    const ReportContent content = buildProjectReport(project, &run);
    const ReportTable* metrics = findTable(content, QStringLiteral("simulation_metrics"));
    QVERIFY(metrics);
    QCOMPARE(*metrics->rows[2][1].value, run.result.metrics.rmsPositionError_m);
    const ReportTable* faults = findTable(content, QStringLiteral("simulation_faults"));
    QVERIFY(faults);
    QCOMPARE(*faults->rows.front()[0].value, double(worst->fault.fault.faults.front().rotor + 1));
    QCOMPARE(*faults->rows.front()[1].value, worst->fault.time_s);
    bool plots = false;
    for (const ReportFigure& f : content.figures)
        plots |= f.id == QLatin1String("simulation") && inkFraction(f.image) > 0.01;
    QVERIFY(plots);
    const QString html = reportHtml(content, true);
    QVERIFY(!html.contains(QStringLiteral("No closed-loop simulation")));
    QVERIFY(!html.contains(QStringLiteral("Stale:")));
    QCOMPARE(findTable(content, QStringLiteral("simulation_settings"))->rows.front()[1].text, QStringLiteral("RSP"));

    // A design computed for other inputs is marked stale; no design says "not run".
    Project heavier = project;
    heavier.airframe.mass_kg *= 1.1;
    QVERIFY(!designIsCurrent(heavier));
    QVERIFY(reportHtml(buildProjectReport(heavier, nullptr), true).contains(QStringLiteral("Stale:")));
    Project none = project;
    none.design.reset();
    const QString noDesign = reportHtml(buildProjectReport(none, nullptr), false);
    QVERIFY(noDesign.contains(QStringLiteral("<b>Not run.</b> The project holds no planner comparison")));
    QVERIFY(!findTable(buildProjectReport(none, nullptr), QStringLiteral("planner_minimum_times")));

    // The studio's overload puts the tables beside the report.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("octo report.html"));
    QCOMPARE(writeProjectReport(project, &run, path), QString());
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("octo report-tables/simulation_metrics.csv"))));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("octo report-tables/fault_table.json"))));
}

void TestReport::cliSimulationAndTables() {
    QTemporaryDir dir;
    const QString html = dir.filePath(QStringLiteral("sim.html"));
    QString out;
    QCOMPARE(runCli({QStringLiteral("report"), testing::projectPath("octo-ppnnppnn.json"), QStringLiteral("-o"), html,
                     QStringLiteral("--simulate"), QStringLiteral("RIP"), QStringLiteral("--fault"),
                     QStringLiteral("M3@5"), QStringLiteral("--tables"), dir.filePath(QStringLiteral("t"))},
                    &out),
             0);
    QVERIFY2(out.contains(QStringLiteral("simulated RIP with fault M3 at t = 5 s")), qPrintable(out));
    const QString text = QString::fromUtf8(readAll(html));
    QVERIFY(text.contains(QStringLiteral("<h2>6 Simulation")));
    QVERIFY(!text.contains(QStringLiteral("No closed-loop simulation")));
    const QString faults = QString::fromUtf8(readAll(dir.filePath(QStringLiteral("t/simulation_faults.csv"))));
    QCOMPARE(faults, QStringLiteral("rotor,time [s],capacity after [–]\n3,5,0\n"));
    // Usage errors: exit 2; bad input: exit 1 with the message.
    QCOMPARE(runCli({QStringLiteral("report"), testing::projectPath("quad-pnpn.json")}, &out), 2);
    QVERIFY(out.contains(QStringLiteral("-o FILE.pdf")));
    QCOMPARE(runCli({QStringLiteral("report"), testing::projectPath("octo-ppnnppnn.json"), QStringLiteral("-o"),
                     dir.filePath(QStringLiteral("x.pdf")), QStringLiteral("--simulate"), QStringLiteral("XYZ")},
                    &out),
             1);
    QVERIFY2(out.contains(QStringLiteral("no planner \"XYZ\" with a plan")), qPrintable(out));
    QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("x.pdf"))));
    QCOMPARE(runCli({QStringLiteral("report"), QStringLiteral("--help")}, &out), 0);
    QVERIFY(out.contains(QStringLiteral("--simulate PLANNER")));
}

// The report on standard output (-o - with --format) and through a stream (/dev/stdout): the
// command's own words go to stderr then; without a format a stream is refused.
void TestReport::cliToStandardOutputAndStreams() {
    const QString project = testing::projectPath("quad-pnpn.json");
    const auto run = [&](const QStringList& args, QByteArray& out, QByteArray& err) {
        QProcess p;
        p.start(cliExecutable(), QStringList{QStringLiteral("report"), project, QStringLiteral("--no-plan")} + args);
        if (!p.waitForFinished(180000)) return -1;
        out = p.readAllStandardOutput();
        err = p.readAllStandardError();
        return p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    };
    QByteArray out, err;
    QCOMPARE(run({"-o", "-", "--format", "html"}, out, err), 0);
    QVERIFY2(out.trimmed().startsWith("<!DOCTYPE html") || out.trimmed().startsWith("<html"), out.left(80).constData());
    QVERIFY(out.trimmed().endsWith("</html>"));
    QVERIFY2(err.contains("wrote the report to standard output"), err.constData());
    QCOMPARE(run({"-o", "/dev/stdout", "--format", "pdf"}, out, err), 0);
    QVERIFY(out.startsWith("%PDF-"));
    QCOMPARE(run({"-o", "-"}, out, err), 1);
    QVERIFY2(err.contains("give the format (pdf or html)"), err.constData());
    QCOMPARE(out, QByteArray());
    QCOMPARE(run({"-o", "-", "--format", "docx"}, out, err), 2);
    QVERIFY2(err.contains("--format must be pdf or html, got 'docx'"), err.constData());
}

void TestReport::cliWithoutDisplay() {
    // No X display: the command switches to the offscreen platform and paints every figure but the
    // 3D path picture, which it says how to get.
    QTemporaryDir dir;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove(QStringLiteral("DISPLAY"));
    env.remove(QStringLiteral("QT_QPA_PLATFORM"));
    env.remove(QStringLiteral("WAYLAND_DISPLAY"));
    const QString html = dir.filePath(QStringLiteral("headless.html"));
    QString out;
    QCOMPARE(runCli({QStringLiteral("report"), testing::projectPath("hexa-pnpnpn.json"), QStringLiteral("-o"), html},
                    &out, &env),
             0);
    const QString text = QString::fromUtf8(readAll(html));
    QVERIFY(text.contains(QStringLiteral("xvfb-run")));
    for (const QString& h : reportSectionHeadings()) QVERIFY(text.contains(h));
    QVERIFY(text.count(QStringLiteral("data:image/png;base64,")) >= 5);
    // --no-plan: the planner sections say so.
    QCOMPARE(runCli({QStringLiteral("report"), testing::projectPath("quad-pnpn.json"), QStringLiteral("-o"), html,
                     QStringLiteral("--no-plan")},
                    &out, &env),
             0);
    QVERIFY(QString::fromUtf8(readAll(html)).contains(QStringLiteral("--no-plan")));
    // Without XDG_RUNTIME_DIR either (a bare headless machine): a refusal is the report's one line,
    // without Qt's note about the runtime folder before it.
    env.remove(QStringLiteral("XDG_RUNTIME_DIR"));
    QCOMPARE(runCli({QStringLiteral("report"), testing::projectPath("quad-pnpn.json"), QStringLiteral("-o"),
                     dir.filePath(QStringLiteral("r.txt")), QStringLiteral("--no-plan")},
                    &out, &env),
             1);
    QVERIFY2(out.startsWith(QStringLiteral("mavrisk report: ")) && out.count(QLatin1Char('\n')) == 1, qPrintable(out));
}

void TestReport::badPaths() {
    const Project project = loadProject(testing::projectPath("quad-pnpn.json").toStdString());
    QTemporaryDir dir;
    // Unknown suffix.
    const QString txt = dir.filePath(QStringLiteral("report.txt"));
    const QString e1 = writeProjectReport(project, nullptr, txt);
    QVERIFY2(e1.contains(txt) && e1.contains(QStringLiteral(".txt")), qPrintable(e1));
    // Unwritable: the "folder" is a file.
    const QString blocker = dir.filePath(QStringLiteral("blocker"));
    {
        QFile f(blocker);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("x");
    }
    for (const QString& name : {QStringLiteral("r.pdf"), QStringLiteral("r.html")}) {
        const QString bad = blocker + QLatin1Char('/') + name;
        const QString e = writeProjectReport(project, nullptr, bad);
        QVERIFY2(!e.isEmpty() && e.contains(bad), qPrintable(e));
    }
    const QString missing = dir.filePath(QStringLiteral("no/such/dir/r.pdf"));
    QVERIFY(writeProjectReport(project, nullptr, missing).contains(missing));
    // Nothing is left behind: only the blocker file.
    QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden),
             QStringList{QStringLiteral("blocker")});
    // The CLI: exit 1 and the message.
    QString out;
    QCOMPARE(runCli({QStringLiteral("report"), testing::projectPath("quad-pnpn.json"), QStringLiteral("-o"), txt,
                     QStringLiteral("--no-plan")},
                    &out),
             1);
    QVERIFY2(out.contains(QStringLiteral("unknown report format")), qPrintable(out));
    QVERIFY(!QFile::exists(txt));
}

void TestReport::studioExport() {
    // File > Export > Report of the main window: the open project with the comparison the planner
    // panel stored, tables beside the report.
    MAVRISK_SKIP_WITHOUT(VtkView::platformSupportsGl(), "the main window hosts VTK views: needs X (xvfb-run)");
    QStandardPaths::setTestModeEnabled(true);
    MainWindow w(sourceTreeFile("/projects"));
    QVERIFY(w.openProject(testing::projectPath("octo-ppnnppnn.json")));
    studio::Document* doc = w.document();
    auto design = std::make_shared<planning::StoredDesign>(
        runProjectDesign(doc->project(), projectDesignSettings(doc->project())));
    QVERIFY(doc->setDesign(design, QStringLiteral("Planner comparison")).accepted());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("studio.pdf"));
    // The report is built in a background job; the event loop keeps turning (a
    // zero-interval timer counts its turns while the job is busy) and the status bar names the file.
    QSignalSpy finished(&w, &MainWindow::reportFinished);
    int turnsWhileExporting = 0;
    QTimer ticker;
    QObject::connect(&ticker, &QTimer::timeout, [&] { turnsWhileExporting += w.isExportingReport(); });
    ticker.start(0);
    QVERIFY(w.exportReport(path));
    QVERIFY(w.isExportingReport());  // returned at once: the work goes on in the background
    QVERIFY(w.findChild<QProgressBar*>("reportProgress")->isVisible());
    QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 300000);
    ticker.stop();
    qInfo("event loop turns while the report was written: %d", turnsWhileExporting);
    QVERIFY2(turnsWhileExporting >= 3, qPrintable(QString::number(turnsWhileExporting)));
    QCOMPARE(finished.first().at(0).toBool(), true);
    QCOMPARE(finished.first().at(1).toString(), path);
    QVERIFY(readAll(path).startsWith("%PDF"));
    QVERIFY2(w.statusBar()->currentMessage().contains(path), qPrintable(w.statusBar()->currentMessage()));
    // The message has the room: the summary gives way to it (it did not, as a permanent widget).
    QVERIFY(!w.findChild<QLabel*>("statusSummary")->isVisible());
    QVERIFY(!w.findChild<QProgressBar*>("reportProgress")->isVisible());
    // The pictures drawn on the GUI thread beforehand are the report's figures (the worker draws no VTK).
    ReportOptions pictures;
    renderReportPictures(doc->project(), nullptr, pictures);
    QVERIFY(pictures.pathPicture && !pictures.pathPicture->isNull());
    QVERIFY(!pictures.simulationPicture);  // no simulation run
    pictures.glFigures = false;            // would render VTK itself: must not be needed
    const ReportContent content = buildProjectReport(doc->project(), nullptr, pictures);
    bool found = false;
    for (const ReportFigure& f : content.figures)
        if (f.id == QLatin1String("paths_3d")) found = f.image == *pictures.pathPicture;
    QVERIFY(found);

    // Cancel: nothing is written, the bar goes away.
    finished.clear();
    const QString cancelled = dir.filePath(QStringLiteral("cancelled.html"));
    QVERIFY(w.exportReport(cancelled));
    w.cancelReport();
    QCOMPARE(finished.count(), 1);
    QCOMPARE(finished.first().at(0).toBool(), false);
    QTRY_VERIFY_WITH_TIMEOUT(!w.isExportingReport(), 60000);
    QCOMPARE(finished.count(), 1);  // nothing delivered after the cancel
    QVERIFY(!QFile::exists(cancelled));
    QVERIFY(!w.findChild<QProgressBar*>("reportProgress")->isVisible());
    const QString csv =
        QString::fromUtf8(readAll(dir.filePath(QStringLiteral("studio-tables/planner_minimum_times.csv"))));
    QVERIFY2(csv.contains(QStringLiteral("RIP,") + QString::number(*design->result.rip.tMin_s, 'g', 12)),
             qPrintable(csv));
    QVERIFY(!w.exportReport(dir.filePath(QStringLiteral("studio.docx"))));  // refused with a message
    QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("studio.docx"))));
}

void TestReport::wrenchModel() {
    // A quadcopter whose axes lean 10 deg forward: under 4d the report says how large the neglected lateral
    // force is (m g tan 10 deg, 17.63 % of m g); under 6d it says so and lists e_Fx, e_Fy.
    Project project = loadProject(sourceTreePath("/tests/core/data/wrench6d/quad-tilt10.json"));
    ReportOptions options;
    options.glFigures = false;
    ReportContent content = buildProjectReport(project, nullptr, options);
    QString text = plainText(reportHtml(content, true));
    QVERIFY2(
        text.contains(QStringLiteral("Neglected lateral force")) && text.contains(QStringLiteral("17.63 % of m g")),
        qPrintable(text.left(3000)));
    const ReportTable* cases = findTable(content, QStringLiteral("fault_table"));
    QVERIFY(cases && !cases->columns.contains(QStringLiteral("e_Fx [N]")));
    project.analysis = AnalysisBlock{WrenchModel::Full6D};
    content = buildProjectReport(project, nullptr, options);
    text = plainText(reportHtml(content, true));
    QVERIFY(text.contains(QStringLiteral("Wrench model: 6-D")));
    QVERIFY(!text.contains(QStringLiteral("Neglected lateral force")));
    cases = findTable(content, QStringLiteral("fault_table"));
    QVERIFY(cases);
    QCOMPARE(cases->columns.indexOf(QStringLiteral("e_Fx [N]")), 9);
    QCOMPARE(cases->columns.size(), cases->rows.front().size());
    // Healthy: hover unreachable with F_x = 0; e_Fx = -m g sin(alpha) cos(alpha).
    const double alpha = 10 * M_PI / 180;
    QVERIFY(std::abs(*cases->rows.front()[9].value +
                     project.airframe.hoverThrust_N() * std::sin(alpha) * std::cos(alpha)) < 1e-9);
    // A planar frame under 4d gets neither paragraph.
    content = buildProjectReport(loadProject(testing::projectPath("quad-pnpn.json").toStdString()), nullptr, options);
    text = plainText(reportHtml(content, true));
    QVERIFY(!text.contains(QStringLiteral("Neglected lateral force")) &&
            !text.contains(QStringLiteral("Wrench model")));
}

QTEST_MAIN(TestReport)
#include "test_report.moc"
