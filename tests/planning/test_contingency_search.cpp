// Contingency-ready minimum times (design_procedure.h: ContingencyRequirement): the time accepted
// is at least the plain minimum time, its tree is complete and the tree just below it is not; a
// limit without a complete tree is a status, not an error; bad settings name their field; the
// search's summary survives the results file.
#include <QtTest>

#include <algorithm>
#include <cmath>

#include "core/analysis/faults.h"
#include "core/base/errors.h"
#include "core/planning/design_procedure.h"
#include "core/planning/design_store.h"
#include "core/project/project.h"
#include "tests/test_paths.h"

using namespace mavrisk;
using namespace mavrisk::planning;
using namespace test_paths;

namespace {

// The moderate mission (Viviani a = 3 m, rest at the ends) with 80 samples; mode M1, continue
// branches only on a 2 s grid with ideal detection: the plain minimum times (18.41 s) have a cell
// without a branch, so the search grows and bisects, with trees of about 10 cells.
struct Setup {
    Airframe airframe;
    Mission mission;
    PlannerSettings settings;
    DesignSettings design;
};

Setup setup() {
    const Project p = loadProject(sourceTreePath("/projects/octo-viviani-3m.json"));
    Setup s{p.airframe, projectMission(p).mission, p.planner->settings, {}};
    s.settings.samples = 80;
    s.design.modes = {parseFaultSpec("M1", p.airframe.rotorCount())};
    s.design.runRcp = false;
    s.design.runRcpIntersection = false;
    s.design.runRspStar = false;
    s.design.requireContingency.enabled = true;
    s.design.requireContingency.tree.step_s = 2.0;
    s.design.requireContingency.tree.branch.tryStop = false;
    s.design.requireContingency.tree.detection = "ideal";
    return s;
}

const DesignResult& required() {
    static const DesignResult r = [] {
        const Setup s = setup();
        return runDesignProcedure(s.airframe, s.mission, s.settings, s.design);
    }();
    return r;
}

ContingencyTree treeAt(const Setup& s, const ConstraintSet& cs, const PlanningContext& ctx, double T) {
    const Plan plan = solvePlan(ctx, cs, T);
    if (!acceptable(plan)) return {};
    return planContingencyTree(ctx, "RIP", plan, ctx.modes, s.design.requireContingency.tree);
}

void requireRejected(const char* what, const std::function<void()>& f, const std::string& field) {
    try {
        f();
        QFAIL(qPrintable(QString("%1: not refused").arg(what)));
    } catch (const ValidationError& e) {
        QVERIFY2(e.field() == field, qPrintable(QString("%1: %2").arg(what, e.what())));
    }
}

}  // namespace

class TestContingencySearch : public QObject {
    Q_OBJECT
private slots:
    void requiredTimeIsAtLeastThePlainOneAndItsTreeIsComplete() {
        const DesignResult& r = required();
        for (const PlannerRun* run : {&r.rip, &*r.rsp}) {
            QVERIFY2(run->contingency, run->name.c_str());
            const ContingencySearch& c = *run->contingency;
            qInfo("%s: T_min plain %.3f s, contingency-ready %s, %d trees, %d branches, %.1f s; delay %s",
                  run->name.c_str(), c.plainTMin_s.value_or(-1), c.tMin_s ? std::to_string(*c.tMin_s).c_str() : "none",
                  c.trees, c.cellsPlanned, c.wallTime_s, c.delaySource.c_str());
            QCOMPARE(c.status, ContingencySearch::Status::Ready);
            QVERIFY(c.plainTMin_s && c.tMin_s);
            QVERIFY(*c.tMin_s >= *c.plainTMin_s);
            QCOMPARE(*run->tMin_s, *c.tMin_s);
            QCOMPARE(run->plan.duration_s, *c.tMin_s);
            QVERIFY(acceptable(run->plan));
            QVERIFY(c.tree && c.tree->ready());
            QCOMPARE(c.tree->planDuration_s, *c.tMin_s);
            QCOMPARE(c.tree->skipped, 0);
            QCOMPARE(static_cast<int>(c.tree->cells.size()),
                     static_cast<int>(contingencyFaultTimes(*c.tMin_s, 2.0).size()));
            QCOMPARE(c.readyContinue + c.readyStop, static_cast<int>(c.tree->cells.size()));
            QCOMPARE(c.trees, static_cast<int>(c.tried.size()));
            QCOMPARE(c.tried.front().first, *c.plainTMin_s);
            QCOMPARE(c.detectionDelay_s, 0.0);
        }
        // The mission time is RIP's contingency-ready time; RSP is searched from the plain RIP time.
        QCOMPARE(r.missionTime_s, *r.rip.tMin_s);
        QVERIFY(r.comparisonTime_s >= *r.rsp->tMin_s);
    }

