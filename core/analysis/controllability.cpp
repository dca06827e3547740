#include "core/analysis/controllability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/analysis/actuation.h"
#include "core/base/errors.h"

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

// Positive and negative sense of each axis of [T, tau_x, tau_y, tau_z, F_x, F_y] (body x forward, y left, z up).
const char* const kPositive[6] = {"more thrust",
                                  "roll torque right side down",
                                  "pitch torque nose down",
                                  "yaw torque counter-clockwise (seen from above)",
                                  "forward force",
                                  "leftward force"};
const char* const kNegative[6] = {"less thrust",          "roll torque left side down",
                                  "pitch torque nose up", "yaw torque clockwise (seen from above)",
                                  "backward force",       "rightward force"};

// Axes whose component prints as non-zero at two decimals, largest first.
std::vector<int> visibleAxes(const Wrench6& n) {
    std::vector<int> axes;
    for (int i = 0; i < 6; ++i)
        if (std::abs(n[i]) >= 0.005) axes.push_back(i);
    std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return std::abs(n[a]) > std::abs(n[b]); });
    return axes;
}

Wrench6 joined(const Eigen::Vector4d& n, const Eigen::Vector2d& lateral) {
    Wrench6 w;
    w << n, lateral;
    return w;
}

}  // namespace

std::string describeDirection(const Eigen::Vector4d& normal) {
    return describeDirection(normal, Eigen::Vector2d::Zero());
}

std::string describeDirection(const Eigen::Vector4d& normal, const Eigen::Vector2d& lateral) {
    const Wrench6 n = joined(normal, lateral);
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
    const std::string direction = describeDirection(w.normal, w.normalLateral);
    if (w.equality) return "cannot add or take away " + direction + " (set without interior)";
    if (w.blocked) return "cannot add " + direction;
    const std::vector<int> axes = visibleAxes(joined(w.normal, w.normalLateral));
    char amount[64];
    if (axes.size() == 1)
        std::snprintf(amount, sizeof amount, "%.4g %s of ", w.slack, axes[0] == 0 || axes[0] >= 4 ? "N" : "N m");
    else
        std::snprintf(amount, sizeof amount, "%.4g (N, N m mixed) along ", w.slack);
    return std::string("can add at most ") + amount + direction;
}

Wrench6 HoverAnalysis::ep6() const { return joined(ep, epLateral); }

