#pragma once
// Trajectory optimisation of eq. (48) over a fixed mission time T, the RIP / RCP / RSP constraint
// sets, metrics (eqs. 49, 50), violation counts and the fault-readiness map.
//
// Representation: clamped uniform B-splines in time, degree 7 for x, y and degree 3 for z, psi,
// with knots at the waypoint times refined `knotsPerInterval` times. Why: the unconstrained
// optimum of eq. (48) (min integral snap^2 / acc^2 plus point penalties) is exactly a C^6 piecewise
// degree-7 (x, y) / C^2 cubic (z, psi) spline with knots at the waypoint times, so it lies in this
// space; the variables are ~4 x (20 r + 1) control points instead of 4 x 210 samples; the wrench at
// any sample depends on only 8 + 8 + 4 + 4 control points (a banded, structured QP); and the plan
// is a smooth Trajectory with analytic derivatives up to 4 for the tracking controller.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/admissible_set.h"
#include "core/analysis/airframe.h"
#include "core/analysis/faults.h"
#include "core/analysis/trajectory.h"
#include "core/base/progress.h"
#include "core/planning/bspline.h"
#include "core/planning/flat_map.h"
#include "core/planning/mission.h"
#include "core/planning/qp_solver.h"

namespace mavrisk::planning {

struct TimeSearchSettings {
    enum class Method { Bisection, Grid };
    Method method = Method::Bisection;
    double min_s = 2.0;         // shortest time tried
    double max_s = 120.0;       // longest time tried; no acceptable plan up to it: t_min = none
    double tolerance_s = 0.05;  // bisection: final bracket width
    double step_s = 1.0;        // grid: T = min, min + step, ... (the paper's "decrease the time")
    bool operator==(const TimeSearchSettings&) const = default;
};

// Sequential convex programming for the exact wrench model (scp.cpp).
struct ScpSettings {
    int maxIterations = 30;
    double trustRadius = 2.0;      // initial trust region on every control point [m | rad]
    double maxTrustRadius = 50.0;  // it doubles after an accepted step that reached it
    double minTrustRadius = 1e-5;  // below it the loop stops ("trust region collapsed")
    // Stop when every imposed inequality holds on the exact wrench (violation_tolerance) and the
    // objective changed by less than this, relative to 1 + |objective|.
    double objectiveTolerance = 1e-6;
    bool operator==(const ScpSettings&) const = default;
};

struct PlannerSettings {
    int samples = 210;         // N: constraint grid over [0, T], both ends included (paper: 210)
    int knotsPerInterval = 2;  // spline knot intervals per waypoint interval
    // Zero velocity, acceleration (and jerk for x, y) at t = 0 and T. Off for the paper mission: its
    // waypoints are equally spaced in time along a closed loop, and starting from rest would make the
    // first and last legs, not the admissible sets, decide the minimum time.
    bool restAtEnds = false;
    // Weights of the smoothness terms of eq. (48) relative to the waypoint penalty (the paper
    // writes 1 but mixes units; see core/planning/README.md: with these defaults waypoints are passed within
    // millimetres when no admissible-set constraint is active).
    double snapWeight = 1e-5;          // on the integral of x''''^2 + y''''^2 [s^7]
    double accelerationWeight = 1e-5;  // on the integral of z''^2 + psi''^2 [s^3]
    // "Passes the waypoints" (steps (b), (c), (f)): every position within this distance, every
    // yaw within yawTolerance_rad of its waypoint (weight > 0 only).
    double waypointTolerance_m = 0.1;
    double yawTolerance_rad = 0.05;
    // A sample violates an inequality when n.u - e exceeds this [N or N m].
    double violationTolerance = 1e-6;
    // The wrench the admissible-set inequalities, violation counts and readiness are computed on:
    // the paper's linearised flat map (default; Cases 1-3) or the exact one (SCP, flight-ready).
    WrenchModel wrenchModel = WrenchModel::Linearised;
    // The air the exact wrench accounts for (flat_map.h): off, the vacuum of the paper.
    PlannerAerodynamics aerodynamics;
    ScpSettings scp;
    TimeSearchSettings timeSearch;
    QpSettings qp;
    bool operator==(const PlannerSettings&) const = default;
};

// Throws ValidationError ("planner.samples: ...") for unusable settings.
void validatePlannerSettings(const PlannerSettings& settings);

// A fault mode of interest with its admissible set and inequalities (eq. 43).
struct ModeSet {
    std::string name;  // "healthy", "M1", "M16"
    FaultCase fault;
    AdmissibleSet set;
    std::vector<Facet> inequalities;  // set.hRepresentation(): distinct facets (docs/paper-errata.md)
};
ModeSet makeModeSet(const Airframe& airframe, const FaultCase& fault);

// The inequalities a planner imposes at every sample, with where each came from.
struct ConstraintSet {
    struct Origin {
        int mode = -1;  // -1: the healthy set, else an index into the modes of the context
        int facet = 0;  // index into that mode's inequalities
    };
    std::vector<Facet> facets;
    std::vector<Origin> origins;
    void add(const ModeSet& set, int modeIndex);                                        // every inequality
    void add(const ModeSet& set, int modeIndex, const std::vector<int>& facetIndices);  // a selection
};

// Linearised flat mapping (Sec. 2.4): wrench = [m g, 0, 0, 0] + M(psi) [z'', x'''', y'''', psi''].
Eigen::Matrix4d flatWrenchMatrix(const Airframe& airframe, double psiRef_rad);
Eigen::Vector4d flatWrench(const Airframe& airframe, const FlatOutputSample& s, double psiRef_rad);

// The planned flat outputs as splines; derivatives up to 4 (x, y), 3 (z, psi; the 4th is 0).
class SplineTrajectory : public Trajectory {
public:
    SplineTrajectory(std::vector<BSplineBasis> bases, std::vector<Eigen::VectorXd> controlPoints);
    double duration() const override { return bases_[0].duration(); }
    FlatOutputSample evaluate(double t) const override;
    const Eigen::VectorXd& controlPoints(int axis) const { return control_[static_cast<std::size_t>(axis)]; }
    const BSplineBasis& basis(int axis) const { return bases_[static_cast<std::size_t>(axis)]; }

private:
    std::vector<BSplineBasis> bases_;
    std::vector<Eigen::VectorXd> control_;
};

struct PlanSample {
    double t = 0;
    FlatOutputSample flat;
    Eigen::Vector4d wrench = Eigen::Vector4d::Zero();            // [T, tau_x, tau_y, tau_z] [N, N m], plan's model
    Eigen::Vector4d linearisedWrench = Eigen::Vector4d::Zero();  // flatWrench at the sample's psi_ref
    Eigen::Vector4d exactWrench = Eigen::Vector4d::Zero();       // exactFlatWrench (at the first design wind)
    // With more than one design wind: the exact wrench at the others (violations and readiness on the
    // exact model take the worst over all of them).
    std::vector<Eigen::Vector4d> otherWindWrenches;
    const Eigen::Vector4d& wrenchOf(WrenchModel m) const {
        return m == WrenchModel::Exact ? exactWrench : linearisedWrench;
    }
};

// What the sequential convex programming of an exact-wrench plan did.
struct ScpReport {
    int iterations = 0;  // linearisations (accepted or rejected steps)
    int qpSolves = 0;    // structured QP solves incl. the linearised start
    int acceptedSteps = 0;
    int corrections = 0;           // accepted steps that needed the second-order correction
    double maxExactViolation = 0;  // largest n.u - e of the imposed inequalities on the exact wrench
    double finalTrustRadius = 0;
    std::string stopReason;  // "converged", "iteration limit", "trust region collapsed", ...
};

struct Plan {
    double duration_s = 0;
    WrenchModel wrenchModel = WrenchModel::Linearised;  // of samples[].wrench and the imposed inequalities
    ScpReport scp;                                      // exact model only
    QpStatus status = QpStatus::NotConverged;
    bool feasible() const { return status == QpStatus::Optimal; }
    bool passesWaypoints = false;       // within the planner's deviation tolerances
    double maxPositionDeviation_m = 0;  // over waypoints with weight > 0
    double maxYawDeviation_rad = 0;
    double eR_m = 0;        // eq. (49) over the waypoints
    double ePsi_rad = 0;    // eq. (50)
    int waypointCount = 0;  // the paper's "/N" divides by this (Table 8: 0.0412 / 0.0019 = 21)
    double objective = 0;   // value of eq. (48)'s cost
    int iterations = 0;     // interior point iterations (all working-set rounds)
    int workingSetRounds = 0;
    int workingSetRows = 0;  // rows the final relaxation kept, of constraintCount
    KktResiduals kkt;
    int constraintCount = 0;
    std::string message;              // infeasible: the most violated constraint, by name
    std::vector<PlanSample> samples;  // the N-sample grid
    std::shared_ptr<const SplineTrajectory> trajectory;
};

// How a plan that does not start at the mission's start begins and ends (a recovery branch from a
// state in motion, core/planning/contingency.h).
struct PlanBoundary {
    // The flat outputs at t = 0: position, velocity and acceleration of x, y, z and the yaw and its
    // rate are matched exactly (the leading control points are fixed, not optimised), so the thrust
    // vector is continuous where the branch joins; the torques may step there.
    FlatOutputSample start;
    bool restAtEnd = false;       // zero velocity, acceleration (and jerk for x, y) at T
    int minIntervals = 6;         // spline knot intervals at least (the fixed start uses the first ones)
    double samplesPerSecond = 0;  // > 0: constraint samples per second of T (at least 21), else settings.samples
};

// Everything that stays fixed while T varies: airframe, mission, settings, modes of interest.
struct PlanningContext {
    Airframe airframe;
    Mission mission;
    PlannerSettings settings;
    ModeSet healthy;
    std::vector<ModeSet> modes;
    std::optional<PlanBoundary> boundary;  // none: the mission's own start (settings.restAtEnds)
};
// Validates the mission and settings; computes the admissible sets.
PlanningContext makePlanningContext(const Airframe& airframe, const Mission& mission, const PlannerSettings& settings,
                                    const std::vector<FaultCase>& modes);

// The QP of eq. (48) at one mission time, without its admissible-set rows.
struct PlanModel {
    double duration_s = 0;
    std::vector<BSplineBasis> bases;
    // Per axis: first variable, variable count, the leading control points fixed by the boundary
    // (their values), and how many control points are tied to the first / last variable (rest).
    std::vector<int> varOffset, varCount, fixedLead, tieStart, tieEnd;
    std::vector<Eigen::VectorXd> fixedValues;
    std::vector<double> sampleTimes, waypointTimes, psiRef;
    // Basis derivatives 0..4 at each sample: sampleBasis[4 k + axis], first index sampleFirst[4 k + axis].
    std::vector<Eigen::MatrixXd> sampleBasis;
    std::vector<int> sampleFirst;
    StructuredQp qp;  // qp.constant = sum alpha_i |q_i|^2: qp's objective is eq. (48)'s cost
    Eigen::VectorXd controlPointsOf(const Eigen::VectorXd& x, int axis) const;
};
PlanModel buildPlanModel(const PlanningContext& ctx, double duration_s);

// The flat outputs of sample k of the model for the QP variables x.
FlatOutputSample sampleFlatOutputs(const PlanModel& model, int sample, const Eigen::VectorXd& x);
// Exact flat wrench of sample k linearised at x: wrench(x') ~ constant + G x'(vars), G the analytic
// Jacobian with respect to the QP variables (the spline control points; chain rule through the
// basis rows of exactFlatState's feature Jacobian).
WrenchMap exactWrenchMap(const Airframe& airframe, const PlanModel& model, int sample, const Eigen::VectorXd& x);
// In the air at design wind `wind` (flat_map.h).
WrenchMap exactWrenchMap(const Airframe& airframe, const PlannerAerodynamics& air, const PlanModel& model, int sample,
                         const Eigen::VectorXd& x, int wind = 0);
// The exact map's features at sample k as a linear function of the QP variables: features = B x(vars)
// (basis rows of the derivative each feature needs; at most 8 + 8 + 4 + 4 control points).
struct ExactFeatureBasis {
    std::vector<int> vars;
    Eigen::Matrix<double, kExactFeatureCount, Eigen::Dynamic> B;
    Eigen::Matrix<double, 3, Eigen::Dynamic> velocityB;  // the velocity [x', y', z'] (the map in the air)
    // The fixed control points' share (a plan from a boundary state): features = B x(vars) + offset.
    ExactFeatures offset = ExactFeatures::Zero();
    Eigen::Vector3d velocityOffset = Eigen::Vector3d::Zero();
    ExactFeatures features(const Eigen::VectorXd& x) const;
    Eigen::Vector3d velocity(const Eigen::VectorXd& x) const;
    FlatOutputSample sample(const Eigen::VectorXd& x) const;  // the features and the velocity
};
ExactFeatureBasis exactFeatureBasis(const PlanModel& model, int sample);
WrenchMap exactWrenchMap(const Airframe& airframe, const ExactFeatureBasis& basis, const Eigen::VectorXd& x);
WrenchMap exactWrenchMap(const Airframe& airframe, const PlannerAerodynamics& air, const ExactFeatureBasis& basis,
                         const Eigen::VectorXd& x, int wind = 0);

// Solves at the context's wrench model: linearised, one convex QP; exact, sequential convex
// programming (scp.cpp) started from the linearised plan.
Plan solvePlan(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& constraints);
// The model's QP with the constraint set's facet rows.
StructuredQp withFacets(const PlanModel& model, const ConstraintSet& constraints);
// A plan from a QP solution x (samples on both wrench models, metrics of eqs. 49, 50).
Plan planFromSolution(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& constraints,
                      const QpResult& result, const Eigen::VectorXd& x, WrenchModel model_);
// Readable "most violated: inequality 3 of M1 at sample 17 (t = 1.2 s), by 0.01".
std::string describeConstraint(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& cs,
                               const ConstraintRef& ref, double violation);
Plan solveExactPlan(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& constraints);
Plan solvePlan(const PlanningContext& ctx, const ConstraintSet& constraints, double duration_s);

// Constraint sets of the planners.
ConstraintSet ripConstraints(const PlanningContext& ctx);
ConstraintSet rcpConstraints(const PlanningContext& ctx, const std::vector<int>& modeIndices);  // sets intersected

struct ViolationCount {
    int pairs = 0;            // (sample, inequality) pairs with n.u - e > tolerance
    int samples = 0;          // distinct samples with at least one
    std::vector<int> facets;  // distinct inequalities violated (indices into the mode's list)
    double worst = 0;         // largest n.u - e
};
// On the plan's own wrench model, or on the given one.
ViolationCount countViolations(const Plan& plan, const ModeSet& mode, double tolerance);
ViolationCount countViolations(const Plan& plan, const ModeSet& mode, double tolerance, WrenchModel model);

// Signed distance of each sample's wrench to each mode's admissible set (> 0 inside):
// result[sample][mode].
std::vector<std::vector<double>> faultReadiness(const Plan& plan, const std::vector<ModeSet>& modes);
std::vector<std::vector<double>> faultReadiness(const Plan& plan, const std::vector<ModeSet>& modes, WrenchModel model);
// Smallest readiness margin of `mode` over the samples at or after `fromTime_s` (what is left of the
// plan from then on) on `model`; +infinity when no sample is left.
double readinessFrom(const Plan& plan, const ModeSet& mode, double fromTime_s, WrenchModel model);

struct TimeSearchResult {
    std::optional<double> tMin_s;                // none: no acceptable plan up to max_s
    Plan plan;                                   // at tMin (or at max_s when none)
    std::vector<std::pair<double, bool>> tried;  // (T, accepted) in the order tried
};
bool acceptable(const Plan& plan);
// Smallest T in [max(lower, min_s), max_s] with a feasible plan passing the waypoints (bisection
// assumes acceptability is monotone in T, which the tests check at the answer). With threads > 1 the
// bisection evaluates the trials it may need next at once (same trials used, same result).
TimeSearchResult minimumTime(const PlanningContext& ctx, const ConstraintSet& constraints, double lowerBound_s = 0,
                             ProgressSink* progress = nullptr, int threads = 1);
// The same search started from a guess `seed_s` of the answer (sequential): the guess is tried first
// and the bracket grown or shrunk from it by 1.25x; fewer trials when the guess is close.
TimeSearchResult minimumTimeNear(const PlanningContext& ctx, const ConstraintSet& constraints, double seed_s,
                                 ProgressSink* progress = nullptr);

}  // namespace mavrisk::planning
