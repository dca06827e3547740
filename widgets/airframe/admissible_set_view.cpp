#include "widgets/airframe/admissible_set_view.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkCubeAxesActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <QComboBox>
#include <QEvent>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QSignalBlocker>
#include <QToolBar>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <functional>

#include "core/base/errors.h"
#include "studio/document.h"
#include "studio/messages.h"
#include "widgets/common/mesh_export.h"
#include "widgets/common/number_text.h"
#include "widgets/common/plot_frame.h"
#include "widgets/common/scene_band.h"
#include "widgets/common/style.h"
#include "widgets/common/vtk_fonts.h"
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

class FitCommand : public vtkCommand {
public:
    static FitCommand* New() { return new FitCommand; }
    void Execute(vtkObject*, unsigned long, void*) override { fit(); }
    std::function<void()> fit;
};

}  // namespace

AdmissibleSetView::AdmissibleSetView(studio::Document* document, QWidget* parent)
    : QWidget(parent), document_(document) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    auto* bar = new QToolBar(tr("3D view"));
    bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
    bar->addAction(tr("Reset camera"), this, &AdmissibleSetView::resetCamera)
        ->setToolTip(tr("Back to the standard (isometric) view, the sets fitted in (Ctrl+R)"));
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
    // Texts nearer the box: in the docks' small panes their offsets took a quarter of the height.
    axes_->SetLabelOffset(9);
    axes_->SetTitleOffset(15);
    renderer->AddActor(axes_);

    band_ = std::make_unique<SceneBand>(renderer, 14, 13);
    band_->setBackground(0.88, 0.91, 0.95);  // the gradient's top
    auto fit = vtkSmartPointer<FitCommand>::New();
    fit->fit = [this] { fitAxesTexts(); };
    fitCommand_ = fit;
    fitTag_ = renderer->AddObserver(vtkCommand::EndEvent, fitCommand_);
    view_->installEventFilter(this);

    connect(document_, &studio::Document::sectionsUpdated, this, &AdmissibleSetView::rebuildScene);
    connect(document_, &studio::Document::projectReplaced, this, [this] { cameraInitialised_ = false; });
    rebuildScene();
}

AdmissibleSetView::~AdmissibleSetView() { view_->renderer()->RemoveObserver(fitTag_); }

bool AdmissibleSetView::eventFilter(QObject* watched, QEvent* event) {
    if (watched == view_) {
        switch (event->type()) {
            case QEvent::MouseButtonPress:
            case QEvent::Wheel:
                userMovedCamera_ = true;
                fitRenders_ = 0;
                break;
            case QEvent::Resize:
                if (!userMovedCamera_ && cameraInitialised_) fitCamera();
                break;
            default:
                break;
        }
    }
    return QWidget::eventFilter(watched, event);
}

void AdmissibleSetView::fitAxesTexts() {
    vtkRenderer* renderer = view_->renderer();
    // Fewer tick labels where they touched, more where there is room (after any render: the user may
    // have turned the set); the next render draws them.
    labelsPending_ = axes_->adaptLabelDensity(renderer);
    if (labelsPending_) view_->update();
    if (fitRenders_ <= 0) return;
    --fitRenders_;
    const QRect viewport = band_->sceneViewport();
    if (viewport.isEmpty()) return;
    const QRectF room = QRectF(viewport).adjusted(4, 4, -4, -4);
    // What must be seen: the box of the sets and every axis title and tick label drawn.
    double b[6];
    axes_->GetBounds(b);
    QRectF all;
    for (int c = 0; c < 8; ++c) {
        renderer->SetWorldPoint(b[c & 1], b[2 + ((c >> 1) & 1)], b[4 + ((c >> 2) & 1)], 1.0);
        renderer->WorldToDisplay();
        const double* d = renderer->GetDisplayPoint();
        all |= QRectF(d[0], d[1], 1e-6, 1e-6);
    }
    for (const QRectF& t : axes_->titleBoxes(renderer)) all |= t;
    for (const QRectF& l : axes_->labelBoxes(renderer)) all |= l;
    const double reach = std::max(all.width() / room.width(), all.height() / room.height());
    const bool inside = room.contains(all);
    if (inside && reach >= 0.93) {  // in view and filling it
        fitRenders_ = 0;
        return;
    }
    vtkCamera* camera = renderer->GetActiveCamera();
    // Centre it: move the camera in its view plane by the offset of the two centres...
    const QPointF shift = room.center() - all.center();
    double focal[3], position[3];
    camera->GetFocalPoint(focal);
    camera->GetPosition(position);
    renderer->SetWorldPoint(focal[0], focal[1], focal[2], 1.0);
    renderer->WorldToDisplay();
    double display[3];
    renderer->GetDisplayPoint(display);
    renderer->SetDisplayPoint(display[0] - shift.x(), display[1] - shift.y(), display[2]);
    renderer->DisplayToWorld();
    const double* w = renderer->GetWorldPoint();
    for (int k = 0; k < 3; ++k) {
        const double delta = w[k] / w[3] - focal[k];
        focal[k] += delta;
        position[k] += delta;
    }
    camera->SetFocalPoint(focal);
    camera->SetPosition(position);
    // ...and scale it with a dolly (a wider view angle would distort the perspective). The texts keep
    // their pixel sizes and offsets, so the step is a little short of the ratio; the next render checks.
    camera->Dolly(std::clamp(0.95 / reach, 0.6, 1.25));
    renderer->ResetCameraClippingRange();
    view_->update();
}

