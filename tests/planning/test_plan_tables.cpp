// The design's tables, defined once (core/planning/design_tables.h) over the format-neutral table
// (core/base/table.h): the renderers' formats, and every cell's value against the design result it
// was made from.
#include <QtTest>
#include <cmath>

#include "core/analysis/airframe.h"
#include "core/base/table.h"
#include "core/planning/design_procedure.h"
#include "core/planning/design_store.h"
#include "core/planning/design_tables.h"

using namespace mavrisk;
using namespace mavrisk::planning;

namespace {

Table sampleTable() {
    Table t;
    t.id = "sample";
    t.title = "Sample";
    t.caption = "One two three four five six seven eight nine ten eleven twelve.";
    t.columns = {{"name", ""}, {"e_ψ", "rad"}, {"count", ""}};
    t.rows = {{textCell("a, \"quoted\""), generalCell(0.123456789012345), countCell(7)},
              {textCell("ψψψψψψ"), generalCell(std::nan("")), countCell(-3)}};
    return t;
}

// The design the tables are checked against: the paper's octocopter, modes M1 and M2, at a fixed
// time (one QP per planner) and with the RSP* iteration.
const DesignResult& design() {
    static const DesignResult r = [] {
        DesignSettings ds;
        ds.modes = {parseFaultSpec("M1", 8), parseFaultSpec("M2", 8)};
        ds.fixedTime_s = 18.0;
        return runDesignProcedure(makeSymmetricAirframe(findPreset("octo-ppnnppnn")->spec), makeVivianiMission(),
                                  PlannerSettings{}, ds);
    }();
    return r;
}

const PlannerRun& comparisonRun(const DesignResult& r, const std::string& name) {
    const PlannerRun* p = findComparisonRun(r, name);
    if (!p) throw std::runtime_error("no run " + name);
    return *p;
}

}  // namespace

class TestPlanTables : public QObject {
    Q_OBJECT
private slots:
    void textAlignsUtf8ColumnsAndWrapsTheCaption() {
        const std::string text = tableToText(sampleTable(), 30);
        const QStringList lines = QString::fromStdString(text).split('\n');
        QCOMPARE(lines[0], QString("Sample"));
        QCOMPARE(lines[1], QString("One two three four five six"));  // 27 code points, the next word would pass 30
        QCOMPARE(lines[2], QString("seven eight nine ten eleven"));
        QCOMPARE(lines[3], QString("twelve."));
        // Widths count code points: "ψψψψψψ" (12 bytes) is 6 wide; the columns start at the same place.
        // Columns two spaces apart, each as wide as its widest cell.
        QCOMPARE(lines[4], QString("  name         e_ψ [rad]  count"));
        QCOMPARE(lines[5], QString("  a, \"quoted\"  0.1235     7"));
        QCOMPARE(lines[6], QString("  ψψψψψψ       —          -3"));
        QCOMPARE(lines[4].indexOf("e_ψ"), lines[5].indexOf("0.1235"));
        QCOMPARE(lines[4].indexOf("count"), lines[6].indexOf("-3"));
    }

    void csvQuotesTextAndKeepsTwelveDigits() {
        const QStringList lines = QString::fromStdString(tableToCsv(sampleTable())).split('\n');
        QCOMPARE(lines[0], QString("name,e_ψ [rad],count"));
        QCOMPARE(lines[1], QString("\"a, \"\"quoted\"\"\",0.123456789012,7"));
        QCOMPARE(lines[2], QString("ψψψψψψ,nan,-3"));
    }

    void jsonKeepsNumbersCountsAndNulls() {
        const nlohmann::json j = tableToJson(sampleTable());
        QCOMPARE(j.at("id").get<std::string>(), std::string("sample"));
        QCOMPARE(j.at("columns")[1].get<std::string>(), std::string("e_ψ [rad]"));
        QCOMPARE(j.at("rows")[0][0].get<std::string>(), std::string("a, \"quoted\""));
        QCOMPARE(j.at("rows")[0][1].get<double>(), 0.123456789012345);  // full precision
        QVERIFY(j.at("rows")[0][2].is_number_integer());
        QVERIFY(j.at("rows")[1][1].is_null());
        QCOMPARE(j.at("rows")[1][2].get<long long>(), -3LL);
    }

    void fixedTextNeverShowsMinusZero() {
        QCOMPARE(fixedText(-0.004, 2), std::string("0.00"));
        QCOMPARE(fixedText(-0.005, 2), std::string("-0.01"));
        QCOMPARE(fixedText(18.0, 2), std::string("18.00"));
        QCOMPARE(generalText(INFINITY), std::string("—"));
        QCOMPARE(generalText(-0.0), std::string("0"));
    }

    // Once, the readiness table printed 7.55e-15 for a margin the solver knows to 1e-6: that is 0.
    void measuredTextShowsNoDigitBeyondTheTolerance() {
        QCOMPARE(measuredText(7.55e-15, 1e-6), std::string("0"));
        QCOMPARE(measuredText(-7.33e-15, 1e-6), std::string("0"));
        QCOMPARE(measuredText(-1e-6, 1e-6), std::string("0"));
        QCOMPARE(measuredText(0.28251234, 1e-6), std::string("0.2825"));
        QCOMPARE(measuredText(-0.00004, 1e-6), std::string("-4e-05"));
        QCOMPARE(measuredText(2.5345e-5, 1e-6), std::string("2.5e-05"));  // digits down to 1e-6 only
        QCOMPARE(measuredText(0.000123456, 1e-9), std::string("0.000123"));
        QCOMPARE(measuredText(1.23456, 0.01), std::string("1.23"));
        QCOMPARE(measuredText(NAN, 1e-6), std::string("—"));
        QCOMPARE(*measuredCell(-3e-12, 1e-6).value, -3e-12);  // the number behind the text is kept
    }

