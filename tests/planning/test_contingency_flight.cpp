// Flying contingency (core/project/contingency_flight.h): the joined reference is continuous at the
// switch and the branch after the blend; an online and a tree supervisor switch the closed loop at
// the detection, the flight runs to the branch's end plus the hold, and a stop branch ends held.
#include <QtTest>

#include <cmath>
#include <limits>

#include "core/base/errors.h"
#include "core/campaign/campaign.h"
#include "core/project/contingency_flight.h"
#include "core/project/contingency_store.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "core/sim/reference.h"
#include "tests/test_paths.h"

using namespace mavrisk;
using namespace test_paths;

namespace {

struct Fixture {
    Project project;
    planning::StoredDesign design;
};

// The default project's exact-wrench RIP plan at 18 s as a stored design.
const Fixture& fixture() {
    static const Fixture f = [] {
        Fixture x{loadProject(sourceTreePath("/projects/octo-ppnnppnn.json")), {}};
        x.project.planner->settings.wrenchModel = planning::WrenchModel::Exact;
        planning::DesignSettings ds;
        ds.modes = {parseFaultSpec("M3", 8)};
        ds.fixedTime_s = 18.0;
        ds.runRcp = ds.runRcpIntersection = ds.runRsp = ds.runRspStar = false;
        x.design = runProjectDesign(x.project, ds);
        return x;
    }();
    return f;
}

const planning::PlannerRun& rip() { return *planning::findComparisonRun(fixture().design.result, "RIP"); }

PlanFlight flightWithFault(double faultTime_s) {
    sim::SimulationSettings s = planFlightSettings(fixture().project);
    s.detection.mode = sim::DetectionMode::Ideal;
    return planFlight(fixture().project, rip(), sim::faultEvents(TimedFault{parseFaultSpec("M3", 8), faultTime_s}), s);
}

void requireHeldAtTheBranchEnd(const sim::SimulationResult& r) {
    QVERIFY2(!r.crashed, r.crashMessage.c_str());
    QCOMPARE(r.switches.size(), std::size_t(1));
    QVERIFY(r.switches[0].holdPoint_m);
    const sim::SimulationSample& last = r.samples.back();
    QVERIFY((last.position_m - *r.switches[0].holdPoint_m).norm() <= campaign::kStoppedDistance_m);
    QVERIFY(last.worldVelocity_mps.norm() < campaign::kStoppedSpeed_mps);
    campaign::FlightOutcome o;
    o.faultTime_s = r.switches[0].detectionTime_s;
    campaign::judgeFlight(r, 1.0, o);
    QCOMPARE(o.outcome, campaign::Outcome::Stopped);
}

}  // namespace

