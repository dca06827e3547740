#include "core/controllability.h"

#include <map>

#include "core/actuation.h"

namespace mavrisk {

const char* hoverClassName(HoverClass c) {
    switch (c) {
        case HoverClass::Controllable:
            return "controllable";
        case HoverClass::Stabilizable:
            return "stabilizable";
        case HoverClass::Unstable:
            return "unstable";
    }
    return "unstable";
}

namespace {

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

    const double zero = settings.zeroTolerance * std::max(1.0, h.uRef.norm());
    if (full.residualNorm <= zero)
        h.hoverClass = HoverClass::Controllable;
    else if (yawFree.residualNorm <= zero)
        h.hoverClass = HoverClass::Stabilizable;
    else
        h.hoverClass = HoverClass::Unstable;

    if (settings.computeFacets) {
        const AdmissibleSet set = computeAdmissibleSet(A, upper, h.capacity);
        h.facets = static_cast<int>(set.facets.size());
        h.setDimension = set.dimension;
        if (h.hoverClass != HoverClass::Controllable)
            h.margin = -full.residualNorm;  // outside: minus the distance to the set
        else if (set.hasInterior())
            h.margin = std::max(0.0, set.minimumSlack(h.uRef));
        else
            h.margin = 0.0;  // a set without interior: every point is on its boundary
    } else {
        h.margin = h.hoverClass == HoverClass::Controllable ? 0.0 : -full.residualNorm;
    }
    return h;
}

}  // namespace

HoverAnalysis analyzeHover(const Airframe& airframe, const FaultCase& fault, const ControllabilitySettings& settings) {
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
