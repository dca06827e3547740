#pragma once
// The planners' structured QP (core/planning/qp_solver.h) through NLopt with a dense Jacobian of all
// constraints: an independent solver the tests check the interior point method against, and the
// side-by-side measurement of docs/benchmarks.md. Not part of the product.
#include "core/planning/qp_solver.h"

namespace mavrisk::testing {

// nloptAlgorithm e.g. NLOPT_LD_SLSQP; starts at `start`, else at the unconstrained optimum. The
// result's multipliers are zero (NLopt does not return them); its KKT residuals say how far x is
// from feasible.
planning::QpResult solveStructuredQpWithNlopt(const planning::StructuredQp& qp, int nloptAlgorithm, double maxTime_s,
                                              const Eigen::VectorXd* start = nullptr);

}  // namespace mavrisk::testing
