#include "widgets/airframe/admissible_set_view.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCaptionActor2D.h>
#include <vtkCubeAxesActor.h>
#include <vtkCubeSource.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkLegendBoxActor.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <QComboBox>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QSignalBlocker>
#include <QToolBar>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/errors.h"
#include "studio/document.h"
#include "studio/messages.h"
#include "widgets/common/mesh_export.h"
#include "widgets/common/plot_frame.h"
#include "widgets/common/style.h"
#include "widgets/common/vtk_view.h"

namespace mavrisk::widgets {

namespace {

void setColour(vtkProperty* p, const QColor& c) { p->SetColor(c.redF(), c.greenF(), c.blueF()); }

vtkSmartPointer<vtkPolyData> scaled(vtkPolyData* input, const double scale[3]) {
    vtkNew<vtkTransform> t;
    t->Scale(scale[0], scale[1], scale[2]);
    vtkNew<vtkTransformPolyDataFilter> f;
    f->SetTransform(t);
    f->SetInputData(input);
    f->Update();
    vtkSmartPointer<vtkPolyData> out = f->GetOutput();
    return out;
}

vtkSmartPointer<vtkActor> meshActor(vtkPolyData* data) {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(data);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    return actor;
}

}  // namespace

AdmissibleSetView::AdmissibleSetView(Document* document, QWidget* parent) : QWidget(parent), document_(document) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    auto* bar = new QToolBar(tr("3D view"));
    bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
    bar->addAction(tr("Reset camera"), this, &AdmissibleSetView::resetCamera)
        ->setToolTip(tr("Fit the sets in view (R)"));
    bar->addAction(tr("Iso"), this, [this] { setStandardView(StandardView::Isometric); })
        ->setToolTip(tr("Isometric view"));
    bar->addAction(tr("View along T"), this, [this] { setStandardView(StandardView::AlongT); })
        ->setToolTip(tr("Look along the thrust axis T [N]: the (τx, τy) plane"));
    bar->addAction(tr("along τx"), this, [this] { setStandardView(StandardView::AlongTauX); })
        ->setToolTip(tr("Look along τx [N m]: the (T, τy) plane"));
    bar->addAction(tr("along τy"), this, [this] { setStandardView(StandardView::AlongTauY); })
        ->setToolTip(tr("Look along τy [N m]: the (T, τx) plane"));
    // The section shown: one wrench coordinate fixed at a value (default tau_z = 0, Fig. 6), re-cut
    // as the value is typed.
    layout->addWidget(bar);
    bar = new QToolBar(tr("Section"));  // a row of its own: the dock is often narrow
    bar->addWidget(new QLabel(tr("Section: fix ")));
    sectionAxisBox_ = new QComboBox;
    sectionAxisBox_->setObjectName("sectionAxis");
    for (const char* name : {"T", "τx", "τy", "τz"}) sectionAxisBox_->addItem(QString::fromUtf8(name));
    sectionAxisBox_->setCurrentIndex(3);
    sectionAxisBox_->setToolTip(tr("The wrench coordinate held fixed; the view shows the other three"));
    bar->addWidget(sectionAxisBox_);
    bar->addWidget(new QLabel(QStringLiteral(" = ")));
    sectionValueEdit_ = new QLineEdit(QStringLiteral("0"));
    sectionValueEdit_->setObjectName("sectionValue");
    sectionValueEdit_->setMaximumWidth(70);
    sectionValueEdit_->setToolTip(tr("Value of the fixed coordinate (T in N, torques in N m)"));
    bar->addWidget(sectionValueEdit_);
    sectionUnit_ = new QLabel(tr(" N m"));
    bar->addWidget(sectionUnit_);
    bar->addWidget(new QLabel(tr("  (the view shows the other three coordinates)")));
    connect(sectionAxisBox_, &QComboBox::currentIndexChanged, this, [this](int axis) {
        // A new coordinate starts at the hover wrench's value of it (T = m g, torques 0).
        const auto& s = document_->sections();
        const double value = axis == 0 ? (s ? s->hoverThrust_N : document_->airframe().hoverThrust_N()) : 0.0;
        setSection(axis, value);
    });
    connect(sectionValueEdit_, &QLineEdit::textEdited, this, [this](const QString& text) {
        bool ok = false;
        const double v = QLocale::c().toDouble(text.trimmed(), &ok);
        if (!ok || !std::isfinite(v)) {
            sectionValueEdit_->setStyleSheet(QStringLiteral("QLineEdit { background: #fde8e8; }"));
            sectionValueEdit_->setToolTip(tr("'%1' is not a number; the section stays at %2").arg(text, sectionName()));
            return;
        }
        setSection(sectionAxis_, v);
    });
    layout->addWidget(bar);
    view_ = new VtkView;
    view_->setToolTip(
        tr("Section τz = 0 of the admissible set, axes T [N], τx [N m], τy [N m].\n"
           "Left-drag rotates, right-drag or wheel zooms, middle-drag pans."));
    layout->addWidget(view_, 1);