class TestContingencyFlight : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { QVERIFY(rip().plan.feasible()); }

    void joinedReferenceIsContinuousAtTheSwitch() {
        const std::shared_ptr<const Trajectory> branch = rip().plan.trajectory;
        const FlatOutputSample from = branch->evaluate(1.05);  // the flown reference, 0.05 s ahead
        const double start = 2.0, at = 3.0, blend = 0.5;
        const std::shared_ptr<const Trajectory> r = sim::makeRejoinedTrajectory(branch, start, from, at, blend);
        const FlatOutputSample x = r->evaluate(at);
        QVERIFY((x.q - from.q).norm() <= 1e-9);
        QVERIFY((x.dq - from.dq).norm() <= 1e-9);
        QVERIFY((x.d2q - from.d2q).norm() <= 1e-9);
        for (double t : {at + blend, at + blend + 0.1, 10.0}) {
            const FlatOutputSample y = r->evaluate(t), b = branch->evaluate(t - start);
            QVERIFY((y.q - b.q).norm() <= 1e-9 && (y.d2q - b.d2q).norm() <= 1e-9);
        }
        // C2 across the end of the blend: value, rate and acceleration meet.
        const FlatOutputSample before = r->evaluate(at + blend - 1e-9), after = r->evaluate(at + blend + 1e-9);
        QVERIFY((before.q - after.q).norm() <= 1e-7);
        QVERIFY((before.dq - after.dq).norm() <= 1e-6);
        QVERIFY((before.d2q - after.d2q).norm() <= 1e-5);
        QCOMPARE(r->duration(), start + branch->duration());
        QVERIFY_THROWS_EXCEPTION(ValidationError, sim::makeRejoinedTrajectory(branch, 3.0, from, 2.0, blend));
        QVERIFY_THROWS_EXCEPTION(ValidationError, sim::makeRejoinedTrajectory(branch, 2.0, from, 3.0, -1.0));
    }

    void onlineStopBranchIsFlownAndHeld() {
        ContingencyFlightSettings c;
        c.mode = ContingencyMode::Online;
        c.branch.tryContinue = false;
        PlanFlight f = flightWithFault(9.5);
        f.options.supervisor = makeContingencySupervisor(fixture().project, fixture().design, rip(), c);
        const sim::SimulationResult r = flyPlan(fixture().project.airframe, f);
        requireHeldAtTheBranchEnd(r);
        const sim::ReferenceSwitchRecord& w = r.switches[0];
        QCOMPARE(w.detectionTime_s, 9.5);
        QVERIFY(std::abs(w.effectiveTime_s - 9.55) <= 1e-12);
        QVERIFY(std::abs(r.settings.duration_s - std::max(18.0, w.endTime_s)) <= 1e-9);
        for (const sim::SimulationSample& s : r.samples)
            QCOMPARE(s.reference, s.t_s < w.effectiveTime_s - 1e-9 ? 0 : 1);
        // The same flight without a supervisor keeps the plan (and its duration).
        const sim::SimulationResult off = flyPlan(fixture().project.airframe, flightWithFault(9.5));
        QVERIFY(off.switches.empty());
        QCOMPARE(off.settings.duration_s, 18.0);
    }

    void descriptionNamesWhatDiffersFromTheDefaults() {
        ContingencyFlightSettings s;
        QCOMPARE(contingencyDescription(s), std::string("off"));
        s.keepReadyPlan = true;  // meaningless without a mode
        QCOMPARE(contingencyDescription(s), std::string("off"));
        s.mode = ContingencyMode::Online;
        s.keepReadyPlan = false;
        QCOMPARE(contingencyDescription(s), std::string("online"));
        s.mode = ContingencyMode::Tree;
        s.branch.continuePace = planning::ContinuePace::Schedule;
        s.branch.stopStretch = 1.5;
        s.keepReadyPlan = true;
        QCOMPARE(contingencyDescription(s), std::string("tree, schedule pace, stop x1.5, ready plan kept"));
    }

    // What is left of a plan from a time on: the smallest readiness margin of the samples from then.
    void readinessFromIsTheMapsMinimumOverWhatIsLeft() {
        const planning::Plan& plan = rip().plan;
        const planning::ModeSet m3 = planning::makeModeSet(fixture().project.airframe, parseFaultSpec("M3", 8));
        const std::vector<std::vector<double>> map = planning::faultReadiness(plan, {m3}, planning::WrenchModel::Exact);
        for (double t : {0.0, 9.5, 13.0, 16.2, 18.0}) {
            double expected = std::numeric_limits<double>::infinity();
            for (std::size_t k = 0; k < plan.samples.size(); ++k)
                if (plan.samples[k].t >= t - 1e-12) expected = std::min(expected, map[k][0]);
            QCOMPARE(planning::readinessFrom(plan, m3, t, planning::WrenchModel::Exact), expected);
        }
        QVERIFY(std::isinf(planning::readinessFrom(plan, m3, 18.5, planning::WrenchModel::Exact)));
    }

    // keepReadyPlan: where what is left of the plan stays in the detected mode's set the flight goes
    // on with the plan (the flight without contingency, sample for sample; a kept switch recorded);
    // where it does not, the online branch is flown as without the option; tree mode keeps it too.
    void keepReadyPlanFliesThePlanWhereItIsReady() {
        const planning::Plan& plan = rip().plan;
        const planning::ModeSet m3 = planning::makeModeSet(fixture().project.airframe, parseFaultSpec("M3", 8));
        const double tolerance = fixture().project.planner->settings.violationTolerance;
        // The plan leaves M3's set near 13.5 s: not ready from 9.5 s; ready from the last sample after it.
        QVERIFY(planning::readinessFrom(plan, m3, 9.5, planning::WrenchModel::Exact) < -tolerance);
        double readyFrom = -1;
        for (auto k = plan.samples.size(); k-- > 0;) {
            if (planning::readinessFrom(plan, m3, plan.samples[k].t, planning::WrenchModel::Exact) < -tolerance) break;
            readyFrom = plan.samples[k].t;
        }
        QVERIFY2(readyFrom > 13.5 && readyFrom < 17.0, qPrintable(QString::number(readyFrom)));
        const double ready = readyFrom + 0.3;

        ContingencyFlightSettings c;
        c.mode = ContingencyMode::Online;
        c.keepReadyPlan = true;
        PlanFlight f = flightWithFault(ready);
        f.options.supervisor = makeContingencySupervisor(fixture().project, fixture().design, rip(), c);
        const sim::SimulationResult r = flyPlan(fixture().project.airframe, f);
        const sim::SimulationResult off = flyPlan(fixture().project.airframe, flightWithFault(ready));
        QCOMPARE(r.switches.size(), std::size_t(1));
        QVERIFY(r.switches[0].kept);
        QVERIFY(!r.switches[0].holdPoint_m);
        QVERIFY2(r.switches[0].label.find("plan kept: ready for M3") != std::string::npos, r.switches[0].label.c_str());
        QCOMPARE(r.samples.size(), off.samples.size());
        for (std::size_t i = 0; i < r.samples.size(); ++i) {
            QCOMPARE(r.samples[i].reference, 0);
            QVERIFY(r.samples[i].position_m == off.samples[i].position_m);
        }
        campaign::FlightOutcome o;
        o.faultTime_s = ready;
        campaign::judgeFlight(r, 1.0, o);
        QCOMPARE(o.outcome, campaign::Outcome::Survived);

        // Not ready: the same branch as online contingency without the option.
        ContingencyFlightSettings plain = c;
        plain.keepReadyPlan = false;
        PlanFlight g = flightWithFault(9.5), h = flightWithFault(9.5);
        g.options.supervisor = makeContingencySupervisor(fixture().project, fixture().design, rip(), c);
        h.options.supervisor = makeContingencySupervisor(fixture().project, fixture().design, rip(), plain);
        const sim::SimulationResult rg = flyPlan(fixture().project.airframe, g);
        const sim::SimulationResult rh = flyPlan(fixture().project.airframe, h);
        QCOMPARE(rg.switches.size(), std::size_t(1));
        QVERIFY(!rg.switches[0].kept);
        QCOMPARE(rg.switches[0].label, rh.switches[0].label);
        QCOMPARE(rg.samples.size(), rh.samples.size());
        QVERIFY(rg.samples.back().position_m == rh.samples.back().position_m);

        // Tree mode: kept where ready, without looking at the tree's cell.
        planning::ContingencySettings ts;
        ts.step_s = 6.0;
        ts.branch.tryContinue = false;
        const planning::PlanningContext pc = designPlanningContext(fixture().project, fixture().design);
        auto tree =
            std::make_shared<const planning::ContingencyTree>(planning::planContingencyTree(pc, "RIP", plan, {m3}, ts));
        ContingencyFlightSettings t = c;
        t.mode = ContingencyMode::Tree;
        PlanFlight e = flightWithFault(ready);
        e.options.supervisor = makeContingencySupervisor(fixture().project, fixture().design, rip(), t, tree);
        const sim::SimulationResult re = flyPlan(fixture().project.airframe, e);
        QCOMPARE(re.switches.size(), std::size_t(1));
        QVERIFY(re.switches[0].kept);
        QVERIFY(re.samples.back().position_m == off.samples.back().position_m);
    }

    void treeStopBranchIsJoinedAndHeld() {
        planning::ContingencySettings ts;
        ts.step_s = 0.5;
        ts.branch.tryContinue = false;
        const planning::PlanningContext c = designPlanningContext(fixture().project, fixture().design);
        auto tree = std::make_shared<const planning::ContingencyTree>(planning::planContingencyTree(
            c, "RIP", rip().plan, {planning::makeModeSet(c.airframe, parseFaultSpec("M3", 8))}, ts));
        // The plan is not ready for M3 everywhere: where its wrench at the start is outside M3's set no
        // branch can start with the plan's acceleration (13.5 and 14 s), and the reason says where.
        QVERIFY(tree->count(planning::BranchKind::None) <= 2);
        for (const planning::ContingencyCell& cell : tree->cells)
            if (!cell.branch.exists())
                QVERIFY2(cell.branch.reason.find("at sample 0 (t = 0 s)") != std::string::npos,
                         cell.branch.reason.c_str());
        QVERIFY(tree->cellFor(0, 9.7)->branch.exists());
        ContingencyFlightSettings fs;
        fs.mode = ContingencyMode::Tree;
        PlanFlight f = flightWithFault(9.7);
        f.options.supervisor = makeContingencySupervisor(fixture().project, fixture().design, rip(), fs, tree);
        const sim::SimulationResult r = flyPlan(fixture().project.airframe, f);
        requireHeldAtTheBranchEnd(r);
        // Next (the default): the plan is followed to the next cell (10 s), whose branch starts on it.
        QVERIFY2(r.switches[0].label.find("tree stop branch of M3 from 10 s") != std::string::npos,
                 r.switches[0].label.c_str());
        QCOMPARE(r.switches[0].detectionTime_s, 9.7);
        QCOMPARE(r.switches[0].effectiveTime_s, 10.0);
        // Earlier: the 9.5 s cell, joined at the detection.
        ContingencyFlightSettings earlier = fs;
        earlier.treeJoin = TreeJoin::Earlier;
        PlanFlight e = flightWithFault(9.6);
        e.options.supervisor = makeContingencySupervisor(fixture().project, fixture().design, rip(), earlier, tree);
        const sim::SimulationResult re = flyPlan(fixture().project.airframe, e);
        QCOMPARE(re.switches.size(), std::size_t(1));
        QVERIFY(re.switches[0].label.find("from 9.5 s") != std::string::npos);
        QCOMPARE(re.switches[0].effectiveTime_s, 9.6);
        // Tree mode needs the run's tree; a supervisor never switches for a mode it has no branch of.
        QVERIFY_THROWS_EXCEPTION(ValidationError,
                                 makeContingencySupervisor(fixture().project, fixture().design, rip(), fs));
        sim::SimulationSettings s = planFlightSettings(fixture().project);
        s.detection.mode = sim::DetectionMode::Ideal;
        PlanFlight other =
            planFlight(fixture().project, rip(), sim::faultEvents(TimedFault{parseFaultSpec("M5", 8), 9.7}), s);
        other.options.supervisor = f.options.supervisor;
        QVERIFY(flyPlan(fixture().project.airframe, other).switches.empty());

        // Stored in the project: read back, current, found for the flight; stale after an edit.
        Project p = fixture().project;
        p.design = std::make_shared<const planning::StoredDesign>(fixture().design);
        StoredContingency stored;
        stored.trees = {*tree};
        stored.delaySources = {"ideal: 0 s"};
        stored.inputs = contingencyInputsJson(p);
        p.contingency = std::make_shared<const StoredContingency>(stored);
        const Project back = projectFromJsonText(projectToJsonText(p), "p.json");
        QVERIFY(back.contingency);
        QVERIFY(contingencyIsCurrent(back));
        QCOMPARE(back.contingency->trees.front().cells.size(), tree->cells.size());
        const auto found = storedTreeFor(back, "RIP", {parseFaultSpec("M3", 8)}, 0.5, ts.branch,
                                         sim::DetectionSettings{.mode = sim::DetectionMode::Ideal});
        QVERIFY(found);
        QVERIFY(!storedTreeFor(back, "RIP", {parseFaultSpec("M4", 8)}, 0.5, ts.branch,
                               sim::DetectionSettings{.mode = sim::DetectionMode::Ideal}));
        QVERIFY(!storedTreeFor(back, "RIP", {parseFaultSpec("M3", 8)}, 0.25, ts.branch,
                               sim::DetectionSettings{.mode = sim::DetectionMode::Ideal}));
        const planning::Branch& readBack = found->cells[19].branch;
        const planning::Branch& planned = tree->cells[19].branch;
        QCOMPARE(readBack.duration_s, planned.duration_s);
        QVERIFY((readBack.plan.trajectory->evaluate(0.3).q - planned.plan.trajectory->evaluate(0.3).q).norm() <= 1e-12);
        Project edited = back;
        edited.airframe.mass_kg *= 1.01;
        QVERIFY(!contingencyIsCurrent(edited));
        QVERIFY(!storedTreeFor(edited, "RIP", {parseFaultSpec("M3", 8)}, 0.5, ts.branch,
                               sim::DetectionSettings{.mode = sim::DetectionMode::Ideal}));
        // A stored branch without its trajectory is refused by its field.
        nlohmann::json j = nlohmann::json::parse(projectToJsonText(p));
        j["results"]["contingency"]["trees"][0]["cells"][2].erase("plan");
        try {
            (void)projectFromJsonText(j.dump(), "p.json");
            QFAIL("a stored branch without its plan was read");
        } catch (const ValidationError& e) {
            QVERIFY2(std::string(e.what()).find("results.contingency.trees[0]") != std::string::npos, e.what());
        }
    }
};

QTEST_GUILESS_MAIN(TestContingencyFlight)
#include "test_contingency_flight.moc"
