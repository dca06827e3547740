// The structured QP solver and the B-spline basis, against independent computations.
#include <QtTest>

#include <nlopt.h>
#include <Eigen/Dense>
#include <limits>
#include <random>

#include "core/planning/bspline.h"
#include "core/planning/qp_solver.h"
#include "tests/bench/nlopt_qp.h"
#include "tests/planning/dense_qp_rows.h"

using namespace mavrisk::planning;
using mavrisk::planning::testing::denseRows;

namespace {

// A random structured QP: n variables, K samples each mapping 6 consecutive variables to a wrench.
StructuredQp randomQp(int n, int K, int F, unsigned seed, double offset) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> N(0, 1);
    StructuredQp qp;
    qp.variables = n;
    Eigen::MatrixXd B(n + 3, n);
    for (int i = 0; i < B.size(); ++i) B.data()[i] = N(rng);
    qp.H = B.transpose() * B;
    qp.g.resize(n);
    for (int i = 0; i < n; ++i) qp.g[i] = 5 * N(rng);
    for (int k = 0; k < K; ++k) {
        WrenchMap w;
        const int first = (k * 3) % (n - 6);
        for (int j = 0; j < 6; ++j) w.vars.push_back(first + j);
        w.G.resize(4, 6);
        for (int i = 0; i < 24; ++i) w.G.data()[i] = N(rng);
        w.constant = Eigen::Vector4d(N(rng), N(rng), N(rng), N(rng)) * 0.1;
        qp.samples.push_back(w);
    }
    qp.normals.resize(F, 4);
    qp.offsets.resize(F);
    for (int f = 0; f < F; ++f) {
        Eigen::Vector4d v(N(rng), N(rng), N(rng), N(rng));
        qp.normals.row(f) = v.normalized().transpose();
        qp.offsets[f] = offset;
    }
    return qp;
}

// A small structured QP (6 variables, 3 samples x 4 facets + 2 bound rows = 14 rows) whose
// unconstrained optimum violates some rows.
StructuredQp smallQp(unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> N(0, 1);
    std::uniform_real_distribution<double> U(0.05, 1.0);
    StructuredQp qp;
    qp.variables = 6;
    Eigen::MatrixXd B(8, 6);
    for (int i = 0; i < B.size(); ++i) B.data()[i] = N(rng);
    qp.H = B.transpose() * B;
    qp.g.resize(6);
    for (int i = 0; i < 6; ++i) qp.g[i] = 3 * N(rng);
    qp.constant = 10 * U(rng);
    for (int k = 0; k < 3; ++k) {
        WrenchMap w;
        for (int j = 0; j < 4; ++j) w.vars.push_back(k + j);
        w.G.resize(4, 4);
        for (int i = 0; i < 16; ++i) w.G.data()[i] = N(rng);
        w.constant = Eigen::Vector4d(N(rng), N(rng), N(rng), N(rng)) * 0.1;
        qp.samples.push_back(w);
    }
    qp.normals.resize(4, 4);
    qp.offsets.resize(4);
    for (int f = 0; f < 4; ++f) {
        qp.normals.row(f) = Eigen::Vector4d(N(rng), N(rng), N(rng), N(rng)).normalized().transpose();
        qp.offsets[f] = U(rng);
    }
    qp.rows.push_back({{0}, {1.0}, U(rng)});
    qp.rows.push_back({{5}, {-1.0}, U(rng)});
    return qp;
}

// The exact optimum by enumeration: every subset W of at most n rows held as equalities, solved
// through the dense KKT system; the feasible candidate with multipliers >= 0 is the optimum (H > 0).
struct Enumerated {
    double objective = std::numeric_limits<double>::infinity();
    Eigen::VectorXd x;
    int candidates = 0;
};
Enumerated enumerateActiveSets(const StructuredQp& qp) {
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    denseRows(qp, A, b);
    const int n = qp.variables, m = static_cast<int>(A.rows());
    Enumerated best;
    for (unsigned mask = 0; mask < (1u << m); ++mask) {
        std::vector<int> W;
        for (int i = 0; i < m; ++i)
            if (mask & (1u << i)) W.push_back(i);
        if (static_cast<int>(W.size()) > n) continue;
        const int w = static_cast<int>(W.size());
        Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + w, n + w);
        Eigen::VectorXd rhs(n + w);
        K.topLeftCorner(n, n) = qp.H;
        rhs.head(n) = -qp.g;
        for (int q = 0; q < w; ++q) {
            K.block(0, n + q, n, 1) = A.row(W[static_cast<std::size_t>(q)]).transpose();
            K.block(n + q, 0, 1, n) = A.row(W[static_cast<std::size_t>(q)]);
            rhs[n + q] = b[W[static_cast<std::size_t>(q)]];
        }
        const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
        if (lu.rank() < n + w) continue;
        const Eigen::VectorXd sol = lu.solve(rhs);
        const Eigen::VectorXd x = sol.head(n);
        if ((A * x - b).maxCoeff() > 1e-10 || (w > 0 && sol.tail(w).minCoeff() < -1e-10)) continue;
        ++best.candidates;
        const double f = 0.5 * x.dot(qp.H * x) + qp.g.dot(x) + qp.constant;
        if (f < best.objective) best.objective = f, best.x = x;
    }
    return best;
}

