#include "core/planning/qp_solver.h"

#include "core/planning/qp_warm_start.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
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

// H factorised once: the unconstrained optimum, the dual function and the polish all solve with it.
struct HessianFactor {
    Eigen::LDLT<Eigen::MatrixXd> ldlt;
    explicit HessianFactor(const Eigen::MatrixXd& H) {
        ldlt.compute(H);
        if (ldlt.info() != Eigen::Success || (H.size() && !(ldlt.vectorD().minCoeff() > 0))) {
            Eigen::MatrixXd Hr = H;
            Hr.diagonal().array() += 1e-12 * std::max(1.0, H.diagonal().cwiseAbs().maxCoeff());
            ldlt.compute(Hr);
        }
    }
    template <typename T>
    auto solve(const T& v) const {
        return ldlt.solve(v);
    }
};

// 1/2 x'Hx + g'x + constant accumulated in extended precision: in the planners the terms are ~1e5
// and the sum ~0.04, so a double evaluation keeps only ~8 digits.
double objectiveOf(const StructuredQp& qp, const Eigen::VectorXd& x) {
    long double sum = qp.constant;
    const Eigen::Index n = x.size();
    for (Eigen::Index j = 0; j < n; ++j) {
        long double hx = 0;
        for (Eigen::Index i = 0; i < n; ++i) hx += static_cast<long double>(qp.H(i, j)) * x[i];
        sum += (0.5L * hx + qp.g[j]) * x[j];
    }
    return static_cast<double>(sum);
}

// The scale the duality gap is measured against: the objective itself (constant included), or its
// rise above the unconstrained optimum f0 when that is larger (objectives near zero).
double gapScale(double f, double f0) { return std::max({std::abs(f), f - f0, std::numeric_limits<double>::min()}); }

// 1 + |b_i| for every row of op (the units of the row: N, N m, m, m/s, ...).
Eigen::VectorXd rowScales(const Operator& op) {
    Eigen::VectorXd minusB;
    op.residual(Eigen::VectorXd::Zero(op.n), minusB);
    return (1.0 + minusB.array().abs()).matrix();
}

double maxStep(const Eigen::VectorXd& v, const Eigen::VectorXd& dv) {
    double alpha = 1.0;
    for (Eigen::Index i = 0; i < v.size(); ++i)
        if (dv[i] < 0) alpha = std::min(alpha, -v[i] / dv[i]);
    return alpha;
}

struct IpmOutput {
    Eigen::VectorXd z, lambda, s;
    int iterations = 0;
    bool converged = false;
    bool finished = false;  // GapMeasure::tryFinish accepted an iterate
    double merit = 0;
    std::string message;
};

// What the stopping rule measures the duality gap with; hf == nullptr (phase 1, H singular): the
// older test, residuals and complementarity relative to the magnitudes of the terms.
struct GapMeasure {
    const HessianFactor* hf = nullptr;
    // Called with (z, lambda, s) once the merit is below settings.polishFrom and each time it has
    // fallen tenfold since the last call; returning true ends the IPM (the caller has a certified
    // optimum).
    std::function<bool(const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&)> tryFinish;
    double constant = 0;                // added to 1/2 z'Hz + g'z
    double unconstrainedObjective = 0;  // f0, constant included
};