    vtkRenderer* renderer = view_->renderer();
    renderer->SetBackground(1, 1, 1);
    renderer->SetBackground2(0.88, 0.91, 0.95);
    renderer->GradientBackgroundOn();

    axes_ = makeStudioCubeAxes(renderer->GetActiveCamera());
    renderer->AddActor(axes_);

    legend_ = vtkSmartPointer<vtkLegendBoxActor>::New();
    legendPin_ = std::make_unique<LegendSizePin>(renderer, legend_);
    legend_->UseBackgroundOn();
    legend_->SetBackgroundColor(1, 1, 1);
    legend_->SetBackgroundOpacity(0.85);
    legend_->BorderOn();
    legend_->GetEntryTextProperty()->SetColor(0.1, 0.1, 0.1);
    renderer->AddViewProp(legend_);

    title_ = vtkSmartPointer<vtkTextActor>::New();
    title_->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
    title_->GetTextProperty()->SetFontSize(16);
    title_->GetTextProperty()->SetJustificationToLeft();
    title_->GetTextProperty()->SetVerticalJustificationToTop();
    title_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    title_->GetPositionCoordinate()->SetValue(0.01, 0.98);
    renderer->AddViewProp(title_);

    connect(document_, &Document::sectionsUpdated, this, &AdmissibleSetView::rebuildScene);
    connect(document_, &Document::projectReplaced, this, [this] { cameraInitialised_ = false; });
    rebuildScene();
}

AdmissibleSetView::~AdmissibleSetView() = default;

