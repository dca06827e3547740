#pragma once
// Convex QP with the structure of the planners' problem (eq. 48):
//   minimise 1/2 x' H x + g' x
//   subject to  normals * (wrenchConstant_k + G_k x) <= offsets   for every sample k (eq. 43)
//               a_r' x <= b_r                                       (generic sparse rows: bounds)
// Every sample shares one facet matrix; the wrench at a sample depends on a few spline control
// points only. A Mehrotra primal-dual interior point method forms the normal equations as
// sum_k G_k' (normals' D_k normals) G_k (4x4 per sample), so one iteration costs O(samples x facets)
// plus one dense Cholesky of the small n x n system. It stops on the Lagrangian duality gap relative
// to the objective (constant included) and on primal residuals in the units of each row; an
// active-set polish then solves the KKT system on the rows the IPM identified as active, so an
// accepted result satisfies the KKT conditions to rounding, with a certified lower bound (the dual
// function at its multipliers) reported beside the objective. Infeasibility is confirmed by a
// phase-1 problem (minimise the largest violation t) that names the most violated constraint.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace mavrisk::planning {

struct WrenchMap {
    std::vector<int> vars;                       // global variable indices of the columns of G
    Eigen::Matrix<double, 4, Eigen::Dynamic> G;  // wrench = constant + G * x(vars)
    Eigen::Vector4d constant = Eigen::Vector4d::Zero();
};

struct SparseRow {
    std::vector<int> vars;
    std::vector<double> coefs;
    double rhs = 0;
};

struct StructuredQp {
    int variables = 0;
    Eigen::MatrixXd H;  // dense, symmetric positive definite (semidefinite: regularised by 1e-12)
    Eigen::VectorXd g;
    // Objective = 1/2 x'Hx + g'x + constant. The constant changes no solution but sets the scale of
    // the stopping rule: the planners' cost is a small difference of large terms (the waypoint sum
    // alpha_i |q_i|^2 cancels against g'x), and the gap is measured against the cost itself.
    double constant = 0;
    std::vector<WrenchMap> samples;
    Eigen::Matrix<double, Eigen::Dynamic, 4> normals;  // one row per facet
    Eigen::VectorXd offsets;
    std::vector<SparseRow> rows;

    int facetCount() const { return static_cast<int>(normals.rows()); }
    int constraintCount() const {
        return facetCount() * static_cast<int>(samples.size()) + static_cast<int>(rows.size());
    }
    // Row values A x - b: a (facets x samples) matrix and the generic rows.
    void residuals(const Eigen::VectorXd& x, Eigen::MatrixXd& wrenchRows, Eigen::VectorXd& genericRows) const;
};

enum class QpStatus { Optimal, Infeasible, NotConverged };
const char* qpStatusName(QpStatus s);

struct QpSettings {
    // IPM stopping rule: duality gap <= tolerance * max(|objective|, objective - unconstrained
    // optimum) and every primal residual <= tolerance * (1 + |b_i|) (row units: N, N m, m, m/s, ...).
    double tolerance = 1e-8;
    int maxIterations = 80;
    double acceptableTolerance = 1e-6;  // accepted when progress stalls above `tolerance`
    // Active-set polish after the IPM: KKT solve on the identified active rows, accepted when every
    // row holds to polishTolerance * (1 + |b_i|), every multiplier is >= -polishTolerance * max
    // multiplier and the relative duality gap is <= tolerance; otherwise the IPM iterate is returned.
    bool polish = true;
    double polishTolerance = 1e-9;
    double polishFrom = 1e-4;              // first polish attempt once the IPM merit is below this (then per decade)
    int maxPolishIterations = 20;          // active-set changes (one row added or dropped each)
    int maxEarlyPolishChanges = 5;         // the same for attempts before the IPM has converged
    double infeasibilityTolerance = 1e-6;  // phase-1 violation above which the problem is infeasible
    // Rows within this slack (relative to 1 + max |b|) of active at the unconstrained optimum
    // start in the working set; the rest join only when a relaxed solution comes near them.
    double screeningMargin = 0.05;
    bool operator==(const QpSettings&) const = default;
};

// A constraint: a wrench row (sample, facet) or a generic row (sample = -1, facet = row index).
struct ConstraintRef {
    int sample = -1;
    int facet = -1;
};

struct KktResiduals {
    double stationarity = 0;     // ||H x + g + A' lambda||_inf
    double primal = 0;           // max(A x - b, 0)
    double complementarity = 0;  // max |lambda_i (b - A x)_i|
    double dualSign = 0;         // max(-lambda, 0)
    // Lagrangian dual function at lambda (clamped to >= 0): min over x of the objective plus
    // lambda'(A x - b), a lower bound on the optimum of the full problem (weak duality), so
    // objective - dualBound bounds how far the objective is above the optimum (x feasible).
    double dualBound = 0;
    double dualityGap = 0;  // objective - dualBound
};

struct QpResult {
    QpStatus status = QpStatus::NotConverged;
    Eigen::VectorXd x;
    Eigen::MatrixXd lambdaWrench;  // facets x samples
    Eigen::VectorXd lambdaRows;
    double objective = 0;  // 1/2 x'Hx + g'x + constant
    int iterations = 0;    // interior point iterations, all rounds
    int workingSetRounds = 0;
    int workingSetRows = 0;  // rows in the final working set
    bool polished = false;   // x, lambda from the active-set polish (else the IPM iterate)
    int activeRows = 0;      // rows with a positive multiplier in the returned solution
    int polishIterations = 0;
    KktResiduals kkt;
    // Infeasible: the smallest achievable largest violation and the constraint attaining it.
    double maxViolation = 0;
    ConstraintRef mostViolated;
    std::string message;
};

QpResult solveStructuredQp(const StructuredQp& qp, const QpSettings& settings = {});
KktResiduals kktResiduals(const StructuredQp& qp, const Eigen::VectorXd& x, const Eigen::MatrixXd& lambdaWrench,
                          const Eigen::VectorXd& lambdaRows);

// 1/2 x'Hx + g'x + constant, accumulated in extended precision (the planners' terms are ~1e5 and
// their sum ~0.04).
double qpObjective(const StructuredQp& qp, const Eigen::VectorXd& x);

}  // namespace mavrisk::planning
