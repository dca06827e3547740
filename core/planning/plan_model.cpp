// The QP of eq. (48) at one mission time: settings, mode sets, constraint sets, the spline model,
// its solve and the plan's waypoint metrics (eqs. 49, 50).
#include "core/planning/planner.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/base/errors.h"

namespace mavrisk::planning {

namespace {
constexpr int kAxes = 4;
constexpr int kX = 0, kY = 1, kZ = 2, kPsi = 3;
int degreeOf(int axis) { return axis < 2 ? 7 : 3; }
// Derivative order whose square is minimised (eqs. 44, 45): snap for x, y, acceleration for z, psi.
int costOrderOf(int axis) { return axis < 2 ? 4 : 2; }
}  // namespace

void validatePlannerSettings(const PlannerSettings& s) {
    // A sample check of a fourth derivative needs a five-point stencil; fewer samples cannot
    // resolve the snap that drives the torques.
    if (s.samples < 5) throw ValidationError("planner.samples", "must be at least 5, got " + std::to_string(s.samples));
    if (s.samples > kMaxSamples)
        throw ValidationError("planner.samples",
                              "must be at most " + std::to_string(kMaxSamples) + ", got " + std::to_string(s.samples));
    if (s.knotsPerInterval < 1 || s.knotsPerInterval > kMaxKnotsPerInterval)
        throw ValidationError("planner.knots_per_interval", "must be an integer between 1 and " +
                                                                std::to_string(kMaxKnotsPerInterval) + ", got " +
                                                                std::to_string(s.knotsPerInterval));
    auto positive = [](double v, const char* f) {
        if (!(v > 0) || !std::isfinite(v))
            throw ValidationError(std::string("planner.") + f, "must be positive and finite");
    };
    positive(s.snapWeight, "snap_weight");
    positive(s.accelerationWeight, "acceleration_weight");
    positive(s.waypointTolerance_m, "waypoint_tolerance");
    positive(s.yawTolerance_rad, "yaw_tolerance");
    if (!(s.violationTolerance >= 0) || !std::isfinite(s.violationTolerance))
        throw ValidationError("planner.violation_tolerance", "must be non-negative and finite");
    const TimeSearchSettings& t = s.timeSearch;
    positive(t.min_s, "time_search.min");
    positive(t.max_s, "time_search.max");
    positive(t.tolerance_s, "time_search.tolerance");
    positive(t.step_s, "time_search.step");
    requireMissionTime(t.min_s, "planner.time_search.min");
    requireMissionTime(t.max_s, "planner.time_search.max");
    if (t.tolerance_s < 1e-6 || t.tolerance_s > kMaxMissionTime_s)
        throw ValidationError("planner.time_search.tolerance", "must be between 1e-06 and 100000 s");
    if (t.step_s < 1e-3 || t.step_s > kMaxMissionTime_s)
        throw ValidationError("planner.time_search.step", "must be between 0.001 and 100000 s");
    if (t.method == TimeSearchSettings::Method::Grid && (t.max_s - t.min_s) / t.step_s > 100000)
        throw ValidationError("planner.time_search.step",
                              "gives more than 100000 grid times between time_search.min and max; take a larger step");
    if (t.max_s < t.min_s) throw ValidationError("planner.time_search.max", "must not be below time_search.min");
    if (s.scp.maxIterations < 1 || s.scp.maxIterations > 1000)
        throw ValidationError("planner.scp.max_iterations",
                              "must be in [1, 1000], got " + std::to_string(s.scp.maxIterations));
    positive(s.scp.trustRadius, "scp.trust_radius");
    validatePlannerAerodynamics(s.aerodynamics, "planner");
    positive(s.scp.objectiveTolerance, "scp.objective_tolerance");
}

ModeSet makeModeSet(const Airframe& airframe, const FaultCase& fault) {
    ModeSet m;
    m.name = fault.name();
    m.fault = fault;
    m.set = computeAdmissibleSet(airframe, fault.capacity(airframe.capacities()));
    m.inequalities = m.set.hRepresentation();
    return m;
}

void ConstraintSet::add(const ModeSet& set, int modeIndex) {
    for (std::size_t i = 0; i < set.inequalities.size(); ++i) {
        facets.push_back(set.inequalities[i]);
        origins.push_back({modeIndex, static_cast<int>(i)});
    }
}

void ConstraintSet::add(const ModeSet& set, int modeIndex, const std::vector<int>& facetIndices) {
    for (int i : facetIndices) {
        facets.push_back(set.inequalities.at(static_cast<std::size_t>(i)));
        origins.push_back({modeIndex, i});
    }
}

SplineTrajectory::SplineTrajectory(std::vector<BSplineBasis> bases, std::vector<Eigen::VectorXd> controlPoints)
    : bases_(std::move(bases)), control_(std::move(controlPoints)) {}

FlatOutputSample SplineTrajectory::evaluate(double t) const {
    FlatOutputSample out;
    out.t = t;
    const double T = duration();
    Eigen::MatrixXd ders;
    for (int a = 0; a < kAxes; ++a) {
        const BSplineBasis& b = bases_[static_cast<std::size_t>(a)];
        const int first = b.evaluate(std::clamp(t, 0.0, T), 4, ders);
        const Eigen::VectorXd v = ders * control_[static_cast<std::size_t>(a)].segment(first, b.degree() + 1);
        out.q[a] = v[0];
        if (t > T) continue;  // holds the end state (at rest) after the mission
        out.dq[a] = v[1];
        out.d2q[a] = v[2];
        out.d3q[a] = v[3];
        out.d4q[a] = v[4];
    }
    return out;
}

// ---------------------------------------------------------------------------------------------

PlanningContext makePlanningContext(const Airframe& airframe, const Mission& mission, const PlannerSettings& settings,
                                    const std::vector<FaultCase>& modes) {
    validateAirframe(airframe);
    validateMission(mission);
    validatePlannerSettings(settings);
    // The spline's size bounds the dense QP (kMaxSplineIntervals): checked before anything is built.
    const long long intervals =
        static_cast<long long>(std::max<std::size_t>(mission.waypoints.size(), 1) - 1) * settings.knotsPerInterval;
    if (intervals > kMaxSplineIntervals)
        throw ValidationError(
            "planner.knots_per_interval",
            std::to_string(mission.waypoints.size()) + " waypoints with " + std::to_string(settings.knotsPerInterval) +
                " knots per interval give " + std::to_string(intervals) + " spline intervals, more than the " +
                std::to_string(kMaxSplineIntervals) + " the planner takes (fewer waypoints or knots per interval)");
    PlanningContext ctx{airframe, mission, settings, makeModeSet(airframe, FaultCase{}), {}};
    for (const FaultCase& f : modes) ctx.modes.push_back(makeModeSet(airframe, f));
    return ctx;
}

Eigen::VectorXd PlanModel::controlPointsOf(const Eigen::VectorXd& x, int axis) const {
    const auto a = static_cast<std::size_t>(axis);
    const int n = bases[a].controlCount(), lead = fixedLead[a];
    Eigen::VectorXd p(n);
    for (int i = 0; i < n; ++i)
        p[i] = i < lead ? fixedValues[a][i] : x[varOffset[a] + std::clamp(i - lead - tieStart[a], 0, varCount[a] - 1)];
    return p;
}

namespace {

double interpolateYaw(const std::vector<double>& times, const Mission& mission, double t) {
    const auto& w = mission.waypoints;
    if (t <= times.front()) return w.front().q[kPsi];
    for (std::size_t i = 1; i < times.size(); ++i)
        if (t <= times[i]) {
            const double f = (t - times[i - 1]) / (times[i] - times[i - 1]);
            return (1 - f) * w[i - 1].q[kPsi] + f * w[i].q[kPsi];
        }
    return w.back().q[kPsi];
}

// Global variable of control point i of `axis` (end points tied for rest at the ends); -1 for a
// control point the boundary fixes.
int varOf(const PlanModel& m, int axis, int i) {
    const auto a = static_cast<std::size_t>(axis);
    if (i < m.fixedLead[a]) return -1;
    return m.varOffset[a] + std::clamp(i - m.fixedLead[a] - m.tieStart[a], 0, m.varCount[a] - 1);
}

double fixedValueOf(const PlanModel& m, int axis, int i) { return m.fixedValues[static_cast<std::size_t>(axis)][i]; }

// Adds coef * (basis row of `axis` at derivative r) to the sparse row (vars, coefs); the fixed
// control points' share goes to `constant`.
void accumulate(const PlanModel& m, int axis, int first, const Eigen::VectorXd& basisRow, double coef,
                std::vector<int>& vars, std::vector<double>& coefs, double& constant) {
    for (Eigen::Index j = 0; j < basisRow.size(); ++j) {
        const int i = first + static_cast<int>(j);
        const int v = varOf(m, axis, i);
        if (v < 0) {
            constant += coef * basisRow[j] * fixedValueOf(m, axis, i);
            continue;
        }
        auto it = std::find(vars.begin(), vars.end(), v);
        if (it == vars.end()) {
            vars.push_back(v);
            coefs.push_back(coef * basisRow[j]);
        } else {
            coefs[static_cast<std::size_t>(it - vars.begin())] += coef * basisRow[j];
        }
    }
}

// Adds 1/2 w p_i p_j (i, j control points of `axis`) to the QP's objective.
void addQuadratic(PlanModel& m, int axis, int i, int j, double w) {
    const int vi = varOf(m, axis, i), vj = varOf(m, axis, j);
    if (vi >= 0 && vj >= 0) {
        m.qp.H(vi, vj) += w;
    } else if (vi >= 0) {
        m.qp.g[vi] += 0.5 * w * fixedValueOf(m, axis, j);
    } else if (vj >= 0) {
        m.qp.g[vj] += 0.5 * w * fixedValueOf(m, axis, i);
    } else {
        m.qp.constant += 0.5 * w * fixedValueOf(m, axis, i) * fixedValueOf(m, axis, j);
    }
}

// Adds c p_i to the QP's objective.
void addLinear(PlanModel& m, int axis, int i, double c) {
    const int v = varOf(m, axis, i);
    if (v >= 0)
        m.qp.g[v] += c;
    else
        m.qp.constant += c * fixedValueOf(m, axis, i);
}

// The leading control points that give `axis` the boundary's derivatives 0..count-1 at t = 0 (the
// clamped basis is triangular there: derivative r depends on control points 0..r only).
Eigen::VectorXd leadingControlPoints(const BSplineBasis& basis, const FlatOutputSample& start, int axis, int count) {
    Eigen::MatrixXd ders;
    basis.evaluate(0.0, count - 1, ders);
    const Eigen::Vector4d* derivative[5] = {&start.q, &start.dq, &start.d2q, &start.d3q, &start.d4q};
    Eigen::VectorXd rhs(count);
    for (int r = 0; r < count; ++r) rhs[r] = (*derivative[r])[axis];
    const Eigen::MatrixXd L = ders.topLeftCorner(count, count);
    return L.triangularView<Eigen::Lower>().solve(rhs);
}

}  // namespace

PlanModel buildPlanModel(const PlanningContext& ctx, double T) {
    if (!(T > 0) || !std::isfinite(T))
        throw ValidationError("time", "the mission time must be positive and finite, got " + std::to_string(T));
    const Mission& mission = ctx.mission;
    const PlannerSettings& st = ctx.settings;
    PlanModel m;
    m.duration_s = T;
    const std::optional<PlanBoundary>& boundary = ctx.boundary;
    int intervals = static_cast<int>(mission.waypoints.size() - 1) * st.knotsPerInterval;
    if (boundary) intervals = std::max(intervals, boundary->minIntervals);
    int offset = 0;
    for (int a = 0; a < kAxes; ++a) {
        m.bases.emplace_back(degreeOf(a), intervals, T);
        const int tie = a < 2 ? 3 : 2;
        // A boundary start fixes position, velocity and acceleration of x, y, z (so the thrust
        // vector, hence the attitude, is continuous) and yaw and yaw rate; jerk, snap and the yaw
        // acceleration are free, so the torques may step at the switch.
        const int lead = boundary ? (a == kPsi ? 2 : 3) : 0;
        m.fixedLead.push_back(lead);
        m.tieStart.push_back(!boundary && st.restAtEnds ? tie : 0);
        m.tieEnd.push_back((boundary ? boundary->restAtEnd : st.restAtEnds) ? tie : 0);
        m.fixedValues.push_back(boundary ? leadingControlPoints(m.bases.back(), boundary->start, a, lead)
                                         : Eigen::VectorXd());
        m.varOffset.push_back(offset);
        m.varCount.push_back(m.bases.back().controlCount() - lead - m.tieStart.back() - m.tieEnd.back());
        if (m.varCount.back() < 1)
            throw ValidationError("planner.knots_per_interval",
                                  std::to_string(intervals) + " spline intervals leave no free control point");
        offset += m.varCount.back();
    }
    const int n = offset;
    m.qp.variables = n;
    m.qp.H = Eigen::MatrixXd::Zero(n, n);
    m.qp.g = Eigen::VectorXd::Zero(n);
    m.waypointTimes = waypointTimes(mission, T);

    // Objective of eq. (48): weight * integral of the squared cost derivative (exact by 4-point
    // Gauss-Legendre per knot interval: the integrand has degree <= 6), plus sum_i alpha_i |q(t_i) - q_i|^2.
    // Stored as 1/2 x'Hx + g'x (+ constant).
    static const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
    static const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
    Eigen::MatrixXd ders;
    for (int a = 0; a < kAxes; ++a) {
        const BSplineBasis& b = m.bases[static_cast<std::size_t>(a)];
        const int r = costOrderOf(a);
        const double weight = a < 2 ? st.snapWeight : st.accelerationWeight;
        const double h = b.knotSpacing();
        for (int iv = 0; iv < intervals; ++iv)
            for (int q = 0; q < 4; ++q) {
                const double t = h * (iv + 0.5 * (1 + gx[q]));
                const int first = b.evaluate(t, r, ders);
                const double w = 2.0 * weight * gw[q] * 0.5 * h;
                for (int i = 0; i <= b.degree(); ++i)
                    for (int j = 0; j <= b.degree(); ++j)
                        addQuadratic(m, a, first + i, first + j, w * ders(r, i) * ders(r, j));
            }
        for (std::size_t i = 0; i < mission.waypoints.size(); ++i) {
            const Waypoint& wp = mission.waypoints[i];
            if (wp.weight <= 0) continue;
            const int first = b.evaluate(m.waypointTimes[i], 0, ders);
            for (int p = 0; p <= b.degree(); ++p) {
                addLinear(m, a, first + p, -2.0 * wp.weight * wp.q[a] * ders(0, p));
                for (int q = 0; q <= b.degree(); ++q)
                    addQuadratic(m, a, first + p, first + q, 2.0 * wp.weight * ders(0, p) * ders(0, q));
            }
            m.qp.constant += wp.weight * wp.q[a] * wp.q[a];
        }
    }

    // Sample grid: wrench maps (eqs. 20, 22, 26) and the bound rows of eq. (46).
    // A branch keeps the density of its constraint grid whatever T the search tries.
    const int N = boundary && boundary->samplesPerSecond > 0
                      ? std::max(21, static_cast<int>(std::ceil(boundary->samplesPerSecond * T)) + 1)
                      : st.samples;
    const Eigen::Vector4d hover(ctx.airframe.hoverThrust_N(), 0, 0, 0);
    const MissionBounds& bounds = mission.bounds;
    const Eigen::Vector4d* lo[3] = {&bounds.qMin, &bounds.qdotMin, &bounds.qddotMin};
    const Eigen::Vector4d* hi[3] = {&bounds.qMax, &bounds.qdotMax, &bounds.qddotMax};
    // Feature of each wrench column: (axis, derivative).
    const int featureAxis[4] = {kZ, kX, kY, kPsi}, featureOrder[4] = {2, 4, 4, 2};
    for (int k = 0; k < N; ++k) {
        const double t = T * k / (N - 1);
        m.sampleTimes.push_back(t);
        const double psi = interpolateYaw(m.waypointTimes, mission, t);
        m.psiRef.push_back(psi);
        const Eigen::Matrix4d M = flatWrenchMatrix(ctx.airframe, psi);
        std::vector<Eigen::MatrixXd> axisDers(kAxes);
        std::vector<int> firsts(kAxes);
        for (int a = 0; a < kAxes; ++a)
            firsts[static_cast<std::size_t>(a)] =
                m.bases[static_cast<std::size_t>(a)].evaluate(t, 4, axisDers[static_cast<std::size_t>(a)]);
        for (int a = 0; a < kAxes; ++a) {
            m.sampleBasis.push_back(axisDers[static_cast<std::size_t>(a)]);
            m.sampleFirst.push_back(firsts[static_cast<std::size_t>(a)]);
        }
        WrenchMap wm;
        wm.constant = hover;
        std::vector<std::vector<double>> rows(4);
        for (int c = 0; c < 4; ++c) {  // feature column c contributes M.col(c) * basis row
            const auto a = static_cast<std::size_t>(featureAxis[c]);
            std::vector<double> dummy;
            std::vector<int> vars;
            double fixedShare = 0;
            accumulate(m, featureAxis[c], firsts[a], axisDers[a].row(featureOrder[c]).transpose(), 1.0, vars, dummy,
                       fixedShare);
            wm.constant += M.col(c) * fixedShare;
            for (std::size_t j = 0; j < vars.size(); ++j) {
                auto it = std::find(wm.vars.begin(), wm.vars.end(), vars[j]);
                std::size_t col = static_cast<std::size_t>(it - wm.vars.begin());
                if (it == wm.vars.end()) {
                    wm.vars.push_back(vars[j]);
                    for (auto& r : rows) r.push_back(0.0);
                }
                for (int w = 0; w < 4; ++w) rows[static_cast<std::size_t>(w)][col] += M(w, c) * dummy[j];
            }
        }
        wm.G.resize(4, static_cast<Eigen::Index>(wm.vars.size()));
        for (int w = 0; w < 4; ++w)
            for (std::size_t j = 0; j < wm.vars.size(); ++j)
                wm.G(w, static_cast<Eigen::Index>(j)) = rows[static_cast<std::size_t>(w)][j];
        m.qp.samples.push_back(std::move(wm));

        for (int order = 0; order < 3; ++order)
            for (int a = 0; a < kAxes; ++a) {
                const auto ua = static_cast<std::size_t>(a);
                const Eigen::VectorXd basisRow = axisDers[ua].row(order).transpose();
                for (int sign : {+1, -1}) {
                    const double limit = sign > 0 ? (*hi[order])[a] : (*lo[order])[a];
                    if (!std::isfinite(limit)) continue;
                    SparseRow row;
                    double fixedShare = 0;
                    accumulate(m, a, firsts[ua], basisRow, sign, row.vars, row.coefs, fixedShare);
                    row.rhs = sign * limit - fixedShare;
                    m.qp.rows.push_back(std::move(row));
                }
            }
    }
    return m;
}

std::string describeConstraint(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& cs,
                               const ConstraintRef& ref, double violation) {
    std::ostringstream os;
    if (ref.sample >= 0) {
        const ConstraintSet::Origin o = cs.origins.at(static_cast<std::size_t>(ref.facet));
        const std::string mode = o.mode < 0 ? ctx.healthy.name : ctx.modes.at(static_cast<std::size_t>(o.mode)).name;
        os << "most violated: inequality " << o.facet << " of " << mode << " at sample " << ref.sample
           << " (t = " << model.sampleTimes.at(static_cast<std::size_t>(ref.sample)) << " s)";
    } else {
        os << "most violated: bound row " << ref.facet << " (sample "
           << ref.facet / std::max<std::size_t>(1, model.qp.rows.size() / model.sampleTimes.size()) << ")";
    }
    os << ", by " << violation;
    return os.str();
}

FlatOutputSample sampleFlatOutputs(const PlanModel& m, int k, const Eigen::VectorXd& x) {
    FlatOutputSample out;
    out.t = m.sampleTimes.at(static_cast<std::size_t>(k));
    for (int a = 0; a < kAxes; ++a) {
        const auto i = static_cast<std::size_t>(4 * k + a);
        const Eigen::MatrixXd& d = m.sampleBasis[i];
        Eigen::VectorXd cp(d.cols());
        for (Eigen::Index j = 0; j < d.cols(); ++j) {
            const int c = m.sampleFirst[i] + static_cast<int>(j), v = varOf(m, a, c);
            cp[j] = v < 0 ? fixedValueOf(m, a, c) : x[v];
        }
        const Eigen::VectorXd v = d * cp;
        out.q[a] = v[0];
        out.dq[a] = v[1];
        out.d2q[a] = v[2];
        out.d3q[a] = v[3];
        out.d4q[a] = v[4];
    }
    return out;
}

ExactFeatureBasis exactFeatureBasis(const PlanModel& m, int k) {
    // Feature f of the exact map is derivative order featureOrder[f] of axis featureAxis[f].
    static const int featureAxis[kExactFeatureCount] = {kX, kY, kZ, kX, kY, kZ, kX, kY, kZ, kPsi, kPsi, kPsi};
    static const int featureOrder[kExactFeatureCount] = {2, 2, 2, 3, 3, 3, 4, 4, 4, 0, 1, 2};
    ExactFeatureBasis fb;
    std::vector<int> column[kAxes];  // column of each basis function of each axis (-1: fixed)
    std::vector<double> fixedValue[kAxes];
    for (int a = 0; a < kAxes; ++a) {
        const auto i = static_cast<std::size_t>(4 * k + a);
        for (Eigen::Index j = 0; j < m.sampleBasis[i].cols(); ++j) {
            const int c = m.sampleFirst[i] + static_cast<int>(j), v = varOf(m, a, c);
            if (v < 0) {
                column[a].push_back(-1);
                fixedValue[a].push_back(fixedValueOf(m, a, c));
                continue;
            }
            fixedValue[a].push_back(0);
            auto it = std::find(fb.vars.begin(), fb.vars.end(), v);
            column[a].push_back(static_cast<int>(it - fb.vars.begin()));
            if (it == fb.vars.end()) fb.vars.push_back(v);
        }
    }
    fb.B.setZero(kExactFeatureCount, static_cast<Eigen::Index>(fb.vars.size()));
    for (int f = 0; f < kExactFeatureCount; ++f) {
        const int a = featureAxis[f];
        const Eigen::MatrixXd& d = m.sampleBasis[static_cast<std::size_t>(4 * k + a)];
        for (Eigen::Index j = 0; j < d.cols(); ++j) {
            const int col = column[a][static_cast<std::size_t>(j)];
            if (col < 0)
                fb.offset[f] += d(featureOrder[f], j) * fixedValue[a][static_cast<std::size_t>(j)];
            else
                fb.B(f, col) += d(featureOrder[f], j);
        }
    }
    fb.velocityB.setZero(3, static_cast<Eigen::Index>(fb.vars.size()));
    for (int a = 0; a < 3; ++a) {
        const Eigen::MatrixXd& d = m.sampleBasis[static_cast<std::size_t>(4 * k + a)];
        for (Eigen::Index j = 0; j < d.cols(); ++j) {
            const int col = column[a][static_cast<std::size_t>(j)];
            if (col < 0)
                fb.velocityOffset[a] += d(1, j) * fixedValue[a][static_cast<std::size_t>(j)];
            else
                fb.velocityB(a, col) += d(1, j);
        }
    }
    return fb;
}

ExactFeatures ExactFeatureBasis::features(const Eigen::VectorXd& x) const {
    Eigen::VectorXd xv(static_cast<Eigen::Index>(vars.size()));
    for (std::size_t j = 0; j < vars.size(); ++j) xv[static_cast<Eigen::Index>(j)] = x[vars[j]];
    return B * xv + offset;
}

Eigen::Vector3d ExactFeatureBasis::velocity(const Eigen::VectorXd& x) const {
    Eigen::VectorXd xv(static_cast<Eigen::Index>(vars.size()));
    for (std::size_t j = 0; j < vars.size(); ++j) xv[static_cast<Eigen::Index>(j)] = x[vars[j]];
    return velocityB * xv + velocityOffset;
}

FlatOutputSample ExactFeatureBasis::sample(const Eigen::VectorXd& x) const {
    FlatOutputSample s = flatSampleOfFeatures(features(x));
    const Eigen::Vector3d v = velocity(x);
    for (int a = 0; a < 3; ++a) s.dq[a] = v[a];
    return s;
}

WrenchMap exactWrenchMap(const Airframe& airframe, const ExactFeatureBasis& fb, const Eigen::VectorXd& x) {
    const ExactFeatures f = fb.features(x);
    const ExactFlatState e = exactFlatState(airframe, flatSampleOfFeatures(f), true);
    WrenchMap wm;
    wm.vars = fb.vars;
    wm.G = e.jacobian * fb.B;
    wm.constant = e.wrench - e.jacobian * (f - fb.offset);
    return wm;
}

WrenchMap exactWrenchMap(const Airframe& airframe, const PlanModel& m, int k, const Eigen::VectorXd& x) {
    return exactWrenchMap(airframe, exactFeatureBasis(m, k), x);
}

WrenchMap exactWrenchMap(const Airframe& airframe, const PlannerAerodynamics& air, const ExactFeatureBasis& fb,
                         const Eigen::VectorXd& x, int wind) {
    if (!air.enabled) return exactWrenchMap(airframe, fb, x);
    const ExactFeatures f = fb.features(x);
    const Eigen::Vector3d v = fb.velocity(x);
    const ExactFlatState e = exactFlatState(airframe, air, fb.sample(x), true, wind);
    WrenchMap wm;
    wm.vars = fb.vars;
    wm.G = e.jacobian * fb.B + e.velocityJacobian * fb.velocityB;
    wm.constant = e.wrench - e.jacobian * (f - fb.offset) - e.velocityJacobian * (v - fb.velocityOffset);
    return wm;
}

WrenchMap exactWrenchMap(const Airframe& airframe, const PlannerAerodynamics& air, const PlanModel& m, int k,
                         const Eigen::VectorXd& x, int wind) {
    return exactWrenchMap(airframe, air, exactFeatureBasis(m, k), x, wind);
}

StructuredQp withFacets(const PlanModel& model, const ConstraintSet& cs) {
    StructuredQp qp = model.qp;  // shares everything but the facet rows
    qp.normals.resize(static_cast<Eigen::Index>(cs.facets.size()), 4);
    qp.offsets.resize(static_cast<Eigen::Index>(cs.facets.size()));
    for (std::size_t f = 0; f < cs.facets.size(); ++f) {
        qp.normals.row(static_cast<Eigen::Index>(f)) = cs.facets[f].normal.transpose();
        qp.offsets[static_cast<Eigen::Index>(f)] = cs.facets[f].offset;
    }
    return qp;
}

Plan solvePlan(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& cs) {
    if (ctx.settings.wrenchModel == WrenchModel::Exact) return solveExactPlan(ctx, model, cs);
    const StructuredQp qp = withFacets(model, cs);
    const QpResult r = solveStructuredQp(qp, ctx.settings.qp);
    Plan plan = planFromSolution(ctx, model, cs, r, r.x, WrenchModel::Linearised);
    if (r.status == QpStatus::Infeasible)
        plan.message += "; " + describeConstraint(ctx, model, cs, r.mostViolated, r.maxViolation);
    return plan;
}

Plan planFromSolution(const PlanningContext& ctx, const PlanModel& model, const ConstraintSet& cs, const QpResult& r,
                      const Eigen::VectorXd& x, WrenchModel wrenchModel) {
    Plan plan;
    plan.duration_s = model.duration_s;
    plan.wrenchModel = wrenchModel;
    plan.status = r.status;
    plan.iterations = r.iterations;
    plan.workingSetRounds = r.workingSetRounds;
    plan.workingSetRows = r.workingSetRows;
    plan.kkt = r.kkt;
    plan.objective = r.objective;  // qp.constant included: eq. (48)'s cost
    plan.constraintCount = static_cast<int>(cs.facets.size() * model.sampleTimes.size() + model.qp.rows.size());
    plan.message = r.message;
    std::vector<Eigen::VectorXd> control;
    for (int a = 0; a < kAxes; ++a) control.push_back(model.controlPointsOf(x, a));
    plan.trajectory = std::make_shared<SplineTrajectory>(model.bases, std::move(control));
    for (std::size_t k = 0; k < model.sampleTimes.size(); ++k) {
        PlanSample s;
        s.t = model.sampleTimes[k];
        s.flat = plan.trajectory->evaluate(s.t);
        s.linearisedWrench = flatWrench(ctx.airframe, s.flat, model.psiRef[k]);
        const PlannerAerodynamics& air = ctx.settings.aerodynamics;
        s.exactWrench = exactFlatWrench(ctx.airframe, air, s.flat);
        for (int w = 1; w < air.windCount(); ++w)
            s.otherWindWrenches.push_back(exactFlatWrench(ctx.airframe, air, s.flat, w));
        s.wrench = s.wrenchOf(wrenchModel);
        plan.samples.push_back(s);
    }
    // Eqs. (49), (50): deviations at the waypoints.
    for (std::size_t i = 0; i < ctx.mission.waypoints.size(); ++i) {
        const Waypoint& wp = ctx.mission.waypoints[i];
        const Eigen::Vector4d q = plan.trajectory->evaluate(model.waypointTimes[i]).q;
        const double dp = (q.head<3>() - wp.q.head<3>()).norm();  // eq. (49) term
        const double dpsi = std::abs(q[kPsi] - wp.q[kPsi]);       // eq. (50) term
        plan.eR_m += dp;
        plan.ePsi_rad += dpsi;
        if (wp.weight > 0) {
            plan.maxPositionDeviation_m = std::max(plan.maxPositionDeviation_m, dp);
            plan.maxYawDeviation_rad = std::max(plan.maxYawDeviation_rad, dpsi);
        }
    }
    plan.waypointCount = static_cast<int>(ctx.mission.waypoints.size());
    plan.passesWaypoints = plan.maxPositionDeviation_m <= ctx.settings.waypointTolerance_m &&
                           plan.maxYawDeviation_rad <= ctx.settings.yawTolerance_rad;
    return plan;
}

Plan solvePlan(const PlanningContext& ctx, const ConstraintSet& constraints, double T) {
    return solvePlan(ctx, buildPlanModel(ctx, T), constraints);
}

ConstraintSet ripConstraints(const PlanningContext& ctx) {
    ConstraintSet cs;
    cs.add(ctx.healthy, -1);
    return cs;
}

ConstraintSet rcpConstraints(const PlanningContext& ctx, const std::vector<int>& modeIndices) {
    ConstraintSet cs = ripConstraints(ctx);
    for (int i : modeIndices) cs.add(ctx.modes.at(static_cast<std::size_t>(i)), i);
    return cs;
}

}  // namespace mavrisk::planning
