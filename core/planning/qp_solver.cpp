#include "core/planning/qp_solver.h"

#include <nlopt.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace mavrisk::planning {

const char* qpStatusName(QpStatus s) {
    switch (s) {
        case QpStatus::Optimal:
            return "optimal";
        case QpStatus::Infeasible:
            return "infeasible";
        case QpStatus::NotConverged:
            return "not converged";
    }
    return "?";
}

void StructuredQp::residuals(const Eigen::VectorXd& x, Eigen::MatrixXd& wrenchRows,
                             Eigen::VectorXd& genericRows) const {
    const int K = static_cast<int>(samples.size());
    Eigen::Matrix<double, 4, Eigen::Dynamic> W(4, K);
    for (int k = 0; k < K; ++k) {
        const WrenchMap& s = samples[static_cast<std::size_t>(k)];
        Eigen::Vector4d w = s.constant;
        for (std::size_t j = 0; j < s.vars.size(); ++j) w += s.G.col(static_cast<Eigen::Index>(j)) * x[s.vars[j]];
        W.col(k) = w;
    }
    wrenchRows = normals * W;
    wrenchRows.colwise() -= offsets;
    genericRows.resize(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t r = 0; r < rows.size(); ++r) {
        double v = -rows[r].rhs;
        for (std::size_t j = 0; j < rows[r].vars.size(); ++j) v += rows[r].coefs[j] * x[rows[r].vars[j]];
        genericRows[static_cast<Eigen::Index>(r)] = v;
    }
}

namespace {

// The constraint operator over a working set of rows: wrench rows (sample, facet) sorted by sample
// and generic rows; optionally with an elastic variable t (index n) entering every row with
// coefficient -1 plus the extra row -t <= 0 (phase 1).
struct Operator {
    const StructuredQp& qp;
    bool elastic;
    int n, F, K, P, R, m;
    std::vector<int> pairFacet;    // facet of wrench row p
    std::vector<int> sampleStart;  // rows of sample k: [sampleStart[k], sampleStart[k + 1])
    std::vector<int> rowIndex;     // generic rows in the working set

    // Every row of the problem.
    Operator(const StructuredQp& q, bool e) : qp(q), elastic(e) {
        std::vector<char> all(static_cast<std::size_t>(q.constraintCount()), 1);
        init(all);
    }
    // Rows i with keep[i] (indexing as StructuredQp: f + F k, then generic rows).
    Operator(const StructuredQp& q, bool e, const std::vector<char>& keep) : qp(q), elastic(e) { init(keep); }

    void init(const std::vector<char>& keep) {
        n = qp.variables + (elastic ? 1 : 0);
        F = qp.facetCount();
        K = static_cast<int>(qp.samples.size());
        sampleStart.assign(static_cast<std::size_t>(K + 1), 0);
        for (int k = 0; k < K; ++k) {
            sampleStart[static_cast<std::size_t>(k)] = static_cast<int>(pairFacet.size());
            for (int f = 0; f < F; ++f)
                if (keep[static_cast<std::size_t>(f + F * k)]) pairFacet.push_back(f);
        }
        sampleStart[static_cast<std::size_t>(K)] = static_cast<int>(pairFacet.size());
        P = static_cast<int>(pairFacet.size());
        for (std::size_t r = 0; r < qp.rows.size(); ++r)
            if (keep[static_cast<std::size_t>(F * K) + r]) rowIndex.push_back(static_cast<int>(r));
        R = static_cast<int>(rowIndex.size());
        m = P + R + (elastic ? 1 : 0);
    }
    // Global row index (StructuredQp layout) of working row i < P + R.
    int globalRow(int i) const {
        if (i < P) {
            const int k =
                static_cast<int>(std::upper_bound(sampleStart.begin(), sampleStart.end(), i) - sampleStart.begin()) - 1;
            return pairFacet[static_cast<std::size_t>(i)] + F * k;
        }
        return F * K + rowIndex[static_cast<std::size_t>(i - P)];
    }

