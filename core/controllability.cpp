#include "core/controllability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/actuation.h"
#include "core/errors.h"

namespace mavrisk {

const char* hoverClassName(HoverClass c) {
    switch (c) {
        case HoverClass::Controllable:
            return "controllable";
        case HoverClass::Marginal:
            return "marginal";
        case HoverClass::Stabilizable:
            return "stabilizable";
        case HoverClass::Unstable:
            return "unstable";
    }
    return "unstable";
}

namespace {

// Positive and negative sense of each axis of [T, tau_x, tau_y, tau_z] (body x forward, y left, z up).
const char* const kPositive[4] = {"more thrust", "roll torque right side down", "pitch torque nose down",
                                  "yaw torque counter-clockwise (seen from above)"};
const char* const kNegative[4] = {"less thrust", "roll torque left side down", "pitch torque nose up",
                                  "yaw torque clockwise (seen from above)"};

// Axes whose component prints as non-zero at two decimals, largest first.
std::vector<int> visibleAxes(const Eigen::Vector4d& n) {
    std::vector<int> axes;
    for (int i = 0; i < 4; ++i)
        if (std::abs(n[i]) >= 0.005) axes.push_back(i);
    std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return std::abs(n[a]) > std::abs(n[b]); });
    return axes;
}

}  // namespace

std::string describeDirection(const Eigen::Vector4d& n) {
    const std::vector<int> axes = visibleAxes(n);
    if (axes.empty()) return "no direction";
    auto phrase = [&](int i) { return std::string(n[i] > 0 ? kPositive[i] : kNegative[i]); };
    if (axes.size() == 1) return phrase(axes[0]);
    std::string text = "a combination of ";
    for (std::size_t k = 0; k < axes.size(); ++k) {
        if (k) text += k + 1 == axes.size() ? " and " : ", ";
        char weight[16];
        std::snprintf(weight, sizeof weight, " (%.2f)", std::abs(n[axes[k]]));
        text += phrase(axes[k]) + weight;
    }
    return text;
}

std::string describeWeakDirection(const WeakDirection& w) {
    const std::string direction = describeDirection(w.normal);
    if (w.equality) return "cannot add or take away " + direction + " (set without interior)";
    if (w.blocked) return "cannot add " + direction;
    const std::vector<int> axes = visibleAxes(w.normal);
    char amount[64];
    if (axes.size() == 1)
        std::snprintf(amount, sizeof amount, "%.4g %s of ", w.slack, axes[0] == 0 ? "N" : "N m");
    else
        std::snprintf(amount, sizeof amount, "%.4g (N, N m mixed) along ", w.slack);
    return std::string("can add at most ") + amount + direction;
}

