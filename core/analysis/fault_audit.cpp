#include "core/analysis/fault_audit.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/analysis/actuation.h"
#include "core/analysis/admissible_set.h"
#include "core/base/errors.h"

namespace mavrisk {

const char* wrenchAxisName(int row) {
    static const char* const kNames[4] = {"thrust", "roll", "pitch", "yaw"};
    return row >= 0 && row < 4 ? kNames[row] : "?";
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

void validate(const FaultAuditSettings& s, int rotorCount) {
    auto positive = [](const char* field, double v) {
        if (!std::isfinite(v) || v <= 0)
            throw ValidationError(field, "must be a finite number > 0, got " + std::to_string(v));
    };
    if (s.maxOrder < 0 || s.maxOrder > rotorCount)
        throw ValidationError("audit.max_order", std::to_string(s.maxOrder) + " is outside 0.." +
                                                     std::to_string(rotorCount) + " (the rotor count)");
    positive("audit.rank_tolerance", s.rankTolerance);
    if (s.rankTolerance >= 1)
        throw ValidationError("audit.rank_tolerance", "must be below 1, got " + std::to_string(s.rankTolerance));
    positive("audit.condition_limit", s.conditionLimit);
    if (s.conditionLimit < 1)
        throw ValidationError("audit.condition_limit", "must be at least 1 (no matrix is better conditioned), got " +
                                                           std::to_string(s.conditionLimit));
    positive("audit.hover_thrust_limit", s.hoverThrustLimit);
    if (s.hoverThrustLimit > 1)
        throw ValidationError("audit.hover_thrust_limit",
                              "must be at most 1 (full thrust), got " + std::to_string(s.hoverThrustLimit));
    positive("audit.opposite_tolerance", s.oppositeTolerance);
}

std::string fmt(const char* spec, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, spec, v);
    return buf;
}

double fullThrust(const Airframe& a, const Eigen::VectorXd& capacity) {
    double t = 0;
    for (int i = 0; i < a.rotorCount(); ++i) {
        const Rotor& r = a.rotors[i];
        t += r.thrustCoefficient * capacity[i] * r.omegaMax_radps * r.omegaMax_radps * r.axis.normalized().z();
    }
    return t;
}

// tau_z range on the line [m g, 0, 0, t] through the admissible set (its inequalities, equalities as pairs).
std::optional<YawAuthority> yawRange(const Airframe& a, const ActuationMatrix& A, const Eigen::VectorXd& capacity) {
    const AdmissibleSet set = computeAdmissibleSet(A, a.omegaMaxSquared(), capacity);
    const Eigen::Vector4d u0 = hoverWrench(a);
    const double tolerance = 1e-9 * std::max(1.0, u0.norm());
    double lo = -kInfinity, hi = kInfinity;
    for (const Facet& f : set.hRepresentation()) {
        const double room = f.offset - f.normal.dot(u0);
        const double nz = f.normal[3];
        if (std::abs(nz) < 1e-12) {
            if (room < -tolerance) return std::nullopt;
        } else if (nz > 0) {
            hi = std::min(hi, room / nz);
        } else {
            lo = std::max(lo, room / nz);
        }
    }
    if (lo > hi + tolerance) return std::nullopt;
    YawAuthority y;
    y.torqueMin_Nm = std::min(lo, hi);
    y.torqueMax_Nm = std::max(lo, hi);
    y.authority_Nm = std::max(0.0, std::min(y.torqueMax_Nm, -y.torqueMin_Nm));
    return y;
}

int classRank(HoverClass c) {
    switch (c) {
        case HoverClass::Controllable:
            return 3;
        case HoverClass::Marginal:
            return 2;
        case HoverClass::Stabilizable:
            return 1;
        case HoverClass::Unstable:
            return 0;
    }
    return 0;
}

std::string rotorName(int rotor0) { return "rotor " + std::to_string(rotor0 + 1); }

std::string allocationWords(const AllocationAfterRemoval& a, const FaultAuditSettings& s) {
    if (a.rank < 4) return "the effectiveness matrix has rank " + std::to_string(a.rank) + " (an axis is lost)";
    if (a.nearSingular)
        return "the effectiveness matrix is near-singular (condition " + fmt("%.3g", a.conditionNumber) + " > " +
               fmt("%.3g", s.conditionLimit) + "; the " + wrenchAxisName(a.weakestRow) + " row is " +
               fmt("%.2f", a.weakestRowAngle_deg) + " deg from the span of the others, the " +
               wrenchAxisName(a.closestRowA) + " and " + wrenchAxisName(a.closestRowB) + " rows " +
               fmt("%.2f", a.closestRowAngle_deg) + " deg apart; pseudo-inverse gains up to " +
               fmt("%.3g", a.gainGrowth) + " times the healthy ones)";
    return "the allocation keeps rank 4 (condition " + fmt("%.3g", a.conditionNumber) + ")";
}

Px4Advice px4Advice(const FaultAuditCase& c, const FaultAuditSettings& s) {
    Px4Advice p;
    const int order = c.fault.order();
    if (order == 0) {
        p.reason = "no fault";
        return p;
    }
    const std::string allocation = allocationWords(c.allocation, s);
    if (c.hoverClass == HoverClass::Unstable) {
        p.reason = "hover is not reachable even with yaw released (margin " + fmt("%.4g", c.margin) +
                   "): no CA_FAILURE_MODE keeps the vehicle in the air; plan for a termination or parachute";
        return p;
    }
    if (order > 1) {
        p.failureMode = 1;
        p.reason =
            "CA_FAILURE_MODE 1 removes only the first failed motor (PX4 handles a failure when none is "
            "handled yet and exactly one motor failed); after removing all " +
            std::to_string(order) + ", " + allocation;
        return p;
    }
    if (c.allocation.nearSingular) {
        p.failureMode = 0;
        p.reason = "removing the motor leaves a near-singular allocation: " + allocation +
                   "; a pseudo-inverse allocator amplifies demands and geometry errors (PX4 before dropping "
                   "unreachable axes lifted a hexacopter off at idle this way)";
        return p;
    }
    p.failureMode = 1;
    p.reason = "removing the motor from the effectiveness matrix lets the pseudo-inverse redistribute: " + allocation;
    if (c.hoverClass == HoverClass::Stabilizable)
        p.reason += "; hover is reachable only with yaw released, and PX4 keeps trying to hold yaw: expect a spin";
    else if (c.hoverClass == HoverClass::Marginal)
        p.reason +=
            "; hover lies on the boundary of the admissible set: no disturbance in its weak direction can "
            "be rejected";
    else
        p.reason += "; hover margin " + fmt("%.4g", c.margin);
    return p;
}

ArdupilotAdvice ardupilotAdvice(const FaultAuditCase& c, double healthyThrust, double weight,
                                const FaultAuditSettings& s) {
    ArdupilotAdvice a;
    const double remaining = c.hoverThrustRatio > 0 ? weight / c.hoverThrustRatio : 0;
    a.thrustMarginOk = c.hoverThrustRatio <= s.hoverThrustLimit;
    a.requiredThrustToWeight = remaining > 0 ? healthyThrust / (remaining * s.hoverThrustLimit) : kInfinity;
    const std::string limit = fmt("%.3g", s.hoverThrustLimit);
    if (!std::isfinite(c.hoverThrustRatio)) {
        a.reason = "no thrust is left";
        return a;
    }
    a.reason = "hover takes " + fmt("%.1f", 100 * c.hoverThrustRatio) + " % of the remaining rotors' full thrust (" +
               (a.thrustMarginOk ? "within" : "above") + " the " + fmt("%.0f", 100 * s.hoverThrustLimit) +
               " % kept for control";
    a.reason += a.thrustMarginOk ? ")" : "; ArduPilot warns of potential thrust loss when a motor saturates)";
    a.reason += "; to keep at most " + limit +
                " after this fault the healthy frame needs a thrust-to-weight ratio of " +
                fmt("%.3g", a.requiredThrustToWeight);
    return a;
}

void adviseOpposite(const Airframe& airframe, const FaultAuditSettings& s, FaultAuditCase& c) {
    if (c.fault.order() != 1 || c.fault.faults[0].capacity != 0) return;
    const int rotor = c.fault.faults[0].rotor;
    const int opposite = oppositeRotor(airframe, rotor, s.oppositeTolerance);
    c.px4.oppositeRotor = opposite;
    if (opposite < 0) {
        c.px4.oppositeReason = rotorName(rotor) + " has no geometric opposite";
        return;
    }
    FaultCase pair;
    pair.faults = {{std::min(rotor, opposite), 0.0}, {std::max(rotor, opposite), 0.0}};
    const HoverAnalysis h = analyzeHover(airframe, pair, s.controllability);
    const AllocationAfterRemoval alloc = allocationAfterRemoval(airframe, pair.capacity(airframe.capacities()), s);
    const int single = classRank(c.hoverClass), both = classRank(h.hoverClass);
    const std::string names = "stopping " + rotorName(opposite) + " as well (" + pair.name() + ")";
    const std::string outcome = std::string(hoverClassName(h.hoverClass)) + ", margin " + fmt("%.4g", h.margin) + "; " +
                                allocationWords(alloc, s);
    if (alloc.nearSingular) {
        c.px4.oppositeReason = names + " leaves a near-singular allocation: do not stop it (" + outcome + ")";
    } else if (both > single || (both == single && both >= classRank(HoverClass::Marginal) &&
                                 h.margin > c.margin + s.controllability.marginTolerance *
                                                           std::max(1.0, hoverWrench(airframe).norm()))) {
        c.px4.stopOpposite = true;
        c.px4.oppositeReason = names + " is better than " + c.fault.name() + " alone (" + hoverClassName(c.hoverClass) +
                               ", margin " + fmt("%.4g", c.margin) + "): " + outcome;
    } else {
        c.px4.oppositeReason = names + " gains nothing over " + c.fault.name() + " alone (" +
                               hoverClassName(c.hoverClass) + ", margin " + fmt("%.4g", c.margin) + "): " + outcome;
    }
}

}  // namespace

