// Layout search panel: a small search run in the background with progress, its Pareto front in the
// table and the scatter plot equal to the engine's, Apply as one undoable command, undo restoring
// the airframe, cancel and bad settings.
#include <QChartView>
#include <QProgressBar>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QTableWidget>
#include <QValueAxis>
#include <QtTest>

#include "core/analysis/actuation.h"
#include "core/search/layout_search.h"
#include "studio/background_job.h"
#include "studio/document.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/airframe/layout_search_panel.h"

using namespace mavrisk;
using namespace mavrisk::widgets;

class TestLayoutSearchPanel : public QObject {
    Q_OBJECT
private slots:
    void runShowsTheEnginesFrontAndApplyIsOneUndoableStep() {
        studio::Document doc;
        doc.openFile(testing::projectPath("hexa-pnpnpn.json"));
        const Airframe before = doc.airframe();
        LayoutSearchPanel panel(&doc);
        panel.resize(1400, 420);
        QString problem;
        QCOMPARE(panel.settings(&problem)->rotorCount, 6);          // the project's rotor count by default
        QCOMPARE(panel.settings(&problem)->physics.mass_kg, 1.54);  // the project's parameters
        panel.setGrids(QStringLiteral("0"), QStringLiteral("0, 10"), QStringLiteral("0"));
        QSignalSpy finished(&panel, &LayoutSearchPanel::searchFinished);
        QSignalSpy busy(panel.job(), &studio::JobSignals::busyChanged);
        QVERIFY(panel.run());
        QVERIFY(panel.isRunning());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 60000);
        QVERIFY(!panel.isRunning());
        QVERIFY(busy.count() >= 2);
        QCOMPARE(panel.progressBar()->value(), 1000);

        // The engine's own result for the same settings, computed here.
        const std::optional<search::SearchSettings> settings = panel.settings(&problem);
        QVERIFY2(settings, qPrintable(problem));
        search::SearchSettings s = *settings;
        s.threads = 1;
        const search::SearchResult direct = search::runLayoutSearch(s);
        const search::SearchResult& shown = *panel.result();
        QCOMPARE(shown.candidates.size(), direct.candidates.size());
        QCOMPARE(shown.ranking, direct.ranking);
        QCOMPARE(int(shown.candidates.size()), 8 + 9);  // planar 8 classes, canted 9 (docs/engine.md)
        // The table holds the front, in rank order; the plot one point per layout.
        QCOMPARE(panel.table()->rowCount(), direct.frontSize);
        for (int row = 0; row < panel.table()->rowCount(); ++row) {
            const search::LayoutCandidate& c = direct.ranked(row + 1);
            QCOMPARE(panel.table()->item(row, LayoutSearchPanel::Spins)->text(), QString::fromStdString(c.spins));
            QCOMPARE(panel.table()->item(row, LayoutSearchPanel::WorstSingle)->data(Qt::UserRole).toDouble(),
                     c.scores.worstSingleMargin);
        }
        QCOMPARE(panel.frontSeries()->count(), direct.frontSize);
        QCOMPARE(panel.otherSeries()->count(), int(direct.candidates.size()) - direct.frontSize);
        QVERIFY(panel.xAxis()->titleText().contains(QStringLiteral("margin [N, N m]")));
        QVERIFY(panel.yAxis()->titleText().contains(QStringLiteral("[%]")));
        panel.setShowAll(true);
        QCOMPARE(panel.table()->rowCount(), int(direct.candidates.size()));
        QVERIFY(testing::savePicture(panel.grab(), QStringLiteral("layout_search_panel.png")));
        QVERIFY(panel.message().contains(QStringLiteral("4-D analysis")));

