#pragma once
// Test helper shared by the planning tests: a StructuredQp's rows as a dense system.
#include <Eigen/Dense>

#include "core/planning/qp_solver.h"

namespace mavrisk::planning::testing {

// Every row as dense a_i' x <= b_i, built from the structure independently of the solver
// (StructuredQp order: facet f of sample k at f + F k, then the extra rows).
inline void denseRows(const StructuredQp& qp, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
    const int F = qp.facetCount(), K = static_cast<int>(qp.samples.size());
    A = Eigen::MatrixXd::Zero(qp.constraintCount(), qp.variables);
    b.resize(qp.constraintCount());
    for (int k = 0; k < K; ++k)
        for (int f = 0; f < F; ++f) {
            const WrenchMap& w = qp.samples[static_cast<std::size_t>(k)];
            for (std::size_t j = 0; j < w.vars.size(); ++j)
                A(f + F * k, w.vars[j]) += qp.normals.row(f).dot(w.G.col(static_cast<Eigen::Index>(j)));
            b[f + F * k] = qp.offsets[f] - qp.normals.row(f).dot(w.constant);
        }
    for (std::size_t r = 0; r < qp.rows.size(); ++r) {
        for (std::size_t j = 0; j < qp.rows[r].vars.size(); ++j)
            A(F * K + static_cast<Eigen::Index>(r), qp.rows[r].vars[j]) += qp.rows[r].coefs[j];
        b[F * K + static_cast<Eigen::Index>(r)] = qp.rows[r].rhs;
    }
}

}  // namespace mavrisk::planning::testing
