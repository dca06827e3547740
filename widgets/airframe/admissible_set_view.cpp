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
#include <QFileInfo>
#include <QToolBar>
#include <QVBoxLayout>

#include "core/errors.h"
#include "studio/document.h"
#include "widgets/common/mesh_export.h"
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
    axes_->SetXLabelFormat("%.0f");
    axes_->SetYLabelFormat("%.1f");
    axes_->SetZLabelFormat("%.1f");
    renderer->AddActor(axes_);

    legend_ = vtkSmartPointer<vtkLegendBoxActor>::New();
    legend_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    legend_->GetPositionCoordinate()->SetValue(0.01, 0.66);
    legend_->GetPosition2Coordinate()->SetValue(0.38, 0.17);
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

    hoverCaption_ = vtkSmartPointer<vtkCaptionActor2D>::New();
    hoverCaption_->BorderOff();
    hoverCaption_->LeaderOn();
    hoverCaption_->ThreeDimensionalLeaderOff();
    hoverCaption_->GetCaptionTextProperty()->SetColor(0, 0, 0);
    hoverCaption_->GetCaptionTextProperty()->BoldOff();
    hoverCaption_->GetCaptionTextProperty()->ItalicOff();
    hoverCaption_->GetCaptionTextProperty()->ShadowOff();
    hoverCaption_->GetCaptionTextProperty()->SetFontSize(13);
    hoverCaption_->SetWidth(0.22);
    hoverCaption_->SetHeight(0.05);
    hoverCaption_->SetPosition(25, 25);
    renderer->AddViewProp(hoverCaption_);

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
        view_->update();
        return;
    }

    // Display scale from the healthy section's extent, so the box is roughly a unit cube.
    double range[3][2] = {{0, 1}, {-1, 1}, {-1, 1}};
    if (!s->healthyYawFree.vertices.empty()) {
        for (int k = 0; k < 3; ++k) range[k][0] = range[k][1] = s->healthyYawFree.vertices.front()[k];
        for (const Eigen::Vector3d& v : s->healthyYawFree.vertices)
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
    auto healthyData = scaled(polyDataFromMesh(s->healthyYawFree), scale_);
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
        auto faultData = scaled(polyDataFromMesh(s->faultYawFree), scale_);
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

    const double hover[3] = {s->hoverThrust_N * scale_[0], 0, 0};
    vtkNew<vtkSphereSource> sphere;
    sphere->SetCenter(hover[0], hover[1], hover[2]);
    sphere->SetRadius(0.018);
    sphere->SetThetaResolution(24);
    sphere->SetPhiResolution(16);
    sphere->Update();
    hoverPoint_ = meshActor(sphere->GetOutput());
    hoverPoint_->GetProperty()->SetColor(0.05, 0.05, 0.05);
    renderer->AddActor(hoverPoint_);
    const QString caption = tr("hover T = m g = %1 N").arg(s->hoverThrust_N, 0, 'f', 2);
    hoverCaption_->SetCaption(caption.toUtf8().constData());
    hoverCaption_->SetAttachmentPoint(const_cast<double*>(hover));

    double bounds[6];
    for (int k = 0; k < 3; ++k) {
        bounds[2 * k] = range[k][0] * scale_[k];
        bounds[2 * k + 1] = range[k][1] * scale_[k];
    }
    axes_->SetBounds(bounds);
    axes_->SetXAxisRange(range[0][0], range[0][1]);
    axes_->SetYAxisRange(range[1][0], range[1][1]);
    axes_->SetZAxisRange(range[2][0], range[2][1]);
    axes_->SetXTitle("T [N]");
    axes_->SetYTitle("tau_x [N m]");
    axes_->SetZTitle("tau_y [N m]");
    axes_->SetXUnits(nullptr);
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
    legend_->SetEntry(0, square(0), showFault ? "healthy (translucent, wireframe)" : "healthy", hc);
    int next = 1;
    if (showFault) {
        const std::string label = "fault " + s->fault.name() + " (solid)";
        legend_->SetEntry(next++, square(0), label.c_str(), fc);
    }
    legend_->SetEntry(next, square(0), "hover point [m g, 0, 0]", bc);

    const std::string title = "Section tau_z = 0 of the admissible set\n" +
                              (showFault ? "healthy vs fault " + s->fault.name() : std::string("healthy airframe")) +
                              (s->faultSet.hasInterior() ? "" : " (fault set has no interior)");
    title_->SetInput(title.c_str());

    if (!cameraInitialised_) {
        setStandardView(StandardView::Isometric);
        cameraInitialised_ = true;
    } else {
        renderer->ResetCameraClippingRange();
        view_->update();
    }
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
            camera->SetPosition(-1.2, -1.6, 1.1);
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
