#pragma once
// Fault-dependent controllability test of Sec. 3.2 (eq. 31) and the fault table of Sec. 3.3.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/admissible_set.h"
#include "core/airframe.h"
#include "core/bvls.h"
#include "core/faults.h"
#include "core/progress.h"

namespace mavrisk {

enum class HoverClass { Controllable, Stabilizable, Unstable };
const char* hoverClassName(HoverClass c);  // "controllable" / "stabilizable" / "unstable"

struct ControllabilitySettings {
    // A residual counts as zero when ||e|| <= zeroTolerance * max(1, ||u_ref||). Exact BVLS leaves
    // ~1e-15 relative on reachable hovers; the smallest genuine losses in the paper's frames are
    // above 1e-3 N m, so 1e-9 separates them by six orders of magnitude.
    double zeroTolerance = 1e-9;
    bool computeFacets = true;  // margin and facet count need the H-representation
    BvlsSettings bvls;
};

struct HoverAnalysis {
    FaultCase fault;
    Eigen::VectorXd capacity;
    Eigen::Vector4d uRef;
    Eigen::Vector4d ep;            // e_p = u_ref - A diag(theta) Omega* (eq. 31 sign)
    Eigen::Vector3d epYawFree;     // same with the yaw row removed: [T, tau_x, tau_y]
    Eigen::VectorXd omegaSquared;  // one minimiser Omega* (not unique beyond 4 rotors)
    HoverClass hoverClass = HoverClass::Unstable;
    double margin = 0;     // signed distance of u_ref to the set boundary (>0 inside)
    int facets = 0;        // distinct facets of the admissible set (within its affine hull)
    int setDimension = 0;  // 4 unless the set has no interior
    bool converged = true;
    // The paper's tables print A Omega* - u_ref (ERRATA.md).
    Eigen::Vector4d epPaperSign() const { return -ep; }
};

HoverAnalysis analyzeHover(const Airframe& airframe, const FaultCase& fault,
                           const ControllabilitySettings& settings = {});

struct OrderSummary {
    int order = 0;
    int cases = 0, controllable = 0, stabilizable = 0, unstable = 0;
    double percent(int count) const { return cases ? 100.0 * count / cases : 0.0; }
};

struct FaultTable {
    std::vector<HoverAnalysis> cases;
    std::vector<OrderSummary> summary;  // one per order present, ascending
};

FaultTable analyzeFaultTable(const Airframe& airframe, const std::vector<FaultCase>& cases,
                             const ControllabilitySettings& settings = {}, ProgressSink* progress = nullptr);
std::vector<OrderSummary> summarize(const std::vector<HoverAnalysis>& cases);

}  // namespace mavrisk