int oppositeRotor(const Airframe& airframe, int rotor, double tolerance) {
    const Eigen::Vector3d& r = airframe.rotors[rotor].position_m;
    const double arm = r.head<2>().norm();
    if (arm <= 0) return -1;
    int best = -1;
    double bestDistance = kInfinity;
    for (int j = 0; j < airframe.rotorCount(); ++j) {
        if (j == rotor) continue;
        const double d = (airframe.rotors[j].position_m.head<2>() + r.head<2>()).norm();
        if (d < bestDistance) {
            bestDistance = d;
            best = j;
        }
    }
    return bestDistance <= tolerance * arm ? best : -1;
}

namespace {

// The allocation statistics of G = A diag(theta) diag(omega_max^2), gainGrowth left at 1.
AllocationAfterRemoval allocationStatistics(const Airframe& airframe, const Eigen::VectorXd& capacity,
                                            const FaultAuditSettings& settings) {
    const ActuationMatrix A = actuationMatrix(airframe);
    const Eigen::MatrixXd G = applyCapacity(A, capacity) * airframe.omegaMaxSquared().asDiagonal();
    AllocationAfterRemoval out;
    out.rotorsLeft = static_cast<int>((capacity.array() > 0).count());

    // Row-normalised: the condition number, the rank and the angles do not depend on the rows' units then.
    Eigen::MatrixXd N = G;
    for (int i = 0; i < 4; ++i) {
        const double norm = G.row(i).norm();
        if (norm > 0) N.row(i) /= norm;
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svdN(N);
    const Eigen::VectorXd sn = svdN.singularValues();
    const double largest = sn.size() ? sn[0] : 0;
    out.rank = 0;
    for (Eigen::Index i = 0; i < sn.size(); ++i)
        if (largest > 0 && sn[i] > settings.rankTolerance * largest) ++out.rank;
    out.conditionNumber = out.rank == 4 ? largest / sn[3] : kInfinity;
    out.nearSingular = out.rank == 4 && out.conditionNumber > settings.conditionLimit;

    // Pseudo-inverse of G itself (the gains in physical units), truncated like the rank.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(G, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd sg = svd.singularValues();
    Eigen::VectorXd inv = Eigen::VectorXd::Zero(sg.size());
    for (Eigen::Index i = 0; i < sg.size() && i < out.rank; ++i) inv[i] = 1.0 / sg[i];
    const Eigen::MatrixXd pinv = svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();  // m x 4
    for (int k = 0; k < 4; ++k) out.pseudoInverseGain[k] = pinv.col(k).cwiseAbs().maxCoeff();

    double bestCos = -1;
    for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) {
            const double cosine = std::min(1.0, std::abs(N.row(a).dot(N.row(b))));
            if (cosine > bestCos) {
                bestCos = cosine;
                out.closestRowA = a;
                out.closestRowB = b;
            }
        }
    out.closestRowAngle_deg = std::acos(bestCos) * 180 / M_PI;

    // The row nearest the span of the other three: sin(angle) = |its part orthogonal to that span|.
    out.weakestRowAngle_deg = 90;
    for (int i = 0; i < 4; ++i) {
        Eigen::MatrixXd others(3, N.cols());
        for (int k = 0, r = 0; k < 4; ++k)
            if (k != i) others.row(r++) = N.row(k);
        const Eigen::VectorXd row = N.row(i).transpose();
        const Eigen::VectorXd coefficients = others.transpose().completeOrthogonalDecomposition().solve(row);
        const Eigen::VectorXd inSpan = others.transpose() * coefficients;
        const double angle = std::atan2((row - inSpan).norm(), inSpan.norm()) * 180 / M_PI;
        if (angle < out.weakestRowAngle_deg) {
            out.weakestRowAngle_deg = angle;
            out.weakestRow = i;
        }
    }
    return out;
}

}  // namespace

