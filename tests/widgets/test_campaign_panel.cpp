// Campaign dock: driven on the bundled octo-moderate project (2 plans x modes M3, 1+2 x K = 3) against a
// direct engine run (the same file, byte for byte), the survival cells coloured by outcome, a click
// flying that case (the same flight as the campaign's), cancel delivering nothing, undo/redo of the
// stored result, staleness after an edit, bad input refused, the report's campaign section, and the
// wind dimensions (undoable settings, the survival-against-wind chart, the report's per-wind table).
#include <QAbstractSeries>
#include <QApplication>
#include <QAreaSeries>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFontMetricsF>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QListWidget>
#include <QPaintEngine>
#include <QPainter>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QTest>
#include <QUndoStack>
#include <algorithm>

#include "core/campaign/campaign.h"
#include "core/planning/design_procedure.h"
#include "core/project/campaign_json.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "report/report_content.h"
#include "tests/widgets/test_helpers.h"
#include "widgets/mission/campaign_map.h"
#include "widgets/mission/campaign_panel.h"
#include "widgets/mission/readiness_map_view.h"

using namespace mavrisk;
using namespace mavrisk::report;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

namespace {

// "1 flight", "3 flights", as the disagreement lines count them.
QString flightCount(int n) { return n == 1 ? QStringLiteral("1 flight") : QStringLiteral("%1 flights").arg(n); }

// The bundled moderate octocopter with the design procedure at its mission's 10 s over M1 and M3
// (the campaign flies M3 and the double fault 1+2, which is not one of the design's modes).
Project projectWithDesign() {
    Project p = loadProject(projectPath("octo-moderate.json").toStdString());
    planning::DesignSettings ds;
    ds.modes = {parseFaultSpec("M1", 8), parseFaultSpec("M3", 8)};
    ds.fixedTime_s = 10.0;
    p.design = std::make_shared<const planning::StoredDesign>(runProjectDesign(p, ds));
    return p;
}

campaign::CampaignSettings smallSettings() {
    campaign::CampaignSettings s;
    s.planners = {"RIP", "RCP M3"};
    s.modes = {parseFaultSpec("M3", 8), parseFaultSpec("1+2", 8)};
    s.times = 3;
    s.threads = 1;
    return s;
}

void configure(CampaignPanel& panel, int times) {
    for (int i = 0; i < panel.planList()->count(); ++i) {
        QListWidgetItem* item = panel.planList()->item(i);
        item->setCheckState(item->text() == "RIP" || item->text() == "RCP M3" ? Qt::Checked : Qt::Unchecked);
    }
    panel.modeCombo()->setCurrentIndex(CampaignPanel::ModeSpec);
    panel.modeSpecEdit()->setText("M3, 1+2");
    panel.samplingCombo()->setCurrentIndex(0);
    panel.timesSpin()->setValue(times);
    panel.jobsSpin()->setValue(2);
}

// A paint device that records where each text is drawn and the clip it was drawn in: a text whole
// inside its clip and the area, apart from every other, is readable.
class TextRecorder : public QPaintEngine {
public:
    struct Text {
        QString text;
        QRectF box, clip;
    };
    std::vector<Text> texts;
    TextRecorder() : QPaintEngine(QPaintEngine::AllFeatures) {}
    bool begin(QPaintDevice*) override { return true; }
    bool end() override { return true; }
    void updateState(const QPaintEngineState& state) override {
        if (state.state() & DirtyTransform) transform_ = state.transform();
        if (state.state() & DirtyClipEnabled) clipped_ = state.isClipEnabled();
        if (state.state() & DirtyClipRegion) clip_ = state.clipRegion().boundingRect();
        if (state.state() & DirtyClipPath) clip_ = state.clipPath().boundingRect();
        if (state.state() & (DirtyClipRegion | DirtyClipPath)) clipped_ = state.clipOperation() != Qt::NoClip;
    }
    void drawPixmap(const QRectF&, const QPixmap&, const QRectF&) override {}
    void drawPolygon(const QPointF*, int, PolygonDrawMode) override {}  // shapes are not recorded
    void drawPath(const QPainterPath&) override {}
    void drawTextItem(const QPointF& p, const QTextItem& item) override {
        const QFontMetricsF fm(item.font());
        const QRectF box(p.x(), p.y() - fm.ascent(), fm.horizontalAdvance(item.text()), fm.ascent() + fm.descent());
        texts.push_back({item.text(), transform_.mapRect(box), clipped_ ? clip_ : QRectF()});
    }
    Type type() const override { return User; }

private:
    QTransform transform_;
    QRectF clip_;
    bool clipped_ = false;
};

class TextRecordingDevice : public QPaintDevice {
public:
    explicit TextRecordingDevice(QSize size) : size_(size) {}
    QPaintEngine* paintEngine() const override { return &engine_; }
    const std::vector<TextRecorder::Text>& texts() const { return engine_.texts; }

protected:
    int metric(PaintDeviceMetric m) const override {
        switch (m) {
            case PdmWidth:
                return size_.width();
            case PdmHeight:
                return size_.height();
            case PdmDpiX:
            case PdmDpiY:
            case PdmPhysicalDpiX:
            case PdmPhysicalDpiY:
                return 96;
            case PdmDepth:
                return 32;
            case PdmDevicePixelRatio:
                return 1;
            case PdmDevicePixelRatioScaled:
                return static_cast<int>(QPaintDevice::devicePixelRatioFScale());
            default:
                return 0;
        }
    }

private:
    QSize size_;
    mutable TextRecorder engine_;
};

}  // namespace