    void comparisonTableHoldsTheDesignsViolations() {
        const DesignResult& r = design();
        const Table t = comparisonTable(r);
        QCOMPARE(t.id, std::string("planner_violations"));
        QCOMPARE(t.columns.size(), std::size_t(4 + 2));
        QCOMPARE(t.columns[4].label, std::string("M1"));
        QCOMPARE(t.rows.size(), r.atComparison.size());
        QVERIFY(QString::fromStdString(t.caption).contains("T = 18.00 s"));
        bool anyViolation = false;
        for (std::size_t i = 0; i < r.atComparison.size(); ++i) {
            const PlannerRun& run = r.atComparison[i];
            QCOMPARE(t.rows[i][0].text, run.name);
            QCOMPARE(*t.rows[i][2].value, run.plan.eR_m);
            QCOMPARE(*t.rows[i][3].value, run.plan.ePsi_rad);
            for (std::size_t m = 0; m < 2; ++m) {
                const auto& v = run.violations[m];
                QCOMPARE(*t.rows[i][4 + m].value, static_cast<double>(v.pairs));
                QCOMPARE(t.rows[i][4 + m].text, std::to_string(v.pairs) + "/" + std::to_string(v.samples));
                QCOMPARE(t.rows[i][4 + m].tone, v.pairs ? CellTone::Bad : CellTone::Good);
                anyViolation = anyViolation || v.pairs > 0;
            }
        }
        QVERIFY(anyViolation);  // RIP leaves the fault sets at 18 s: the table has something to show
        // RCP M1 keeps M1's set: 0 pairs in its own column.
        const int rcp = t.rowNamed("RCP M1");
        QVERIFY(rcp >= 0);
        QCOMPARE(*t.rows[static_cast<std::size_t>(rcp)][4].value, 0.0);
        QCOMPARE(comparisonRun(r, "RCP M1").violations[0].pairs, 0);
        // Filtered to the planners asked for, in the design's order.
        DesignTableOptions only;
        only.planners = {Planner::Rsp};  // RIP is always shown
        const Table some = comparisonTable(r, only);
        QCOMPARE(some.rows.size(), std::size_t(2));
        QCOMPARE(some.rows[0][0].text, std::string("RIP"));
        QCOMPARE(some.rows[1][0].text, std::string("RSP"));
    }

    void readinessTableHoldsEachRunsWorstMarginPerMode() {
        const DesignResult& r = design();
        const Table t = readinessTable(r);
        QCOMPARE(t.id, std::string("planner_readiness"));
        QCOMPARE(t.rows.size(), r.atComparison.size());
        const double tol = DesignTableOptions{}.violationTolerance;
        for (std::size_t i = 0; i < r.atComparison.size(); ++i) {
            const PlannerRun& run = r.atComparison[i];
            for (std::size_t m = 0; m < 2; ++m) {
                double worst = INFINITY;
                for (const auto& sample : run.readiness) worst = std::min(worst, sample[m]);
                const TableCell& c = t.rows[i][1 + m];
                QVERIFY2(c.value, c.text.c_str());
                QCOMPARE(*c.value, worst);
                QCOMPARE(c.tone, worst < -tol ? CellTone::Bad : CellTone::Good);
                // Two computations that must agree: a run that violates a mode's inequalities has a
                // negative margin to that mode's set, and one that violates none has none.
                QCOMPARE(run.violations[m].pairs > 0, worst < -tol);
            }
        }
    }

    void fixedTimeDesignHasNoMinimumTimes() {
        const DesignResult& r = design();
        const Table t = minimumTimesTable(r);
        QVERIFY(t.rows.empty());
        QVERIFY(QString::fromStdString(t.caption).contains("fixed time"));
        QCOMPARE(tableToCsv(t), std::string("planner,T_min [s],e_R [m],e_R/N [m],e_ψ [rad],e_ψ/N [rad],feasible,"
                                            "inequalities per sample\n"));
        // RSP ran at T, not searched: its T_min cell says so.
        const Table rsp = rspComparisonTable(r);
        QCOMPARE(rsp.rows[0][0].text, std::string("RSP"));
        QCOMPARE(rsp.rows[0][1].text, std::string("(at T)"));
        QVERIFY(!rsp.rows[0][1].value);
    }

    void everyTableHasAStableIdAndRowsAsWideAsItsColumns() {
        const std::vector<Table> all = designTables(design());
        QStringList ids;
        for (const Table& t : all) {
            ids << QString::fromStdString(t.id);
            for (const auto& row : t.rows) QCOMPARE(row.size(), t.columns.size());
            const nlohmann::json j = tableToJson(t);
            QCOMPARE(j.at("rows").size(), t.rows.size());
        }
        // At a fixed time no minimum times; without extra RSP* rounds no rounds table.
        QStringList expected{"planner_violations", "planner_readiness", "rsp_comparison"};
        if (!design().rspStarRounds.empty()) expected << "rsp_star_rounds";
        expected << "design_steps";
        QCOMPARE(ids, expected);
    }
};

QTEST_APPLESS_MAIN(TestPlanTables)
#include "test_plan_tables.moc"
