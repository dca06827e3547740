// The structured QP solver and the B-spline basis, against independent computations.
#include <QtTest>

#include <nlopt.h>
#include <Eigen/Dense>
#include <random>

#include "core/planning/bspline.h"
#include "core/planning/qp_solver.h"

using namespace mavrisk::planning;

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
        const QpResult r = solveStructuredQp(qp);
        QCOMPARE(r.status, QpStatus::Optimal);
        const Eigen::VectorXd direct = qp.H.fullPivLu().solve(-qp.g);
        QVERIFY((r.x - direct).norm() <= 1e-9 * (1 + direct.norm()));
        QVERIFY(r.kkt.stationarity < 1e-8);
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
        // Optimality against NLopt's SLSQP on the same (small) problem: objectives agree.
        const QpResult n = solveStructuredQpWithNlopt(qp, NLOPT_LD_SLSQP, 10.0);
        QVERIFY(maxResidual(qp, n.x) < 1e-6);
        QVERIFY2(r.objective <= n.objective + 1e-6 * (1 + std::abs(n.objective)),
                 qPrintable(QString("ipm %1 nlopt %2").arg(r.objective).arg(n.objective)));
        QVERIFY(std::abs(r.objective - n.objective) < 1e-4 * (1 + std::abs(n.objective)));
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