AllocationAfterRemoval allocationAfterRemoval(const Airframe& airframe, const Eigen::VectorXd& capacity,
                                              const FaultAuditSettings& settings) {
    AllocationAfterRemoval out = allocationStatistics(airframe, capacity, settings);
    const AllocationAfterRemoval healthy = allocationStatistics(airframe, airframe.capacities(), settings);
    out.gainGrowth = 0;
    for (int k = 0; k < 4; ++k)
        if (healthy.pseudoInverseGain[k] > 0)
            out.gainGrowth = std::max(out.gainGrowth, out.pseudoInverseGain[k] / healthy.pseudoInverseGain[k]);
    return out;
}

FaultAudit auditFaults(const Airframe& airframe, const FaultAuditSettings& settings, ProgressSink* progress) {
    validateAirframe(airframe);
    validate(settings, airframe.rotorCount());
    std::vector<FaultCase> faults = enumerateFaultCases(airframe.rotorCount(), settings.maxOrder);
    ControllabilitySettings controllability = settings.controllability;
    controllability.wrench = WrenchModel::Planar4D;
    SubProgress hoverPart(progress, 0.0, 0.5, "hover ");
    const FaultTable table = analyzeFaultTable(airframe, faults, controllability, &hoverPart);

    FaultAudit audit;
    audit.settings = settings;
    audit.settings.controllability = controllability;
    const ActuationMatrix A = actuationMatrix(airframe);
    const double weight = airframe.hoverThrust_N();
    const double healthyThrust = fullThrust(airframe, airframe.capacities());
    audit.healthyThrustToWeight = healthyThrust / weight;
    const std::optional<YawAuthority> healthyYaw = yawRange(airframe, A, airframe.capacities());

    audit.cases.reserve(faults.size());
    for (std::size_t i = 0; i < faults.size(); ++i) {
        throwIfCancelled(progress);
        const HoverAnalysis& h = table.cases[i];
        FaultAuditCase c;
        c.fault = faults[i];
        c.hoverClass = h.hoverClass;
        c.margin = h.margin;
        c.allocation = allocationAfterRemoval(airframe, h.capacity, audit.settings);
        const double thrust = fullThrust(airframe, h.capacity);
        c.hoverThrustRatio = thrust > 0 ? weight / thrust : kInfinity;
        c.yaw = yawRange(airframe, A, h.capacity);
        if (c.yaw && healthyYaw && healthyYaw->authority_Nm > 0)
            c.yaw->authorityFraction = c.yaw->authority_Nm / healthyYaw->authority_Nm;
        c.px4 = px4Advice(c, audit.settings);
        adviseOpposite(airframe, audit.settings, c);
        c.ardupilot = ardupilotAdvice(c, healthyThrust, weight, audit.settings);
        audit.cases.push_back(std::move(c));
        reportProgress(progress, 0.5 + 0.5 * static_cast<double>(i + 1) / static_cast<double>(faults.size()),
                       "allocation");
    }
    return audit;
}

