#include "tests/bench/nlopt_qp.h"

#include <nlopt.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <string>
#include <vector>

namespace mavrisk::testing {

using planning::QpResult;
using planning::QpStatus;
using planning::StructuredQp;
using planning::WrenchMap;

namespace {

struct NloptData {
    const StructuredQp* qp;
    Eigen::VectorXd x0, r0;  // unconstrained optimum and the gradient there (~0)
    double f0 = 0;           // objective at x0, constant included
};

// The objective (constant included) as f0 + r0'd + 1/2 d'Hd with d = x - x0: accurate to rounding
// of the objective itself, so NLopt's relative ftol means what it says (evaluated directly, the
// planners' objective is a ~1e5 sum cancelling to ~0.04).
double nloptObjective(unsigned n, const double* x, double* grad, void* data) {
    const auto* d = static_cast<NloptData*>(data);
    const Eigen::VectorXd dx = Eigen::Map<const Eigen::VectorXd>(x, n) - d->x0;
    const Eigen::VectorXd Hd = d->qp->H * dx;
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = d->r0 + Hd;
    return d->f0 + d->r0.dot(dx) + 0.5 * dx.dot(Hd);
}

// Every row A x - b <= 0: the wrench rows (facet f of sample k at f + F k), then the generic rows.
void nloptConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    const auto* d = static_cast<NloptData*>(data);
    const StructuredQp& qp = *d->qp;
    const int F = qp.facetCount(), K = static_cast<int>(qp.samples.size());
    Eigen::MatrixXd wrenchRows;
    Eigen::VectorXd genericRows;
    qp.residuals(Eigen::Map<const Eigen::VectorXd>(x, n), wrenchRows, genericRows);
    Eigen::Map<Eigen::VectorXd> r(result, m);
    r.head(F * K) = Eigen::Map<const Eigen::VectorXd>(wrenchRows.data(), F * K);
    r.tail(genericRows.size()) = genericRows;
    if (!grad) return;
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(grad, m, n);
    J.setZero();
    for (int k = 0; k < K; ++k) {
        const WrenchMap& s = qp.samples[static_cast<std::size_t>(k)];
        const Eigen::MatrixXd rowsK = qp.normals * s.G;  // F x L
        for (int f = 0; f < F; ++f)
            for (std::size_t j = 0; j < s.vars.size(); ++j)
                J(f + F * k, s.vars[j]) += rowsK(f, static_cast<Eigen::Index>(j));
    }
    for (std::size_t rr = 0; rr < qp.rows.size(); ++rr) {
        const planning::SparseRow& row = qp.rows[rr];
        for (std::size_t j = 0; j < row.vars.size(); ++j)
            J(F * K + static_cast<Eigen::Index>(rr), row.vars[j]) += row.coefs[j];
    }
}

}  // namespace

QpResult solveStructuredQpWithNlopt(const StructuredQp& qp, int nloptAlgorithm, double maxTime_s,
                                    const Eigen::VectorXd* start) {
    Eigen::MatrixXd Hr = qp.H;  // semidefinite H regularised as the IPM does
    Hr.diagonal().array() += 1e-12 * std::max(1.0, qp.H.diagonal().cwiseAbs().maxCoeff());
    const Eigen::VectorXd free = Hr.ldlt().solve(-qp.g);
    NloptData data{&qp, free, qp.H * free + qp.g, planning::qpObjective(qp, free)};
    const int m = qp.constraintCount();
    nlopt_opt opt = nlopt_create(static_cast<nlopt_algorithm>(nloptAlgorithm), static_cast<unsigned>(qp.variables));
    nlopt_set_min_objective(opt, nloptObjective, &data);
    std::vector<double> tol(static_cast<std::size_t>(m), 1e-9);
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(m), nloptConstraints, &data, tol.data());
    nlopt_set_ftol_rel(opt, 1e-12);
    nlopt_set_xtol_rel(opt, 1e-10);
    nlopt_set_maxtime(opt, maxTime_s);
    Eigen::VectorXd x = start ? *start : free;
    double f = 0;
    const nlopt_result code = nlopt_optimize(opt, x.data(), &f);
    nlopt_destroy(opt);
    QpResult res;
    res.status = code > 0 ? QpStatus::Optimal : QpStatus::NotConverged;
    res.message = "nlopt code " + std::to_string(static_cast<int>(code));
    res.x = x;
    res.lambdaWrench = Eigen::MatrixXd::Zero(qp.facetCount(), static_cast<Eigen::Index>(qp.samples.size()));
    res.lambdaRows = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(qp.rows.size()));
    res.objective = planning::qpObjective(qp, x);
    res.kkt = planning::kktResiduals(qp, x, res.lambdaWrench, res.lambdaRows);
    return res;
}

}  // namespace mavrisk::testing