// Mehrotra predictor-corrector on min 1/2 z'Hz + g'z, A z + s = b, s >= 0 (infeasible start).
IpmOutput runIpm(const Operator& op, const Eigen::MatrixXd& H, const Eigen::VectorXd& g, Eigen::VectorXd z,
                 const QpSettings& settings, const GapMeasure& gm) {
    const int m = op.m, n = op.n;
    IpmOutput out;
    Eigen::VectorXd r, s(m), lambda = Eigen::VectorXd::Ones(m), ATy, rd, rp, rhs, dz, Adz, ds, dl, rc;
    op.residual(z, r);
    s = (-r).cwiseMax(1.0);
    const double bScale = 1.0 + op.rhsNorm();
    const double regularisation = 1e-13 * std::max(1.0, H.diagonal().cwiseAbs().maxCoeff());
    Eigen::MatrixXd M(n, n);
    Eigen::LLT<Eigen::MatrixXd> llt;
    Eigen::VectorXd minusB, scale, bestZ, bestLambda, bestS, Hrd;
    double bestMerit = std::numeric_limits<double>::infinity(), lastTry = bestMerit;
    int bestIt = -1;
    op.residual(Eigen::VectorXd::Zero(n), minusB);
    const Eigen::ArrayXd rowScale = 1.0 + minusB.array().abs();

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
        double merit = 0;
        if (gm.hf) {
            // Primal residuals in row units, and the Lagrangian duality gap f(z) - d(lambda) <=
            // s'lambda + |lambda'rp| + 1/2 rd'H^-1 rd (the dual function at lambda is a lower bound
            // on the optimum) relative to the objective.
            Hrd = gm.hf->solve(rd);
            const double f = 0.5 * z.dot(Hz) + g.dot(z) + gm.constant;
            const double gap = s.dot(lambda) + std::abs(lambda.dot(rp)) + 0.5 * std::max(0.0, rd.dot(Hrd));
            merit = std::max((rp.array().abs() / rowScale).maxCoeff(), gap / gapScale(f, gm.unconstrainedObjective));
        } else {
            const double dScale = 1.0 + Hz.cwiseAbs().maxCoeff() + g.cwiseAbs().maxCoeff();
            const double objScale = 1.0 + std::abs(z.dot(Hz)) + std::abs(g.dot(z));
            merit = std::max({rp.cwiseAbs().maxCoeff() / bScale, rd.cwiseAbs().maxCoeff() / dScale, mu * m / objScale});
        }
        // Late iterations can lose accuracy (D = lambda / s spans ~20 decades): keep the best iterate.
        if (merit < bestMerit) {
            bestMerit = merit;
            bestIt = it;
            bestZ = z;
            bestLambda = lambda;
            bestS = s;
        }
        if (gm.tryFinish && merit <= settings.polishFrom && merit <= 0.1 * lastTry) {
            lastTry = merit;
            if (gm.tryFinish(z, lambda, s)) {
                out.converged = out.finished = true;
                break;
            }
        }
        if (merit <= settings.tolerance) {
            out.converged = true;
            break;
        }
        // Stalled: no better iterate for 4 iterations once acceptable (lost accuracy), or for 15 before
        // (the gap is not monotone while the primal residuals are still being removed).
        if (it - bestIt >= (bestMerit <= settings.acceptableTolerance ? 4 : 15)) {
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
    out.s = bestIt >= 0 ? bestS : s;
    out.merit = bestMerit;
    return out;
}

}  // namespace

namespace {

// KKT residuals, dual function value and duality gap of the full problem at (x, lambda).
KktResiduals kktOf(const StructuredQp& qp, const Operator& op, const HessianFactor& hf, const Eigen::VectorXd& x,
                   const Eigen::VectorXd& lambda) {
    Eigen::VectorXd r, ATy, ATyc;
    op.residual(x, r);
    op.transposeTimes(lambda, ATy);
    const Eigen::VectorXd Hx = qp.H * x;
    KktResiduals k;
    k.stationarity = (Hx + qp.g + ATy).cwiseAbs().maxCoeff();
    k.primal = std::max(0.0, r.size() ? r.maxCoeff() : 0.0);
    k.complementarity = r.size() ? lambda.cwiseProduct(r).cwiseAbs().maxCoeff() : 0.0;
    k.dualSign = std::max(0.0, lambda.size() ? -lambda.minCoeff() : 0.0);
    // Dual function at lambda+ = max(lambda, 0): min_y f(y) + lambda+'(A y - b) = L(x, lambda+) -
    // 1/2 rd' H^-1 rd with rd = H x + g + A' lambda+ (its gradient at x). The gap is summed from its
    // terms, not as a difference of objectives (which cancel to a few digits in the planners).
    const Eigen::VectorXd lc = lambda.cwiseMax(0.0);
    op.transposeTimes(lc, ATyc);
    const Eigen::VectorXd rd = Hx + qp.g + ATyc;
    const double curvature = rd.dot(hf.solve(rd));
    const double objective = objectiveOf(qp, x);
    k.dualityGap = -lc.dot(r) + 0.5 * std::max(0.0, curvature);
    k.dualBound = objective - k.dualityGap;
    return k;
}

}  // namespace