void AdmissibleSetView::rebuildScene() {
    vtkRenderer* renderer = view_->renderer();
    for (vtkActor* a :
         {healthySurface_.Get(), healthyEdges_.Get(), faultSurface_.Get(), faultEdges_.Get(), hoverPoint_.Get()})
        if (a) renderer->RemoveActor(a);
    healthySurface_ = healthyEdges_ = faultSurface_ = faultEdges_ = hoverPoint_ = nullptr;
    const auto& s = document_->sections();
    if (!s) {
        title_->SetInput("Admissible set: computing...");
        healthySection_ = faultSection_ = PolytopeMesh{};
        view_->update();
        return;
    }

    // The chosen section: the document's tau_z = 0 meshes, or a section of the sets it holds (a few
    // dozen facets clipped: well under a millisecond, so it is cut here, live).
    const bool yawFree = sectionAxis_ == 3 && sectionValue_ == 0;
    healthySection_ = yawFree ? s->healthyYawFree : section(s->healthySet, {sectionAxis_}, {sectionValue_});
    faultSection_ = yawFree ? s->faultYawFree : section(s->faultSet, {sectionAxis_}, {sectionValue_});
    int axes[3], n = 0;  // the section's coordinates: the free wrench axes, in order
    for (int k = 0; k < 4; ++k)
        if (k != sectionAxis_) axes[n++] = k;

    // Display scale from the healthy section's extent, so the box is roughly a unit cube.
    double range[3][2] = {{0, 1}, {-1, 1}, {-1, 1}};
    if (!healthySection_.vertices.empty()) {
        for (int k = 0; k < 3; ++k) range[k][0] = range[k][1] = healthySection_.vertices.front()[k];
        for (const Eigen::Vector3d& v : healthySection_.vertices)
            for (int k = 0; k < 3; ++k) {
                range[k][0] = std::min(range[k][0], v[k]);
                range[k][1] = std::max(range[k][1], v[k]);
            }
    }
    for (int k = 0; k < 3; ++k) {
        const double width = std::max(1e-9, range[k][1] - range[k][0]);
        scale_[k] = 1.0 / width;
    }

    const bool showFault = s->fault.order() > 0;
    auto healthyData = scaled(polyDataFromMesh(healthySection_), scale_);
    healthySurface_ = meshActor(healthyData);
    setColour(healthySurface_->GetProperty(), style::healthySetColour());
    healthySurface_->GetProperty()->SetOpacity(showFault ? 0.18 : 0.85);
    healthyEdges_ = meshActor(healthyData);
    healthyEdges_->GetProperty()->SetRepresentationToWireframe();
    setColour(healthyEdges_->GetProperty(), style::healthySetColour().darker(170));
    healthyEdges_->GetProperty()->SetLineWidth(1.5);
    healthyEdges_->GetProperty()->LightingOff();
    renderer->AddActor(healthySurface_);
    renderer->AddActor(healthyEdges_);

    if (showFault) {
        auto faultData = scaled(polyDataFromMesh(faultSection_), scale_);
        faultSurface_ = meshActor(faultData);
        setColour(faultSurface_->GetProperty(), style::faultSetColour());
        faultSurface_->GetProperty()->SetOpacity(1.0);
        faultSurface_->GetProperty()->SetSpecular(0.2);
        faultEdges_ = meshActor(faultData);
        faultEdges_->GetProperty()->SetRepresentationToWireframe();
        setColour(faultEdges_->GetProperty(), style::faultSetColour().darker(180));
        faultEdges_->GetProperty()->LightingOff();
        faultEdges_->GetProperty()->SetLineWidth(1.0);
        renderer->AddActor(faultSurface_);
        renderer->AddActor(faultEdges_);
    }

    // The hover wrench [m g, 0, 0, 0] in the section's coordinates; drawn when it lies in the section.
    const double hoverWrench[4] = {s->hoverThrust_N, 0, 0, 0};
    const bool hoverInSection = std::abs(hoverWrench[sectionAxis_] - sectionValue_) <= 1e-9 * (1 + s->hoverThrust_N);
    const double hover[3] = {hoverWrench[axes[0]] * scale_[0], hoverWrench[axes[1]] * scale_[1],
                             hoverWrench[axes[2]] * scale_[2]};
    vtkNew<vtkSphereSource> sphere;
    sphere->SetCenter(hover[0], hover[1], hover[2]);
    sphere->SetRadius(0.018);
    sphere->SetThetaResolution(24);
    sphere->SetPhiResolution(16);
    sphere->Update();
    hoverPoint_ = meshActor(sphere->GetOutput());
    hoverPoint_->GetProperty()->SetColor(0.05, 0.05, 0.05);
    if (hoverInSection) renderer->AddActor(hoverPoint_);

    double bounds[6];
    for (int k = 0; k < 3; ++k) {
        bounds[2 * k] = range[k][0] * scale_[k];
        bounds[2 * k + 1] = range[k][1] * scale_[k];
    }
    axes_->SetBounds(bounds);
    axes_->SetXAxisRange(range[0][0], range[0][1]);
    axes_->SetYAxisRange(range[1][0], range[1][1]);
    axes_->SetZAxisRange(range[2][0], range[2][1]);
    static const char* const kTitles[4] = {"T [N]", "tau_x [N m]", "tau_y [N m]", "tau_z [N m]"};
    axes_->SetXTitle(kTitles[axes[0]]);
    axes_->SetYTitle(kTitles[axes[1]]);
    axes_->SetZTitle(kTitles[axes[2]]);
    axes_->SetXUnits(nullptr);
    // Labels as short as the spacing allows (VTK puts up to ~10 on an axis: "3.0 2.0 1.0 0.0 -1.0"
    // ran together; "3 2 1 0 -1" does not).
    const char* formats[] = {"%.0f", "%.1f", "%.2f", "%.3f"};
    auto format = [&](int k) {
        const double step = niceStep(range[k][1] - range[k][0], 8);
        return formats[std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 3)];
    };
    axes_->SetXLabelFormat(format(0));
    axes_->SetYLabelFormat(format(1));
    axes_->SetZLabelFormat(format(2));
    axes_->SetLabelScaling(false, 0, 0, 0);

    auto square = [](double) {
        vtkNew<vtkCubeSource> cube;
        cube->Update();
        vtkSmartPointer<vtkPolyData> out = cube->GetOutput();
        return out;
    };
    legend_->SetNumberOfEntries(showFault ? 3 : 2);
    const QColor h = style::healthySetColour(), f = style::faultSetColour();
    // The legend writes each entry in its colour: use darker shades so the text reads on white.
    const QColor hd = h.darker(150), fd = f.darker(115);
    double hc[3] = {hd.redF(), hd.greenF(), hd.blueF()}, fc[3] = {fd.redF(), fd.greenF(), fd.blueF()},
           bc[3] = {0, 0, 0};
    const std::string base = faultCaseName(FaultCase{}, document_->airframe()).toStdString();
    legend_->SetEntry(0, square(0), (showFault ? base + " (translucent, wireframe)" : base).c_str(), hc);
    int next = 1;
    if (showFault) {
        const std::string label = "fault " + s->fault.name() + " (solid)";
        legend_->SetEntry(next++, square(0), label.c_str(), fc);
    }
    // The hover point's value is in the legend (a caption beside the point was tiny and sat on the set).
    const std::string hoverText = (hoverInSection ? "hover point T = m g = " : "hover T = m g = ") +
                                  QString::number(s->hoverThrust_N, 'f', 2).toStdString() +
                                  (hoverInSection ? " N, tau = 0" : " N, tau = 0: not in this section");
    legend_->SetEntry(next, square(0), hoverText.c_str(), bc);
    std::size_t longest = hoverText.size();
    for (int i = 0; i < next; ++i) longest = std::max(longest, std::strlen(legend_->GetEntryString(i)));
    legendPin_->set(0.01, 0.86, next + 1, static_cast<int>(longest));

    const std::string title = "Section " + sectionName().toStdString() + " of the admissible set\n" +
                              (showFault ? base + " vs fault " + s->fault.name() : base + " airframe") +
                              (s->faultSet.hasInterior() ? "" : " (fault set has no interior)") +
                              (healthySection_.vertices.empty() ? "\n(this section misses the set)" : "");
    title_->SetInput(title.c_str());

    if (!cameraInitialised_) {
        setStandardView(StandardView::Isometric);
        cameraInitialised_ = true;
    } else {
        renderer->ResetCameraClippingRange();
        view_->update();
    }
}

