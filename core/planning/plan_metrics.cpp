// Violation counts and the fault-readiness map of a plan.
#include "core/planning/planner.h"

#include <algorithm>
#include <limits>

namespace mavrisk::planning {

namespace {

// The wrenches of a sample on a model: with the exact one, one per design wind.
template <class F>
void forEachWrench(const PlanSample& s, WrenchModel model, F f) {
    f(s.wrenchOf(model));
    if (model == WrenchModel::Exact)
        for (const Eigen::Vector4d& u : s.otherWindWrenches) f(u);
}

}  // namespace

ViolationCount countViolations(const Plan& plan, const ModeSet& mode, double tolerance) {
    return countViolations(plan, mode, tolerance, plan.wrenchModel);
}

ViolationCount countViolations(const Plan& plan, const ModeSet& mode, double tolerance, WrenchModel model) {
    ViolationCount v;
    std::vector<char> hit(mode.inequalities.size(), 0);
    for (const PlanSample& s : plan.samples) {
        bool any = false;
        for (std::size_t f = 0; f < mode.inequalities.size(); ++f) {
            double excess = -1e300;
            forEachWrench(s, model, [&](const Eigen::Vector4d& u) {
                excess = std::max(excess, mode.inequalities[f].normal.dot(u) - mode.inequalities[f].offset);
            });
            v.worst = std::max(v.worst, excess);
            if (excess > tolerance) {
                ++v.pairs;
                any = true;
                hit[f] = 1;
            }
        }
        v.samples += any ? 1 : 0;
    }
    for (std::size_t f = 0; f < hit.size(); ++f)
        if (hit[f]) v.facets.push_back(static_cast<int>(f));
    return v;
}

std::vector<std::vector<double>> faultReadiness(const Plan& plan, const std::vector<ModeSet>& modes) {
    return faultReadiness(plan, modes, plan.wrenchModel);
}

std::vector<std::vector<double>> faultReadiness(const Plan& plan, const std::vector<ModeSet>& modes,
                                                WrenchModel model) {
    std::vector<std::vector<double>> map;
    map.reserve(plan.samples.size());
    // Each mode's nearest point outside starts the next sample's search (neighbouring samples share
    // the face they are nearest to).
    std::vector<Eigen::VectorXd> nearest(modes.size());
    for (const PlanSample& s : plan.samples) {
        std::vector<double> row;
        row.reserve(modes.size());
        for (std::size_t m = 0; m < modes.size(); ++m) {
            double margin = 1e300;
            forEachWrench(s, model, [&](const Eigen::Vector4d& u) {
                margin = std::min(margin, modes[m].set.signedDistance(u, &nearest[m]));
            });
            row.push_back(margin);
        }
        map.push_back(std::move(row));
    }
    return map;
}

double readinessFrom(const Plan& plan, const ModeSet& mode, double fromTime_s, WrenchModel model) {
    double margin = std::numeric_limits<double>::infinity();
    Eigen::VectorXd nearest;
    for (const PlanSample& s : plan.samples)
        if (s.t >= fromTime_s - 1e-12)
            forEachWrench(s, model, [&](const Eigen::Vector4d& u) {
                margin = std::min(margin, mode.set.signedDistance(u, &nearest));
            });
    return margin;
}

}  // namespace mavrisk::planning
