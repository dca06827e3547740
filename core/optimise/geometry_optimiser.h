#pragma once
// Geometry optimiser (docs/engine.md): continuous rotor geometry (arm azimuths, arm lengths, cant,
// dihedral, height, omega_max) chosen by NLopt so that a frame keeps hover after rotor faults, scored
// by the fault analysis of Sec. 3 (core/analysis/controllability.h). Qt-free; multi-start on a
// thread pool, cancellable with progress (core/base/progress.h); the result is the same for any
// thread count. Every reported layout is re-analysed by analyzeFaultTable, the engine `analyze` uses.
//
// Rotor geometry (body frame x forward, y left, z up; angles in degrees). Rotor k has
//   azimuth a (from +y towards +x, eq. 13), e_r = (sin a, cos a, 0) the arm's horizontal direction,
//   e_t = (cos a, -sin a, 0) the direction of increasing azimuth (clockwise seen from above);
//   arm length l (horizontal distance from the z axis) and height h: position l e_r + h e_z;
//   dihedral g: the motor mount tilted towards the centre by g, as a dihedral arm tilts it
//     (the layout search's dihedral without its rise, which is the height here): n0 = cos g e_z - sin g e_r;
//   cant c: the thrust axis rotated about the arm by c, c > 0 towards e_t: a = cos c n0 + sin c e_t;
//   omega_max: the rotor's speed limit.
// Every rotor off the z axis with an upward-leaning axis has exactly one such description
// (rotorGeometries), so any project's frame is a start. The layout search's radial cant c_r with
// dihedral g_s is dihedral g_s - c_r here, with l cos g_s and height l sin g_s.
//
// Mass, gravity and inertias are the project's (they are not recomputed from the geometry); the
// rotors keep their spins and coefficients.
#include <cstdint>
#include <string>
#include <vector>

#include "core/analysis/airframe.h"
#include "core/analysis/controllability.h"
#include "core/base/progress.h"

