// 3D path view and fault-readiness map, driven with a planner comparison computed here (octocopter PPNNPPNN, the
// project's Viviani mission and planner, all single faults): the paths hold the plans' samples, the slider moves the
// vehicle to the plan's position, the current fault recolours the rotors, a heat-map click selects planner, time and
// fault, the map is red where the readiness is negative, and the report pictures are non-blank. GL: needs X.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QHelpEvent>
#include <QImage>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>
#include <QToolTip>
#include <memory>

#include "core/planning/design_procedure.h"
#include "core/planning/design_store.h"
#include "core/sim/simulation.h"
#include "studio/document.h"
#include "tests/requirements.h"
#include "tests/widgets/test_helpers.h"
#include "tests/widgets/tick_labels.h"
#include "widgets/common/vtk_view.h"
#include "widgets/mission/path_scene.h"
#include "widgets/mission/path_view.h"
#include "widgets/mission/readiness_map_view.h"

using namespace mavrisk;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

namespace {

std::shared_ptr<const planning::StoredDesign> computeDesign(const Project& p) {
    planning::DesignSettings ds;
    for (const FaultCase& f : enumerateFaultCases(p.airframe.rotorCount(), 1))
        if (f.order() == 1) ds.modes.push_back(f);
    auto s = std::make_shared<planning::StoredDesign>();
    s->result = planning::runDesignProcedure(p.airframe, p.mission->mission, p.planner->settings, ds);
    s->modes = ds.modes;
    s->inputs = designInputsJson(p);
    s->createdAt = "2026-12-13T20:00:00Z";
    return s;
}

// Share of sampled pixels that differ clearly from the colour at the top centre.
double drawnShare(const QImage& image) {
    const QImage img = image.convertToFormat(QImage::Format_RGB32);
    const QRgb bg = img.pixel(img.width() / 2, 2);
    int differing = 0, total = 0;
    for (int y = 0; y < img.height(); y += 2)
        for (int x = 0; x < img.width(); x += 2, ++total) {
            const QRgb p = img.pixel(x, y);
            differing +=
                std::abs(qRed(p) - qRed(bg)) + std::abs(qGreen(p) - qGreen(bg)) + std::abs(qBlue(p) - qBlue(bg)) > 60;
        }
    return differing / double(std::max(1, total));
}

int differentPixels(const QImage& a, const QImage& b) {
    if (a.size() != b.size()) return a.width() * a.height();
    const QImage x = a.convertToFormat(QImage::Format_RGB32), y = b.convertToFormat(QImage::Format_RGB32);
    int n = 0;
    for (int r = 0; r < x.height(); ++r)
        for (int c = 0; c < x.width(); ++c) n += x.pixel(c, r) != y.pixel(c, r);
    return n;
}

bool isRed(QRgb p) { return qRed(p) > 150 && qRed(p) > qGreen(p) + 50 && qRed(p) > qBlue(p) + 50; }
int redPixels(const QImage& image) {
    const QImage img = image.convertToFormat(QImage::Format_RGB32);
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) n += isRed(img.pixel(x, y));
    return n;
}

// The first (sample, mode) of a run with a negative / clearly positive margin.
std::optional<std::pair<int, int>> findCell(const planning::PlannerRun& run, bool negative) {
    for (std::size_t k = 0; k < run.readiness.size(); ++k)
        for (std::size_t m = 0; m < run.readiness[k].size(); ++m) {
            const double v = run.readiness[k][m];
            if (negative ? v < -0.05 : v > 0.1) return std::make_pair(int(k), int(m));
        }
    return std::nullopt;
}

// Pixels of the wind arrow's blue (26, 115, 204), shaded.
int windBluePixels(const QImage& image) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const QColor c = image.pixelColor(x, y);
            if (c.blue() > 120 && c.blue() - c.red() > 90 && c.green() > 0.35 * c.blue() && c.green() < 0.75 * c.blue())
                ++n;
        }
    return n;
}

}  // namespace

class TestPathViews : public QObject {
    Q_OBJECT
    std::shared_ptr<const planning::StoredDesign> design_;

    void openWithDesign(studio::Document& doc) {
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        QVERIFY(doc.setDesign(design_, QStringLiteral("test comparison")).accepted());
        QVERIFY(doc.project().design);
    }

private slots:
    void initTestCase() {
        MAVRISK_SKIP_WITHOUT(VtkView::platformSupportsGl(),
                             "GL views need an X server (run under xvfb-run); platform is offscreen");
        const Project p = loadProject(projectPath("octo-ppnnppnn.json").toStdString());
        QVERIFY(p.mission && p.planner);
        design_ = computeDesign(p);
        QVERIFY(design_->result.atComparison.size() >= 3);
        QVERIFY(planning::findComparisonRun(design_->result, "RIP"));
        QVERIFY(planning::findComparisonRun(design_->result, "RSP"));
        qInfo("comparison time %.2f s, %zu planners, %zu modes", design_->result.comparisonTime_s,
              design_->result.atComparison.size(), design_->modes.size());
    }

