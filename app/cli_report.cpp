// mavrisk report: the project report (HTML or PDF) headless. Needs Qt (fonts, images, the PDF
// writer), so it is built into `mavrisk` only with the studio.
#include <QApplication>
#include <QSurfaceFormat>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>

#include "app/cli.h"
#include "app/cli_progress.h"
#include "app/cli_wrench.h"
#include "core/base/errors.h"
#include "core/planning/design_procedure.h"
#include "core/planning/design_store.h"
#include "core/project/design_requests.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "core/sim/simulation.h"
#include "core/sim/simulation_json.h"
#include "report/report.h"
#include "studio/document.h"

namespace mavrisk::cli {

namespace {

const char* kReportHelp =
    "Usage: mavrisk report PROJECT -o FILE.pdf|FILE.html|- [--format pdf|html] [--no-plan]\n"
    "                      [--simulate PLANNER [--fault SPEC@TIME] [--attitude-reference small-angle|exact]]\n"
    "                      [--tables DIR] [--wrench 4d|6d]\n"
    "\n"
    "Writes the project report: airframe (layout, parameters, actuation matrix), fault table up to\n"
    "double faults with its summary, admissible-set pictures (healthy, the worst single fault and the\n"
    "planner's modes of interest), planner comparison (Tables 8-13 style, RSP vs RSP*, step log),\n"
    "planned paths and fault-readiness maps, an optional simulated flight and, for the paper's\n"
    "airframes, the paper's Tables 1-7 printed vs computed. Every figure and table is numbered and\n"
    "captioned with units. The format follows the suffix: .html/.htm is one self-contained file\n"
    "(figures embedded as PNG), .pdf is A4 with page numbers. Files are replaced atomically.\n"
    "  -o FILE, --output FILE  the report to write (required); - is standard output, and a device,\n"
    "                          FIFO or /dev/stdout is written through (give --format then)\n"
    "  --format pdf|html       the format when the name has no .pdf/.html suffix\n"
    "  --wrench 4d|6d          the fault table's wrench model (default: the project's analysis.wrench, else\n"
    "                          4d; docs/wrench-6d.md)\n"
    "  --no-plan               without a stored planner comparison in the project, leave the planner\n"
    "                          sections empty (default: run the design procedure with the project's\n"
    "                          planner block, all single faults when it names no modes; ~1-3 s)\n"
    "  --simulate PLANNER      fly that planner's plan (RIP, \"RCP M1\", RSP, RSP*, ...) in closed loop\n"
    "                          with the project's simulation settings and report the flight\n"
    "  --fault SPEC@TIME       the fault of that flight, e.g. M3@8.5, 1,6@4 or 3:40%@8.5 (rotor 3 at 40 %) [s]\n"
    "                          (default: the plan's worst single fault at its worst moment, the most\n"
    "                          negative readiness margin)\n"
    "  --attitude-reference R  controller of that flight: small-angle (the paper's eq. 26) or exact\n"
    "                          (thrust-vector inversion; default: the simulation block's, exact when\n"
    "                          it names none). The flight starts in the plan's own state with a tilt\n"
    "                          limit of 89 deg (unless the simulation block sets one), as\n"
    "                          `mavrisk simulate --plan` and the studio.\n"
    "  --tables DIR            also write every table as DIR/<table>.csv and DIR/<table>.json, plus\n"
    "                          the engine's own fault-table and design exports\n"
    "Display: every figure but one is painted without OpenGL. The 3D path picture (VTK) needs an X\n"
    "display: with DISPLAY set it is included; without one the command switches to Qt's offscreen\n"
    "platform by itself, leaves that picture out and says so in the report (run it as\n"
    "`xvfb-run -a mavrisk report ...` to have it on a machine without a display).\n"
    "Exit codes: 0 written, 1 bad input (project, planner, fault, unwritable path), 2 usage.\n";

QtMessageHandler g_qtMessageHandler = nullptr;

// Qt notes that XDG_RUNTIME_DIR is unset on a headless machine (and takes a folder of its own):
// nothing the report's user has to act on, and it came before the report's own message.
void dropRuntimeDirNote(QtMsgType type, const QMessageLogContext& context, const QString& message) {
    if (message.startsWith(QLatin1String("QStandardPaths: XDG_RUNTIME_DIR"))) return;
    if (g_qtMessageHandler) g_qtMessageHandler(type, context, message);
}

}  // namespace

int runReport(const Args& args, std::ostream& out, std::ostream& err) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << kReportHelp;
        return kExitOk;
    }
    std::string projectPath, output, reportFormat, tables, simulatePlanner, faultSpec, attitude, value;
    bool noPlan = false;
    std::optional<WrenchModel> wrench;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeWrenchOption(args, i, wrench))
            continue;
        else if (takeValue(args, i, "-o", value) || takeValue(args, i, "--output", value))
            output = value;
        else if (takeValue(args, i, "--format", value)) {
            if (value != "pdf" && value != "html")
                throw UsageError{"--format must be pdf or html, got '" + printableText(value.substr(0, 40)) + "'"};
            reportFormat = value;
        } else if (args[i] == "--no-plan")
            noPlan = true;
        else if (takeValue(args, i, "--simulate", value))
            simulatePlanner = value;
        else if (takeValue(args, i, "--fault", value))
            faultSpec = value;
        else if (takeValue(args, i, "--attitude-reference", value))
            attitude = value;
        else if (takeValue(args, i, "--tables", value))
            tables = value;
        else
            takeProjectArgument(args[i], projectPath);
    }
    if (projectPath.empty()) throw UsageError{"no project file given"};
    if (output.empty()) throw UsageError{"no report file given (-o FILE.pdf or -o FILE.html)"};
    if (!faultSpec.empty() && simulatePlanner.empty()) throw UsageError{"--fault needs --simulate PLANNER"};
    if (!attitude.empty() && simulatePlanner.empty()) throw UsageError{"--attitude-reference needs --simulate PLANNER"};
    if (!attitude.empty() && attitude != "small-angle" && attitude != "exact")
        throw UsageError{"--attitude-reference must be small-angle or exact, got '" + attitude + "'"};

    checkOutputTargets({projectPath}, {{"-o", output}});
    // The report on standard output: what the command says about itself goes to stderr.
    const std::string reportPath = output == "-" ? std::string("/dev/stdout") : output;
    std::ostream& info = output == "-" ? err : out;
    if (const QString error =
            report::checkReportPath(QString::fromStdString(reportPath), QString::fromStdString(reportFormat));
        !error.isEmpty())
        throw ValidationError("-o", error.toStdString());
    Project project = loadProject(projectPath);
    if (wrench) project.analysis = AnalysisBlock{*wrench};
    const int rotors = project.airframe.rotorCount();
    // Parse the fault before any long work: "3:0.4@8.5" is rotor 3 at 40 % from 8.5 s (core/analysis/faults.h).
    std::optional<TimedFault> fault;
    if (!faultSpec.empty()) fault = parseTimedFault(faultSpec, rotors, "--fault");

    // Qt: the offscreen platform unless there is a display (the figures need no GL).
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY") &&
        qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QSurfaceFormat format = QSurfaceFormat::defaultFormat();
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    QSurfaceFormat::setDefaultFormat(format);
    static int qtArgc = 1;
    static char name[] = "mavrisk";
    static char* qtArgv[] = {name, nullptr};
    g_qtMessageHandler = qInstallMessageHandler(dropRuntimeDirNote);
    std::unique_ptr<QApplication> app;
    if (!QCoreApplication::instance()) app = std::make_unique<QApplication>(qtArgc, qtArgv);

    report::ReportOptions options;
    options.tablesDirectory = QString::fromStdString(tables);
    options.format = QString::fromStdString(reportFormat);
    const QString platform = QGuiApplication::platformName();
    options.glFigures = platform != QLatin1String("offscreen") && platform != QLatin1String("minimal");

    std::unique_ptr<StderrProgress> progress = commandProgress("report", err);
    const bool designNeeded = !project.design && !noPlan;
    SubProgress designPart(progress.get(), 0.0, designNeeded ? 0.4 : 0.0, "design: ");
    SubProgress reportPart(progress.get(), designNeeded ? 0.4 : 0.0, 1.0, "report: ");
    options.progress = progress ? &reportPart : nullptr;
    std::optional<ProjectDesign> design;
    if (project.design || !noPlan) {
        // The same engine call as the studio's planner panel and `mavrisk plan`.
        design = namingProject(projectPath, [&] { return ensureDesign(project, &designPart); });
        if (!design->stored) {
            project.design = design->design;
            options.designNote = QStringLiteral(
                "Computed for this report by <code>mavrisk report</code> (not stored in "
                "the project file).");
        }
    } else {
        options.noDesignNote = QStringLiteral(
            "<b>Not run</b> (<code>--no-plan</code>, and the project holds no "
            "stored planner comparison).");
    }

    std::unique_ptr<studio::SimulationRun> run;
    if (!simulatePlanner.empty()) {
        if (!design)
            throw UsageError{"--simulate needs a planner comparison: the project has none and --no-plan was given"};
        const planning::PlannerRun* plan = &findPlan(*design, simulatePlanner, "--simulate " + simulatePlanner);
        if (!fault) {
            if (const std::optional<WorstFault> worst = worstFault(*design->design, *plan)) fault = worst->fault;
        }
        if (!fault)
            throw ValidationError("--simulate " + simulatePlanner,
                                  "the plan has no readiness margins to pick a fault from; give --fault SPEC@TIME");
        sim::SimulationSettings settings = planFlightSettings(project);  // as `mavrisk simulate --plan`
        if (!attitude.empty())
            settings.attitudeReference = sim::parseAttitudeReference(attitude, "--attitude-reference");
        const PlanFlight flight = planFlight(project, *plan, sim::faultEvents(*fault), settings);
        CancelFlag never;
        run = std::make_unique<studio::SimulationRun>();
        run->planner = QString::fromStdString(plan->name);
        run->faults = flight.settings.faults;
        run->result = flyPlan(project.airframe, flight, &never);
        info << "simulated " << plan->name << " with fault " << fault->fault.name() << " at t = " << fault->time_s
             << " s: " << (run->result.crashed ? "crashed (" + run->result.crashMessage + ")" : std::string("no crash"))
             << ", e_R = " << run->result.metrics.eR_m << " m\n";
    }

    const QString error = report::writeProjectReport(project, run.get(), QString::fromStdString(reportPath), options);
    progress.reset();  // the bar's line cleared before the command's last words
    if (!error.isEmpty()) {
        err << "mavrisk report: " << printableText(error.toStdString()) << "\n";
        return kExitBadInput;
    }
    info << "wrote " << (output == "-" ? std::string("the report to standard output") : output)
         << (tables.empty() ? "" : " and the tables in " + tables) << "\n";
    return kExitOk;
}

}  // namespace mavrisk::cli