double maxResidual(const StructuredQp& qp, const Eigen::VectorXd& x) {
    Eigen::MatrixXd w;
    Eigen::VectorXd g;
    qp.residuals(x, w, g);
    double r = w.size() ? w.maxCoeff() : -1e300;
    if (g.size()) r = std::max(r, g.maxCoeff());
    return r;
}

}  // namespace

class TestPlanQp : public QObject {
    Q_OBJECT
private slots:
    void bsplinePartitionAndDerivatives_data() {
        QTest::addColumn<int>("degree");
        QTest::newRow("cubic") << 3;
        QTest::newRow("septic") << 7;
    }
    void bsplinePartitionAndDerivatives() {
        QFETCH(int, degree);
        const BSplineBasis b(degree, 9, 4.5);
        QCOMPARE(b.controlCount(), 9 + degree);
        Eigen::VectorXd c(b.controlCount());
        for (int i = 0; i < c.size(); ++i) c[i] = std::sin(0.7 * i) + 0.1 * i * i;
        Eigen::MatrixXd d, dp, dm;
        for (double t : {0.0, 0.37, 1.2, 2.25, 3.999, 4.5}) {
            const int first = b.evaluate(t, 4, d);
            QVERIFY(std::abs(d.row(0).sum() - 1.0) < 1e-13);  // partition of unity
            QVERIFY(std::abs(d.row(1).sum()) < 1e-10);
            // Derivative r against a central difference of derivative r - 1 (inside the domain).
            if (t <= 0.01 || t >= 4.49) continue;
            const double h = 1e-6;
            const int fp = b.evaluate(t + h, 4, dp), fm = b.evaluate(t - h, 4, dm);
            auto value = [&](const Eigen::MatrixXd& D, int f, int r) { return D.row(r).dot(c.segment(f, degree + 1)); };
            for (int r = 1; r <= std::min(4, degree); ++r) {
                const double fd = (value(dp, fp, r - 1) - value(dm, fm, r - 1)) / (2 * h);
                const double an = value(d, first, r);
                QVERIFY2(std::abs(fd - an) < 1e-4 * (1 + std::abs(an)),
                         qPrintable(QString("t %1 r %2: %3 vs %4").arg(t).arg(r).arg(an).arg(fd)));
            }
        }
    }

    void unconstrainedEqualsDirectSolve() {
        StructuredQp qp = randomQp(30, 20, 12, 1, 1e6);  // offsets so large no row is active
        qp.constant = 7.25;
        const QpResult r = solveStructuredQp(qp);
        QCOMPARE(r.status, QpStatus::Optimal);
        const Eigen::VectorXd direct = qp.H.fullPivLu().solve(-qp.g);
        QVERIFY((r.x - direct).norm() <= 1e-9 * (1 + direct.norm()));
        QVERIFY(r.kkt.stationarity < 1e-8);
        // Closed form of the optimum, c - 1/2 g'H^-1 g; the dual bound with zero multipliers is it.
        const double closedForm = qp.constant + 0.5 * qp.g.dot(direct);  // g.direct = -g.H^-1.g
        QVERIFY2(std::abs(r.objective - closedForm) <= 1e-10 * std::abs(closedForm),
                 qPrintable(QString("%1 vs %2").arg(r.objective, 0, 'g', 17).arg(closedForm, 0, 'g', 17)));
        QVERIFY(std::abs(r.kkt.dualBound - closedForm) <= 1e-10 * std::abs(closedForm));
        QVERIFY(std::abs(r.kkt.dualityGap) <= 1e-12 * std::abs(closedForm));
        QCOMPARE(r.activeRows, 0);
    }

