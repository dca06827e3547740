#pragma once
// Pre-flight fault audit: for every fault case up to an order, what a flight stack's allocator meets after
// removing the failed rotors (rank, conditioning and gains of the pseudo-inverse of the remaining effectiveness
// matrix), the hover thrust and yaw authority left, the hover class of the controllability analysis, and the
// PX4 / ArduPilot settings that fit, each with its reason (docs/fault-audit.md).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/airframe.h"
#include "core/analysis/controllability.h"
#include "core/analysis/faults.h"
#include "core/base/progress.h"
#include "core/base/table.h"

namespace mavrisk {

struct FaultAuditSettings {
    int maxOrder = 2;  // every combination of 1..maxOrder failed rotors, after the healthy case
    // Singular values of the row-normalised effectiveness matrix below rankTolerance times the largest count
    // as zero (the allocation has lost an axis; a truncating pseudo-inverse drops it cleanly).
    double rankTolerance = 1e-9;
    // A full-rank allocation whose row-normalised condition number exceeds this is near-singular: its
    // pseudo-inverse gains are large and the allocation follows noise in the geometry. Healthy symmetric
    // frames have 1, every full-rank fault up to order 3 of the paper's five frames stays below 9; a hexacopter
    // whose roll and yaw rows are 1.3 deg apart after a motor and its opposite stopped has 153
    // (docs/fault-audit.md).
    double conditionLimit = 20;
    // Largest hover thrust ratio (hover thrust over the remaining rotors' full thrust) kept after a fault:
    // 0.5 is a 2:1 thrust-to-weight ratio in the rotors left.
    double hoverThrustLimit = 0.5;
    // A rotor is the opposite of another when its position is within this fraction of the other's distance
    // from the body origin of the point reflection -r.
    double oppositeTolerance = 0.1;
    ControllabilitySettings controllability;  // the hover class and margin (4-D wrench model)
};

// The wrench axes of the effectiveness matrix's rows, for text: "thrust", "roll", "pitch", "yaw".
const char* wrenchAxisName(int row);

// The allocation a flight stack computes once the failed rotors' columns are zeroed: G = A diag(theta)
// diag(omega_max^2) (wrench per unit of normalised command, squared speed over its maximum).
struct AllocationAfterRemoval {
    int rotorsLeft = 0;
    int rank = 0;                // numerical rank of the row-normalised G (rankTolerance)
    double conditionNumber = 0;  // of the row-normalised G; infinite when rank < 4
    bool nearSingular = false;   // rank 4 and conditionNumber > conditionLimit
    // Largest |entry| of the untruncated pseudo-inverse of G per wrench axis (normalised command per N for
    // thrust, per N m for the torques): what a plain pseudo-inverse allocator multiplies a demand by. When
    // rank < 4 the pseudo-inverse is truncated at rankTolerance (the lost axis gets gain 0).
    Eigen::Vector4d pseudoInverseGain = Eigen::Vector4d::Zero();
    // Largest ratio of pseudoInverseGain to the healthy allocation's, over the axes.
    double gainGrowth = 1;
    // The two rows of G closest in direction, and their angle [deg] (0 when parallel or a row is zero).
    int closestRowA = 0, closestRowB = 1;
    double closestRowAngle_deg = 90;
    // The row nearest the span of the other three and that angle [deg] (0 when rank < 4): which axis the
    // allocation is about to lose.
    int weakestRow = 0;
    double weakestRowAngle_deg = 90;
};

// The yaw torque range at hover: tau_z with [T, tau_x, tau_y] = [m g, 0, 0] in the admissible set.
struct YawAuthority {
    double torqueMin_Nm = 0, torqueMax_Nm = 0;
    double authority_Nm = 0;       // min(torqueMax, -torqueMin), 0 when the range does not contain 0
    double authorityFraction = 0;  // authority over the healthy frame's
};

// PX4's control allocator (src/modules/control_allocator): CA_FAILURE_MODE 0 ignores a detected motor
// failure, 1 removes the first failed motor from the effectiveness matrix (only when no failure is handled
// yet and exactly one motor failed).
struct Px4Advice {
    std::optional<int> failureMode;  // empty: no setting keeps hover
    std::string reason;
    // Single faults: whether stopping the geometric opposite of the failed rotor as well leaves a better
    // allocation (class, margin, conditioning compared).
    bool stopOpposite = false;
    int oppositeRotor = -1;  // 0-based, -1 when the rotor has no geometric opposite or the case is not a single fault
    std::string oppositeReason;
};

// ArduPilot tells users to fix a vehicle whose motors saturate at full output (the "Potential Thrust Loss"
// warning) by raising its thrust-to-weight ratio; the audit applies hoverThrustLimit to the rotors left.
struct ArdupilotAdvice {
    bool thrustMarginOk = false;  // hoverThrustRatio <= hoverThrustLimit
    // The healthy thrust-to-weight ratio the frame needs for this fault to stay within the limit.
    double requiredThrustToWeight = 0;
    std::string reason;
};

struct FaultAuditCase {
    FaultCase fault;
    AllocationAfterRemoval allocation;
    HoverClass hoverClass = HoverClass::Unstable;  // analyzeHover's class and margin
    double margin = 0;
    double hoverThrustRatio = 0;      // m g over the remaining rotors' full thrust (infinite when none is left)
    std::optional<YawAuthority> yaw;  // empty: hover is not reachable even with yaw released
    Px4Advice px4;
    ArdupilotAdvice ardupilot;
};

struct FaultAudit {
    std::vector<FaultAuditCase> cases;  // healthy first, then by order as enumerateFaultCases
    FaultAuditSettings settings;
    double healthyThrustToWeight = 0;  // full thrust of all rotors over m g
};

// Throws ValidationError naming the setting ("audit.max_order", "audit.condition_limit", ...) for values out
// of range, or the airframe's field for an invalid airframe.
FaultAudit auditFaults(const Airframe& airframe, const FaultAuditSettings& settings = {},
                       ProgressSink* progress = nullptr);

// The audit as tables for every front end (report, studio): "fault_audit", one row per case with the reasons as
// cell details, and "fault_audit_reasons", the reasons of every faulted case in words.
Table faultAuditTable(const FaultAudit& audit);
Table faultAuditReasonsTable(const FaultAudit& audit);

// The allocation of one capacity vector (exposed for tests and single cases).
AllocationAfterRemoval allocationAfterRemoval(const Airframe& airframe, const Eigen::VectorXd& capacity,
                                              const FaultAuditSettings& settings);

// The geometric opposite of a rotor (the one nearest the point reflection of its position through the body
// origin, within oppositeTolerance), or -1.
int oppositeRotor(const Airframe& airframe, int rotor, double tolerance);

}  // namespace mavrisk