namespace {

void validate(const ControllabilitySettings& s) {
    auto check = [](const char* field, double v) {
        if (!std::isfinite(v) || v < 0)
            throw ValidationError(field, "must be a finite number >= 0, got " + std::to_string(v));
    };
    check("controllability.zero_tolerance", s.zeroTolerance);
    check("controllability.margin_tolerance", s.marginTolerance);
}

HoverAnalysis analyze(const Airframe& airframe, const ActuationMatrix& A, const FaultCase& fault,
                      const ControllabilitySettings& settings) {
    HoverAnalysis h;
    h.fault = fault;
    h.capacity = fault.capacity(airframe.capacities());
    h.uRef = hoverWrench(airframe);
    const Eigen::Index m = A.cols();
    const Eigen::VectorXd upper = airframe.omegaMaxSquared();

    // eq. (31) in scaled variables Omega_s = omega_max^2 y, y in [0, 1], so the problem is
    // well conditioned; the residual is unchanged by the scaling.
    const Eigen::MatrixXd G = applyCapacity(A, h.capacity) * upper.asDiagonal();
    const BvlsResult full =
        solveBoundedLeastSquares(G, h.uRef, Eigen::VectorXd::Zero(m), Eigen::VectorXd::Ones(m), settings.bvls);
    h.ep = full.residual;
    h.omegaSquared = upper.cwiseProduct(full.x);
    // Yaw released (Sec. 3.2): the same problem without the tau_z row.
    const Eigen::MatrixXd G3 = G.topRows(3);
    const BvlsResult yawFree = solveBoundedLeastSquares(G3, h.uRef.head<3>(), Eigen::VectorXd::Zero(m),
                                                        Eigen::VectorXd::Ones(m), settings.bvls);
    h.epYawFree = yawFree.residual;
    h.converged = full.converged && yawFree.converged;

    const double scale = std::max(1.0, h.uRef.norm());
    const double zero = settings.zeroTolerance * scale;
    if (full.residualNorm <= zero)
        h.paperClass = HoverClass::Controllable;
    else if (yawFree.residualNorm <= zero)
        h.paperClass = HoverClass::Stabilizable;
    else
        h.paperClass = HoverClass::Unstable;

    const AdmissibleSet set = computeAdmissibleSet(A, upper, h.capacity);
    h.facets = static_cast<int>(set.facets.size());
    h.setDimension = set.dimension;
    if (h.paperClass != HoverClass::Controllable) {
        h.hoverClass = h.paperClass;
        h.margin = -full.residualNorm;  // outside: minus the distance to the set
        return h;
    }
    // Reachable: the margin (the ACAI of Du, Quan et al.) decides between controllable and marginal. A set
    // without interior has every point on its boundary.
    h.margin = set.hasInterior() ? std::max(0.0, set.minimumSlack(h.uRef)) : 0.0;
    const double marginZero = settings.marginTolerance * scale;
    h.hoverClass = h.margin > marginZero ? HoverClass::Controllable : HoverClass::Marginal;
    for (const Facet& f : set.facets) {
        const double slack = f.offset - f.normal.dot(h.uRef);
        if (slack <= h.margin + marginZero) h.weakDirections.push_back({f.normal, slack, slack <= marginZero, false});
    }
    std::stable_sort(h.weakDirections.begin(), h.weakDirections.end(),
                     [](const WeakDirection& a, const WeakDirection& b) { return a.slack < b.slack; });
    for (const Eigen::Vector4d& e : set.equalities) h.weakDirections.push_back({e, 0.0, true, true});
    return h;
}

}  // namespace

HoverAnalysis analyzeHover(const Airframe& airframe, const FaultCase& fault, const ControllabilitySettings& settings) {
    validate(settings);
    return analyze(airframe, actuationMatrix(airframe), fault, settings);
}

std::vector<OrderSummary> summarize(const std::vector<HoverAnalysis>& cases) {
    std::map<int, OrderSummary> byOrder;
    for (const HoverAnalysis& h : cases) {
        OrderSummary& s = byOrder[h.fault.order()];
        s.order = h.fault.order();
        ++s.cases;
        if (h.hoverClass == HoverClass::Controllable)
            ++s.controllable;
        else if (h.hoverClass == HoverClass::Marginal)
            ++s.marginal;
        else if (h.hoverClass == HoverClass::Stabilizable)
            ++s.stabilizable;
        else
            ++s.unstable;
    }
    std::vector<OrderSummary> out;
    for (auto& [order, s] : byOrder) out.push_back(s);
    return out;
}

FaultTable analyzeFaultTable(const Airframe& airframe, const std::vector<FaultCase>& cases,
                             const ControllabilitySettings& settings, ProgressSink* progress) {
    validate(settings);
    FaultTable table;
    const ActuationMatrix A = actuationMatrix(airframe);
    table.cases.reserve(cases.size());
    for (std::size_t i = 0; i < cases.size(); ++i) {
        throwIfCancelled(progress);
        table.cases.push_back(analyze(airframe, A, cases[i], settings));
        reportProgress(progress, static_cast<double>(i + 1) / static_cast<double>(cases.size()), "fault table");
    }
    table.summary = summarize(table.cases);
    return table;
}

}  // namespace mavrisk
