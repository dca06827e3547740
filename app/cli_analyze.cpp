// mavrisk analyze: the fault table of Sec. 3.3 for a project's airframe.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/cli.h"
#include "app/cli_wrench.h"
#include "core/analysis/actuation.h"
#include "core/analysis/controllability.h"
#include "core/analysis/exports.h"
#include "core/project/project.h"

namespace mavrisk::cli {

namespace {

const char* kAnalyzeHelp =
    "Usage: mavrisk analyze PROJECT [--max-order K] [--fault SPEC]... [--wrench 4d|6d] [--json FILE|-] [--csv FILE|-]\n"
    "                       [--paper-sign]\n"
    "\n"
    "Controllability of hover (u_ref = [m g, 0, 0, 0]) for the healthy case and every fault case,\n"
    "by exact bounded least squares on the actuation matrix (eq. 31), again with yaw released.\n"
    "  --max-order K   all combinations of 1..K failed rotors (default 2, at most the rotor count)\n"
    "  --fault SPEC    only this case (repeatable): rotors from 1, comma-separated, each optionally\n"
    "                  with a remaining capacity: 1,6  3:0.4  M16  healthy\n"
    "  --wrench 4d|6d  4d: the paper's u = [T, tau_x, tau_y, tau_z]; 6d: u = [T, tau_x, tau_y, tau_z, F_x, F_y]\n"
    "                  with the lateral forces of tilted rotor axes (docs/wrench-6d.md); default: the\n"
    "                  project's analysis.wrench, else 4d\n"
    "  --json FILE     JSON (fields in docs/cli.md); - for standard output\n"
    "  --csv FILE      CSV, one row per case; - for standard output\n"
    "  --paper-sign    print A*Omega - u_ref as the paper's tables do (JSON/CSV always hold eq. 31's e_p)\n"
    "Without --json/--csv a readable table is printed.\n";

}  // namespace

int runAnalyze(const Args& args, std::ostream& out, std::ostream&) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << kAnalyzeHelp;
        return kExitOk;
    }
    std::string projectPath, jsonTarget, csvTarget, value;
    long long maxOrder = -1;  // -1: the default, 2 or the rotor count when it has fewer rotors
    bool paperSign = false;
    std::vector<std::string> faultSpecs;
    std::optional<WrenchModel> wrench;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeWrenchOption(args, i, wrench)) {
            continue;
        } else if (takeValue(args, i, "--max-order", value)) {
            char* end = nullptr;
            errno = 0;
            const long long k = std::strtoll(value.c_str(), &end, 10);
            if (value.empty() || *end != '\0' || k < 0 || errno == ERANGE)
                throw UsageError{"--max-order needs a whole number >= 0, got '" + value + "'"};
            maxOrder = k;  // compared with the rotor count before any narrowing
        } else if (takeValue(args, i, "--fault", value)) {
            faultSpecs.push_back(value);
        } else if (takeValue(args, i, "--json", value)) {
            jsonTarget = value;
        } else if (takeValue(args, i, "--csv", value)) {
            csvTarget = value;
        } else if (args[i] == "--paper-sign") {
            paperSign = true;
        } else {
            takeProjectArgument(args[i], projectPath);
        }
    }
    if (projectPath.empty()) throw UsageError{"no project file given"};
    checkOutputTargets({projectPath}, {{"--json", jsonTarget}, {"--csv", csvTarget}});
    const Project project = loadProject(projectPath);
    const Airframe& airframe = project.airframe;

    std::vector<FaultCase> cases;
    if (faultSpecs.empty()) {
        if (maxOrder < 0) maxOrder = std::min(2, airframe.rotorCount());
        if (maxOrder > airframe.rotorCount())
            throw ValidationError("--max-order", std::to_string(maxOrder) + " exceeds the rotor count " +
                                                     std::to_string(airframe.rotorCount()) + " of " + projectPath);
        try {
            cases = enumerateFaultCases(airframe.rotorCount(), static_cast<int>(maxOrder));
        } catch (const ValidationError& e) {  // beyond the cases enumerated at once (core/analysis/faults.h)
            throw ValidationError("--max-order", std::string(e.what()).substr(e.field().size() + 2));
        }
    } else {
        for (const std::string& s : faultSpecs) cases.push_back(parseFaultSpec(s, airframe.rotorCount()));
    }
    ControllabilitySettings settings;
    settings.wrench = chosenWrenchModel(project, wrench);
    const FaultTable table = analyzeFaultTable(airframe, cases, settings);

    Outputs outputs(out);
    if (!jsonTarget.empty()) outputs.add(jsonTarget, faultTableToJsonText(airframe, table, settings, 2));
    if (!csvTarget.empty()) outputs.add(csvTarget, faultTableToCsv(table));
    outputs.commit();
    if (!jsonTarget.empty() || !csvTarget.empty()) return kExitOk;
    if (settings.wrench == WrenchModel::Full6D) {
        printFaultTable6(out, project, table, settings, paperSign);
        return kExitOk;
    }

    out << project.name << " (" << airframe.rotorCount() << " rotors, m = " << airframe.mass_kg << " kg, u_ref = ["
        << tableNumber(airframe.hoverThrust_N(), "%.4f") << " N, 0, 0, 0])\n"
        << (paperSign ? "A*Omega - u_ref (the paper's printed sign)" : "e_p = u_ref - A*Omega* (eq. 31)")
        << "; T in N, torques in N m; margin = signed distance of u_ref to the set boundary\n"
        << "marginal: hover reachable only on the boundary (margin <= "
        << tableNumber(settings.marginTolerance * std::max(1.0, hoverWrench(airframe).norm()), "%.3g")
        << "): no disturbance in a weak direction can be rejected\n\n";
    out << "fault        e_T       e_tau_x   e_tau_y   e_tau_z  | yaw-free: e_T  e_tau_x   e_tau_y  | class          "
           "margin  facets\n";
    const double sign = paperSign ? -1.0 : 1.0;
    for (const HoverAnalysis& h : table.cases) {
        std::string name = h.fault.name();
        name.resize(std::max<std::size_t>(name.size(), 10), ' ');
        out << name;
        for (int i = 0; i < 4; ++i) out << ' ' << tableNumber(sign * h.ep[i], "%9.4f");
        out << "  |";
        for (int i = 0; i < 3; ++i) out << ' ' << tableNumber(sign * h.epYawFree[i], "%9.4f");
        std::string cls = hoverClassName(h.hoverClass);
        cls.resize(13, ' ');
        out << "  | " << cls << ' ' << tableNumber(h.margin, "%8.4f") << ' ' << h.facets;
        if (h.setDimension < 4 && h.setDimension >= 0) out << " (no interior, dim " << h.setDimension << ")";
        out << '\n';
        if (h.hoverClass == HoverClass::Marginal)
            for (const WeakDirection& w : h.weakDirections)
                out << "             weak: " << describeWeakDirection(w) << '\n';
    }
    out << "\nsummary:\n";
    for (const OrderSummary& s : table.summary) {
        char buf[400];
        std::snprintf(
            buf, sizeof buf,
            "  order %d: %d cases, %d controllable (%.1f %%), %d marginal (%.1f %%), %d stabilizable (%.1f %%), "
            "%d unstable (%.1f %%); controllability lost in %.1f %% (the paper's count, marginal cases are "
            "controllable there)\n",
            s.order, s.cases, s.controllable, s.percent(s.controllable), s.marginal, s.percent(s.marginal),
            s.stabilizable, s.percent(s.stabilizable), s.unstable, s.percent(s.unstable),
            s.percent(s.stabilizable + s.unstable));
        out << buf;
    }
    printNeglectedLateralForce(out, airframe, table);
    return kExitOk;
}

}  // namespace mavrisk::cli