    // out = A z - b
    void residual(const Eigen::VectorXd& z, Eigen::VectorXd& out) const {
        out.resize(m);
        const double t = elastic ? z[n - 1] : 0.0;
        for (int k = 0; k < K; ++k) {
            const int p0 = sampleStart[static_cast<std::size_t>(k)], p1 = sampleStart[static_cast<std::size_t>(k + 1)];
            if (p0 == p1) continue;
            const WrenchMap& s = qp.samples[static_cast<std::size_t>(k)];
            Eigen::Vector4d w = s.constant;
            for (std::size_t j = 0; j < s.vars.size(); ++j) w += s.G.col(static_cast<Eigen::Index>(j)) * z[s.vars[j]];
            for (int p = p0; p < p1; ++p) {
                const int f = pairFacet[static_cast<std::size_t>(p)];
                out[p] = qp.normals.row(f).dot(w) - qp.offsets[f] - t;
            }
        }
        for (int i = 0; i < R; ++i) {
            const SparseRow& row = qp.rows[static_cast<std::size_t>(rowIndex[static_cast<std::size_t>(i)])];
            double v = -row.rhs - t;
            for (std::size_t j = 0; j < row.vars.size(); ++j) v += row.coefs[j] * z[row.vars[j]];
            out[P + i] = v;
        }
        if (elastic) out[m - 1] = -t;
    }
    // out = A' y
    void transposeTimes(const Eigen::VectorXd& y, Eigen::VectorXd& out) const {
        out.setZero(n);
        for (int k = 0; k < K; ++k) {
            const int p0 = sampleStart[static_cast<std::size_t>(k)], p1 = sampleStart[static_cast<std::size_t>(k + 1)];
            if (p0 == p1) continue;
            Eigen::Vector4d zk = Eigen::Vector4d::Zero();
            for (int p = p0; p < p1; ++p)
                zk += y[p] * qp.normals.row(pairFacet[static_cast<std::size_t>(p)]).transpose();
            const WrenchMap& s = qp.samples[static_cast<std::size_t>(k)];
            for (std::size_t j = 0; j < s.vars.size(); ++j)
                out[s.vars[j]] += s.G.col(static_cast<Eigen::Index>(j)).dot(zk);
        }
        for (int i = 0; i < R; ++i) {
            const SparseRow& row = qp.rows[static_cast<std::size_t>(rowIndex[static_cast<std::size_t>(i)])];
            for (std::size_t j = 0; j < row.vars.size(); ++j) out[row.vars[j]] += row.coefs[j] * y[P + i];
        }
        if (elastic) out[n - 1] = -y.sum();
    }
    // M += A' diag(d) A, per sample through the 4x4 matrix sum_f d_f n_f n_f'.
    void addNormalMatrix(const Eigen::VectorXd& d, Eigen::MatrixXd& M) const {
        using Local = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 32, 32>;
        for (int k = 0; k < K; ++k) {
            const int p0 = sampleStart[static_cast<std::size_t>(k)], p1 = sampleStart[static_cast<std::size_t>(k + 1)];
            if (p0 == p1) continue;
            Eigen::Matrix4d W = Eigen::Matrix4d::Zero();
            Eigen::Vector4d v = Eigen::Vector4d::Zero();
            double dsum = 0;
            for (int p = p0; p < p1; ++p) {
                const Eigen::Vector4d nf = qp.normals.row(pairFacet[static_cast<std::size_t>(p)]).transpose();
                W.noalias() += d[p] * nf * nf.transpose();
                v += d[p] * nf;
                dsum += d[p];
            }
            const WrenchMap& s = qp.samples[static_cast<std::size_t>(k)];
            const Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 32> WG = W * s.G;
            Local local = s.G.transpose() * WG;
            const std::size_t L = s.vars.size();
            for (std::size_t b = 0; b < L; ++b)
                for (std::size_t a = 0; a < L; ++a)
                    M(s.vars[a], s.vars[b]) += local(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
            if (elastic) {
                const Eigen::VectorXd cross = s.G.transpose() * v;
                for (std::size_t a = 0; a < L; ++a) {
                    M(s.vars[a], n - 1) -= cross[static_cast<Eigen::Index>(a)];
                    M(n - 1, s.vars[a]) -= cross[static_cast<Eigen::Index>(a)];
                }
                M(n - 1, n - 1) += dsum;
            }
        }
        for (int i = 0; i < R; ++i) {
            const SparseRow& row = qp.rows[static_cast<std::size_t>(rowIndex[static_cast<std::size_t>(i)])];
            const double dr = d[P + i];
            for (std::size_t a = 0; a < row.vars.size(); ++a) {
                for (std::size_t b = 0; b < row.vars.size(); ++b)
                    M(row.vars[a], row.vars[b]) += dr * row.coefs[a] * row.coefs[b];
                if (elastic) {
                    M(row.vars[a], n - 1) -= dr * row.coefs[a];
                    M(n - 1, row.vars[a]) -= dr * row.coefs[a];
                }
            }
            if (elastic) M(n - 1, n - 1) += dr;
        }
        if (elastic) M(n - 1, n - 1) += d[m - 1];
    }
    double rhsNorm() const {
        double b = qp.offsets.size() ? qp.offsets.cwiseAbs().maxCoeff() : 0.0;
        for (const SparseRow& r : qp.rows) b = std::max(b, std::abs(r.rhs));
        return b;
    }
};

double maxStep(const Eigen::VectorXd& v, const Eigen::VectorXd& dv) {
    double alpha = 1.0;
    for (Eigen::Index i = 0; i < v.size(); ++i)
        if (dv[i] < 0) alpha = std::min(alpha, -v[i] / dv[i]);
    return alpha;
}

struct IpmOutput {
    Eigen::VectorXd z, lambda;
    int iterations = 0;
    bool converged = false;
    double merit = 0;
    std::string message;
};

// Mehrotra predictor-corrector on min 1/2 z'Hz + g'z, A z + s = b, s >= 0 (infeasible start).
IpmOutput runIpm(const Operator& op, const Eigen::MatrixXd& H, const Eigen::VectorXd& g, Eigen::VectorXd z,
                 const QpSettings& settings) {
    const int m = op.m, n = op.n;
    IpmOutput out;
    Eigen::VectorXd r, s(m), lambda = Eigen::VectorXd::Ones(m), ATy, rd, rp, rhs, dz, Adz, ds, dl, rc;
    op.residual(z, r);
    s = (-r).cwiseMax(1.0);
    const double bScale = 1.0 + op.rhsNorm();
    const double regularisation = 1e-13 * std::max(1.0, H.diagonal().cwiseAbs().maxCoeff());
    Eigen::MatrixXd M(n, n);
    Eigen::LLT<Eigen::MatrixXd> llt;
    Eigen::VectorXd minusB, scale, bestZ, bestLambda;
    double bestMerit = std::numeric_limits<double>::infinity();
    int bestIt = -1;
    op.residual(Eigen::VectorXd::Zero(n), minusB);

    auto solveDirection = [&](const Eigen::VectorXd& rcv) {
        // (H + A'DA) dz = -rd + A'((rc - lambda rp) / s)
        op.transposeTimes(((rcv - lambda.cwiseProduct(rp)).array() / s.array()).matrix(), ATy);
        rhs = -rd + ATy;
        dz = scale.asDiagonal() * llt.solve(scale.asDiagonal() * rhs);
        op.residual(dz, Adz);  // A dz - b
        Adz -= minusB;
        ds = -rp - Adz;
        dl = ((-rcv - lambda.cwiseProduct(ds)).array() / s.array()).matrix();
    };

    for (int it = 0; it < settings.maxIterations; ++it) {
        out.iterations = it;
        op.residual(z, r);
        rp = r + s;
        op.transposeTimes(lambda, ATy);
        const Eigen::VectorXd Hz = H * z;
        rd = Hz + g + ATy;
        const double mu = s.dot(lambda) / m;
        const double dScale = 1.0 + Hz.cwiseAbs().maxCoeff() + g.cwiseAbs().maxCoeff();
        const double objScale = 1.0 + std::abs(z.dot(Hz)) + std::abs(g.dot(z));
        // Relative primal, dual and complementarity errors; late iterations can lose accuracy
        // (D = lambda / s spans ~20 decades), so the best iterate is kept.
        const double merit =
            std::max({rp.cwiseAbs().maxCoeff() / bScale, rd.cwiseAbs().maxCoeff() / dScale, mu * m / objScale});
        if (merit < bestMerit) {
            bestMerit = merit;
            bestIt = it;
            bestZ = z;
            bestLambda = lambda;
        }
        if (merit <= settings.tolerance) {
            out.converged = true;
            break;
        }
        if (it - bestIt >= 4) {
            out.message = "stalled";
            break;
        }
        if (!std::isfinite(mu) || lambda.maxCoeff() > 1e14 * (1.0 + g.cwiseAbs().maxCoeff())) {
            out.message = "dual iterates diverge (infeasible problem)";
            break;
        }
        M = H;
        M.diagonal().array() += regularisation;
        op.addNormalMatrix((lambda.array() / s.array()).matrix(), M);
        // Jacobi scaling: the diagonal spans many decades once constraints become active.
        scale = M.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
        llt.compute(scale.asDiagonal() * M * scale.asDiagonal());
        if (llt.info() != Eigen::Success) {
            out.message = "normal matrix not positive definite";
            break;
        }
        // Predictor (affine scaling).
        solveDirection(s.cwiseProduct(lambda));
        const double ap = maxStep(s, ds), ad = maxStep(lambda, dl);
        const double alphaAff = std::min(ap, ad);
        const double muAff = (s + alphaAff * ds).dot(lambda + alphaAff * dl) / m;
        const double sigma = std::pow(std::max(0.0, muAff / mu), 3);
        const Eigen::VectorXd dsAff = ds, dlAff = dl;
        // Corrector with centring.
        rc = s.cwiseProduct(lambda) + dsAff.cwiseProduct(dlAff);
        rc.array() -= sigma * mu;
        solveDirection(rc);
        const double alpha = std::min(1.0, 0.995 * std::min(maxStep(s, ds), maxStep(lambda, dl)));
        z += alpha * dz;
        s += alpha * ds;
        lambda += alpha * dl;
        out.iterations = it + 1;
    }
    if (!out.converged && bestMerit <= settings.acceptableTolerance) out.converged = true;
    if (!out.converged && out.message.empty()) out.message = "iteration limit reached";
    out.z = bestIt >= 0 ? bestZ : z;
    out.lambda = bestIt >= 0 ? bestLambda : lambda;
    out.merit = bestMerit;
    return out;
}

}  // namespace

KktResiduals kktResiduals(const StructuredQp& qp, const Eigen::VectorXd& x, const Eigen::MatrixXd& lambdaWrench,
                          const Eigen::VectorXd& lambdaRows) {
    const Operator op(qp, false);
    Eigen::VectorXd lambda(op.m);
    Eigen::Map<Eigen::MatrixXd>(lambda.data(), op.F, op.K) = lambdaWrench;
    lambda.tail(op.R) = lambdaRows;
    Eigen::VectorXd r, ATy;
    op.residual(x, r);
    op.transposeTimes(lambda, ATy);
    KktResiduals k;
    k.stationarity = (qp.H * x + qp.g + ATy).cwiseAbs().maxCoeff();
    k.primal = std::max(0.0, r.size() ? r.maxCoeff() : 0.0);
    k.complementarity = r.size() ? lambda.cwiseProduct(r).cwiseAbs().maxCoeff() : 0.0;
    k.dualSign = std::max(0.0, lambda.size() ? -lambda.minCoeff() : 0.0);
    return k;
}

namespace {

ConstraintRef refOf(const Operator& op, Eigen::Index i) {
    if (i < op.F * op.K) return {static_cast<int>(i / op.F), static_cast<int>(i % op.F)};
    return {-1, static_cast<int>(i - op.F * op.K)};
}

void fillResult(const StructuredQp& qp, const Operator& op, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                QpResult& res) {
    res.x = x;
    res.lambdaWrench = Eigen::Map<const Eigen::MatrixXd>(lambda.data(), op.F, op.K);
    res.lambdaRows = lambda.segment(op.F * op.K, op.R);
    res.objective = 0.5 * x.dot(qp.H * x) + qp.g.dot(x);
    res.kkt = kktResiduals(qp, x, res.lambdaWrench, res.lambdaRows);
}

}  // namespace

QpResult solveStructuredQp(const StructuredQp& qp, const QpSettings& settings) {
    const int n = qp.variables;
    const Operator full(qp, false);
    // Start at the unconstrained optimum (exactly the answer when no constraint is active).
    Eigen::VectorXd x0 = qp.H.ldlt().solve(-qp.g);
    if (!x0.allFinite()) {
        Eigen::MatrixXd Hr = qp.H;
        Hr.diagonal().array() += 1e-12 * std::max(1.0, qp.H.diagonal().cwiseAbs().maxCoeff());
        x0 = Hr.ldlt().solve(-qp.g);
    }
    QpResult res;
    Eigen::VectorXd rFull;
    full.residual(x0, rFull);
    if (full.m == 0 || rFull.maxCoeff() <= 0) {
        // Unconstrained optimum is feasible: it is optimal with zero multipliers.
        res.status = QpStatus::Optimal;
        fillResult(qp, full, x0, Eigen::VectorXd::Zero(full.m), res);
        return res;
    }
    // Working set (constraint generation): rows violated or nearly active at the unconstrained
    // optimum; rows the relaxed solution violates are added and the relaxation re-solved. A
    // relaxed optimum that satisfies every row is the optimum of the full problem (checked by the
    // KKT residuals on all rows).
    const double bScale = 1.0 + full.rhsNorm();
    std::vector<char> keep(static_cast<std::size_t>(full.m), 0);
    for (int i = 0; i < full.m; ++i) keep[static_cast<std::size_t>(i)] = rFull[i] > -settings.screeningMargin * bScale;
    Eigen::VectorXd x = x0;
    std::string why;
    for (int round = 0; round < 30; ++round) {
        const Operator op(qp, false, keep);
        IpmOutput ipm = runIpm(op, qp.H, qp.g, x0, settings);
        res.iterations += ipm.iterations;
        ++res.workingSetRounds;
        if (!ipm.converged) {
            why = ipm.message;
            break;
        }
        x = ipm.z;
        full.residual(x, rFull);
        int added = 0;
        for (int i = 0; i < full.m; ++i)
            if (!keep[static_cast<std::size_t>(i)] && rFull[i] > -0.1 * settings.screeningMargin * bScale) {
                keep[static_cast<std::size_t>(i)] = 1;
                added += rFull[i] > settings.tolerance * bScale ? 1 : 0;
            }
        if (added == 0) {
            Eigen::VectorXd lambda = Eigen::VectorXd::Zero(full.m);
            for (int i = 0; i < op.P + op.R; ++i) lambda[op.globalRow(i)] = ipm.lambda[i];
            res.status = QpStatus::Optimal;
            res.workingSetRows = op.P + op.R;
            fillResult(qp, full, x, lambda, res);
            return res;
        }
    }
    if (why.empty()) why = "working set did not settle";
    // Phase 1: minimise the largest violation t over [x, t] (tiny proximal term keeps x bounded).
    const Operator op1(qp, true);
    Eigen::MatrixXd H1 = Eigen::MatrixXd::Zero(n + 1, n + 1);
    H1.topLeftCorner(n, n).diagonal() = 1e-8 * qp.H.diagonal().cwiseAbs().cwiseMax(1e-12);
    Eigen::VectorXd g1(n + 1);
    g1.head(n) = -H1.topLeftCorner(n, n).diagonal().cwiseProduct(x0);
    g1[n] = 1.0;
    Eigen::VectorXd z0(n + 1);
    z0.head(n) = x0;
    z0[n] = std::max(0.0, rFull.maxCoeff()) + 1.0;
    IpmOutput p1 = runIpm(op1, H1, g1, z0, settings);
    Eigen::VectorXd r;
    full.residual(p1.z.head(n), r);
    Eigen::Index worst = 0;
    res.maxViolation = r.maxCoeff(&worst);
    res.mostViolated = refOf(full, worst);
    res.iterations += p1.iterations;
    Eigen::VectorXd minusB;
    full.residual(Eigen::VectorXd::Zero(n), minusB);
    if (res.maxViolation > settings.infeasibilityTolerance * (1.0 + std::abs(minusB[worst]))) {
        res.status = QpStatus::Infeasible;
        res.message = "no plan satisfies every constraint: the smallest achievable largest violation is " +
                      std::to_string(res.maxViolation);
    } else {
        res.status = QpStatus::NotConverged;
        res.message = "interior point method did not converge (" + why + "); the constraints are feasible";
    }
    fillResult(qp, full, p1.z.head(n), Eigen::VectorXd::Zero(full.m), res);
    return res;
}

// ---------------------------------------------------------------------------------------------
// NLopt (dense) for comparison.
namespace {

struct NloptData {
    const StructuredQp* qp;
    const Operator* op;
};

double nloptObjective(unsigned n, const double* x, double* grad, void* data) {
    const auto* d = static_cast<NloptData*>(data);
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    const Eigen::VectorXd Hx = d->qp->H * xv;
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = Hx + d->qp->g;
    return 0.5 * xv.dot(Hx) + d->qp->g.dot(xv);
}

void nloptConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    const auto* d = static_cast<NloptData*>(data);
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::VectorXd r;
    d->op->residual(xv, r);
    Eigen::Map<Eigen::VectorXd>(result, m) = r;
    if (grad) {
        // Row i of the Jacobian = A' e_i; built row by row from the structure.
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(grad, m, n);
        J.setZero();
        const Operator& op = *d->op;
        for (int k = 0; k < op.K; ++k) {
            const WrenchMap& s = d->qp->samples[static_cast<std::size_t>(k)];
            const Eigen::MatrixXd rowsK = d->qp->normals * s.G;  // F x L
            for (int f = 0; f < op.F; ++f)
                for (std::size_t j = 0; j < s.vars.size(); ++j)
                    J(f + op.F * k, s.vars[j]) += rowsK(f, static_cast<Eigen::Index>(j));
        }
        for (int rr = 0; rr < op.R; ++rr) {
            const SparseRow& row = d->qp->rows[static_cast<std::size_t>(rr)];
            for (std::size_t j = 0; j < row.vars.size(); ++j) J(op.F * op.K + rr, row.vars[j]) += row.coefs[j];
        }
    }
}

}  // namespace