    void pictureFunctionsReturnNonBlankImages() {
        const QImage one = renderReadinessMap(*design_, "RIP", QSize(900, 360));
        QCOMPARE(one.size(), QSize(900, 360));
        QVERIFY(savePicture(one, "pv-readiness-RIP.png"));
        QVERIFY2(drawnShare(one) > 0.15, qPrintable(QString::number(drawnShare(one))));
        const planning::PlannerRun* rip = planning::findComparisonRun(design_->result, "RIP");
        QVERIFY2(findCell(*rip, true), "RIP is expected to be unready for some fault (the paper's story)");
        QVERIFY2(redPixels(one) > 500, qPrintable(QString("%1 red pixels").arg(redPixels(one))));

        const QImage all = renderReadinessMap(*design_, "", QSize(1000, 1200));
        QCOMPARE(all.size(), QSize(1000, 1200));
        QVERIFY(savePicture(all, "pv-readiness-all.png"));
        QVERIFY(drawnShare(all) > 0.15);

        Project project = loadProject(projectPath("octo-ppnnppnn.json").toStdString());
        project.design = design_;
        const FaultCase m3 = parseFaultSpec("M3", 8);
        QElapsedTimer clock;
        clock.start();
        const QImage path = renderPathPicture(project, nullptr, m3, QSize(1000, 700));
        qInfo("renderPathPicture 1000 x 700: %lld ms", static_cast<long long>(clock.elapsed()));
        QCOMPARE(path.size(), QSize(1000, 700));
        QVERIFY(savePicture(path, "pv-path-picture.png"));
        QVERIFY2(drawnShare(path) > 0.03, qPrintable(QString::number(drawnShare(path))));

        PathPictureOptions options;
        options.fault = m3;
        options.planner = "RIP";
        options.time = 8.0;
        options.colourByMargin = true;
        const QImage coloured = renderPathPicture(project, options, QSize(1000, 700));
        QVERIFY(savePicture(coloured, "pv-path-margin.png"));
        QCOMPARE(coloured.size(), QSize(1000, 700));
        QVERIFY2(redPixels(coloured) > 50, qPrintable(QString("%1 red pixels").arg(redPixels(coloured))));
        // The pictures show what was asked: colouring by margin at t = 8 s changes the drawing.
        QVERIFY(drawnShare(coloured) > 0.03);
        QVERIFY2(differentPixels(path, coloured) > 1000, qPrintable(QString::number(differentPixels(path, coloured))));
    }

