#pragma once
// The structured QP solver started from a caller's working set (used by the sequential
// convex programming of scp.cpp, whose subproblems differ only in the linearised wrench rows and lie
// inside a trust region around the iterate). A separate header so that the solver's public one,
// included nearly everywhere, stays unchanged.
#include <Eigen/Core>
#include <vector>

#include "core/planning/qp_solver.h"

namespace mavrisk::planning {

struct QpWarmStart {
    // Initial working set, one flag per row in StructuredQp's layout (f + F k, then the generic rows;
    // empty: the rows violated or nearly active at the unconstrained optimum). Rows left out join
    // when the relaxed solution comes near them, and the result is checked on every row, so the set
    // only changes the cost, never the certified optimum.
    std::vector<char> workingSet;
    // Rows (same layout) active at the solution of a neighbouring problem: the active-set polish is
    // tried on them first, and when it certifies the optimum (KKT to rounding on every row, duality
    // gap within tolerance) no interior point iteration is needed; otherwise the solve runs as usual.
    std::vector<int> activeRows;
};

QpResult solveStructuredQp(const StructuredQp& qp, const QpSettings& settings, const QpWarmStart& warm);

// A working set for a subproblem confined to the box |x - center|_inf <= radius by its own generic
// rows (a trust region): every generic row, and the wrench rows a'x <= b that
//  - can be active somewhere in the box (a wrench row with a'x_c - b + radius |a|_1 < 0 holds
//    strictly on the whole box, so it is inactive at the optimum), and
//  - are within margin (1 + |b|) of active at the centre (the others start outside and join only
//    if the relaxed solution comes near them).
std::vector<char> trustRegionWorkingSet(const StructuredQp& qp, const Eigen::VectorXd& center, double radius,
                                        double margin);

}  // namespace mavrisk::planning