KktResiduals kktResiduals(const StructuredQp& qp, const Eigen::VectorXd& x, const Eigen::MatrixXd& lambdaWrench,
                          const Eigen::VectorXd& lambdaRows) {
    const Operator op(qp, false);
    Eigen::VectorXd lambda(op.m);
    Eigen::Map<Eigen::MatrixXd>(lambda.data(), op.F, op.K) = lambdaWrench;
    lambda.tail(op.R) = lambdaRows;
    return kktOf(qp, op, HessianFactor(qp.H), x, lambda);
}

namespace {

ConstraintRef refOf(const Operator& op, Eigen::Index i) {
    if (i < op.F * op.K) return {static_cast<int>(i / op.F), static_cast<int>(i % op.F)};
    return {-1, static_cast<int>(i - op.F * op.K)};
}

void fillResult(const StructuredQp& qp, const Operator& op, const HessianFactor& hf, const Eigen::VectorXd& x,
                const Eigen::VectorXd& lambda, QpResult& res) {
    res.x = x;
    res.lambdaWrench = Eigen::Map<const Eigen::MatrixXd>(lambda.data(), op.F, op.K);
    res.lambdaRows = lambda.segment(op.F * op.K, op.R);
    res.objective = objectiveOf(qp, x);
    res.activeRows = static_cast<int>((lambda.array() > 0).count());
    res.kkt = kktOf(qp, op, hf, x, lambda);
}

// Row i of the full problem (StructuredQp layout) as a dense a' x <= b.
void denseRow(const StructuredQp& qp, int i, Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> a, double& b) {
    const int F = qp.facetCount(), K = static_cast<int>(qp.samples.size());
    a.setZero();
    if (i < F * K) {
        const int f = i % F;
        const WrenchMap& s = qp.samples[static_cast<std::size_t>(i / F)];
        const Eigen::RowVector4d nf = qp.normals.row(f);
        for (std::size_t j = 0; j < s.vars.size(); ++j) a[s.vars[j]] += nf.dot(s.G.col(static_cast<Eigen::Index>(j)));
        b = qp.offsets[f] - nf.dot(s.constant);
    } else {
        const SparseRow& row = qp.rows[static_cast<std::size_t>(i - F * K)];
        for (std::size_t j = 0; j < row.vars.size(); ++j) a[row.vars[j]] += row.coefs[j];
        b = row.rhs;
    }
}

struct PolishOutput {
    bool ok = false;
    Eigen::VectorXd x, lambda;  // lambda over every row of the full problem
    int iterations = 0;
    std::string why;
};

// Active-set polish: on the working set W (rows held as equalities) the KKT system
// [H A_W'; A_W 0] [x; l] = [-g; b_W] is solved through its Schur complement
// S = A_W H^-1 A_W' (x = x0 - H^-1 A_W' l with x0 = -H^-1 g, S l = A_W x0 - b_W; a rank-deficient S,
// from dependent active rows, gets the minimum-norm l, which leaves x unique). A row with a
// negative multiplier leaves W, the most violated row outside W joins it; when neither exists the
// KKT conditions of the full problem hold.
PolishOutput polishActiveSet(const StructuredQp& qp, const Operator& full, const HessianFactor& hf,
                             const Eigen::VectorXd& x0, std::vector<int> active, const QpSettings& settings,
                             int maxChanges) {
    PolishOutput out;
    const int n = qp.variables;
    // At most n rows are linearly independent; a guess with more is degenerate or wrong, and the
    // dense Schur complement would cost O(w^3): leave such problems to the IPM.
    if (static_cast<int>(active.size()) > n) {
        out.why =
            std::to_string(active.size()) + " rows look active, more than the " + std::to_string(n) + " variables";
        return out;
    }
    const Eigen::VectorXd rowScale = rowScales(full);
    std::vector<char> in(static_cast<std::size_t>(full.m), 0);
    for (int i : active) in[static_cast<std::size_t>(i)] = 1;
    Eigen::VectorXd r, x, lw;
    for (int it = 0; it <= maxChanges; ++it) {
        out.iterations = it;
        if (static_cast<int>(active.size()) > n) break;
        const Eigen::Index w = static_cast<Eigen::Index>(active.size());
        Eigen::MatrixXd A(w, n);
        Eigen::VectorXd b(w);
        for (Eigen::Index q = 0; q < w; ++q) denseRow(qp, active[static_cast<std::size_t>(q)], A.row(q), b[q]);
        x = x0;
        lw.resize(w);
        if (w > 0) {
            const Eigen::MatrixXd Y = hf.solve(A.transpose());  // H^-1 A_W'
            const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(A * Y);
            lw = cod.solve(A * x0 - b);
            x = x0 - Y * lw;
            lw += cod.solve(A * x - b);  // one step of iterative refinement on A_W x = b_W
            x = x0 - Y * lw;
            Eigen::Index j = 0;
            const double lmin = lw.minCoeff(&j);
            if (lmin < -settings.polishTolerance * lw.cwiseAbs().maxCoeff()) {
                in[static_cast<std::size_t>(active[static_cast<std::size_t>(j)])] = 0;
                active.erase(active.begin() + j);
                continue;
            }
        }
        full.residual(x, r);
        int worst = -1;
        double worstExcess = settings.polishTolerance;
        for (int i = 0; i < full.m; ++i) {
            const double v = r[i] / rowScale[i];
            if (!in[static_cast<std::size_t>(i)] && v > worstExcess) worstExcess = v, worst = i;
        }
        if (worst >= 0) {
            in[static_cast<std::size_t>(worst)] = 1;
            active.push_back(worst);
            continue;
        }
        out.ok = true;
        out.x = x;
        out.lambda = Eigen::VectorXd::Zero(full.m);
        for (Eigen::Index q = 0; q < w; ++q) out.lambda[active[static_cast<std::size_t>(q)]] = std::max(0.0, lw[q]);
        return out;
    }
    out.why = "the active set did not settle in " + std::to_string(out.iterations) + " changes";
    return out;
}

}  // namespace

