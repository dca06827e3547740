// Recovery branches and contingency trees (core/planning/contingency.h): a branch starts on the
// plan's state, its exact wrench stays inside the fault mode's set, a stop branch ends at rest, an
// impossible branch is a result, the tree is independent of the thread count and survives its JSON.
#include <QtTest>

#include <QElapsedTimer>
#include <cmath>

#include "core/analysis/faults.h"
#include "core/base/errors.h"
#include "core/planning/contingency.h"
#include "core/project/project.h"
#include "tests/test_paths.h"

using namespace mavrisk;
using namespace mavrisk::planning;
using namespace test_paths;

namespace {

struct Fixture {
    PlanningContext context;
    Plan plan;
};

// The default project's exact-wrench RIP plan at 18 s: a plan in fast motion everywhere.
const Fixture& fixture() {
    static const Fixture f = [] {
        const Project p = loadProject(sourceTreePath("/projects/octo-ppnnppnn.json"));
        PlannerSettings s = p.planner->settings;
        s.wrenchModel = planning::WrenchModel::Exact;
        Fixture x{makePlanningContext(p.airframe, projectMission(p).mission, s, {}), {}};
        x.plan = solvePlan(x.context, ripConstraints(x.context), 18.0);
        return x;
    }();
    return f;
}

ModeSet mode(const char* spec) {
    return makeModeSet(fixture().context.airframe, parseFaultSpec(spec, fixture().context.airframe.rotorCount()));
}

void requireStartsOnPlan(const Branch& b, const Plan& plan) {
    const FlatOutputSample n = plan.trajectory->evaluate(b.startTime_s);
    const FlatOutputSample s = b.plan.trajectory->evaluate(0.0);
    for (int a = 0; a < 3; ++a) {
        QVERIFY2(std::abs(s.q[a] - n.q[a]) <= 1e-9, qPrintable(QString("position axis %1").arg(a)));
        QVERIFY2(std::abs(s.dq[a] - n.dq[a]) <= 1e-9, qPrintable(QString("velocity axis %1").arg(a)));
        QVERIFY2(std::abs(s.d2q[a] - n.d2q[a]) <= 1e-9, qPrintable(QString("acceleration axis %1").arg(a)));
    }
    QVERIFY(std::abs(s.q[3] - n.q[3]) <= 1e-9);
    QVERIFY(std::abs(s.dq[3] - n.dq[3]) <= 1e-9);
}

// Every sample's exact wrench inside the set to the planner's violation tolerance.
void requireInsideSet(const Branch& b, const ModeSet& m, double tolerance) {
    QVERIFY(!b.plan.samples.empty());
    for (const PlanSample& s : b.plan.samples)
        for (const Facet& f : m.inequalities) QVERIFY(f.normal.dot(s.exactWrench) - f.offset <= tolerance);
    QVERIFY(b.minMargin >= -tolerance);
}

}  // namespace