Eigen::Matrix<double, 5, 1> HoverAnalysis::epYawFree5() const {
    Eigen::Matrix<double, 5, 1> e;
    e << epYawFree, epYawFreeLateral;
    return e;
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

// The paper's class from eq. (31)'s residuals: zero with every row, zero with yaw released, or neither
// (tolerance relative to the reference wrench's scale).
HoverClass paperClassOf(double fullResidual, double yawFreeResidual, double scale,
                        const ControllabilitySettings& settings) {
    const double zero = settings.zeroTolerance * scale;
    if (fullResidual <= zero) return HoverClass::Controllable;
    if (yawFreeResidual <= zero) return HoverClass::Stabilizable;
    return HoverClass::Unstable;
}

// The lateral force of Omega*: under 4d what the model neglects (docs/wrench-6d.md).
// G4 are the scaled T/torque rows (4 x m, variables y = Omega / omega_max^2 in [0, 1]), y the minimiser found.
void setLateralForce(const Airframe& airframe, const Eigen::MatrixXd& G4, const Eigen::VectorXd& y,
                     const ControllabilitySettings& settings, HoverAnalysis& h) {
    h.tiltedAxes = hasTiltedAxes(airframe);
    if (!h.tiltedAxes) return;
    const Eigen::MatrixXd L = lateralForceMatrix(airframe) * h.capacity.asDiagonal();
    h.lateralForce_N = L * h.omegaSquared;
    h.lateralForceFraction = h.lateralForce_N.norm() / airframe.hoverThrust_N();
    // Smallest lateral force with the same T/torque wrench: min |L y| subject to G4 y = G4 y*, y in [0, 1]^m,
    // with the equality as rows weighted 1e6 (their residual is then ~1e-12 of the lateral force).
    const Eigen::Index m = G4.cols();
    constexpr double kWeight = 1e6;
    Eigen::MatrixXd stacked(6, m);
    stacked << kWeight * G4, L * airframe.omegaMaxSquared().asDiagonal();
    Eigen::VectorXd target = Eigen::VectorXd::Zero(6);
    target.head<4>() = kWeight * (G4 * y);
    const BvlsResult r = solveBoundedLeastSquares(stacked, target, Eigen::VectorXd::Zero(m), Eigen::VectorXd::Ones(m),
                                                  settings.bvls, &y);
    h.minimumLateralForce_N = std::min(r.residual.tail<2>().norm(), h.lateralForce_N.norm());
    h.minimumLateralForceFraction = h.minimumLateralForce_N / airframe.hoverThrust_N();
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
    setLateralForce(airframe, G, full.x, settings, h);

    const double scale = std::max(1.0, h.uRef.norm());
    h.paperClass = paperClassOf(full.residualNorm, yawFree.residualNorm, scale, settings);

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

// The 6-D wrench model (docs/wrench-6d.md): the same tests as analyze() on u = [T, tau_x, tau_y, tau_z, F_x,
// F_y], u_ref = [m g, 0, 0, 0, 0, 0], with the margin measured in the wrench space the rotors actuate.
HoverAnalysis analyze6(const Airframe& airframe, const ActuationMatrix6& A, const FaultCase& fault,
                       const ControllabilitySettings& settings) {
    HoverAnalysis h;
    h.wrench = WrenchModel::Full6D;
    h.fault = fault;
    h.capacity = fault.capacity(airframe.capacities());
    const Wrench6 u = hoverWrench6(airframe);
    h.uRef = u.head<4>();
    const Eigen::Index m = A.cols();
    const Eigen::VectorXd upper = airframe.omegaMaxSquared();

    // eq. (31) with the lateral rows, in scaled variables y in [0, 1].
    const Eigen::MatrixXd G = A * h.capacity.asDiagonal() * upper.asDiagonal();
    const BvlsResult full =
        solveBoundedLeastSquares(G, u, Eigen::VectorXd::Zero(m), Eigen::VectorXd::Ones(m), settings.bvls);
    h.ep = full.residual.head<4>();
    h.epLateral = full.residual.tail<2>();
    h.omegaSquared = upper.cwiseProduct(full.x);
    // Yaw released: without the tau_z row; the lateral forces must still vanish.
    Eigen::MatrixXd G5(5, m);
    G5 << G.topRows(3), G.bottomRows(2);
    Eigen::VectorXd u5(5);
    u5 << u.head<3>(), u.tail<2>();
    const BvlsResult yawFree =
        solveBoundedLeastSquares(G5, u5, Eigen::VectorXd::Zero(m), Eigen::VectorXd::Ones(m), settings.bvls);
    h.epYawFree = yawFree.residual.head<3>();
    h.epYawFreeLateral = yawFree.residual.tail<2>();
    h.converged = full.converged && yawFree.converged;
    setLateralForce(airframe, G.topRows(4), full.x, settings, h);

    const double scale = std::max(1.0, u.norm());
    h.paperClass = paperClassOf(full.residualNorm, yawFree.residualNorm, scale, settings);

    const AdmissibleSet6 set = computeAdmissibleSet6(A, upper, h.capacity);
    h.facets = static_cast<int>(set.facets.size());
    h.setDimension = set.dimension;
    h.wrenchDimension = set.wrenchDimension();
    if (h.paperClass != HoverClass::Controllable) {
        h.hoverClass = h.paperClass;
        h.margin = -full.residualNorm;
        return h;
    }
    h.margin = set.hasInterior() ? std::max(0.0, set.minimumSlack(u)) : 0.0;
    const double marginZero = settings.marginTolerance * scale;
    h.hoverClass = h.margin > marginZero ? HoverClass::Controllable : HoverClass::Marginal;
    for (const Facet6& f : set.facets) {
        const double slack = f.offset - f.normal.dot(u);
        if (slack <= h.margin + marginZero)
            h.weakDirections.push_back({f.normal.head<4>(), slack, slack <= marginZero, false, f.normal.tail<2>()});
    }
    std::stable_sort(h.weakDirections.begin(), h.weakDirections.end(),
                     [](const WeakDirection& a, const WeakDirection& b) { return a.slack < b.slack; });
    for (const Wrench6& e : set.equalities) h.weakDirections.push_back({e.head<4>(), 0.0, true, true, e.tail<2>()});
    return h;
}

}  // namespace

HoverAnalysis analyzeHover(const Airframe& airframe, const FaultCase& fault, const ControllabilitySettings& settings) {
    validate(settings);
    if (settings.wrench == WrenchModel::Full6D) return analyze6(airframe, actuationMatrix6(airframe), fault, settings);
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
    table.wrench = settings.wrench;
    table.tiltedAxes = hasTiltedAxes(airframe);
    const ActuationMatrix A = actuationMatrix(airframe);
    const ActuationMatrix6 A6 =
        settings.wrench == WrenchModel::Full6D ? actuationMatrix6(airframe) : ActuationMatrix6();
    table.cases.reserve(cases.size());
    for (std::size_t i = 0; i < cases.size(); ++i) {
        throwIfCancelled(progress);
        table.cases.push_back(settings.wrench == WrenchModel::Full6D ? analyze6(airframe, A6, cases[i], settings)
                                                                     : analyze(airframe, A, cases[i], settings));
        reportProgress(progress, static_cast<double>(i + 1) / static_cast<double>(cases.size()), "fault table");
    }
    table.summary = summarize(table.cases);
    return table;
}

}  // namespace mavrisk