        // Apply rank 2: one command; the airframe is the engine's candidate.
        const int commands = doc.undoStack()->count();
        panel.table()->selectRow(1);
        QCOMPARE(panel.selectedRank(), 2);
        QSignalSpy applied(&panel, &LayoutSearchPanel::layoutApplied);
        QCOMPARE(panel.applySelected(), QString());
        QCOMPARE(applied.count(), 1);
        QCOMPARE(doc.undoStack()->count(), commands + 1);
        const Airframe expected = search::candidateAirframe(direct, direct.ranked(2));
        QVERIFY(doc.airframe() == expected);
        QVERIFY((actuationMatrix(doc.airframe()) - actuationMatrix(expected)).cwiseAbs().maxCoeff() == 0);
        QVERIFY(doc.airframe() != before);
        QVERIFY(panel.message().startsWith("Applied"));
        doc.undoStack()->undo();
        QVERIFY(doc.airframe() == before);
        QVERIFY2(panel.message().isEmpty(), qPrintable(panel.message()));  // once, "Applied ..." stayed
        doc.undoStack()->redo();
        QVERIFY(doc.airframe() == expected);
    }

    void sixDimensionalWrenchModel() {
        studio::Document doc;
        doc.openFile(testing::projectPath("hexa-pnpnpn.json"));
        LayoutSearchPanel panel(&doc);
        panel.setSpins(QStringLiteral("PNPNPN"));
        panel.setGrids(QStringLiteral("0"), QStringLiteral("20"), QStringLiteral("0"));
        panel.setWrenchModel(WrenchModel::Full6D);
        QString problem;
        QCOMPARE(panel.settings(&problem)->controllability.wrench, WrenchModel::Full6D);
        QSignalSpy finished(&panel, &LayoutSearchPanel::searchFinished);
        QVERIFY(panel.run());
        QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 60000);
        QVERIFY(panel.message().contains(QStringLiteral("6-D wrench")));
        // The engine's 6-D score of this layout (docs/findings.md: -0.0376, hover lost in a single fault).
        search::SearchSettings s = *panel.settings(&problem);
        const search::SearchResult direct = search::runLayoutSearch(s);
        QCOMPARE(panel.result()->candidates[0].scores.worstSingleMargin, direct.candidates[0].scores.worstSingleMargin);
        QVERIFY(panel.result()->candidates[0].scores.worstSingleMargin < 0);
    }

    void cancelKeepsThePreviousResult() {
        studio::Document doc;
        doc.openFile(testing::projectPath("octo-ppnnppnn.json"));
        LayoutSearchPanel panel(&doc);
        panel.setRotorCount(12);
        panel.setGrids(QStringLiteral("0"), QStringLiteral("0, 2, 4, 6, 8, 10, 12, 14"), QStringLiteral("0, 5"));
        QSignalSpy finished(&panel, &LayoutSearchPanel::searchFinished);
        QVERIFY(panel.run());
        panel.cancel();
        QTRY_VERIFY_WITH_TIMEOUT(!panel.isRunning(), 20000);
        QCOMPARE(finished.count(), 0);
        QVERIFY(!panel.result());
        QVERIFY(panel.message().contains(QStringLiteral("cancelled")));
    }

    void badSettingsAreNamed() {
        studio::Document doc;
        doc.openFile(testing::projectPath("octo-ppnnppnn.json"));
        LayoutSearchPanel panel(&doc);
        panel.setRotorCount(7);
        panel.setSpins(QStringLiteral("balanced"));
        QVERIFY(!panel.run());
        QVERIFY2(panel.message().startsWith(QStringLiteral("spins: balanced strings need an even rotor count")),
                 qPrintable(panel.message()));
        panel.setRotorCount(8);
        panel.setSpins(QStringLiteral("all"));
        panel.setGrids(QStringLiteral("0"), QStringLiteral("0, ten"), QStringLiteral("0"));
        QVERIFY(!panel.run());
        QVERIFY2(panel.message().contains(QStringLiteral("Cants: item 2 'ten'")), qPrintable(panel.message()));
        panel.setGrids(QStringLiteral("0"), QStringLiteral("95"), QStringLiteral("0"));
        QVERIFY(!panel.run());
        QVERIFY2(panel.message().startsWith(QStringLiteral("cants_deg[0]")), qPrintable(panel.message()));
        QVERIFY(!panel.isRunning());
        QCOMPARE(panel.applySelected(), QStringLiteral("Select a layout in the table first"));
    }
};

QTEST_MAIN(TestLayoutSearchPanel)
#include "test_layout_search_panel.moc"