namespace mavrisk::optimise {

enum class VariableKind { Azimuth, ArmLength, Cant, Dihedral, Height, OmegaMax };
// "azimuth" | "arm_length" | "cant" | "dihedral" | "height" | "omega_max"
const char* variableKindName(VariableKind kind);
const char* variableKindUnit(VariableKind kind);  // "deg" | "m" | "rad/s"
// Also accepts "arm-length", "omega-max"; anything else is a ValidationError naming `field`.
VariableKind parseVariableKind(const std::string& value, const std::string& field);

// How rotors share variables (rotors count from 1 here):
//   none:        one variable per rotor;
//   alike:       one variable for every rotor (not for azimuth: it would turn the whole frame);
//   alternating: even rotor count; cant and dihedral are +x on rotors 1, 3, ... and -x on 2, 4, ...
//                (tilts that alternate); azimuth is the layout search's pair offset (rotors 1, 3, ...
//                move by +x/2, the others by -x/2); arm length, height and omega_max take one value
//                on rotors 1, 3, ... and one on 2, 4, ...;
//   mirror:      about the x-z plane (y -> -y): each rotor and its mirror image in the start layout
//                share a variable, azimuth offsets and cants with opposite signs; a rotor on the x
//                axis keeps its azimuth and cant and has variables of its own for the other kinds.
enum class Symmetry { None, Alike, Alternating, Mirror };
const char* symmetryName(Symmetry s);  // "none" | "alike" | "alternating" | "mirror"
Symmetry parseSymmetry(const std::string& value, const std::string& field);

// What is maximised (all in the mixed N / N m units of eq. 31 unless said otherwise):
//   WorstSingle:  the smallest margin over the single faults;
//   WorstOrder:   the smallest margin over every fault of order 1..faultOrder;
//   Fmea:         the expected margin over the faults of order 1..faultOrder, each weighted by its
//                 probability prod_{i failed} p_i prod_{j healthy} (1 - p_j) (equal weights without p);
//   MinPower:     the hover thrust ratio (least thrust lost to tilt), subject to every fault of order
//                 1..faultOrder keeping a margin of at least minMargin.
// The first three minus powerWeight * (1 - hover thrust ratio).
enum class ObjectiveKind { WorstSingle, WorstOrder, Fmea, MinPower };
const char* objectiveKindName(ObjectiveKind o);  // "worst-single" | "worst-order" | "fmea" | "min-power"

// One rotor in the terms of the file comment.
struct RotorGeometry {
    double azimuth_deg = 0;
    double armLength_m = 0;
    double cant_deg = 0;
    double dihedral_deg = 0;
    double height_m = 0;
    double omegaMax_radps = 0;
    double value(VariableKind kind) const;
    void set(VariableKind kind, double v);
};

// The description of every rotor; ValidationError naming the rotor when one sits on the z axis or
// its axis does not lean upwards.
std::vector<RotorGeometry> rotorGeometries(const Airframe& airframe);
// `base` with its rotors moved and turned to `geometry` (spins, coefficients, capacities kept).
Airframe withRotorGeometries(const Airframe& base, const std::vector<RotorGeometry>& geometry);

struct VariableBounds {
    VariableKind kind = VariableKind::Cant;
    double lower = 0, upper = 0;
};
// Defaults (n rotors, L the start's mean arm length, w the mean omega_max): azimuth offset
// +/- 180/n deg, cant +/- 45 deg, dihedral +/- 30 deg, arm length 0.5 L .. 1.5 L, height
// -0.5 L .. 0.5 L, omega_max 0.5 w .. 1.5 w. Azimuth bounds are on the offset from the start azimuth.
VariableBounds defaultBounds(VariableKind kind, const Airframe& start);

struct OptimiseSettings {
    std::vector<VariableKind> vary;  // at least one kind, each once
    Symmetry symmetry = Symmetry::Alike;
    std::vector<VariableBounds> bounds;  // per kind, replacing defaultBounds
    ObjectiveKind objective = ObjectiveKind::WorstSingle;
    int faultOrder = 1;                           // WorstOrder, Fmea, MinPower: orders 1..faultOrder
    std::vector<double> rotorFailureProbability;  // Fmea: one per rotor in (0, 1), or empty
    double minMargin = 0;                         // MinPower
    double powerWeight = 0;                       // >= 0
    double minHoverThrustRatio = 0;               // constraint, in [0, 1]
    double propDiameter_m = 0;                    // rotor centres at least this far apart (0: no constraint)
    int starts = 8;                               // start 1 is the project's layout, the others drawn from `seed`
    std::uint64_t seed = 1;
    int maxEvaluations = 300;  // per start
    int threads = 0;           // 0: every core
    // Under 6d: a case counts only when its wrench space is all of R^6 (every lateral direction
    // actuated); in a smaller one (a planar frame, where 6d is the 4-D analysis) its margin is capped
    // at 0 and it is not fault tolerant. What "fully actuated after a failure" asks.
    bool fullActuation = false;
    ControllabilitySettings controllability;  // its `wrench` picks the 4-D (paper) or 6-D model
};

// One decision variable and the rotors it sets.
struct DesignVariable {
    VariableKind kind = VariableKind::Cant;
    std::string name;         // "cant", "cant (rotors 1, 3, 5)", "azimuth offset (rotor 2)"
    std::vector<int> rotors;  // 0-based
    double lower = 0, upper = 0, start = 0;
};

// The variables of `settings` on `start` (validated): ValidationError naming the setting and value
// ("vary", "symmetry", "bounds.cant", "prop_diameter", ...), also when the start layout is infeasible.
std::vector<DesignVariable> designVariables(const Airframe& start, const OptimiseSettings& settings);
// The rotor geometry of variable values x (one per variable).
std::vector<RotorGeometry> geometryOf(const Airframe& start, const OptimiseSettings& settings,
                                      const std::vector<double>& x);

// One layout scored as the optimiser sees it.
struct LayoutEvaluation {
    std::vector<double> margins;      // one per objective fault case (order 1..K, enumeration order)
    double worstMargin = 0;           // smallest of `margins`
    std::string worstFault;           // its name ("M3")
    double expectedMargin = 0;        // Fmea weighting
    double hoverThrustRatio = 1;      // m g / (b sum Omega_i), Omega the minimum-norm hover solution
    double hoverSpeedSquaredSum = 0;  // sum Omega_i = sum omega_i^2 at hover [rad^2/s^2] (power proxy)
    double minRotorDistance_m = 0;    // closest pair of rotor centres
    int closestPair[2] = {0, 0};      // 0-based
    double objective = 0;
    double violation = 0;       // largest constraint violation (0: feasible)
    std::string infeasibility;  // what is violated, in words (empty when feasible)
    bool feasible() const { return violation <= 0; }
};

// The objective's fault cases for a rotor count (orders 1..K).
std::vector<FaultCase> objectiveFaults(int rotorCount, const OptimiseSettings& settings);
LayoutEvaluation evaluateLayout(const Airframe& airframe, const OptimiseSettings& settings);

// The exact analysis of one layout (analyzeFaultTable over the healthy case and orders 1..K).
struct ExactAnalysis {
    Airframe airframe;
    std::vector<RotorGeometry> geometry;
    FaultTable table;
    LayoutEvaluation evaluation;  // from the table's margins
    HoverClass healthyClass = HoverClass::Unstable;
    double healthyMargin = 0;
    // Every fault of order 1..K controllable (margin above the tolerance) and, with fullActuation, in a
    // 6-D wrench space: fault tolerant in this model.
    bool faultTolerant = false;
};
ExactAnalysis analyseLayout(const Airframe& airframe, const OptimiseSettings& settings);

// One start of the multi-start.
struct StartRun {
    int index = 0;                            // 0: the project's layout
    std::vector<double> startValues, values;  // values: the best evaluated point (feasible if any was)
    double startObjective = 0, objective = 0;
    bool feasible = false;
    double violation = 0;
    int evaluations = 0;
    std::string stop;                 // NLopt's reason: "xtol reached", "max evaluations", ...
    std::vector<double> history;      // the objective of every evaluation, in order
    std::vector<double> bestHistory;  // best feasible objective so far after each (NaN before one)
};

struct OptimiseResult {
    OptimiseSettings settings;
    std::string method = "LN_COBYLA";
    std::vector<DesignVariable> variables;
    std::vector<StartRun> runs;
    int bestRun = 0;
    bool feasible = false;         // some start found a layout meeting every constraint
    int evaluations = 0;           // over every start
    std::vector<double> values;    // the best start's
    ExactAnalysis start, optimum;  // the project's layout and the optimum, re-analysed
};

OptimiseResult runGeometryOptimisation(const Airframe& start, const OptimiseSettings& settings,
                                       ProgressSink* progress = nullptr);

}  // namespace mavrisk::optimise