namespace {

CellTone classTone(HoverClass c) {
    return c == HoverClass::Controllable ? CellTone::Good : c == HoverClass::Marginal ? CellTone::Plain : CellTone::Bad;
}

std::string failureModeText(const FaultAuditCase& c) {
    if (c.fault.order() == 0) return "-";
    return c.px4.failureMode ? std::to_string(*c.px4.failureMode) : "none";
}

std::string oppositeText(const FaultAuditCase& c) {
    if (c.px4.oppositeRotor < 0) return "-";
    return (c.px4.stopOpposite ? "yes (rotor " : "no (rotor ") + std::to_string(c.px4.oppositeRotor + 1) + ")";
}

}  // namespace

Table faultAuditTable(const FaultAudit& audit) {
    const FaultAuditSettings& s = audit.settings;
    Table t;
    t.id = "fault_audit";
    t.title = "Fault audit";
    t.caption = "Pre-flight fault audit up to order " + std::to_string(s.maxOrder) +
                ": the allocation after removing the failed rotors (rank and condition number of the row-normalised "
                "effectiveness matrix, near-singular above " +
                generalText(s.conditionLimit, 3) +
                "; gain growth: the largest pseudo-inverse gain over the healthy one; the two closest rows and their "
                "angle), the hover class and margin, the hover thrust in % of the remaining rotors' full thrust, the "
                "yaw authority at hover in % of the healthy frame's, the PX4 CA_FAILURE_MODE and whether to stop the "
                "opposite motor, and the ArduPilot thrust margin (hover thrust ratio at most " +
                generalText(s.hoverThrustLimit, 3) + ").";
    t.columns = {{"fault", ""},           {"rotors left", ""},   {"rank", ""},
                 {"condition", ""},       {"near-singular", ""}, {"gain growth", ""},
                 {"closest rows", ""},    {"row angle", "deg"},  {"class", ""},
                 {"margin", "N | N m"},   {"hover thrust", "%"}, {"yaw authority", "%"},
                 {"CA_FAILURE_MODE", ""}, {"stop opposite", ""}, {"ArduPilot margin", ""}};
    for (const FaultAuditCase& c : audit.cases) {
        const AllocationAfterRemoval& a = c.allocation;
        std::vector<TableCell> row;
        row.push_back(textCell(c.fault.name()));
        row.push_back(countCell(a.rotorsLeft));
        row.push_back(countCell(a.rank));
        TableCell condition = std::isfinite(a.conditionNumber) ? generalCell(a.conditionNumber, 3) : textCell("inf");
        if (a.nearSingular) condition.tone = CellTone::Bad;
        row.push_back(condition);
        row.push_back(textCell(a.nearSingular ? "yes" : "no", a.nearSingular ? CellTone::Bad : CellTone::Plain));
        row.push_back(generalCell(a.gainGrowth, 3));
        row.push_back(textCell(std::string(wrenchAxisName(a.closestRowA)) + "/" + wrenchAxisName(a.closestRowB)));
        row.push_back(fixedCell(a.closestRowAngle_deg, 2));
        row.push_back(textCell(hoverClassName(c.hoverClass), classTone(c.hoverClass)));
        row.push_back(fixedCell(c.margin, 4));
        row.push_back(fixedCell(100 * c.hoverThrustRatio, 1));
        row.push_back(c.yaw ? fixedCell(100 * c.yaw->authorityFraction, 1) : textCell("-"));
        TableCell mode = textCell(failureModeText(c));
        mode.detail = c.px4.reason;
        row.push_back(mode);
        TableCell opposite = textCell(oppositeText(c), c.px4.stopOpposite ? CellTone::Good : CellTone::Plain);
        opposite.detail = c.px4.oppositeReason;
        row.push_back(opposite);
        TableCell margin = textCell(c.ardupilot.thrustMarginOk ? "ok" : "short",
                                    c.ardupilot.thrustMarginOk ? CellTone::Good : CellTone::Bad);
        margin.detail = c.ardupilot.reason;
        row.push_back(margin);
        t.rows.push_back(std::move(row));
    }
    return t;
}

Table faultAuditReasonsTable(const FaultAudit& audit) {
    Table t;
    t.id = "fault_audit_reasons";
    t.title = "Fault audit reasons";
    t.caption =
        "Why each setting of the fault audit fits: PX4's control allocator removes the first failed motor "
        "from its effectiveness matrix with CA_FAILURE_MODE 1; stopping the opposite motor is advised only "
        "when the pair leaves a better allocation; ArduPilot asks for thrust in reserve so that no motor "
        "saturates.";
    t.columns = {{"fault", ""}, {"PX4", ""}, {"opposite motor", ""}, {"ArduPilot", ""}};
    for (const FaultAuditCase& c : audit.cases) {
        if (c.fault.order() == 0) continue;
        t.rows.push_back({textCell(c.fault.name()), textCell(c.px4.reason),
                          textCell(c.px4.oppositeReason.empty() ? "-" : c.px4.oppositeReason),
                          textCell(c.ardupilot.reason)});
    }
    return t;
}

}  // namespace mavrisk