    void pathViewHoldsEveryPlanAndMovesTheVehicle() {
        studio::Document doc;
        openWithDesign(doc);
        PathView view(&doc);
        view.resize(1000, 760);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));

        for (const planning::PlannerRun& run : design_->result.atComparison) {
            const QString name = QString::fromStdString(run.name);
            QCOMPARE(view.pathPointCount(name), static_cast<int>(run.plan.samples.size()));
            const auto pts = view.scene().pathPoints(name);
            for (std::size_t k = 0; k < pts.size(); k += 37)
                QVERIFY((pts[k] - run.plan.samples[k].flat.q.head<3>()).norm() < 1e-12);
        }
        QCOMPARE(view.scene().waypointCount(), static_cast<int>(doc.missionOrDefault().mission.waypoints.size()));

        doc.setSelectedPlanner(QStringLiteral("RSP"));
        const planning::PlannerRun* rsp = doc.selectedPlannerRun();
        QVERIFY(rsp && rsp->plan.trajectory);
        QCOMPARE(view.timeSlider()->maximum(), static_cast<int>(std::lround(rsp->plan.duration_s / 0.01)));
        QElapsedTimer clock;
        clock.start();
        view.timeSlider()->setValue(523);
        const qint64 sliderUs = clock.nsecsElapsed() / 1000;
        QCOMPARE(doc.currentTime(), 5.23);
        QVERIFY(view.vehiclePosition());
        const Eigen::Vector3d expected = rsp->plan.trajectory->evaluate(5.23).q.head<3>();
        QVERIFY2((*view.vehiclePosition() - expected).norm() < 1e-9,
                 qPrintable(QString("vehicle off by %1 m").arg((*view.vehiclePosition() - expected).norm())));
        // The document's time moves the slider and the vehicle too.
        doc.setCurrentTime(11.5);
        QCOMPARE(view.timeSlider()->value(), 1150);
        QVERIFY((*view.vehiclePosition() - rsp->plan.trajectory->evaluate(11.5).q.head<3>()).norm() < 1e-9);
        // Attitude from the flat mapping: the tilt is the planned horizontal acceleration over g (small angles).
        const auto s = rsp->plan.trajectory->evaluate(11.5);
        const Eigen::Vector3d e = view.scene().vehicleEuler();
        QVERIFY(std::abs(std::hypot(e[0], e[1]) - s.d2q.head<2>().norm() / doc.airframe().gravity_mps2) < 1e-12);
        QCOMPARE(e[2], s.q[3]);

        // Rotor colours follow the current fault.
        QCOMPARE(view.scene().rotorDiscCount(), 8);
        for (int i = 0; i < 8; ++i) QCOMPARE(view.rotorColour(i), PathScene::healthyRotorColour());
        doc.setCurrentFault(parseFaultSpec("M3", 8));
        QCOMPARE(view.rotorColour(2), PathScene::failedRotorColour());
        for (int i : {0, 1, 3, 4, 5, 6, 7}) QCOMPARE(view.rotorColour(i), PathScene::healthyRotorColour());
        QCOMPARE(view.scene().vehiclePosition().has_value(), true);

        QTRY_VERIFY(drawnShare(view.grabImage()) > 0.03);
        const QImage plain = view.grabImage();
        QVERIFY(savePicture(plain, "pv-path-view.png"));
        QVERIFY(savePicture(view.grab(), "pv-path-view-widget.png"));
        QVERIFY(drawnShare(plain) > 0.03);

        clock.restart();
        view.marginCheckBox()->setChecked(true);  // a full rebuild with the fault's admissible set and 210 distances
        qInfo("slider move (vehicle rebuilt): %lld us; scene rebuild with margins: %lld us",
              static_cast<long long>(sliderUs), static_cast<long long>(clock.nsecsElapsed() / 1000));
        // Margin colouring: the selected path's samples against M3's set, the same numbers as the stored readiness.
        view.marginCheckBox()->setChecked(true);
        QVERIFY(view.scene().marginColoured());
        // The colour bar names the wrench model the margins are on (this design's: the paper's linearised one).
        QVERIFY2(view.scene().colourBarTitle().startsWith(QStringLiteral("margin,\nlinearised\nwrench [N, N m]\n")),
                 qPrintable(view.scene().colourBarTitle()));
        const auto& margins = view.scene().margins();
        QCOMPARE(margins.size(), rsp->plan.samples.size());
        int m3 = -1;
        for (std::size_t m = 0; m < design_->modes.size(); ++m)
            if (design_->modes[m] == parseFaultSpec("M3", 8)) m3 = static_cast<int>(m);
        QVERIFY(m3 >= 0);
        for (std::size_t k = 0; k < margins.size(); k += 13)
            QVERIFY2(std::abs(margins[k] - rsp->readiness[k][static_cast<std::size_t>(m3)]) < 1e-9,
                     qPrintable(QString("sample %1: %2 vs %3").arg(k).arg(margins[k]).arg(rsp->readiness[k][m3])));
        doc.setSelectedPlanner(QStringLiteral("RIP"));
        QTRY_VERIFY(redPixels(view.grabImage()) > 30);
        const QImage coloured = view.grabImage();
        QVERIFY(savePicture(coloured, "pv-path-view-margin.png"));
        QVERIFY(redPixels(coloured) > 30);
        // RIP leaves M3's set: the bar says where the margin is fatal.
        QCOMPARE(view.scene().colourBarTitle(), QStringLiteral("margin,\nlinearised\nwrench [N, N m]\n< 0: fatal"));
    }

    // Colouring a plan made on the exact wrench model, the colour bar says so and the margins are the
    // signed distances of that plan's exact wrench (an exact-model RIP plan at the comparison time in place of RIP).
    void colourBarNamesTheExactWrenchModel() {
        const Project p = loadProject(projectPath("octo-ppnnppnn.json").toStdString());
        planning::PlannerSettings settings = p.planner->settings;
        settings.wrenchModel = planning::WrenchModel::Exact;
        const auto ctx = planning::makePlanningContext(p.airframe, p.mission->mission, settings, design_->modes);
        auto exact = std::make_shared<planning::StoredDesign>(*design_);
        exact->result.wrenchModel = planning::WrenchModel::Exact;
        planning::PlannerRun* rip = nullptr;
        for (planning::PlannerRun& run : exact->result.atComparison)
            if (run.name == "RIP") rip = &run;
        QVERIFY(rip);
        rip->plan = planning::solvePlan(ctx, planning::ripConstraints(ctx), exact->result.comparisonTime_s);
        QVERIFY2(rip->plan.feasible(), rip->plan.message.c_str());
        QCOMPARE(rip->plan.wrenchModel, planning::WrenchModel::Exact);
        rip->readiness = planning::faultReadiness(rip->plan, ctx.modes);

        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        QVERIFY(doc.setDesign(exact, QStringLiteral("exact RIP")).accepted());
        doc.setSelectedPlanner(QStringLiteral("RIP"));
        doc.setCurrentFault(parseFaultSpec("M3", 8));
        PathView view(&doc);
        view.resize(900, 640);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        view.marginCheckBox()->setChecked(true);
        QVERIFY(view.scene().marginColoured());
        QVERIFY2(view.scene().colourBarTitle().startsWith(QStringLiteral("margin,\nexact\nwrench [N, N m]\n")),
                 qPrintable(view.scene().colourBarTitle()));
        const auto& margins = view.scene().margins();
        QCOMPARE(margins.size(), rip->plan.samples.size());
        int m3 = -1;
        for (std::size_t m = 0; m < exact->modes.size(); ++m)
            if (exact->modes[m] == parseFaultSpec("M3", 8)) m3 = static_cast<int>(m);
        QVERIFY(m3 >= 0);
        for (std::size_t k = 0; k < margins.size(); k += 13) {
            const double onExact =
                ctx.modes[static_cast<std::size_t>(m3)].set.signedDistance(rip->plan.samples[k].exactWrench);
            QVERIFY2(std::abs(margins[k] - onExact) < 1e-9,
                     qPrintable(QString("sample %1: %2 vs %3").arg(k).arg(margins[k]).arg(onExact)));
        }
        // The exact and the linearised wrench differ along this plan, so the check above tells them apart.
        double largestDifference = 0;
        for (const auto& s : rip->plan.samples)
            largestDifference = std::max(largestDifference, (s.exactWrench - s.linearisedWrench).norm());
        QVERIFY2(largestDifference > 0.1, qPrintable(QString::number(largestDifference)));
        QTRY_VERIFY(drawnShare(view.grabImage()) > 0.03);
    }

    // The legend's text has the same size in pixels whatever the view's size, the compact legend
    // covers a small part of the scene and almost none of the selected path, the title has a band of its own above
    // the scene's viewport (the cube axes and their labels are clipped to that viewport, so they cannot run under
    // it) and fits its width, the colour bar lies inside the view beside the legend, and the cube axes' tick labels
    // are round and apart.
    void overlayFitsTheViewAtEverySize() {
        studio::Document doc;
        openWithDesign(doc);
        doc.setSelectedPlanner(QStringLiteral("RIP"));
        doc.setCurrentFault(parseFaultSpec("M4", 8));
        doc.setCurrentTime(12.77);
        PathView view(&doc);
        view.marginCheckBox()->setChecked(true);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        const planning::PlannerRun* rip = doc.selectedPlannerRun();
        QVERIFY(rip);
        std::vector<int> fonts;
        for (const QSize size : {QSize(576, 420), QSize(1000, 760)}) {
            view.resize(size);
            QCoreApplication::processEvents();
            const QImage image = view.grabImage();  // renders: the overlay is laid out for this size
            QVERIFY(savePicture(image, QStringLiteral("pv-overlay-%1x%2.png").arg(size.width()).arg(size.height())));
            const QString tickProblems = tickLabelProblems(view.scene().axes(), view.vtkView()->renderer());
            QVERIFY2(tickProblems.isEmpty(), qPrintable(tickProblems));
            for (const QRectF& t : view.scene().axes()->titleBoxes(view.vtkView()->renderer()))
                QVERIFY2(QRectF(view.scene().sceneViewport()).contains(t), "an axis title outside the scene");
            const PathScene& scene = view.scene();
            const QRect vp = scene.sceneViewport(), band = scene.titleBand(), title = scene.titleBox(),
                        legend = scene.legendBox(), bar = scene.colourBarBox();
            qInfo(
                "view %dx%d: scene %dx%d, title band %d px (title %dx%d), legend %dx%d at %d,%d (text %d px), "
                "colour bar %dx%d at %d,%d",
                image.width(), image.height(), vp.width(), vp.height(), band.height(), title.width(), title.height(),
                legend.width(), legend.height(), legend.x(), legend.y(), scene.legendFontPx(), bar.width(),
                bar.height(), bar.x(), bar.y());
            QCOMPARE(vp.width(), image.width());
            QCOMPARE(vp.height() + band.height(), image.height());
            QVERIFY(!band.intersects(vp));
            QVERIFY2(band.contains(title), "the title fits its band (not clipped at the right either)");
            fonts.push_back(scene.legendFontPx());
            QVERIFY(scene.legendFontPx() >= 9 && scene.legendFontPx() <= 16);
            QVERIFY(vp.contains(legend));
            const double share = double(legend.width()) * legend.height() / (double(vp.width()) * vp.height());
            QVERIFY2(share < 0.2, qPrintable(QString("the legend covers %1 of the scene").arg(share)));
            QVERIFY(scene.marginColoured() && !bar.isEmpty());
            QVERIFY(vp.contains(bar));
            // The title as drawn ("margin, linearised" ran over the right edge), centred over the bar's
            // box by VTK, is no wider than the box.
            const double barTitle = scene.colourBarTitleWidth();
            QVERIFY2(barTitle > 20 && barTitle <= bar.width(),
                     qPrintable(
                         QStringLiteral("colour bar title %1 px wide, its box %2 px").arg(barTitle).arg(bar.width())));
            QVERIFY(!bar.intersects(legend));
            const auto boxText = [](const QRectF& r) {
                return QStringLiteral("(%1, %2)-(%3, %4)").arg(r.left()).arg(r.top()).arg(r.right()).arg(r.bottom());
            };
            // Once, the bar's title sat on its top tick label (in the report's picture too).
            const QRectF barTitleBox = scene.colourBarTitleBox();
            QVERIFY(!barTitleBox.isEmpty());
            const std::vector<QRectF> barLabels = scene.colourBarLabelBoxes();
            QVERIFY(barLabels.size() >= 3);
            for (const QRectF& l : barLabels)
                QVERIFY2(!barTitleBox.adjusted(-1, -2, 1, 2).intersects(l),
                         qPrintable(QStringLiteral("the colour bar's title %1 on a tick label %2")
                                        .arg(boxText(barTitleBox), boxText(l))));
            int covered = 0;
            for (const auto& sample : rip->plan.samples) {
                const Eigen::Vector2d d = scene.toDisplay(sample.flat.q.head<3>());
                covered += legend.contains(QPoint(int(d.x()), int(d.y())));
            }
            QVERIFY2(
                covered <= int(rip->plan.samples.size()) / 20,
                qPrintable(
                    QString("%1 of %2 samples of RIP under the legend").arg(covered).arg(rip->plan.samples.size())));
        }
        QCOMPARE(fonts[0], fonts[1]);

        // Compact: the selected plan by name, the others as one entry; "List every plan" names them all.
        const int plans = static_cast<int>(design_->result.atComparison.size());
        QVERIFY(view.scene().legendTexts().contains(QStringLiteral("RIP (selected, coloured by margin)")));
        QVERIFY(view.scene().legendTexts().contains(QStringLiteral("%1 other plans").arg(plans - 1)));
        QVERIFY(!view.scene().legendTexts().contains(QStringLiteral("RSP")));
        view.fullLegendCheckBox()->setChecked(true);
        for (const QString& name : {QStringLiteral("RSP"), QStringLiteral("RCP M1"), QStringLiteral("RCP M1+...+M8")})
            QVERIFY2(view.scene().legendTexts().contains(name), qPrintable(view.scene().legendTexts().join(" | ")));
        QCOMPARE(view.scene().legendTexts().size(), 2 + plans + 1);  // waypoints, reference, plans, vehicle
        const QImage full = view.grabImage();
        QVERIFY(savePicture(full, "pv-overlay-full-legend.png"));
        QCOMPARE(view.scene().legendFontPx(), fonts[0]);
        QVERIFY(view.scene().sceneViewport().contains(view.scene().legendBox()));
    }

    void heatMapClickSelectsPlannerTimeAndFault() {
        studio::Document doc;
        openWithDesign(doc);
        {  // the stored comparison survives a save and reopen
            QTemporaryDir dir;
            doc.saveAs(dir.filePath(QStringLiteral("octo-with-design.json")));
            studio::Document again;
            again.openFile(dir.filePath(QStringLiteral("octo-with-design.json")));
            QVERIFY(again.project().design);
            QCOMPARE(again.project().design->result.atComparison.size(),
                     doc.project().design->result.atComparison.size());
        }
        ReadinessMapView map(&doc);
        map.resize(1100, 420);
        map.show();
        QVERIFY(QTest::qWaitForWindowExposed(&map));
        map.setShownPlanner(QStringLiteral("RIP"));
        QCOMPARE(map.shownPlanner(), QStringLiteral("RIP"));
        QCOMPARE(doc.selectedPlanner(), QStringLiteral("RIP"));

        const planning::PlannerRun* rip = planning::findComparisonRun(design_->result, "RIP");
        const auto negative = findCell(*rip, true);
        const auto positive = findCell(*rip, false);
        QVERIFY(negative && positive);
        const QImage image = map.mapWidget()->grab().toImage().convertToFormat(QImage::Format_RGB32);
        QVERIFY(savePicture(image, "pv-readiness-view.png"));
        const QPoint red = map.cellCentre("RIP", negative->first, negative->second);
        const QPoint blue = map.cellCentre("RIP", positive->first, positive->second);
        QVERIFY(red.x() >= 0 && blue.x() >= 0);
        QVERIFY2(isRed(image.pixel(red)), qPrintable(QString::number(image.pixel(red), 16)));
        QVERIFY(!isRed(image.pixel(blue)));

        // The tooltip names planner, fault, time and margin of the cell under the mouse.
        QHelpEvent help(QEvent::ToolTip, red, map.mapWidget()->mapToGlobal(red));
        QApplication::sendEvent(map.mapWidget(), &help);
        const QString tip = QToolTip::text();
        const double v = rip->readiness[negative->first][negative->second];
        QVERIFY2(tip.contains(QStringLiteral("RIP")) &&
                     tip.contains(QString::fromStdString(design_->result.modes[negative->second].name)) &&
                     tip.contains(QStringLiteral("t = %1 s").arg(rip->plan.samples[negative->first].t, 0, 'f', 2)) &&
                     tip.contains(QString::number(v, 'f', 3)) && tip.contains(QStringLiteral("[N, N m]")),
                 qPrintable(tip));

        // Click a cell of RSP in the stacked view: planner, time and fault follow.
        map.setShownPlanner(QString());
        const planning::PlannerRun* rsp = planning::findComparisonRun(design_->result, "RSP");
        const int sample = 150, mode = 4;
        const QPoint at = map.cellCentre("RSP", sample, mode);
        QVERIFY(at.x() >= 0);
        QTest::mouseClick(map.mapWidget(), Qt::LeftButton, {}, at);
        QCOMPARE(doc.selectedPlanner(), QStringLiteral("RSP"));
        QCOMPARE(doc.currentTime(), rsp->plan.samples[sample].t);
        QVERIFY(doc.currentFault() == design_->modes[mode]);
        QVERIFY(savePicture(map.mapWidget()->grab(), "pv-readiness-view-all.png"));
    }

    void simulatedFlightAndOffscreenPictureBesideTheDock() {
        studio::Document doc;
        openWithDesign(doc);
        doc.setSelectedPlanner(QStringLiteral("RSP"));
        PathView view(&doc);
        view.resize(900, 700);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        const planning::PlannerRun* rsp = doc.selectedPlannerRun();
        QVERIFY(rsp && rsp->plan.trajectory);

        // Rotor 3 fails at 8 s of the RSP plan.
        auto run = std::make_shared<studio::SimulationRun>();
        run->planner = QStringLiteral("RSP");
        run->faults = {sim::FaultEvent{8.0, 2, 0.0}};
        sim::SimulationSettings settings;
        settings.faults = run->faults;
        sim::SimulationOptions options;
        options.startOnReference = true;
        run->result = sim::runSimulation(doc.airframe(), *rsp->plan.trajectory, settings, options);
        QVERIFY(run->result.samples.size() > 100);
        qInfo("simulated %zu samples to t = %.2f s, crashed %d (%s), max position error %.3f m",
              run->result.samples.size(), run->result.samples.back().t_s, int(run->result.crashed),
              run->result.crashMessage.c_str(), run->result.metrics.maxPositionError_m);
        doc.setSimulation(run);
        QCOMPARE(view.scene().simulatedPointCount(), static_cast<int>(run->result.samples.size()));
        QTRY_VERIFY(drawnShare(view.grabImage()) > 0.03);
        const QImage before = view.grabImage();
        QVERIFY(savePicture(before, "pv-path-view-flight.png"));

        // The report's offscreen picture, made while the dock's GL widget lives: both stay correct.
        const QImage picture = renderPathPicture(doc.project(), run.get(), parseFaultSpec("M3", 8), QSize(800, 600));
        QVERIFY(savePicture(picture, "pv-path-picture-flight.png"));
        QCOMPARE(picture.size(), QSize(800, 600));
        QVERIFY(drawnShare(picture) > 0.03);
        QVERIFY(redPixels(picture) > 20);  // the vehicle at the fault time with rotor 3 failed
        view.update();
        QTRY_VERIFY(differentPixels(before, view.grabImage()) < before.width() * before.height() / 100);
        const QImage after = view.grabImage();
        QVERIFY2(differentPixels(before, after) < before.width() * before.height() / 100,
                 qPrintable(QString("%1 pixels changed").arg(differentPixels(before, after))));
    }

    // Once, at 1600 x 1000 the crash's label beside its point ran over the x ticks, and at 1280 x 800 the
    // title was clipped at the right and the legend covered a third of the scene. At the dock's sizes in
    // the window's mission layout (1600 x 1000: 550 x 355, 1280 x 800: 362 x 270) the crash is a legend
    // entry, the title fits its band and the legend covers no axis title or tick label: in the smaller
    // pane it would cover a quarter of the scene, in the larger the z ticks, so in both it is folded to
    // one line, which a click unfolds (and another folds again).
    void crashInTheLegendAndTitleWhole_data() {
        QTest::addColumn<QSize>("size");
        QTest::addColumn<bool>("folded");
        QTest::newRow("1600x1000") << QSize(550, 355) << true;
        QTest::newRow("1280x800") << QSize(362, 270) << true;
    }
    void crashInTheLegendAndTitleWhole() {
        QFETCH(QSize, size);
        QFETCH(bool, folded);
        studio::Document doc;
        openWithDesign(doc);
        doc.setSelectedPlanner(QStringLiteral("RIP"));
        doc.setCurrentFault(parseFaultSpec("M4", 8));
        doc.setCurrentTime(12.77);
        PathView view(&doc);
        view.resize(size);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        view.resize(size + (view.size() - view.vtkView()->size()));
        QTRY_COMPARE(view.vtkView()->size(), size);
        const planning::PlannerRun* rip = doc.selectedPlannerRun();
        QVERIFY(rip && rip->plan.trajectory);
        auto run = std::make_shared<studio::SimulationRun>();
        run->planner = QStringLiteral("RIP");
        run->faults = {sim::FaultEvent{12.77, 3, 0.0}};
        sim::SimulationSettings settings;
        settings.faults = run->faults;
        sim::SimulationOptions options;
        options.startOnReference = true;
        run->result = sim::runSimulation(doc.airframe(), *rip->plan.trajectory, settings, options);
        QVERIFY2(run->result.crashed, "RIP with M4 failing at 12.77 s crashes (the screenshot's flight)");
        doc.setSimulation(run);
        QImage image = view.grabImage();
        const PathScene& scene = view.scene();
        vtkRenderer* renderer = view.vtkView()->renderer();
        drawTickLabelBoxes(image, scene.axes(), renderer);
        QVERIFY(savePicture(image, QStringLiteral("pv-crash-%1x%2.png").arg(size.width()).arg(size.height())));
        // This flight (default simulation settings, not the project's) crashes before M4 fails.
        QVERIFY(run->result.crashTime_s < 12.77);
        const QString crash =
            QStringLiteral("crash at t = %1 s, before the fault").arg(run->result.crashTime_s, 0, 'f', 2);
        QVERIFY2(scene.legendTexts().contains(crash), qPrintable(scene.legendTexts().join(" | ")));
        const QRect band = scene.titleBand(), title = scene.titleBox(), legend = scene.legendBox();
        QVERIFY2(band.contains(title),
                 qPrintable(QStringLiteral("title %1 px wide in a band of %2").arg(title.width()).arg(band.width())));
        for (const std::vector<QRectF>& texts :
             {scene.axes()->titleBoxes(renderer), scene.axes()->labelBoxes(renderer)})
            for (const QRectF& t : texts) {
                QVERIFY2(!QRectF(legend).intersects(t), "the legend covers an axis text");
                QVERIFY(QRectF(scene.sceneViewport()).contains(t));
            }
        QCOMPARE(scene.legendFolded(), folded);
        const double viewportArea = double(scene.sceneViewport().width()) * scene.sceneViewport().height();
        QVERIFY2(legend.width() * legend.height() <= PathScene::kLegendFoldShare * viewportArea,
                 qPrintable(QStringLiteral("legend %1 x %2 px").arg(legend.width()).arg(legend.height())));
        // A click on the legend (Qt's y runs down) flips it; the choice stays for the next renders.
        auto clickLegend = [&] {
            const QRect box = scene.legendBox();
            QTest::mouseClick(view.vtkView(), Qt::LeftButton, {},
                              QPoint(box.center().x(), view.vtkView()->height() - 1 - box.center().y()));
        };
        clickLegend();
        QTRY_COMPARE(scene.legendFolded(), !folded);
        QVERIFY(scene.hasLegendChoice());
        if (folded) {
            QVERIFY(scene.legendBox().height() > 3 * legend.height());  // every entry shown
            QVERIFY(QRectF(scene.sceneViewport()).contains(scene.legendBox()));
        }
        QVERIFY(savePicture(view.grabImage(),
                            QStringLiteral("pv-crash-%1x%2-clicked.png").arg(size.width()).arg(size.height())));
        clickLegend();
        QTRY_COMPARE(scene.legendFolded(), folded);
        // A drag over the legend rotates the view and leaves it as it is.
        const QRect box = scene.legendBox();
        const QPoint from(box.center().x(), view.vtkView()->height() - 1 - box.center().y());
        QTest::mousePress(view.vtkView(), Qt::LeftButton, {}, from);
        QTest::mouseMove(view.vtkView(), from + QPoint(40, 10));
        QTest::mouseRelease(view.vtkView(), Qt::LeftButton, {}, from + QPoint(40, 10));
        view.grabImage();
        QCOMPARE(scene.legendFolded(), folded);
    }

    // A flight in the air: its steady wind is an arrow above the box, named in the legend; the vacuum has none.
    void windArrowShowsTheFlightsSteadyWind() {
        studio::Document doc;
        openWithDesign(doc);
        doc.setSelectedPlanner(QStringLiteral("RSP"));
        PathView view(&doc);
        view.resize(900, 700);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QVERIFY(!view.scene().windShown());
        const planning::PlannerRun* rsp = doc.selectedPlannerRun();
        QVERIFY(rsp && rsp->plan.trajectory);
        QTRY_VERIFY(drawnShare(view.grabImage()) > 0.03);
        const int blueBefore = windBluePixels(view.grabImage());
        auto run = std::make_shared<studio::SimulationRun>();
        run->planner = QStringLiteral("RSP");
        sim::SimulationSettings settings;
        settings.air.enabled = true;
        settings.air.wind_mps = {0, 6, 0};
        sim::SimulationOptions options;
        options.startOnReference = true;
        run->result = sim::runSimulation(doc.airframe(), *rsp->plan.trajectory, settings, options);
        doc.setSimulation(run);
        QVERIFY(view.scene().windShown());
        QVERIFY(*view.scene().windShown() == Eigen::Vector3d(0, 6, 0));
        QCOMPARE(view.scene().windLabel(), QString("wind 6.0 m/s towards 90° from +x"));
        QVERIFY(view.scene().legendTexts().contains(view.scene().windLabel()));
        QTRY_VERIFY(windBluePixels(view.grabImage()) > blueBefore + 200);  // the arrow is drawn
        QVERIFY(savePicture(view.grabImage(), "pv-path-view-wind.png"));
        // The project's simulation block names the air when no flight is shown.
        doc.setSimulation(nullptr);
        QVERIFY(!view.scene().windShown());
    }

    void pictureWithoutDisplayIsAMessageNotACrash() {
        const QByteArray display = qgetenv("DISPLAY");
        qunsetenv("DISPLAY");
        Project project = loadProject(projectPath("octo-ppnnppnn.json").toStdString());
        project.design = design_;
        const QImage image = renderPathPicture(project, nullptr, FaultCase{}, QSize(400, 300));
        qputenv("DISPLAY", display);
        QCOMPARE(image.size(), QSize(400, 300));
        QVERIFY(drawnShare(image) > 0.001);
    }

    void emptyStateWithoutDesign() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        ReadinessMapView map(&doc);
        map.resize(700, 300);
        map.show();
        QVERIFY(QTest::qWaitForWindowExposed(&map));
        QVERIFY(!map.plannerCombo()->isEnabled());
        QCOMPARE(map.cellCentre("RIP", 0, 0), QPoint(-1, -1));
        QVERIFY(savePicture(map.grab(), "pv-readiness-empty.png"));
        PathView view(&doc);
        view.resize(700, 500);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QVERIFY(savePicture(view.grabImage(), "pv-path-empty.png"));
        for (const QRectF& t : view.scene().axes()->titleBoxes(view.vtkView()->renderer()))  // "x [m]" was cut
            QVERIFY2(QRectF(view.scene().sceneViewport()).contains(t),
                     qPrintable(QStringLiteral("axis title at (%1, %2) %3 x %4 outside the scene")
                                    .arg(t.x())
                                    .arg(t.y())
                                    .arg(t.width())
                                    .arg(t.height())));
        QCOMPARE(view.pathPointCount("RIP"), -1);
        // The hint is in the title's band, above the scene (drawn in it, it ran over the waypoints).
        QVERIFY(view.scene().title().contains("no planner comparison yet"));
        QVERIFY(view.scene().titleBand().contains(view.scene().titleBox()));
        QVERIFY(!view.scene().titleBand().intersects(view.scene().sceneViewport()));
        QVERIFY(view.scene().waypointCount() > 0);
        QVERIFY(!view.vehiclePosition());
    }
};

QTEST_MAIN(TestPathViews)
#include "test_path_views.moc"