    // Below the accepted time by the search's tolerance the tree has a cell without a branch, unless
    // the accepted time is the plain minimum time. Re-planned here from scratch.
    void theTreeJustBelowTheRequiredTimeIsIncomplete() {
        const DesignResult& r = required();
        const Setup s = setup();
        const PlanningContext ctx = makePlanningContext(s.airframe, s.mission, s.settings, s.design.modes);
        const ContingencySearch& c = *r.rip.contingency;
        QCOMPARE(c.tolerance_s, s.settings.timeSearch.tolerance_s);
        if (*c.tMin_s == *c.plainTMin_s) {
            QVERIFY(c.tried.size() == 1 && c.tried[0].second);
            QSKIP("the plain RIP minimum time is contingency-ready here: nothing lies below it");
        }
        // The largest time tried with an incomplete tree brackets the answer to the tolerance.
        double lo = 0;
        for (const auto& [T, complete] : c.tried)
            if (!complete && T < *c.tMin_s) lo = std::max(lo, T);
        QVERIFY(*c.tMin_s - lo <= c.tolerance_s + 1e-9);
        QVERIFY(!treeAt(s, ripConstraints(ctx), ctx, lo).ready());
        const double below = std::max(*c.plainTMin_s, *c.tMin_s - c.tolerance_s);
        const ContingencyTree t = treeAt(s, ripConstraints(ctx), ctx, below);
        qInfo("RIP tree at %.3f s: %d of %zu cells without a branch", below,
              static_cast<int>(t.cells.size()) - t.count(BranchKind::Continue) - t.count(BranchKind::Stop),
              t.cells.size());
        QVERIFY(!t.cells.empty());
        QVERIFY(!t.ready());
    }

    // A time search whose limit is below every complete tree: the result says so and the run keeps
    // its plain minimum time and plan.
    void noCompleteTreeUpToTheLimitIsAStatus() {
        const DesignResult& first = required();
        const ContingencySearch& c = *first.rip.contingency;
        if (*c.tMin_s == *c.plainTMin_s) QSKIP("the plain RIP minimum time is contingency-ready here");
        Setup s = setup();
        s.settings.timeSearch.max_s = *c.plainTMin_s + 0.5 * (*c.tMin_s - *c.plainTMin_s);
        s.design.runRsp = false;
        const DesignResult r = runDesignProcedure(s.airframe, s.mission, s.settings, s.design);
        QVERIFY(r.rip.contingency);
        QCOMPARE(r.rip.contingency->status, ContingencySearch::Status::NoCompleteTree);
        QVERIFY(!r.rip.contingency->tMin_s);
        QVERIFY(r.rip.tMin_s && r.rip.contingency->plainTMin_s);
        QCOMPARE(*r.rip.tMin_s, *r.rip.contingency->plainTMin_s);
        QCOMPARE(r.rip.plan.duration_s, *r.rip.tMin_s);
        QVERIFY(std::none_of(r.rip.contingency->tried.begin(), r.rip.contingency->tried.end(),
                             [](const auto& t) { return t.second; }));
        QVERIFY(r.rip.contingency->tried.back().first <= s.settings.timeSearch.max_s + 1e-9);
        QVERIFY(std::any_of(r.steps.begin(), r.steps.end(), [](const std::string& line) {
            return line.find("no time up to the search limit has a complete tree") != std::string::npos;
        }));
    }

    void badSettingsNameTheirField() {
        Setup s = setup();
        auto run = [&s] { (void)runDesignProcedure(s.airframe, s.mission, s.settings, s.design); };
        s.design.requireContingency.tree.step_s = 0;
        requireRejected("step 0", run, "planner.require_contingency.step");
        s = setup();
        s.design.requireContingency.tree.step_s = -1;
        requireRejected("step -1", run, "planner.require_contingency.step");
        s = setup();
        s.design.requireContingency.tree.detectionDelay_s = -0.5;
        requireRejected("delay -0.5", run, "planner.require_contingency.detection_delay");
        s = setup();
        s.design.requireContingency.tolerance_s = -1;
        requireRejected("tolerance -1", run, "planner.require_contingency.tolerance");
        s = setup();
        s.design.requireContingency.tree.branch.tryContinue = s.design.requireContingency.tree.branch.tryStop = false;
        requireRejected("no branch kind", run, "planner.require_contingency.branches");
        s = setup();
        s.design.fixedTime_s = 20;  // the requirement is of the searches: a fixed time only says so
        s.design.runRsp = false;
        const DesignResult fixed = runDesignProcedure(s.airframe, s.mission, s.settings, s.design);
        QVERIFY(!fixed.rip.contingency);
        QVERIFY(fixed.steps.size() > 1 && fixed.steps[1].find("minimum-time searches only") != std::string::npos);
    }

    // The summary is part of the stored design: read back field by field.
    void theSearchSurvivesTheResultsFile() {
        StoredDesign stored;
        stored.result = required();
        stored.modes = setup().design.modes;
        stored.inputs = nlohmann::json::object();
        const StoredDesign back = storedDesignFromJson(storedDesignToJson(stored), 8);
        for (const auto& [a, b] :
             {std::pair{&stored.result.rip, &back.result.rip}, std::pair{&*stored.result.rsp, &*back.result.rsp}}) {
            QVERIFY(b->contingency);
            const ContingencySearch &x = *a->contingency, &y = *b->contingency;
            QCOMPARE(y.status, x.status);
            QCOMPARE(y.plainTMin_s, x.plainTMin_s);
            QCOMPARE(y.tMin_s, x.tMin_s);
            QCOMPARE(y.trees, x.trees);
            QCOMPARE(y.cellsPlanned, x.cellsPlanned);
            QCOMPARE(y.tried, x.tried);
            QCOMPARE(y.detection, x.detection);
            QCOMPARE(y.step_s, x.step_s);
            QCOMPARE(y.readyStop, x.readyStop);
            QVERIFY(!y.tree);  // the tree itself is not stored
        }
        nlohmann::json j = storedDesignToJson(stored);
        j["result"]["rip"]["contingency"]["status"] = "maybe";
        try {
            (void)storedDesignFromJson(j, 8);
            QFAIL("a bad status was read");
        } catch (const ValidationError& e) {
            QCOMPARE(e.field(), std::string("results.design.result.rip.contingency.status"));
        }
    }
};

QTEST_GUILESS_MAIN(TestContingencySearch)
#include "test_contingency_search.moc"