class TestCampaignPanel : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    // Once, in a dock narrower than the map's texts, the title "flown: outcome after the fault" was cut at
    // both ends and the margin legend ran past the right edge: at every width from the 1280 x 800
    // layout's up, each text of a plan's map is whole, inside the area and apart from the others.
    void planMapTextsWholeAtDockWidths_data() {
        QTest::addColumn<int>("width");
        for (const int w : {400, 480, 560, 640, 900}) QTest::addRow("%d px", w) << w;
    }
    void planMapTextsWholeAtDockWidths() {
        QFETCH(int, width);
        Project p = projectWithDesign();
        campaign::CampaignSettings settings = smallSettings();
        p.campaign = std::make_shared<const campaign::StoredCampaign>(
            campaign::makeStoredCampaign(p, campaign::runCampaign(p, *p.design, settings)));
        const CampaignMapData data = campaignMapData(p);
        const int fontPx = 15;
        const QRectF area(8, 4, width - 16, campaignPlanHeight(2, fontPx));
        TextRecordingDevice device(QSize(width, static_cast<int>(area.bottom()) + 4));
        {
            QPainter painter(&device);
            paintCampaignPlan(painter, data, 0, area, fontPx);
        }
        const auto& texts = device.texts();
        QVERIFY(texts.size() > 10);
        QStringList all;
        for (const auto& t : texts) all << t.text;
        QVERIFY2(all.contains("flown: outcome after the fault"), qPrintable(all.join(" | ")));
        for (std::size_t i = 0; i < texts.size(); ++i) {
            const auto& t = texts[i];
            QVERIFY2(area.adjusted(-1, -1, 1, 1).contains(t.box), qPrintable(QString("'%1' at %2..%3 outside 8..%4")
                                                                                 .arg(t.text)
                                                                                 .arg(t.box.left())
                                                                                 .arg(t.box.right())
                                                                                 .arg(area.right())));
            if (!t.clip.isNull())
                QVERIFY2(t.clip.adjusted(-1.5, -1.5, 1.5, 1.5).contains(t.box),
                         qPrintable(QString("'%1' cut by its box (%2 px of %3)")
                                        .arg(t.text)
                                        .arg(t.clip.width())
                                        .arg(t.box.width())));
            for (std::size_t j = i + 1; j < texts.size(); ++j)
                QVERIFY2(!t.box.adjusted(1, 1, -1, -1).intersects(texts[j].box.adjusted(1, 1, -1, -1)),
                         qPrintable(QString("'%1' overlaps '%2'").arg(t.text, texts[j].text)));
        }
    }

    void drivesTheDockAgainstTheEngine() {
        const Project start = projectWithDesign();
        studio::Document doc;
        doc.newProject(start);
        CampaignPanel panel(&doc);
        panel.resize(1400, 900);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        QCOMPARE(panel.planList()->count() >= 2, true);
        QVERIFY(panel.statusText().contains("No campaign stored"));

        // Bad input: a rotor the airframe lacks, no plan ticked.
        configure(panel, 3);
        panel.modeSpecEdit()->setText("M3, M9");
        QVERIFY(!panel.run());
        QVERIFY2(panel.message().startsWith("modes:") && panel.message().contains("M9"), qPrintable(panel.message()));
        configure(panel, 3);
        for (int i = 0; i < panel.planList()->count(); ++i) panel.planList()->item(i)->setCheckState(Qt::Unchecked);
        QVERIFY(!panel.run());
        QVERIFY(panel.message().startsWith("plans:"));

        // Run: 2 plans x 2 modes x 3 times.
        configure(panel, 3);
        const int commandsBefore = doc.undoStack()->count();
        QSignalSpy finished(&panel, &CampaignPanel::runFinished);
        QSignalSpy mapped(&panel, &CampaignPanel::mapUpdated);
        QVERIFY(panel.run());
        QVERIFY(panel.isRunning());
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 120000);
        QCOMPARE(finished.at(0).at(0).toBool(), true);
        const auto stored = doc.project().campaign;
        QVERIFY(stored);
        QCOMPARE(doc.undoStack()->count(), commandsBefore + 1);
        QVERIFY(doc.campaignIsCurrent());

        // The same campaign flown directly by the engine: the same file.
        const campaign::CampaignResult direct = campaign::runCampaign(start, *start.design, smallSettings());
        QCOMPARE(direct.totalFlights, std::size_t(12));
        QCOMPARE(stored->result.totalFlights, std::size_t(12));
        QCOMPARE(campaign::campaignToJson(stored->result, stored->inputs).dump(2),
                 campaign::campaignToJson(direct, campaign::campaignInputsJson(start, true, direct)).dump(2));
        for (std::size_t k = 0; k < direct.flights.size(); ++k) {
            QCOMPARE(stored->result.flights[k].outcome, direct.flights[k].outcome);
            QCOMPARE(stored->result.flights[k].margin, direct.flights[k].margin);
        }

        // Tables: per plan "all" + 2 modes; the confusion table one row per plan.
        QCOMPARE(panel.survivalTable()->rowCount(), 6);
        QCOMPARE(panel.confusionTable()->rowCount(), 2);
        const campaign::PlanSummary& rip = direct.plans[0];
        QCOMPARE(panel.survivalTable()->item(0, 0)->text(), QString("RIP"));
        QCOMPARE(panel.survivalTable()->item(0, 1)->text(), QString("all"));
        QCOMPARE(panel.survivalTable()->item(0, 3)->text(), QString::number(rip.overall.survived));
        QCOMPARE(panel.survivalTable()->item(0, 4)->text(), QString::number(rip.overall.stopped));
        QCOMPARE(panel.survivalTable()->item(0, 6)->text(), QString::number(rip.overall.crashed));
        QCOMPARE(panel.survivalTable()->item(0, 8)->text(), QString("%1 - %2")
                                                                .arg(100 * rip.overall.survival.low, 0, 'f', 1)
                                                                .arg(100 * rip.overall.survival.high, 0, 'f', 1));
        QCOMPARE(panel.confusionTable()->item(1, 4)->text(), QString::number(direct.plans[1].confusion.trueNegative));
        QCOMPARE(panel.confusionTable()->item(0, 1)->text(), QString::number(rip.confusion.truePositive));
        // Without contingency there is no branch table.
        QVERIFY(panel.branchConfusionTable()->isHidden());
        // Where the readiness prediction and the flights disagree, one line says so and why, with the
        // user guide's section; where they agree, nothing.
        int wrong = 0, wronglySafe = 0;
        for (const campaign::PlanSummary& p : direct.plans) {
            wrong += p.confusion.falsePositive + p.confusion.falseNegative;
            wronglySafe += p.confusion.falsePositive;
        }
        qInfo("predicted and flown disagree in %d flights (%d predicted survivable)", wrong, wronglySafe);
        QCOMPARE(panel.explanationText().isEmpty(), wrong == 0);
        if (wrong > 0) {
            QVERIFY2(panel.explanationText().contains(
                         QStringLiteral("disagree</b> in %1: %2 predicted").arg(flightCount(wrong)).arg(wronglySafe)),
                     qPrintable(panel.explanationText()));
            QVERIFY(panel.explanationText().contains("User guide: Campaign"));
            QSignalSpy guide(&panel, &CampaignPanel::userGuideRequested);
            emit panel.findChild<QLabel*>("predictionExplanation")->linkActivated("guide");
            QCOMPARE(guide.count(), 1);
            QCOMPARE(guide.at(0).at(0).toString(), QString("Campaign"));
        }
        // The readiness map says it too, for the planner it shows (every planner: the campaign's
        // total), with the same link; a planner whose flights agree gets no line.
        {
            ReadinessMapView readiness(&doc);
            readiness.resize(900, 500);
            readiness.show();
            QVERIFY(QTest::qWaitForWindowExposed(&readiness));
            readiness.setShownPlanner(QString());
            QCOMPARE(readiness.explanationText().isEmpty(), wrong == 0);
            if (wrong > 0)
                QVERIFY(
                    readiness.explanationText().contains(QStringLiteral("disagree</b> in %1").arg(flightCount(wrong))));
            for (const campaign::PlanSummary& p : direct.plans) {
                const QString name = QString::fromStdString(p.planner);
                readiness.setShownPlanner(name);
                QCOMPARE(readiness.shownPlanner(), name);
                const int planWrong = p.confusion.falsePositive + p.confusion.falseNegative;
                QVERIFY2(readiness.explanationText().isEmpty() == (planWrong == 0),
                         qPrintable(name + ": " + readiness.explanationText()));
                if (planWrong == 0) continue;
                QVERIFY2(readiness.explanationText().contains(
                             QStringLiteral("disagree</b> for %1 in %2 ").arg(name).arg(flightCount(planWrong))),
                         qPrintable(readiness.explanationText()));
                QVERIFY(readiness.explanationText().contains("User guide: Campaign"));
                QSignalSpy guide(&readiness, &ReadinessMapView::userGuideRequested);
                emit readiness.findChild<QLabel*>("predictionExplanation")->linkActivated("guide");
                QCOMPARE(guide.count(), 1);
                QCOMPARE(guide.at(0).at(0).toString(), QString("Campaign"));
            }
            QVERIFY(savePicture(readiness.grab(), "readiness-disagreement.png"));
        }

        // The heat map: every flight's cell in its outcome's colour.
        QTRY_VERIFY_WITH_TIMEOUT(panel.mapData() && panel.mapData()->campaign == stored, 20000);
        QCOMPARE(int(panel.mapData()->margins.size()), 2);
        QVERIFY(!panel.mapData()->margins[0].empty());
        QCOMPARE(int(panel.mapData()->margins[0][0].size()), 2);
        QApplication::processEvents();
        const QImage image = panel.mapWidget()->grab().toImage();
        QVERIFY(savePicture(image, "campaign-panel-map.png"));
        int outcomes[3] = {0, 0, 0};
        for (std::size_t k = 0; k < stored->result.flights.size(); ++k) {
            const QPoint c = panel.flightCellCentre(k);
            QVERIFY(image.rect().contains(c));
            const campaign::Outcome o = stored->result.flights[k].outcome;
            QCOMPARE(image.pixelColor(c).rgb(), campaignOutcomeColour(o).rgb());
            ++outcomes[static_cast<int>(o)];
        }
        qInfo("outcomes: %d survived, %d degraded, %d crashed", outcomes[0], outcomes[1], outcomes[2]);
        // The colours were checked on more than one outcome (single faults are survived here, the
        // adjacent double fault 1+2 is not).
        QVERIFY(outcomes[0] > 0 && outcomes[1] + outcomes[2] > 0);

        // A click flies that case into the Document's simulation: the campaign's own flight.
        const std::size_t pick = 4;  // RIP, M12, the middle fault time
        const campaign::FlightOutcome& f = stored->result.flights[pick];
        QCOMPARE(f.plan, 0);
        QCOMPARE(f.mode, 1);
        QSignalSpy flown(&panel, &CampaignPanel::caseFlown);
        QTest::mouseClick(panel.mapWidget(), Qt::LeftButton, {}, panel.flightCellCentre(pick));
        QTRY_COMPARE_WITH_TIMEOUT(flown.count(), 1, 30000);
        QCOMPARE(flown.at(0).at(0).toInt(), int(pick));
        QVERIFY(doc.simulation());
        QCOMPARE(doc.simulation()->planner, QString("RIP"));
        QCOMPARE(doc.selectedPlanner(), QString("RIP"));
        QCOMPARE(doc.currentTime(), f.faultTime_s);
        QCOMPARE(QString::fromStdString(doc.currentFault().name()), QString("M12"));
        QCOMPARE(int(doc.simulation()->faults.size()), 2);
        QCOMPARE(doc.simulation()->faults[0].rotor, 0);
        QCOMPARE(doc.simulation()->faults[1].rotor, 1);
        QCOMPARE(doc.simulation()->faults[1].time_s, f.faultTime_s);
        QVERIFY(panel.lastFlownCase());
        QCOMPARE(panel.lastFlownCase()->outcome, f.outcome);
        QCOMPARE(panel.lastFlownCase()->maxErrorAfter_m, f.maxErrorAfter_m);
        QCOMPARE(panel.lastFlownCase()->rmsErrorAfter_m, f.rmsErrorAfter_m);
        QCOMPARE(panel.lastFlownCase()->crashTime_s, f.crashTime_s);
        const sim::SimulationResult again =
            flyPlan(start.airframe, campaign::campaignCaseFlight(start, *start.design, stored->result, f));
        QCOMPARE(doc.simulation()->result.samples.size(), again.samples.size());
        QCOMPARE(doc.simulation()->result.crashed, again.crashed);
        QVERIFY(doc.simulation()->result.samples.back().position_m == again.samples.back().position_m);

        // The report's campaign section.
        ReportOptions options;
        options.glFigures = false;
        {
            const ReportContent report = buildProjectReport(doc.project(), nullptr, options);
            const auto table = std::find_if(report.tables.begin(), report.tables.end(),
                                            [](const ReportTable& t) { return t.id == "campaign_survival"; });
            QVERIFY(table != report.tables.end());
            QCOMPARE(int(table->rows.size()), 6);
            QCOMPARE(table->rows[0][3].value.value(), double(rip.overall.survived));
            QCOMPARE(table->rows[0][7].value.value(), 100 * rip.overall.survival.low);
            const auto confusion = std::find_if(report.tables.begin(), report.tables.end(),
                                                [](const ReportTable& t) { return t.id == "campaign_confusion"; });
            QVERIFY(confusion != report.tables.end());
            QCOMPARE(confusion->rows[1][4].value.value(), double(direct.plans[1].confusion.trueNegative));
            int figures = 0;
            for (const ReportFigure& fig : report.figures)
                if (fig.id.startsWith("campaign_")) {
                    ++figures;
                    QVERIFY(!fig.image.isNull());
                    QVERIFY(fig.caption.contains("fault time t [s]"));
                }
            QCOMPARE(figures, 2);
            QVERIFY(reportSectionHeadings().contains("7 Fault campaign"));
        }

        // Stale after an edit of the airframe; current again after its undo.
        Airframe heavier = doc.airframe();
        heavier.mass_kg *= 1.01;
        QVERIFY(doc.editAirframe(heavier, "heavier").accepted());
        QVERIFY(!doc.campaignIsCurrent());
        QVERIFY(panel.statusText().contains("stale"));
        // Once, the stale plan's title was cut at "stale: the" in the dock at 1280 x 800. Its header
        // lines fit the map's width there (about 520 px) and at 1600 x 1000, the stale note whole.
        QTRY_VERIFY_WITH_TIMEOUT(panel.mapData() && !panel.mapData()->current, 20000);
        for (const double width : {520.0, 700.0})
            for (int plan = 0; plan < 2; ++plan) {
                const auto header = campaignPlanHeader(*panel.mapData(), plan, width, 13);
                QCOMPARE(int(header.size()), 2);
                QVERIFY2(header[0].text.endsWith("stale: the inputs changed"), qPrintable(header[0].text));
                for (const auto& line : header) {
                    QVERIFY2(QFontMetricsF(line.font).horizontalAdvance(line.text) <= width,
                             qPrintable(QStringLiteral("'%1' wider than %2 px").arg(line.text).arg(width)));
                    QVERIFY(line.font.pixelSize() >= 9);
                }
            }
        doc.undoStack()->undo();
        QVERIFY(doc.campaignIsCurrent());
        QVERIFY(!panel.statusText().contains("stale"));

        // Cancel: a larger campaign is stopped; nothing is delivered, the stored result stays.
        configure(panel, 50);
        finished.clear();
        const int commands = doc.undoStack()->count();
        QVERIFY(panel.run());
        QVERIFY(panel.isRunning());
        panel.cancel();
        QCOMPARE(finished.count(), 1);
        QCOMPARE(finished.at(0).at(0).toBool(), false);
        QTRY_VERIFY_WITH_TIMEOUT(!panel.isRunning(), 30000);
        QTest::qWait(50);  // any late delivery would land in this event loop turn
        QCOMPARE(finished.count(), 1);
        QCOMPARE(doc.project().campaign, stored);
        QCOMPARE(doc.undoStack()->count(), commands);

        // Undo removes the stored campaign (tables and report say so), redo restores the same one.
        doc.undoStack()->setIndex(commandsBefore);
        QVERIFY(!doc.project().campaign);
        QCOMPARE(panel.survivalTable()->rowCount(), 0);
        QVERIFY(panel.statusText().contains("No campaign stored"));
        {
            const ReportContent report = buildProjectReport(doc.project(), nullptr, options);
            bool said = false;
            for (const ReportBlock& b : report.blocks) said = said || b.html.contains("No campaign stored");
            QVERIFY(said);
        }
        doc.undoStack()->redo();
        QCOMPARE(doc.project().campaign, stored);
        QCOMPARE(panel.survivalTable()->rowCount(), 6);
    }

    void monteCarloCapacitiesAndDegradedThreshold() {
        // The dock's Monte Carlo capacity range and degraded threshold reach the engine as the CLI's
        // --capacity uniform:0.2:0.6 --degraded-threshold 0.25 would: the same flights as a direct run.
        const Project start = projectWithDesign();
        studio::Document doc;
        doc.newProject(start);
        CampaignPanel panel(&doc);
        configure(panel, 3);
        QVERIFY(!panel.capacityCombo()->isEnabled());  // grid flights keep the modes' own capacities
        panel.samplingCombo()->setCurrentIndex(1);
        panel.samplesSpin()->setValue(4);
        panel.seedSpin()->setValue(7);
        QVERIFY(panel.capacityCombo()->isEnabled());
        QVERIFY(!panel.capacityLowSpin()->isEnabled());
        panel.capacityCombo()->setCurrentIndex(1);
        QVERIFY(panel.capacityLowSpin()->isEnabled() && panel.capacityHighSpin()->isEnabled());
        panel.capacityLowSpin()->setValue(70);
        panel.capacityHighSpin()->setValue(60);
        QVERIFY(!panel.run());
        QVERIFY2(panel.message().startsWith("capacity:") && panel.message().contains("70"),
                 qPrintable(panel.message()));
        panel.capacityLowSpin()->setValue(20);
        panel.degradedThresholdSpin()->setValue(0.25);

        QString problem;
        const auto request = panel.buildRequest(&problem);
        QVERIFY2(request, qPrintable(problem));
        const campaign::CampaignSettings& s = request->settings;
        QCOMPARE(s.sampling, campaign::Sampling::MonteCarlo);
        QCOMPARE(s.samples, 4);
        QCOMPARE(s.seed, std::uint64_t(7));
        QCOMPARE(s.capacity.kind, campaign::CapacityDistribution::Kind::Uniform);
        QCOMPARE(s.capacity.low, 0.2);
        QCOMPARE(s.capacity.high, 0.6);
        QCOMPARE(s.degradedThreshold_m, 0.25);

        QSignalSpy finished(&panel, &CampaignPanel::runFinished);
        QVERIFY(panel.run());
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 120000);
        QCOMPARE(finished.at(0).at(0).toBool(), true);
        const auto stored = doc.project().campaign;
        QVERIFY(stored);
        campaign::CampaignSettings direct = smallSettings();
        direct.sampling = campaign::Sampling::MonteCarlo;
        direct.samples = 4;
        direct.seed = 7;
        direct.capacity = {campaign::CapacityDistribution::Kind::Uniform, 0.2, 0.6};
        direct.degradedThreshold_m = 0.25;
        const campaign::CampaignResult r = campaign::runCampaign(start, *start.design, direct);
        QCOMPARE(campaign::campaignToJson(stored->result, stored->inputs).dump(2),
                 campaign::campaignToJson(r, campaign::campaignInputsJson(start, true, r)).dump(2));
        QCOMPARE(r.flights.size(), std::size_t(8));
        for (const campaign::FlightOutcome& f : stored->result.flights)
            for (double c : f.capacities) QVERIFY2(c >= 0.2 && c <= 0.6, qPrintable(QString::number(c)));
        QVERIFY2(panel.statusText().contains("degraded above 0.25 m") && panel.statusText().contains("20-60 %"),
                 qPrintable(panel.statusText()));
    }

    // The wind dimensions are project settings: each edit one undo step, undo and redo restore the
    // widgets, bad lists refused naming the field; a run in wind stores per-wind tables, the chart
    // draws one line (and one interval band) per plan through the per-wind survival, and the report
    // has the per-wind table and figure.
    void windSettingsUndoRedoAndSurvivalChart() {
        const Project start = projectWithDesign();
        studio::Document doc;
        doc.newProject(start);
        CampaignPanel panel(&doc);
        panel.resize(1400, 900);
        QVERIFY(!doc.project().campaignWind);
        QVERIFY(!panel.windSpeedsEdit()->isEnabled());
        const int base = doc.undoStack()->count();

        panel.windCheck()->setChecked(true);
        QCOMPARE(doc.undoStack()->count(), base + 1);
        QVERIFY(doc.project().campaignWind);
        QCOMPARE(doc.project().campaignWind->speeds_mps, (std::vector<double>{0, 5, 10}));
        QVERIFY(panel.windSpeedsEdit()->isEnabled() && !panel.windSpeedLowSpin()->isEnabled());
        panel.windSpeedsEdit()->setText("0, 8");
        emit panel.windSpeedsEdit()->editingFinished();
        QCOMPARE(doc.undoStack()->count(), base + 2);
        QCOMPARE(doc.project().campaignWind->speeds_mps, (std::vector<double>{0, 8}));
        panel.turbulenceCheck(2)->setChecked(true);
        QCOMPARE(doc.undoStack()->count(), base + 3);
        QCOMPARE(int(doc.project().campaignWind->turbulence.size()), 2);
        QVERIFY(doc.project().campaignWind->turbulence[1] == sim::TurbulenceIntensity::Moderate);

        doc.undoStack()->undo();
        QVERIFY(!panel.turbulenceCheck(2)->isChecked());
        QCOMPARE(int(doc.project().campaignWind->turbulence.size()), 1);
        doc.undoStack()->undo();
        QCOMPARE(panel.windSpeedsEdit()->text(), QString("0, 5, 10"));
        doc.undoStack()->undo();
        QVERIFY(!doc.project().campaignWind && !panel.windCheck()->isChecked());
        doc.undoStack()->redo();
        doc.undoStack()->redo();
        QCOMPARE(panel.windSpeedsEdit()->text(), QString("0, 8"));
        doc.undoStack()->redo();
        QVERIFY(panel.turbulenceCheck(2)->isChecked());
        QCOMPARE(doc.project().campaignWind->speeds_mps, (std::vector<double>{0, 8}));

        // Refused: nothing pushed, the widgets back to the project's values.
        const int edits = doc.undoStack()->count();
        panel.windSpeedsEdit()->setText("0, 0");
        emit panel.windSpeedsEdit()->editingFinished();
        QVERIFY2(panel.message().startsWith("campaign.wind.speeds[1]: repeats 0"), qPrintable(panel.message()));
        panel.windSpeedsEdit()->setText("0, 60");
        emit panel.windSpeedsEdit()->editingFinished();
        QVERIFY2(panel.message().startsWith("campaign.wind.speeds[1]: must be in [0, 50] m/s, got 60"),
                 qPrintable(panel.message()));
        panel.windDirectionsEdit()->setText("east");
        emit panel.windDirectionsEdit()->editingFinished();
        QVERIFY2(panel.message().startsWith("campaign.wind.directions: needs comma-separated numbers"),
                 qPrintable(panel.message()));
        QCOMPARE(doc.undoStack()->count(), edits);
        QCOMPARE(panel.windSpeedsEdit()->text(), QString("0, 8"));
        QCOMPARE(panel.windDirectionsEdit()->text(), QString("0"));

        // Saved and read back with the project.
        const Project loaded = projectFromJsonText(projectToJsonText(doc.project()), "w.json");
        QVERIFY(loaded.campaignWind == doc.project().campaignWind);

        // A run: 2 plans x M3 x 1 time x 2 speeds, calm air only (one line per plan).
        panel.turbulenceCheck(2)->setChecked(false);
        configure(panel, 1);
        panel.modeSpecEdit()->setText("M3");
        QSignalSpy finished(&panel, &CampaignPanel::runFinished);
        QVERIFY(panel.run());
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 120000);
        QCOMPARE(finished.at(0).at(0).toBool(), true);
        const auto stored = doc.project().campaign;
        QVERIFY(stored);
        const campaign::CampaignResult& r = stored->result;
        QVERIFY(r.settings.wind == doc.project().campaignWind);
        QCOMPARE(int(r.flights.size()), 4);
        QCOMPARE(int(r.winds.size()), 2);
        QCOMPARE(panel.windTable()->rowCount(), 4);
        QVERIFY2(panel.statusText().contains("in wind: 2 conditions"), qPrintable(panel.statusText()));
        QCOMPARE(panel.windTable()->item(3, 1)->text(), QString("8 m/s, none"));
        QCOMPARE(panel.windTable()->item(3, 2)->text(), QString("1"));

        QChart* chart = panel.windChartView()->chart();
        QVERIFY(chart);
        QList<QLineSeries*> lines;
        int bands = 0;
        for (QAbstractSeries* series : chart->series()) {
            if (auto* line = qobject_cast<QLineSeries*>(series)) lines << line;
            if (qobject_cast<QAreaSeries*>(series)) ++bands;
        }
        QCOMPARE(int(lines.size()), int(r.plans.size()));
        QCOMPARE(bands, int(r.plans.size()));
        for (int p = 0; p < int(lines.size()); ++p) {
            QCOMPARE(lines[p]->name(), QString::fromStdString(r.plans[std::size_t(p)].planner));
            QCOMPARE(int(lines[p]->count()), 2);
            for (int w = 0; w < 2; ++w) {
                QCOMPARE(lines[p]->at(w).x(), r.winds[std::size_t(w)].speedLow_mps);
                QCOMPARE(lines[p]->at(w).y(), 100 * r.plans[std::size_t(p)].perWind[std::size_t(w)].survival.fraction);
            }
        }
        panel.resultTabs()->setCurrentIndex(2);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        QVERIFY(savePicture(panel.grab(), "campaign-panel-wind.png"));

        // The report: the per-wind table (a row per plan and wind) and the figure.
        ReportOptions options;
        options.glFigures = false;
        const ReportContent report = buildProjectReport(doc.project(), nullptr, options);
        const auto table = std::find_if(report.tables.begin(), report.tables.end(),
                                        [](const ReportTable& t) { return t.id == "campaign_wind"; });
        QVERIFY(table != report.tables.end());
        QCOMPARE(int(table->rows.size()), 4);
        QCOMPARE(table->rows[1][1].value.value(), 8.0);
        QCOMPARE(table->rows[1][4].value.value(), double(r.plans[0].perWind[1].flights));
        QCOMPARE(table->rows[1][8].value.value(), 100 * r.plans[0].perWind[1].survival.fraction);
        const auto figure = std::find_if(report.figures.begin(), report.figures.end(),
                                         [](const ReportFigure& f) { return f.id == "campaign_wind"; });
        QVERIFY(figure != report.figures.end() && !figure->image.isNull());
        QVERIFY(savePicture(figure->image, "report-campaign-wind.png"));

        // A campaign without a sweep has no chart.
        campaign::CampaignResult calm = r;
        calm.settings.wind.reset();
        calm.winds.clear();
        QVERIFY(makeWindSurvivalChart(calm) == nullptr);
    }
};

QTEST_MAIN(TestCampaignPanel)
#include "test_campaign_panel.moc"