QpResult solveStructuredQp(const StructuredQp& qp, const QpSettings& settings) {
    return solveStructuredQp(qp, settings, QpWarmStart{});
}

std::vector<char> trustRegionWorkingSet(const StructuredQp& qp, const Eigen::VectorXd& center, double radius,
                                        double margin) {
    const int F = qp.facetCount(), K = static_cast<int>(qp.samples.size());
    std::vector<char> keep(static_cast<std::size_t>(qp.constraintCount()), 1);
    Eigen::MatrixXd a;
    for (int k = 0; k < K; ++k) {
        const WrenchMap& s = qp.samples[static_cast<std::size_t>(k)];
        Eigen::Vector4d w = s.constant;
        for (std::size_t j = 0; j < s.vars.size(); ++j) w += s.G.col(static_cast<Eigen::Index>(j)) * center[s.vars[j]];
        a.noalias() = qp.normals * s.G;  // row f: the wrench row's coefficients on the sample's variables
        for (int f = 0; f < F; ++f) {
            const double value = qp.normals.row(f).dot(w) - qp.offsets[f];
            const double scale = 1.0 + std::abs(qp.offsets[f]);
            // A margin of rounding so that a row touching the box's edge is kept.
            const bool reachable = value + radius * a.row(f).cwiseAbs().sum() >= -1e-9 * scale;
            keep[static_cast<std::size_t>(f + F * k)] = reachable && value > -margin * scale;
        }
    }
    return keep;
}

