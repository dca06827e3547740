// Admissible-set views: the VTK 3D view and the hover section render non-blank images that change
// when the current fault changes (pixel content checked, not just "no crash"). GL: needs X.
#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <QComboBox>
#include <QFileInfo>
#include <QImage>
#include <QLineEdit>
#include <QSet>
#include <QTemporaryDir>
#include <QTest>

#include "core/analysis/admissible_set.h"
#include "studio/document.h"
#include "tests/requirements.h"
#include "tests/widgets/test_helpers.h"
#include "tests/widgets/tick_labels.h"
#include "widgets/airframe/admissible_set_view.h"
#include "widgets/airframe/hover_section_view.h"
#include "widgets/common/scene_band.h"
#include "widgets/common/vtk_fonts.h"
#include "widgets/common/vtk_view.h"

using namespace mavrisk;
using namespace mavrisk::widgets;
using namespace mavrisk::testing;

namespace {
// Share of pixels that differ clearly from the top-left background pixel, and distinct colours.
struct Content {
    double nonBackground = 0;
    int colours = 0;
};
Content contentOf(const QImage& image) {
    const QImage img = image.convertToFormat(QImage::Format_RGB32);
    QSet<QRgb> colours;
    int differing = 0;
    const QRgb bg = img.pixel(img.width() / 2, 2);
    for (int y = 0; y < img.height(); y += 2)
        for (int x = 0; x < img.width(); x += 2) {
            const QRgb p = img.pixel(x, y);
            colours.insert(p & 0xF0F0F0);
            if (std::abs(qRed(p) - qRed(bg)) + std::abs(qGreen(p) - qGreen(bg)) + std::abs(qBlue(p) - qBlue(bg)) > 60)
                ++differing;
        }
    return {differing / double((img.width() / 2) * (img.height() / 2)), static_cast<int>(colours.size())};
}
// The display box (origin bottom-left) of the healthy section shown in the 3D view.
QRectF setFootprint(AdmissibleSetView& view) {
    vtkRenderer* renderer = view.vtkView()->renderer();
    const double* k = view.displayScale();
    QRectF set;
    for (const Eigen::Vector3d& v : view.shownHealthySection().vertices) {
        renderer->SetWorldPoint(v.x() * k[0], v.y() * k[1], v.z() * k[2], 1.0);
        renderer->WorldToDisplay();
        const double* d = renderer->GetDisplayPoint();
        set |= QRectF(d[0], d[1], 1e-6, 1e-6);
    }
    return set;
}
int differentPixels(const QImage& a, const QImage& b) {
    if (a.size() != b.size()) return a.width() * a.height();
    int n = 0;
    for (int y = 0; y < a.height(); y += 2)
        for (int x = 0; x < a.width(); x += 2) n += a.pixel(x, y) != b.pixel(x, y);
    return n;
}
}  // namespace