class TestContingency : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { QVERIFY(fixture().plan.feasible()); }

    void continueBranchStartsOnThePlanAndStaysInTheSet() {
        const ModeSet m = mode("M1");
        const double t = 15.0;  // past the stretch (12-14.6 s) where the plan's wrench leaves M1's set
        QElapsedTimer clock;
        clock.start();
        const Branch b = planBranch(fixture().context, fixture().plan, m, t, fixture().plan.trajectory->evaluate(t),
                                    BranchKind::Continue, BranchSettings{});
        qInfo("continue M1 at 15 s: %s %.3f s, %d trials, %lld ms, reason '%s'", branchKindName(b.kind), b.duration_s,
              b.trials, static_cast<long long>(clock.elapsed()), b.reason.c_str());
        QCOMPARE(b.kind, BranchKind::Continue);
        requireStartsOnPlan(b, fixture().plan);
        requireInsideSet(b, m, fixture().context.settings.violationTolerance);
        QVERIFY(b.plan.passesWaypoints);
        // It ends where the mission ends (the last waypoint, within the waypoint tolerance).
        const Eigen::Vector4d last = fixture().context.mission.waypoints.back().q;
        QVERIFY((b.end.head<3>() - last.head<3>()).norm() <= fixture().context.settings.waypointTolerance_m);
    }

    // On the healthy set from the plan's own state the plan's tail is a candidate: a continue branch
    // exists within the plan's time left.
    void healthyBranchContinuesWithinTheTimeLeft() {
        for (double t : {0.0, 6.0, 12.5}) {
            const Branch b = planBranch(fixture().context, fixture().plan, fixture().context.healthy, t,
                                        fixture().plan.trajectory->evaluate(t), BranchKind::Continue, BranchSettings{});
            QCOMPARE(b.kind, BranchKind::Continue);
            QVERIFY(b.duration_s <= fixture().plan.duration_s - t + 1e-9);
            QVERIFY(b.duration_s >= 0.8 * (fixture().plan.duration_s - t) - 1e-9);
            requireStartsOnPlan(b, fixture().plan);
        }
    }

    // The schedule pace keeps the plan's time left where the set allows it; the minimum pace hurries
    // below it on the same cell (the healthy set allows both from the plan's own state).
    void schedulePaceKeepsTheTimeLeft() {
        const double t = 12.5, left = fixture().plan.duration_s - t;
        const FlatOutputSample start = fixture().plan.trajectory->evaluate(t);
        BranchSettings schedule;
        schedule.continuePace = ContinuePace::Schedule;
        const Branch kept = planBranch(fixture().context, fixture().plan, fixture().context.healthy, t, start,
                                       BranchKind::Continue, schedule);
        QCOMPARE(kept.kind, BranchKind::Continue);
        QCOMPARE(kept.duration_s, left);
        QCOMPARE(kept.trials, 1);
        requireStartsOnPlan(kept, fixture().plan);
        const Branch hurried = planBranch(fixture().context, fixture().plan, fixture().context.healthy, t, start,
                                          BranchKind::Continue, BranchSettings{});
        QCOMPARE(hurried.kind, BranchKind::Continue);
        QVERIFY2(hurried.duration_s < left - 0.02 * left + 1e-9, qPrintable(QString::number(hurried.duration_s)));
        QVERIFY(kept.minMargin > hurried.minMargin);
        QCOMPARE(continuePaceFromName("schedule", "x"), ContinuePace::Schedule);
        QVERIFY_THROWS_EXCEPTION(ValidationError, continuePaceFromName("fast", "contingency.continue_pace"));
    }

    // Where the plan's pace cannot go on in M1's set (and no stretch of it can), the policy stops.
    void policyFallsBackToStop() {
        const double t = 6.0;
        const Branch b =
            planBranch(fixture().context, fixture().plan, mode("M1"), t, fixture().plan.trajectory->evaluate(t), {});
        qInfo("policy M1 at 6 s: %s %.3f s, %d trials, %.0f ms", branchKindName(b.kind), b.duration_s, b.trials,
              1e3 * b.solveTime_s);
        QCOMPARE(b.kind, BranchKind::Stop);
        requireStartsOnPlan(b, fixture().plan);
    }

    void stopBranchEndsAtRest() {
        const ModeSet m = mode("M3");
        for (double t : {2.0, 9.5, 15.0}) {
            QElapsedTimer clock;
            clock.start();
            const Branch b = planBranch(fixture().context, fixture().plan, m, t, fixture().plan.trajectory->evaluate(t),
                                        BranchKind::Stop, BranchSettings{});
            qInfo("stop M3 at %.1f s: %s %.3f s, %d trials, %lld ms, reason '%s'", t, branchKindName(b.kind),
                  b.duration_s, b.trials, static_cast<long long>(clock.elapsed()), b.reason.c_str());
            QCOMPARE(b.kind, BranchKind::Stop);
            requireStartsOnPlan(b, fixture().plan);
            requireInsideSet(b, m, fixture().context.settings.violationTolerance);
            const FlatOutputSample e = b.plan.trajectory->evaluate(b.duration_s);
            QVERIFY(e.dq.norm() <= 1e-9);
            QVERIFY(e.d2q.norm() <= 1e-9);
            QVERIFY(e.d3q.head<2>().norm() <= 1e-9);
            QVERIFY((e.q - b.end).norm() <= 1e-12);
        }
    }

    // A stretched stop brakes for the asked multiple of the minimum stop, still at rest at its end and
    // inside the set, with more margin than the minimum-time brake.
    void stretchedStopBrakesLonger() {
        const ModeSet m = mode("M3");
        const double t = 9.5;
        const FlatOutputSample start = fixture().plan.trajectory->evaluate(t);
        const Branch fastest = planBranch(fixture().context, fixture().plan, m, t, start, BranchKind::Stop, {});
        BranchSettings longer;
        longer.stopStretch = 1.5;
        const Branch gentle = planBranch(fixture().context, fixture().plan, m, t, start, BranchKind::Stop, longer);
        QCOMPARE(fastest.kind, BranchKind::Stop);
        QCOMPARE(gentle.kind, BranchKind::Stop);
        QVERIFY2(std::abs(gentle.duration_s - 1.5 * fastest.duration_s) <= 1e-9,
                 qPrintable(QString("%1 against %2").arg(gentle.duration_s).arg(fastest.duration_s)));
        QCOMPARE(gentle.trials, fastest.trials + 1);
        requireStartsOnPlan(gentle, fixture().plan);
        requireInsideSet(gentle, m, fixture().context.settings.violationTolerance);
        const FlatOutputSample e = gentle.plan.trajectory->evaluate(gentle.duration_s);
        QVERIFY(e.dq.norm() <= 1e-9 && e.d2q.norm() <= 1e-9);
        QVERIFY(gentle.minMargin > fastest.minMargin);
        longer.stopStretch = 0.5;
        QVERIFY_THROWS_EXCEPTION(ValidationError, validateBranchSettings(longer, "contingency"));
    }

    // An impossible branch is a result: with four rotors of one spin gone no hover is left.
    void impossibleBranchIsNoneWithItsReason() {
        const ModeSet m = mode("1,2,5,6");
        const double t = 9.0;
        const Branch b =
            planBranch(fixture().context, fixture().plan, m, t, fixture().plan.trajectory->evaluate(t), {});
        QCOMPARE(b.kind, BranchKind::None);
        QVERIFY(b.reason.find("continue") != std::string::npos);
        QVERIFY(b.reason.find("stop") != std::string::npos);
        QVERIFY(!b.plan.trajectory);
    }

    void badSettingsNameTheirField() {
        ContingencySettings s;
        s.step_s = 0;
        QVERIFY_THROWS_EXCEPTION(ValidationError, validateContingencySettings(s, "contingency"));
        try {
            validateContingencySettings(s, "contingency");
        } catch (const ValidationError& e) {
            QVERIFY(std::string(e.what()).find("contingency.step") != std::string::npos);
        }
        s = {};
        s.detectionDelay_s = -0.1;
        QVERIFY_THROWS_EXCEPTION(ValidationError, validateContingencySettings(s, "contingency"));
        s = {};
        s.detectionDelay_s = std::nan("");
        QVERIFY_THROWS_EXCEPTION(ValidationError, validateContingencySettings(s, "contingency"));
        s = {};
        s.branch.tryContinue = s.branch.tryStop = false;
        QVERIFY_THROWS_EXCEPTION(ValidationError, validateContingencySettings(s, "contingency"));
        s = {};
        s.branch.stopMaxDuration_s = -1;
        QVERIFY_THROWS_EXCEPTION(ValidationError, validateContingencySettings(s, "contingency"));
    }

    // Stop branches only (cheap): the same cells on 1 and 2 threads; the JSON round trip keeps every
    // cell and rebuilds each branch's trajectory.
    void treeIsIndependentOfThreadsAndRoundTrips() {
        ContingencySettings s;
        s.step_s = 5.0;
        s.detectionDelay_s = 0.3;
        s.branch.tryContinue = false;
        s.branch.continuePace = ContinuePace::Schedule;  // stored and read back (no continue tried here)
        s.branch.stopStretch = 1.25;
        const std::vector<ModeSet> modes = {mode("M2"), mode("M7")};
        s.threads = 1;
        const ContingencyTree one = planContingencyTree(fixture().context, "RIP", fixture().plan, modes, s);
        s.threads = 2;
        const ContingencyTree two = planContingencyTree(fixture().context, "RIP", fixture().plan, modes, s);
        QCOMPARE(one.cells.size(), std::size_t(8));  // 0, 5, 10, 15 s for each mode
        QCOMPARE(two.cells.size(), one.cells.size());
        for (std::size_t i = 0; i < one.cells.size(); ++i) {
            QCOMPARE(one.cells[i].branch.kind, two.cells[i].branch.kind);
            QCOMPARE(one.cells[i].branch.duration_s, two.cells[i].branch.duration_s);
            QCOMPARE(one.cells[i].detectionTime_s, one.cells[i].faultTime_s + 0.3);
        }
        QVERIFY(one.ready());
        const nlohmann::json j = contingencyTreeToJson(one, true, true);
        QCOMPARE(j.at("contingency_ready").get<bool>(), true);
        QCOMPARE(j.at("cells").size(), one.cells.size());
        QCOMPARE(j.at("cells")[0].at("samples").at("q")[0].size(), std::size_t(4));
        const ContingencyTree back = contingencyTreeFromJson(nlohmann::json::parse(j.dump()), 8, "contingency");
        QCOMPARE(back.cells.size(), one.cells.size());
        QCOMPARE(back.modes, one.modes);
        ContingencySettings stored = one.settings;
        stored.threads = 0;  // how it was run, not what it is
        QVERIFY(back.settings == stored);
        for (std::size_t i = 0; i < one.cells.size(); ++i) {
            const Branch &a = one.cells[i].branch, &b = back.cells[i].branch;
            QCOMPARE(b.kind, a.kind);
            QCOMPARE(b.duration_s, a.duration_s);
            QVERIFY(b.plan.trajectory);
            for (double t : {0.0, 0.5 * a.duration_s, a.duration_s}) {
                const FlatOutputSample x = a.plan.trajectory->evaluate(t), y = b.plan.trajectory->evaluate(t);
                QVERIFY((x.q - y.q).norm() <= 1e-12 && (x.d2q - y.d2q).norm() <= 1e-9);
            }
        }
        // The cell of a detection: the latest at or before it.
        QCOMPARE(one.cellFor(1, 10.4)->detectionTime_s, 10.3);
        QCOMPARE(one.cellFor(1, 0.1)->detectionTime_s, 0.3);  // before the first: the first
        // A cell whose mode is not in the tree is refused by name.
        nlohmann::json bad = j;
        bad["cells"][2]["mode"] = "M5";
        try {
            contingencyTreeFromJson(bad, 8, "results.contingency[0]");
            QFAIL("a cell of an unknown mode was read");
        } catch (const ValidationError& e) {
            QVERIFY(std::string(e.what()).find("results.contingency[0].cells[2].mode") != std::string::npos);
        }
    }
};

QTEST_GUILESS_MAIN(TestContingency)
#include "test_contingency.moc"