QString AdmissibleSetView::setSection(int axis, double value) {
    if (axis < 0 || axis > 3) return tr("section axis %1: must be 0 (T), 1, 2 or 3 (tau_x, tau_y, tau_z)").arg(axis);
    if (!std::isfinite(value)) return tr("section value: must be a finite number");
    const bool newAxis = axis != sectionAxis_;
    sectionAxis_ = axis;
    sectionValue_ = value;
    {
        const QSignalBlocker block(sectionAxisBox_);
        sectionAxisBox_->setCurrentIndex(axis);
    }
    bool ok = false;
    const double shown = QLocale::c().toDouble(sectionValueEdit_->text().trimmed(), &ok);
    if (!ok || shown != value) sectionValueEdit_->setText(QString::number(value, 'g', 6));
    sectionValueEdit_->setStyleSheet(QString());
    sectionValueEdit_->setToolTip(tr("Value of the fixed coordinate (T in N, torques in N m)"));
    sectionUnit_->setText(axis == 0 ? tr(" N") : tr(" N m"));
    if (newAxis) cameraInitialised_ = false;
    rebuildScene();
    return {};
}

QString AdmissibleSetView::sectionName() const {
    static const char* const kNames[4] = {"T", "tau_x", "tau_y", "tau_z"};
    return QStringLiteral("%1 = %2 %3")
        .arg(QLatin1String(kNames[sectionAxis_]))
        .arg(sectionValue_, 0, 'g', 6)
        .arg(sectionAxis_ == 0 ? QStringLiteral("N") : QStringLiteral("N m"));
}

void AdmissibleSetView::resetCamera() {
    view_->renderer()->ResetCamera();
    view_->renderer()->GetActiveCamera()->Zoom(0.9);
    view_->update();
}

void AdmissibleSetView::setStandardView(StandardView v) {
    vtkCamera* camera = view_->renderer()->GetActiveCamera();
    camera->SetFocalPoint(0, 0, 0);
    switch (v) {
        case StandardView::Isometric:
            // 45 degrees between the first two axes: neither is foreshortened so much that VTK's
            // tick labels (it chooses their number) run together along it.
            camera->SetPosition(-1.45, -1.45, 1.1);
            camera->SetViewUp(0, 0, 1);
            break;
        case StandardView::AlongT:
            camera->SetPosition(1, 0, 0);
            camera->SetViewUp(0, 0, 1);
            break;
        case StandardView::AlongTauX:
            camera->SetPosition(0, -1, 0);
            camera->SetViewUp(0, 0, 1);
            break;
        case StandardView::AlongTauY:
            camera->SetPosition(0, 0, 1);
            camera->SetViewUp(0, 1, 0);
            break;
    }
    resetCamera();
}

QImage AdmissibleSetView::grabImage() { return view_->renderToImage(); }

void AdmissibleSetView::exportMeshes(const QString& path) const {
    const auto& s = document_->sections();
    if (!s) throw Error("no admissible set computed yet");
    const QString fault = QString::fromStdString(s->fault.name());
    std::vector<NamedMesh> meshes{{QStringLiteral("healthy_tauz0"), &s->healthyYawFree},
                                  {QStringLiteral("healthy_hover"), &s->healthyHover}};
    if (s->fault.order() > 0) {
        meshes.push_back({fault + QStringLiteral("_tauz0"), &s->faultYawFree});
        meshes.push_back({fault + QStringLiteral("_hover"), &s->faultHover});
    }
    if (QFileInfo(path).suffix().compare(QLatin1String("obj"), Qt::CaseInsensitive) == 0)
        writeMeshesObj(path, meshes);
    else
        writeMeshesVtp(path, meshes);
}

}  // namespace mavrisk::widgets