class TestSetViews : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        MAVRISK_SKIP_WITHOUT(VtkView::platformSupportsGl(),
                             "GL views need an X server (run under xvfb-run); platform is offscreen");
        QStandardPaths::setTestModeEnabled(true);
    }

    void threeDViewRendersSetsAndFollowsFault() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        AdmissibleSetView view(&doc);
        view.resize(640, 520);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QVERIFY(waitForAnalysis(doc));
        QTRY_VERIFY(contentOf(view.grabImage()).nonBackground > 0.08);  // the view has rendered the sets
        const QImage healthy = view.grabImage();
        QVERIFY(!healthy.isNull());
        QVERIFY(savePicture(healthy, "test-3d-healthy.png"));
        const Content c = contentOf(healthy);
        QVERIFY2(c.nonBackground > 0.08, qPrintable(QString("only %1 of the pixels drawn").arg(c.nonBackground)));
        QVERIFY2(c.colours > 30, qPrintable(QString("%1 colours").arg(c.colours)));

        doc.setCurrentFault(parseFaultSpec("1,2", 8));
        QVERIFY(waitForAnalysis(doc));
        QTRY_VERIFY(differentPixels(healthy, view.grabImage()) > 500);
        const QImage fault = view.grabImage();
        QVERIFY(savePicture(fault, "test-3d-M12.png"));
        QVERIFY(differentPixels(healthy, fault) > 500);
        // The fault's solid colour (orange) is present.
        int orange = 0;
        const QImage f = fault.convertToFormat(QImage::Format_RGB32);
        for (int y = 0; y < f.height(); y += 2)
            for (int x = 0; x < f.width(); x += 2) {
                const QColor p = f.pixelColor(x, y);
                orange += p.red() > 150 && p.green() > 40 && p.green() < 150 && p.blue() < 90;
            }
        QVERIFY2(orange > 200, qPrintable(QString("%1 orange samples").arg(orange)));

        view.setStandardView(AdmissibleSetView::StandardView::AlongT);
        QTRY_VERIFY(differentPixels(fault, view.grabImage()) > 500);
    }

    // Once, Reset camera (and Ctrl+R) kept the orientation of "View along T" or of a rotation, and left
    // the T axis squeezed at the edge. It returns to the standard isometric view: the same camera
    // direction and view-up as a fresh view, the set framed as in a fresh view (also after a zoom and
    // a resize), every axis text inside the scene.
    void resetCameraReturnsToTheStandardView() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        AdmissibleSetView view(&doc);
        view.resize(640, 520);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QVERIFY(waitForAnalysis(doc));
        QTRY_VERIFY(contentOf(view.grabImage()).nonBackground > 0.08);
        vtkCamera* camera = view.vtkView()->renderer()->GetActiveCamera();
        auto direction = [&] {
            double p[3], f[3];
            camera->GetPosition(p);
            camera->GetFocalPoint(f);
            return Eigen::Vector3d(p[0] - f[0], p[1] - f[1], p[2] - f[2]).normalized();
        };
        auto viewUp = [&] {
            double u[3];
            camera->GetViewUp(u);
            return Eigen::Vector3d(u[0], u[1], u[2]).normalized();
        };
        view.grabImage();
        const Eigen::Vector3d standard = direction(), standardUp = viewUp();
        const QRectF fresh = setFootprint(view);
        view.setStandardView(AdmissibleSetView::StandardView::AlongT);
        camera->Azimuth(30);
        camera->Elevation(20);
        camera->Zoom(2.5);
        view.grabImage();
        QVERIFY((direction() - standard).norm() > 0.1);
        view.resize(view.width() - 120, view.height());
        QTest::qWait(50);
        view.resize(view.width() + 120, view.height());
        view.resetCamera();
        QImage image = view.grabImage();
        QVERIFY2((direction() - standard).norm() < 1e-6,
                 qPrintable(QStringLiteral("direction off by %1").arg((direction() - standard).norm())));
        QVERIFY((viewUp() - standardUp).norm() < 1e-6);
        const QRectF reset = setFootprint(view);
        vtkRenderer* renderer = view.vtkView()->renderer();
        drawTickLabelBoxes(image, view.axes(), renderer);
        QVERIFY(savePicture(image, "test-3d-after-reset.png"));
        QVERIFY2(std::abs(reset.width() - fresh.width()) <= 0.08 * fresh.width() &&
                     std::abs(reset.height() - fresh.height()) <= 0.08 * fresh.height(),
                 qPrintable(QStringLiteral("set %1 x %2 after the reset, %3 x %4 fresh")
                                .arg(reset.width())
                                .arg(reset.height())
                                .arg(fresh.width())
                                .arg(fresh.height())));
        const QRectF scene(view.band()->sceneViewport());
        for (const std::vector<QRectF>& texts : {view.axes()->titleBoxes(renderer), view.axes()->labelBoxes(renderer)})
            for (const QRectF& t : texts) QVERIFY(scene.contains(t));
    }

    // Once, the default camera left most of the pane empty: the set took about a sixth of it. At the
    // sizes the window gives the view (1280 x 800: 389 x 239, 1600 x 1000: 576 x 339) the healthy
    // section's footprint takes much of the scene's height (the pane is wider than the box's
    // projection) and spreads across it, with every axis title and tick label inside the scene.
    void threeDViewFramesTheSetToFillThePane_data() {
        QTest::addColumn<QString>("project");
        QTest::addColumn<QSize>("size");
        for (const QSize size : {QSize(389, 239), QSize(576, 339)})
            for (const char* project : {"octo-ppnnppnn.json", "hexa-pnpnpn.json", "quad-pnpn.json"})
                QTest::addRow("%s %dx%d", project, size.width(), size.height()) << QString::fromLatin1(project) << size;
    }
    void threeDViewFramesTheSetToFillThePane() {
        QFETCH(QString, project);
        QFETCH(QSize, size);
        studio::Document doc;
        doc.openFile(projectPath(qPrintable(project)));
        AdmissibleSetView view(&doc);
        view.resize(size);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        view.resize(size + (view.size() - view.vtkView()->size()));  // the 3D view itself at `size`
        QTRY_COMPARE(view.vtkView()->size(), size);
        QVERIFY(waitForAnalysis(doc));
        QTRY_VERIFY(contentOf(view.grabImage()).nonBackground > 0.05);
        QImage image = view.grabImage();
        vtkRenderer* renderer = view.vtkView()->renderer();
        const QRectF scene(view.band()->sceneViewport());
        const QRectF set = setFootprint(view);
        drawTickLabelBoxes(image, view.axes(), renderer);
        QVERIFY(savePicture(image, QStringLiteral("3d-fill-%1-%2x%3.png")
                                       .arg(QFileInfo(project).baseName())
                                       .arg(size.width())
                                       .arg(size.height())));
        const double high = set.height() / scene.height(), wide = set.width() / scene.width();
        const double area = set.width() * set.height() / (scene.width() * scene.height());
        qInfo("set %.0fx%.0f in a scene of %.0fx%.0f: %.2f of the height, %.2f of the width, %.2f of the area",
              set.width(), set.height(), scene.width(), scene.height(), high, wide, area);
        QVERIFY2(wide >= 0.28, qPrintable(QStringLiteral("the set takes %1 of the scene's width").arg(wide)));
        QVERIFY2(high >= 0.4, qPrintable(QStringLiteral("the set takes %1 of the scene's height").arg(high)));
        QVERIFY2(area >= 0.125, qPrintable(QStringLiteral("the set takes %1 of the scene").arg(area)));
        for (const std::vector<QRectF>& texts : {view.axes()->titleBoxes(renderer), view.axes()->labelBoxes(renderer)})
            for (const QRectF& t : texts)
                QVERIFY2(scene.contains(t), qPrintable(QStringLiteral("a text at (%1, %2) %3 x %4 outside the scene")
                                                           .arg(t.x())
                                                           .arg(t.y())
                                                           .arg(t.width())
                                                           .arg(t.height())));
    }

    // Once, with T fixed the tau_z ticks printed as "-0.0.0.2", and the tau_x and T labels ran together
    // at the box's corner ("4 2 0 -2 0 20 40"). For every section and fault, at the window's two
    // sizes, the labels are round and apart, also at the corners.
    void threeDTickLabelsApartInEverySection_data() {
        QTest::addColumn<QString>("project");
        QTest::addColumn<QString>("fault");
        QTest::addColumn<int>("axis");
        QTest::addColumn<QSize>("size");
        for (const QSize size : {QSize(389, 239), QSize(576, 339)})
            for (int axis = 0; axis < 4; ++axis)
                for (const auto& [project, fault] :
                     {std::pair{"octo-ppnnppnn.json", "1,2"}, std::pair{"hexa-pnpnpn.json", ""},
                      std::pair{"quad-pnpn.json", ""}})
                    QTest::addRow("%s %s fix %d %dx%d", project, *fault ? fault : "healthy", axis, size.width(),
                                  size.height())
                        << QString::fromLatin1(project) << QString::fromLatin1(fault) << axis << size;
    }
    void threeDTickLabelsApartInEverySection() {
        QFETCH(QString, project);
        QFETCH(QString, fault);
        QFETCH(int, axis);
        QFETCH(QSize, size);
        studio::Document doc;
        doc.openFile(projectPath(qPrintable(project)));
        AdmissibleSetView view(&doc);
        view.resize(size);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        view.resize(size + (view.size() - view.vtkView()->size()));
        QTRY_COMPARE(view.vtkView()->size(), size);
        if (!fault.isEmpty()) doc.setCurrentFault(parseFaultSpec(fault.toStdString(), doc.airframe().rotorCount()));
        QVERIFY(waitForAnalysis(doc));
        QVERIFY(view.setSection(axis, axis == 0 ? doc.sections()->hoverThrust_N : 0.0).isEmpty());
        QImage image = view.grabImage();
        vtkRenderer* renderer = view.vtkView()->renderer();
        drawTickLabelBoxes(image, view.axes(), renderer);
        QVERIFY(savePicture(image, QStringLiteral("3d-ticks-%1-%2-fix%3-%4x%5.png")
                                       .arg(QFileInfo(project).baseName(), fault.isEmpty() ? "healthy" : fault)
                                       .arg(axis)
                                       .arg(size.width())
                                       .arg(size.height())));
        const QString problems = tickLabelProblems(view.axes(), renderer);
        QVERIFY2(problems.isEmpty(), qPrintable(problems));
    }

    // The section chooser. tau_z = 0 shows the document's section (Fig. 6); any
    // other choice is the core's general section of the same sets, re-cut as the value is typed.
    void sectionChooserReslicesLive() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        AdmissibleSetView view(&doc);
        view.resize(640, 520);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QVERIFY(waitForAnalysis(doc));
        const auto s = doc.sections();
        QCOMPARE(view.sectionAxis(), 3);
        QCOMPARE(view.sectionName(), QString("τz = 0 N m"));
        // The title is drawn with a font that has τ (fonts-dejavu-core comes with the set-up).
        QVERIFY(!studioFontFile().empty());
        QCOMPARE(view.band()->title(), QString("Section τz = 0 N m of the admissible set"));
        QVERIFY(view.band()->legendTexts().join('|').contains(QStringLiteral("τ = 0")));
        QCOMPARE(view.shownHealthySection().vertices, s->healthyYawFree.vertices);
        // The general section with tau_z fixed at 0 is the yaw-free one (the core's two paths agree).
        const PolytopeMesh general = section(s->healthySet, {3}, {0.0});
        QCOMPARE(general.vertices.size(), s->healthyYawFree.vertices.size());
        QCOMPARE(general.faces.size(), s->healthyYawFree.faces.size());
        const QImage yawFree = view.grabImage();

        // T = 30 N typed into the value field: the section of (tau_x, tau_y, tau_z).
        auto* axis = view.findChild<QComboBox*>("sectionAxis");
        auto* value = view.findChild<QLineEdit*>("sectionValue");
        QVERIFY(axis && value);
        axis->setCurrentIndex(0);
        QCOMPARE(view.sectionAxis(), 0);
        QCOMPARE(view.sectionValue(), s->hoverThrust_N);  // a new coordinate starts at the hover wrench
        value->selectAll();
        QTest::keyClicks(value, "30");
        QCOMPARE(view.sectionValue(), 30.0);
        QCOMPARE(view.sectionName(), QString("T = 30 N"));
        QCOMPARE(view.band()->title(), QString("Section T = 30 N of the admissible set"));
        const PolytopeMesh t30 = section(s->healthySet, {0}, {30.0});
        QVERIFY(!t30.vertices.empty());
        QCOMPARE(view.shownHealthySection().vertices, t30.vertices);
        for (const Eigen::Vector3d& v : t30.vertices) {  // (tau_x, tau_y, tau_z) of wrenches in the set
            QVERIFY(s->healthySet.contains(Eigen::Vector4d(30.0, v.x(), v.y(), v.z()), 1e-7));
        }
        QTRY_VERIFY(differentPixels(yawFree, view.grabImage()) > 500);
        QVERIFY(savePicture(view.grabImage(), "test-3d-T30.png"));
        // Text is refused in place: the section stays.
        QTest::keyClicks(value, "x");
        QCOMPARE(view.sectionValue(), 30.0);
        QVERIFY(!value->styleSheet().isEmpty());
        // tau_x = 0 through the API; a section beyond the set is empty and said so.
        QVERIFY(view.setSection(1, 0.0).isEmpty());
        QCOMPARE(view.shownHealthySection().vertices, section(s->healthySet, {1}, {0.0}).vertices);
        QVERIFY(view.setSection(0, 1e4).isEmpty());
        QVERIFY(view.shownHealthySection().vertices.empty());
        QVERIFY(!view.setSection(4, 0.0).isEmpty());
        QCOMPARE(view.sectionAxis(), 0);
    }

    void exportsMeshes() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        AdmissibleSetView view(&doc);
        doc.setCurrentFault(parseFaultSpec("1", 8));
        QVERIFY(waitForAnalysis(doc));
        QTemporaryDir dir;
        view.exportMeshes(dir.filePath("sets.vtp"));
        view.exportMeshes(dir.filePath("sets.obj"));
        QFile vtp(dir.filePath("sets.vtp")), obj(dir.filePath("sets.obj"));
        QVERIFY(vtp.open(QIODevice::ReadOnly));
        QVERIFY(vtp.readAll().contains("<PolyData"));
        QVERIFY(obj.open(QIODevice::ReadOnly));
        const QByteArray objText = obj.readAll();
        QVERIFY(objText.contains("g healthy_tauz0"));
        QVERIFY(objText.contains("g M1_tauz0"));
        QVERIFY(objText.contains("\nf "));
    }

    void hoverSectionDrawsPolygons() {
        studio::Document doc;
        doc.openFile(projectPath("octo-ppnnppnn.json"));
        HoverSectionView view(&doc);
        view.resize(420, 420);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QVERIFY(waitForAnalysis(doc));
        const QImage healthy = view.grab().toImage();
        QVERIFY(contentOf(healthy).nonBackground > 0.03);
        doc.setCurrentFault(parseFaultSpec("1,2", 8));
        QVERIFY(waitForAnalysis(doc));
        const QImage fault = view.grab().toImage();
        QVERIFY(differentPixels(healthy, fault) > 300);
        QVERIFY(!doc.sections()->faultHover.vertices.empty() || doc.sections()->faultHover.dimension < 2);
    }

    // Once, the hover section's note (weak directions, least authority) was drawn on the plot and
    // covered the sets. At the sizes the docks give it, the note lies beside or below the plot, whole
    // inside the view, and the plot keeps a usable size.
    void hoverSectionNoteClearOfThePlot_data() {
        QTest::addColumn<QString>("project");
        QTest::addColumn<QString>("fault");
        QTest::addColumn<QSize>("size");
        for (const QSize size : {QSize(420, 420), QSize(576, 340), QSize(460, 300), QSize(300, 520)})
            for (const auto& [project, fault] :
                 {std::pair{"octo-ppnnppnn.json", ""}, std::pair{"hexa-pnpnpn.json", "3,6"}})
                QTest::addRow("%s %s %dx%d", project, *fault ? fault : "healthy", size.width(), size.height())
                    << QString::fromLatin1(project) << QString::fromLatin1(fault) << size;
    }
    void hoverSectionNoteClearOfThePlot() {
        QFETCH(QString, project);
        QFETCH(QString, fault);
        QFETCH(QSize, size);
        studio::Document doc;
        doc.openFile(projectPath(qPrintable(project)));
        HoverSectionView view(&doc);
        view.resize(size);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QVERIFY(waitForAnalysis(doc));
        if (!fault.isEmpty()) {
            doc.setCurrentFault(parseFaultSpec(fault.toStdString(), doc.airframe().rotorCount()));
            QVERIFY(waitForAnalysis(doc));
        }
        const QImage image = view.grab().toImage();
        QVERIFY(savePicture(image, QStringLiteral("hover-note-%1-%2-%3x%4.png")
                                       .arg(QFileInfo(project).baseName(), fault.isEmpty() ? "healthy" : fault)
                                       .arg(size.width())
                                       .arg(size.height())));
        const QRectF plot = view.plotRect(), note = view.noteRect();
        QVERIFY(!view.noteText().isEmpty());  // both cases have one (least authority / weak directions)
        const auto text = [](const QRectF& r) {
            return QStringLiteral("(%1, %2) %3 x %4").arg(r.x()).arg(r.y()).arg(r.width()).arg(r.height());
        };
        QVERIFY2(!note.intersects(plot), qPrintable("note " + text(note) + " on the plot " + text(plot)));
        QVERIFY2(QRectF(view.rect()).contains(note), qPrintable("note " + text(note) + " cut by the view's edge"));
        QVERIFY(plot.width() >= 100);
    }

    // Once, at 1280 x 800 the hexacopter PPNNPN's and the quadcopter's hover sections collapsed: four
    // "can add at most ..." lines took the room, the plot shrank to a few pixels, its ticks overprinted
    // and the legend was cut ("hover (τ"). At the dock's sizes in the window (1280 x 800: 372 x 285,
    // 1600 x 1000: 576 x 340) the plot keeps most of the room, its tick labels and the legend's
    // entries lie apart and inside the view, and the note (cut to the lines that fit) stays clear.
    void hoverSectionKeepsItsPlot_data() {
        QTest::addColumn<QString>("project");
        QTest::addColumn<QString>("fault");
        QTest::addColumn<QSize>("size");
        for (const QSize size : {QSize(372, 285), QSize(576, 340)})
            for (const auto& [project, fault] :
                 {std::pair{"hexa-ppnnpn.json", ""}, std::pair{"hexa-ppnnpn.json", "2"},
                  std::pair{"quad-pnpn.json", ""}, std::pair{"quad-pnpn.json", "1"},
                  std::pair{"octo-ppnnppnn.json", ""}, std::pair{"hexa-pnpnpn.json", "3,6"}})
                QTest::addRow("%s %s %dx%d", project, *fault ? fault : "healthy", size.width(), size.height())
                    << QString::fromLatin1(project) << QString::fromLatin1(fault) << size;
    }
    void hoverSectionKeepsItsPlot() {
        QFETCH(QString, project);
        QFETCH(QString, fault);
        QFETCH(QSize, size);
        studio::Document doc;
        doc.openFile(projectPath(qPrintable(project)));
        HoverSectionView view(&doc);
        view.resize(size);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        if (!fault.isEmpty()) doc.setCurrentFault(parseFaultSpec(fault.toStdString(), doc.airframe().rotorCount()));
        QVERIFY(waitForAnalysis(doc));
        const QImage image = view.grab().toImage();
        QVERIFY(savePicture(image, QStringLiteral("hover-%1-%2-%3x%4.png")
                                       .arg(QFileInfo(project).baseName(), fault.isEmpty() ? "healthy" : fault)
                                       .arg(size.width())
                                       .arg(size.height())));
        const auto text = [](const QRectF& r) {
            return QStringLiteral("(%1, %2) %3 x %4").arg(r.x()).arg(r.y()).arg(r.width()).arg(r.height());
        };
        const QRectF plot = view.plotRect(), note = view.noteRect(), all(view.rect());
        qInfo("plot %s, note %s", qPrintable(text(plot)), qPrintable(text(note)));
        QVERIFY2(plot.width() >= 0.4 * std::min(size.width(), size.height()), qPrintable("plot " + text(plot)));
        QVERIFY(all.contains(plot));
        if (!note.isEmpty()) {
            QVERIFY2(!note.intersects(plot), qPrintable("note " + text(note) + " on the plot"));
            QVERIFY2(all.contains(note), qPrintable("note " + text(note) + " cut"));
        }
        const std::vector<QRectF> ticks = view.tickLabelRects(), legend = view.legendRects();
        QVERIFY(ticks.size() >= 4);
        QVERIFY(legend.size() >= 2);
        for (std::size_t i = 0; i < ticks.size(); ++i) {
            QVERIFY2(all.contains(ticks[i]), qPrintable("tick label " + text(ticks[i]) + " cut"));
            QVERIFY2(!ticks[i].intersects(note), qPrintable("tick label " + text(ticks[i]) + " on the note"));
            for (std::size_t j = i + 1; j < ticks.size(); ++j)
                QVERIFY2(!ticks[i].adjusted(-2, -1, 2, 1).intersects(ticks[j]),
                         qPrintable("tick labels " + text(ticks[i]) + " and " + text(ticks[j]) + " touch"));
        }
        for (std::size_t i = 0; i < legend.size(); ++i) {
            QVERIFY2(all.contains(legend[i]), qPrintable("legend entry " + text(legend[i]) + " cut"));
            QVERIFY2(!legend[i].intersects(plot), qPrintable("legend entry " + text(legend[i]) + " on the plot"));
            for (std::size_t j = i + 1; j < legend.size(); ++j) QVERIFY(!legend[i].intersects(legend[j]));
        }
    }

    // The axis ticks of the 3D views: round steps, the data's range widened to whole steps.
    void roundAxisTicksWidenToWholeSteps_data() {
        QTest::addColumn<double>("lo");
        QTest::addColumn<double>("hi");
        QTest::addColumn<double>("tickLo");
        QTest::addColumn<double>("tickHi");
        QTest::addColumn<double>("step");
        QTest::newRow("hexa thrust 0..37.8 N") << 0.0 << 37.8 << 0.0 << 40.0 << 10.0;
        QTest::newRow("torque -2.4..2.4 N m") << -2.4 << 2.4 << -3.0 << 3.0 << 1.0;
        QTest::newRow("octo thrust 0..60.1 N") << 0.0 << 60.1 << 0.0 << 70.0 << 10.0;
        QTest::newRow("quad thrust 0..25.9 N") << 0.0 << 25.9 << 0.0 << 30.0 << 5.0;
        QTest::newRow("off zero 1.02..1.98") << 1.02 << 1.98 << 1.0 << 2.0 << 0.2;
        QTest::newRow("reversed 3..-3") << 3.0 << -3.0 << -3.0 << 3.0 << 1.0;
        QTest::newRow("a point at 5") << 5.0 << 5.0 << 4.4 << 5.6 << 0.2;
        QTest::newRow("small -0.013..0.021") << -0.013 << 0.021 << -0.02 << 0.03 << 0.01;
    }
    void roundAxisTicksWidenToWholeSteps() {
        QFETCH(double, lo);
        QFETCH(double, hi);
        QFETCH(double, tickLo);
        QFETCH(double, tickHi);
        QFETCH(double, step);
        const AxisTicks t = roundAxisTicks(lo, hi);
        QVERIFY2(std::abs(t.step - step) < 1e-12 * step, qPrintable(QString::number(t.step)));
        QVERIFY2(std::abs(t.lo - tickLo) < 1e-9 * step, qPrintable(QString::number(t.lo)));
        QVERIFY2(std::abs(t.hi - tickHi) < 1e-9 * step, qPrintable(QString::number(t.hi)));
        QCOMPARE(t.count, int(std::lround((tickHi - tickLo) / step)) + 1);
        QVERIFY(t.lo <= std::min(lo, hi) && t.hi >= std::max(lo, hi));
    }
};

QTEST_MAIN(TestSetViews)
#include "test_set_views.moc"