void AdmissibleSetView::rebuildScene() {
    vtkRenderer* renderer = view_->renderer();
    for (vtkActor* a :
         {healthySurface_.Get(), healthyEdges_.Get(), faultSurface_.Get(), faultEdges_.Get(), hoverPoint_.Get()})
        if (a) renderer->RemoveActor(a);
    healthySurface_ = healthyEdges_ = faultSurface_ = faultEdges_ = hoverPoint_ = nullptr;
    const auto& s = document_->sections();
    if (!s) {
        band_->setTitle(tr("Admissible set: computing..."));
        band_->setLegend({});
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
    // The vertical axis a little shorter: the panes are wider than high, and a cube seen from above
    // leaves their sides empty.
    constexpr double kLength[3] = {1.0, 1.0, 0.6};
    for (int k = 0; k < 3; ++k) {
        const double width = std::max(1e-9, range[k][1] - range[k][0]);
        scale_[k] = kLength[k] / width;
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

    // The box: the healthy section's extent widened to whole tick steps (round labels at its ends).
    for (int k = 0; k < 3; ++k) axes_->setAxisData(k, range[k][0], range[k][1], scale_[k]);
    // The axes' texts are VTK's vector font, ASCII only: tau_x where every other text writes τx.
    static const char* const kTitles[4] = {"T [N]", "tau_x [N m]", "tau_y [N m]", "tau_z [N m]"};
    axes_->SetXTitle(kTitles[axes[0]]);
    axes_->SetYTitle(kTitles[axes[1]]);
    axes_->SetZTitle(kTitles[axes[2]]);
    axes_->SetXUnits(nullptr);

    const QColor h = style::healthySetColour(), f = style::faultSetColour();
    const QString base = studio::faultCaseName(FaultCase{}, document_->airframe());
    std::vector<SceneBand::Entry> legend;
    legend.push_back({h.darker(110), showFault ? base + tr(" (translucent)") : base});
    if (showFault) legend.push_back({f, tr("fault %1 (solid)").arg(QString::fromStdString(s->fault.name()))});
    // The hover point's value is in the legend (a caption beside the point was tiny and sat on the set).
    const QString thrust = QString::number(s->hoverThrust_N, 'f', 2);
    legend.push_back({QColor(13, 13, 13), hoverInSection
                                              ? tr("hover point (m g = %1 N, τ = 0)").arg(thrust)
                                              : tr("hover (m g = %1 N, τ = 0): not in this section").arg(thrust)});
    band_->setLegend(legend);

    // One line: the legend names the airframe and the fault.
    QString title = tr("Section %1 of the admissible set").arg(sectionName());
    if (!s->faultSet.hasInterior()) title += tr(" (fault set has no interior)");
    if (healthySection_.vertices.empty()) title += tr("\n(this section misses the set)");
    band_->setTitle(title);

    if (!cameraInitialised_) {
        setStandardView(StandardView::Isometric);
        cameraInitialised_ = true;
    } else if (!userMovedCamera_) {
        fitCamera();  // the new texts fitted in as after a reset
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
    emit sectionChanged(sectionName());
    return {};
}

QString AdmissibleSetView::sectionName() const {
    static const char* const kNames[4] = {"T", "τx", "τy", "τz"};
    return QStringLiteral("%1 = %2 %3")
        .arg(QString::fromUtf8(kNames[sectionAxis_]))
        .arg(generalNumber(sectionValue_, 6))
        .arg(sectionAxis_ == 0 ? QStringLiteral("N") : QStringLiteral("N m"));
}

void AdmissibleSetView::resetCamera() { setStandardView(StandardView::Isometric); }

void AdmissibleSetView::fitCamera() {
    view_->renderer()->ResetCamera();
    view_->renderer()->GetActiveCamera()->Zoom(0.9);
    userMovedCamera_ = false;
    fitRenders_ = 16;
    view_->update();
}

void AdmissibleSetView::setStandardView(StandardView v) {
    vtkCamera* camera = view_->renderer()->GetActiveCamera();
    camera->SetFocalPoint(0, 0, 0);
    switch (v) {
        case StandardView::Isometric:
            // 45 degrees between the first two axes: neither is foreshortened so much that VTK's
            // tick labels (it chooses their number) run together along it. Seen from 18 degrees above
            // (a higher eye made the box's ground diagonal tall and the set small in a wide pane).
            camera->SetPosition(-1.45, -1.45, 0.65);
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
    fitCamera();
}

QImage AdmissibleSetView::grabImage() {
    QImage image = view_->renderToImage();
    for (int i = 0; i < 16 && (fitRenders_ > 0 || labelsPending_); ++i) image = view_->renderToImage();
    return image;
}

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