QpResult solveStructuredQp(const StructuredQp& qp, const QpSettings& settings, const QpWarmStart& warm) {
    const int n = qp.variables;
    const Operator full(qp, false);
    const HessianFactor hf(qp.H);
    // Start at the unconstrained optimum (exactly the answer when no constraint is active).
    const Eigen::VectorXd x0 = hf.solve(-qp.g);
    QpResult res;
    Eigen::VectorXd rFull;
    full.residual(x0, rFull);
    if (full.m == 0 || rFull.maxCoeff() <= 0) {
        // Unconstrained optimum is feasible: it is optimal with zero multipliers.
        res.status = QpStatus::Optimal;
        fillResult(qp, full, hf, x0, Eigen::VectorXd::Zero(full.m), res);
        return res;
    }
    GapMeasure gm;
    gm.hf = &hf;
    gm.constant = qp.constant;
    gm.unconstrainedObjective = objectiveOf(qp, x0);
    const Eigen::VectorXd rowScale = rowScales(full);
    // Working set (constraint generation): rows violated or nearly active at the unconstrained
    // optimum; rows the relaxed solution violates are added and the relaxation re-solved. A
    // relaxed optimum that satisfies every row is the optimum of the full problem (checked by the
    // KKT residuals on all rows).
    const double bScale = 1.0 + full.rhsNorm();
    std::vector<char> keep(static_cast<std::size_t>(full.m), 0);
    if (warm.workingSet.size() == keep.size())
        keep = warm.workingSet;
    else
        for (int i = 0; i < full.m; ++i)
            keep[static_cast<std::size_t>(i)] = rFull[i] > -settings.screeningMargin * bScale;
    Eigen::VectorXd x = x0;
    std::string why, polishNote;
    QpResult polished;
    const Operator* current = nullptr;
    // The polish on the rows the IPM iterate of the current working set sees as active (multiplier
    // above slack); true when it certifies the optimum of the full problem (KKT to rounding and a
    // relative duality gap <= tolerance), which is then in `polished`.
    // Early attempts (IPM merit above tolerance) may change the guessed active set only a little.
    auto tryPolishWith = [&](const Eigen::VectorXd& lambda, const Eigen::VectorXd& s, int maxChanges) {
        std::vector<int> active;
        for (int i = 0; i < current->P + current->R; ++i)
            if (lambda[i] > s[i]) active.push_back(current->globalRow(i));
        const PolishOutput p = polishActiveSet(qp, full, hf, x0, std::move(active), settings, maxChanges);
        polished.polishIterations += p.iterations;
        if (!p.ok) {
            polishNote = "active-set polish failed (" + p.why + ")";
            return false;
        }
        fillResult(qp, full, hf, p.x, p.lambda, polished);
        if (polished.kkt.dualityGap > settings.tolerance * gapScale(polished.objective, gm.unconstrainedObjective)) {
            polishNote = "active-set polish rejected (duality gap " + std::to_string(polished.kkt.dualityGap) + ")";
            return false;
        }
        polished.polished = true;
        polished.status = QpStatus::Optimal;
        polished.message.clear();
        return true;
    };
    if (settings.polish)
        gm.tryFinish = [&](const Eigen::VectorXd&, const Eigen::VectorXd& lambda, const Eigen::VectorXd& s) {
            return tryPolishWith(lambda, s, settings.maxEarlyPolishChanges);
        };
    if (settings.polish && !warm.activeRows.empty()) {
        std::vector<int> guess;
        for (int i : warm.activeRows)
            if (i >= 0 && i < full.m) guess.push_back(i);
        const PolishOutput p =
            polishActiveSet(qp, full, hf, x0, std::move(guess), settings, settings.maxEarlyPolishChanges);
        polished.polishIterations += p.iterations;
        if (p.ok) {
            fillResult(qp, full, hf, p.x, p.lambda, polished);
            if (polished.kkt.dualityGap <=
                settings.tolerance * gapScale(polished.objective, gm.unconstrainedObjective)) {
                polished.polished = true;
                polished.status = QpStatus::Optimal;
                polished.message.clear();
                return polished;
            }
        }
        polished = QpResult{};
    }
    for (int round = 0; round < 30; ++round) {
        const Operator op(qp, false, keep);
        current = &op;
        IpmOutput ipm = runIpm(op, qp.H, qp.g, x0, settings, gm);
        res.iterations += ipm.iterations;
        ++res.workingSetRounds;
        res.workingSetRows = op.P + op.R;
        if (ipm.finished ||
            (settings.polish && ipm.converged && tryPolishWith(ipm.lambda, ipm.s, settings.maxPolishIterations))) {
            polished.iterations = res.iterations;
            polished.workingSetRounds = res.workingSetRounds;
            polished.workingSetRows = res.workingSetRows;
            return polished;
        }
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
                added += rFull[i] > settings.tolerance * rowScale[i] ? 1 : 0;
            }
        if (added == 0) {
            Eigen::VectorXd lambda = Eigen::VectorXd::Zero(full.m);
            for (int i = 0; i < op.P + op.R; ++i) lambda[op.globalRow(i)] = ipm.lambda[i];
            res.status = QpStatus::Optimal;
            res.polishIterations = polished.polishIterations;
            fillResult(qp, full, hf, x, lambda, res);
            if (settings.polish) res.message = polishNote + "; interior point iterate returned";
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
    IpmOutput p1 = runIpm(op1, H1, g1, z0, settings, GapMeasure{});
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
    fillResult(qp, full, hf, p1.z.head(n), Eigen::VectorXd::Zero(full.m), res);
    return res;
}

double qpObjective(const StructuredQp& qp, const Eigen::VectorXd& x) { return objectiveOf(qp, x); }

}  // namespace mavrisk::planning