    void smallQpsMatchActiveSetEnumeration() {
        // 40 random 6-variable, 14-row QPs against the exact optimum by enumerating active sets
        // (independent dense KKT solves): objective to 1e-9 relative, x to 1e-7.
        int withActiveRows = 0, polished = 0;
        for (unsigned seed = 1; seed <= 40; ++seed) {
            const StructuredQp qp = smallQp(seed);
            const Enumerated ref = enumerateActiveSets(qp);
            QVERIFY2(ref.candidates == 1, qPrintable(QString("seed %1: %2 KKT points").arg(seed).arg(ref.candidates)));
            const QpResult r = solveStructuredQp(qp);
            QCOMPARE(r.status, QpStatus::Optimal);
            QVERIFY2(std::abs(r.objective - ref.objective) <= 1e-9 * std::abs(ref.objective),
                     qPrintable(QString("seed %1: %2 vs %3")
                                    .arg(seed)
                                    .arg(r.objective, 0, 'g', 15)
                                    .arg(ref.objective, 0, 'g', 15)));
            QVERIFY2((r.x - ref.x).norm() <= 1e-7 * (1 + ref.x.norm()), qPrintable(QString("seed %1").arg(seed)));
            // The reported bound is a lower bound equal to the optimum; the gap is its difference.
            QVERIFY(r.kkt.dualBound <= ref.objective + 1e-12 * std::abs(ref.objective));
            QVERIFY(std::abs(r.kkt.dualBound - ref.objective) <= 1e-9 * std::abs(ref.objective));
            QVERIFY(std::abs(r.objective - r.kkt.dualBound - r.kkt.dualityGap) <= 1e-12 * std::abs(ref.objective));
            withActiveRows += r.activeRows > 0 ? 1 : 0;
            polished += r.polished ? 1 : 0;
        }
        qInfo("%d of 40 with active rows, %d polished", withActiveRows, polished);
        QVERIFY(withActiveRows >= 30);  // the comparison is about constrained optima
    }

    void constrainedSatisfiesKkt_data() {
        QTest::addColumn<unsigned>("seed");
        QTest::addColumn<double>("offset");
        QTest::newRow("loose") << 2u << 3.0;
        QTest::newRow("tight") << 3u << 0.5;
        QTest::newRow("very tight") << 4u << 0.3;
    }
    void constrainedSatisfiesKkt() {
        QFETCH(unsigned, seed);
        QFETCH(double, offset);
        const StructuredQp qp = randomQp(30, 40, 16, seed, offset);
        const QpResult r = solveStructuredQp(qp);
        QCOMPARE(r.status, QpStatus::Optimal);
        const double scale = 1 + qp.g.cwiseAbs().maxCoeff();
        QVERIFY2(r.kkt.stationarity < 1e-6 * scale, qPrintable(QString::number(r.kkt.stationarity)));
        QVERIFY(r.kkt.primal < 1e-7);
        QVERIFY(r.kkt.complementarity < 1e-6);
        QVERIFY(r.kkt.dualSign == 0);
        QVERIFY(r.polished);
        // Optimality against NLopt's SLSQP on the same (small) problem: objectives agree, and the
        // IPM's dual bound is below NLopt's feasible objective.
        const QpResult n = mavrisk::testing::solveStructuredQpWithNlopt(qp, NLOPT_LD_SLSQP, 10.0);
        QVERIFY(maxResidual(qp, n.x) < 1e-6);
        QVERIFY2(std::abs(r.objective - n.objective) <= 1e-7 * std::abs(n.objective),
                 qPrintable(QString("ipm %1 nlopt %2").arg(r.objective, 0, 'g', 15).arg(n.objective, 0, 'g', 15)));
        QVERIFY(r.kkt.dualBound <= n.objective + 1e-9 * std::abs(n.objective));
        QVERIFY(r.kkt.dualityGap <= 1e-9 * std::abs(r.objective));
    }

    void genericRowsAreBounds() {
        StructuredQp qp = randomQp(20, 5, 4, 5, 1e6);
        const Eigen::VectorXd free = qp.H.ldlt().solve(-qp.g);
        // x_3 <= free_3 - 1 must become active.
        qp.rows.push_back({{3}, {1.0}, free[3] - 1.0});
        const QpResult r = solveStructuredQp(qp);
        QCOMPARE(r.status, QpStatus::Optimal);
        QVERIFY(std::abs(r.x[3] - (free[3] - 1.0)) < 1e-7);
        QVERIFY(r.lambdaRows[0] > 0);
        QVERIFY(r.kkt.stationarity < 1e-6 * (1 + qp.g.cwiseAbs().maxCoeff()));
    }

    void infeasibleIsReportedWithMostViolatedRow() {
        StructuredQp qp = randomQp(20, 5, 4, 6, 1e6);
        // x_2 <= -1 and -x_2 <= -1 (x_2 >= 1) cannot both hold; the best compromise violates both by 1.
        qp.rows.push_back({{2}, {1.0}, -1.0});
        qp.rows.push_back({{2}, {-1.0}, -1.0});
        const QpResult r = solveStructuredQp(qp);
        QCOMPARE(r.status, QpStatus::Infeasible);
        QVERIFY(std::abs(r.maxViolation - 1.0) < 1e-4);
        QCOMPARE(r.mostViolated.sample, -1);
        QVERIFY(r.mostViolated.facet == 0 || r.mostViolated.facet == 1);
        QVERIFY(!r.message.empty());
    }
};

QTEST_APPLESS_MAIN(TestPlanQp)
#include "test_plan_qp.moc"