QpResult solveStructuredQpWithNlopt(const StructuredQp& qp, int nloptAlgorithm, double maxTime_s,
                                    const Eigen::VectorXd* start) {
    const Operator op(qp, false);
    NloptData data{&qp, &op};
    nlopt_opt opt = nlopt_create(static_cast<nlopt_algorithm>(nloptAlgorithm), static_cast<unsigned>(qp.variables));
    nlopt_set_min_objective(opt, nloptObjective, &data);
    std::vector<double> tol(static_cast<std::size_t>(op.m), 1e-9);
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(op.m), nloptConstraints, &data, tol.data());
    nlopt_set_ftol_rel(opt, 1e-12);
    nlopt_set_xtol_rel(opt, 1e-10);
    nlopt_set_maxtime(opt, maxTime_s);
    Eigen::VectorXd x;
    if (start) {
        x = *start;
    } else {
        Eigen::MatrixXd Hr = qp.H;
        Hr.diagonal().array() += 1e-12 * std::max(1.0, qp.H.diagonal().maxCoeff());
        x = Hr.llt().solve(-qp.g);
    }
    double f = 0;
    const nlopt_result code = nlopt_optimize(opt, x.data(), &f);
    nlopt_destroy(opt);
    QpResult res;
    res.status = code > 0 ? QpStatus::Optimal : QpStatus::NotConverged;
    res.message = "nlopt code " + std::to_string(static_cast<int>(code));
    fillResult(qp, op, x, Eigen::VectorXd::Zero(op.m), res);
    return res;
}

}  // namespace mavrisk::planning
