// mavrisk audit: the pre-flight fault audit of a project's airframe (docs/fault-audit.md).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "app/cli.h"
#include "core/analysis/exports.h"
#include "core/analysis/fault_audit.h"
#include "core/exchange/exchange.h"
#include "core/project/project.h"

namespace mavrisk::cli {

namespace {

const char* kAuditHelp =
    "Usage: mavrisk audit PROJECT [--max-order K] [--condition-limit X] [--hover-thrust-limit R] [--json FILE|-]\n"
    "\n"
    "Pre-flight fault audit: for the healthy case and every combination of 1..K failed rotors, the\n"
    "allocation a flight stack computes after removing them (rank and condition number of the remaining\n"
    "effectiveness matrix, the largest pseudo-inverse gain, a near-singular flag), the hover class and\n"
    "margin, the hover thrust ratio and yaw authority left, and the PX4 CA_FAILURE_MODE, whether to stop\n"
    "the opposite motor, and the ArduPilot thrust margin, each with its reason (docs/fault-audit.md).\n"
    "  --max-order K            all combinations of 1..K failed rotors (default 2, at most the rotor count)\n"
    "  --condition-limit X      near-singular above this row-normalised condition number (default 20)\n"
    "  --hover-thrust-limit R   hover thrust ratio kept after a fault, 0 < R <= 1 (default 0.5)\n"
    "  --json FILE              JSON (fields in docs/cli.md); - for standard output\n"
    "Without --json a readable table is printed, each case's reasons under it.\n";

double positiveNumber(const std::string& flag, const std::string& value) {
    double v = 0;
    if (!exchange::parseNumber(value, v) || !std::isfinite(v) || v <= 0)
        throw UsageError{flag + " needs a number > 0, got '" + value + "'"};
    return v;
}

std::string padded(std::string s, std::size_t width) {
    if (s.size() < width) s.resize(width, ' ');
    return s;
}

}  // namespace

int runAudit(const Args& args, std::ostream& out, std::ostream&) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << kAuditHelp;
        return kExitOk;
    }
    std::string projectPath, jsonTarget, value;
    long long maxOrder = -1;  // -1: 2, or the rotor count when it has fewer rotors
    FaultAuditSettings settings;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeValue(args, i, "--max-order", value)) {
            char* end = nullptr;
            errno = 0;
            const long long k = std::strtoll(value.c_str(), &end, 10);
            if (value.empty() || *end != '\0' || k < 0 || errno == ERANGE)
                throw UsageError{"--max-order needs a whole number >= 0, got '" + value + "'"};
            maxOrder = k;
        } else if (takeValue(args, i, "--condition-limit", value)) {
            settings.conditionLimit = positiveNumber("--condition-limit", value);
        } else if (takeValue(args, i, "--hover-thrust-limit", value)) {
            settings.hoverThrustLimit = positiveNumber("--hover-thrust-limit", value);
        } else if (takeValue(args, i, "--json", value)) {
            jsonTarget = value;
        } else {
            takeProjectArgument(args[i], projectPath);
        }
    }
    if (projectPath.empty()) throw UsageError{"no project file given"};
    checkOutputTargets({projectPath}, {{"--json", jsonTarget}});
    if (settings.conditionLimit < 1)
        throw ValidationError("--condition-limit",
                              "must be at least 1 (no matrix is better conditioned), got " + value);
    if (settings.hoverThrustLimit > 1)
        throw ValidationError("--hover-thrust-limit", "must be at most 1 (full thrust), got " + value);
    const Project project = loadProject(projectPath);
    const Airframe& airframe = project.airframe;
    if (maxOrder < 0) maxOrder = std::min(2, airframe.rotorCount());
    if (maxOrder > airframe.rotorCount())
        throw ValidationError("--max-order", std::to_string(maxOrder) + " exceeds the rotor count " +
                                                 std::to_string(airframe.rotorCount()) + " of " + projectPath);
    if (faultCaseCount(airframe.rotorCount(), static_cast<int>(maxOrder)) > kMaxFaultCases)
        throw ValidationError("--max-order", "order " + std::to_string(maxOrder) + " of " +
                                                 std::to_string(airframe.rotorCount()) +
                                                 " rotors gives more than the " + std::to_string(kMaxFaultCases) +
                                                 " fault cases enumerated at once");
    settings.maxOrder = static_cast<int>(maxOrder);
    const FaultAudit audit = auditFaults(airframe, settings);

    if (!jsonTarget.empty()) {
        Outputs outputs(out);
        outputs.add(jsonTarget, faultAuditToJson(airframe, audit).dump(2) + "\n");
        outputs.commit();
        return kExitOk;
    }
    out << project.name << " (" << airframe.rotorCount() << " rotors, m = " << airframe.mass_kg
        << " kg, healthy thrust-to-weight " << tableNumber(audit.healthyThrustToWeight, "%.3f") << ")\n"
        << "allocation after removing the failed rotors: rank and condition number of the row-normalised "
           "effectiveness matrix\n(near-singular above "
        << tableNumber(settings.conditionLimit, "%.3g")
        << "), largest pseudo-inverse gain against the healthy one, the two closest rows; hover thrust\n"
           "ratio = m g over the remaining rotors' full thrust (ArduPilot margin: at most "
        << tableNumber(settings.hoverThrustLimit, "%.3g") << "); yaw authority at hover against the healthy one\n\n";
    out << "fault      left rank     cond  gain x  closest rows        class          margin  hover %  yaw %  "
           "CA_FAILURE_MODE  stop opposite  AP margin\n";
    for (const FaultAuditCase& c : audit.cases) {
        const AllocationAfterRemoval& a = c.allocation;
        std::string rows = std::string(wrenchAxisName(a.closestRowA)) + "/" + wrenchAxisName(a.closestRowB) + " " +
                           tableNumber(a.closestRowAngle_deg, "%.2f");
        out << padded(c.fault.name(), 10) << ' ' << printfNumber("%4.0f", a.rotorsLeft) << ' '
            << printfNumber("%4.0f", a.rank) << ' '
            << (std::isfinite(a.conditionNumber) ? tableNumber(a.conditionNumber, "%8.3g") : std::string("     inf"))
            << (a.nearSingular ? '!' : ' ') << tableNumber(a.gainGrowth, "%6.3g") << "  " << padded(rows, 19) << ' '
            << padded(hoverClassName(c.hoverClass), 13) << ' ' << tableNumber(c.margin, "%8.4f") << ' '
            << (std::isfinite(c.hoverThrustRatio) ? tableNumber(100 * c.hoverThrustRatio, "%8.1f")
                                                  : std::string("       -"))
            << ' ' << (c.yaw ? tableNumber(100 * c.yaw->authorityFraction, "%6.1f") : std::string("     -")) << "  "
            << padded(c.fault.order() == 0 ? "-"
                      : c.px4.failureMode  ? std::to_string(*c.px4.failureMode)
                                           : "none",
                      15)
            << "  "
            << padded(c.px4.oppositeRotor < 0 ? "-"
                      : c.px4.stopOpposite    ? "yes (rotor " + std::to_string(c.px4.oppositeRotor + 1) + ")"
                                              : "no (rotor " + std::to_string(c.px4.oppositeRotor + 1) + ")",
                      13)
            << "  " << (c.ardupilot.thrustMarginOk ? "ok" : "short") << '\n';
    }
    out << "\n! near-singular: a plain pseudo-inverse allocator amplifies demands and geometry errors\n";
    out << "\nreasons:\n";
    for (const FaultAuditCase& c : audit.cases) {
        if (c.fault.order() == 0) continue;
        out << c.fault.name() << "\n  PX4: " << c.px4.reason << '\n';
        if (!c.px4.oppositeReason.empty()) out << "  opposite motor: " << c.px4.oppositeReason << '\n';
        out << "  ArduPilot: " << c.ardupilot.reason << '\n';
    }
    return kExitOk;
}

}  // namespace mavrisk::cli
