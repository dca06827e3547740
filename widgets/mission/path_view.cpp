#include "widgets/mission/path_view.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>
#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QPainter>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "core/project/contingency_store.h"
#include "studio/document.h"
#include "studio/messages.h"
#include "widgets/common/vtk_view.h"
#include "widgets/mission/path_scene.h"

namespace mavrisk::widgets {

namespace {

void setBackground(vtkRenderer* renderer) {
    // Darker at the bottom than the admissible-set view: the white end of the margin colours must stay visible.
    renderer->SetBackground(0.78, 0.81, 0.86);
    renderer->SetBackground2(0.96, 0.97, 0.98);
    renderer->GradientBackgroundOn();
}

}  // namespace

QImage renderPathPicture(const Project& project, const studio::SimulationRun* simulation, const FaultCase& fault,
                         const QSize& size) {
    PathPictureOptions options;
    options.simulation = simulation;
    options.fault = fault;
    if (simulation) {
        options.planner = simulation->planner;
        if (!simulation->faults.empty()) options.time = simulation->faults.front().time_s;
    }
    return renderPathPicture(project, options, size);
}

QImage renderPathPicture(const Project& project, const PathPictureOptions& options, const QSize& size) {
    const int w = std::max(16, size.width()), h = std::max(16, size.height());
#if defined(Q_OS_UNIX) && !defined(Q_OS_MACOS)
    // VTK's X render window aborts the process without a display: say so in the picture instead.
    if (qEnvironmentVariableIsEmpty("DISPLAY")) {
        QImage message(w, h, QImage::Format_RGB32);
        message.fill(Qt::white);
        QPainter p(&message);
        p.setPen(QColor(120, 40, 20));
        p.drawRect(message.rect().adjusted(0, 0, -1, -1));
        p.drawText(message.rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap,
                   QObject::tr("The 3D path picture needs an X server for OpenGL (run under xvfb-run)."));
        return message;
    }
#endif
    // VTK makes its own GL context current; Qt's bookkeeping would still name a widget's context, so remember it and
    // make it current again afterwards.
    QOpenGLContext* qtContext = QOpenGLContext::currentContext();
    QSurface* qtSurface = qtContext ? qtContext->surface() : nullptr;

    vtkNew<vtkRenderWindow> window;
    window->SetOffScreenRendering(1);
    window->SetSize(w, h);
    window->SetMultiSamples(0);
    vtkNew<vtkRenderer> renderer;
    setBackground(renderer);
    window->AddRenderer(renderer);
    QImage image;
    {
        PathScene scene(renderer);
        scene.setLegendFolded(false);  // a picture has no click to unfold it
        PathSceneInput input;
        input.project = &project;
        input.simulation = options.simulation;
        input.fault = options.fault;
        input.selectedPlanner = options.planner;
        input.showVehicle = options.time.has_value();
        input.time_s = options.time.value_or(0);
        input.colourByMargin = options.colourByMargin;
        input.fullLegend = options.fullLegend;
        scene.rebuild(input);
        scene.resetCamera();
        window->Render();
        for (int i = 0; i < 12; ++i) {  // tick labels that fit, and every axis text in view
            const bool relabelled = scene.adaptAxisLabels();
            if (!(scene.fitAxesTexts() | relabelled)) break;
            window->Render();
        }

        vtkNew<vtkWindowToImageFilter> grab;
        grab->SetInput(window);
        grab->SetInputBufferTypeToRGB();
        grab->ReadFrontBufferOff();
        grab->Update();
        vtkImageData* pixels = grab->GetOutput();
        int dims[3] = {0, 0, 0};
        pixels->GetDimensions(dims);
        image = QImage(dims[0], dims[1], QImage::Format_RGB888);
        const auto* data = static_cast<const unsigned char*>(pixels->GetScalarPointer());
        if (data)
            for (int y = 0; y < dims[1]; ++y)  // VTK's rows start at the bottom
                std::copy_n(data + static_cast<std::size_t>(y) * dims[0] * 3, dims[0] * 3,
                            image.scanLine(dims[1] - 1 - y));
        window->RemoveRenderer(renderer);
    }
    window->Finalize();
    if (qtContext) {
        qtContext->doneCurrent();
        qtContext->makeCurrent(qtSurface);
    }
    return image.convertToFormat(QImage::Format_RGB32);
}

PathView::PathView(studio::Document* document, QWidget* parent) : QWidget(parent), document_(document) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(2);

    auto* bar = new QHBoxLayout;
    bar->setContentsMargins(4, 2, 4, 0);
    auto* reset = new QPushButton(tr("Reset view"));
    reset->setToolTip(tr("Fit every path in view, isometric"));
    bar->addWidget(reset);
    marginBox_ = new QCheckBox(tr("Colour by margin"));
    marginBox_->setToolTip(
        tr("Colour the selected planner's path by the signed distance [N, N m] of each sample's wrench to the "
           "current fault's admissible set: red where that fault would be fatal at that moment"));
    bar->addWidget(marginBox_);
    legendBox_ = new QCheckBox(tr("Legend: all plans"));
    legendBox_->setObjectName(QStringLiteral("pathLegendFull"));
    legendBox_->setToolTip(
        tr("Name every compared plan in the legend (otherwise the selected plan by name, the "
           "others as one entry with their colours)"));
    bar->addWidget(legendBox_);
    status_ = new QLabel;
    status_->setWordWrap(true);
    bar->addWidget(status_, 1);
    layout->addLayout(bar);

    view_ = new VtkView;
    view_->setToolTip(
        tr("Planned paths at the comparison time, axes x, y, z [m].\n"
           "Left-drag rotates, right-drag or wheel zooms, middle-drag pans; a click on the legend folds or "
           "unfolds it."));
    view_->installEventFilter(this);
    layout->addWidget(view_, 1);

    auto* timeBar = new QHBoxLayout;
    timeBar->setContentsMargins(4, 0, 4, 2);
    timeBar->addWidget(new QLabel(tr("Time [s]:")));
    slider_ = new QSlider(Qt::Horizontal);
    slider_->setToolTip(
        tr("Time along the plans [s]: moves the vehicle on the selected planner's path "
           "(shared with the fault-readiness map and the simulation panel)"));
    slider_->setRange(0, 0);
    timeBar->addWidget(slider_, 1);
    timeLabel_ = new QLabel;
    timeLabel_->setMinimumWidth(
        timeLabel_->fontMetrics().horizontalAdvance(QStringLiteral("t = 000.00 s of 000.00 s")));
    timeBar->addWidget(timeLabel_);
    layout->addLayout(timeBar);

    setBackground(view_->renderer());
    scene_ = std::make_unique<PathScene>(view_->renderer());
    connect(view_, &VtkView::rendered, this, [this] {
        labelsPending_ = scene_->adaptAxisLabels();
        labelsPending_ |= scene_->fitAxesTexts();
        if (labelsPending_) view_->update();
    });

    connect(reset, &QPushButton::clicked, this, &PathView::resetCamera);
    connect(marginBox_, &QCheckBox::toggled, this, &PathView::rebuild);
    connect(legendBox_, &QCheckBox::toggled, this, &PathView::rebuild);
    connect(slider_, &QSlider::valueChanged, this, [this](int v) {
        if (syncing_) return;
        document_->setCurrentTime(v * kSliderResolution_s);
    });
    connect(document_, &studio::Document::currentTimeChanged, this, [this] {
        syncSlider();
        updateVehicle();
    });
    for (auto signal :
         {&studio::Document::designChanged, &studio::Document::missionChanged, &studio::Document::currentFaultChanged,
          &studio::Document::simulationChanged, &studio::Document::projectChanged})
        connect(document_, signal, this, &PathView::rebuild);
    connect(document_, &studio::Document::selectedPlannerChanged, this, &PathView::rebuild);
    connect(document_, &studio::Document::shownBranchChanged, this, &PathView::rebuild);
    connect(document_, &studio::Document::projectReplaced, this, [this] { cameraInitialised_ = false; });
    rebuild();
}

PathView::~PathView() { scene_.reset(); }

bool PathView::eventFilter(QObject* watched, QEvent* event) {
    if (watched != view_) return QWidget::eventFilter(watched, event);
    if (event->type() == QEvent::MouseButtonPress) {
        const auto* e = static_cast<QMouseEvent*>(event);
        pressedAt_.reset();
        if (e->button() == Qt::LeftButton) pressedAt_ = e->position();
    } else if (event->type() == QEvent::MouseButtonRelease && pressedAt_) {
        const auto* e = static_cast<QMouseEvent*>(event);
        const QPointF press = *pressedAt_;
        pressedAt_.reset();
        // A click, not a rotation: on the legend it folds or unfolds it (display pixels have y up).
        const double ratio = view_->devicePixelRatioF();
        const QPoint display(static_cast<int>(press.x() * ratio),
                             static_cast<int>((view_->height() - press.y() - 1) * ratio));
        if (e->button() == Qt::LeftButton && (e->position() - press).manhattanLength() <= 3 &&
            scene_->legendBox().contains(display)) {
            scene_->setLegendFolded(!scene_->legendFolded());
            view_->update();
        }
    }
    return QWidget::eventFilter(watched, event);
}

namespace {
PathSceneInput inputOf(const studio::Document& document, bool colourByMargin, bool fullLegend) {
    PathSceneInput input;
    input.project = &document.project();
    input.simulation = document.simulation().get();
    input.fault = document.currentFault();
    input.selectedPlanner = document.selectedPlanner();
    input.time_s = document.currentTime();
    input.colourByMargin = colourByMargin;
    input.fullLegend = fullLegend;
    if (const planning::ContingencyCell* cell = document.shownBranchCell()) {
        const planning::ContingencyTree* tree =
            document.project().contingency->treeOf(document.shownBranchPlanner().toStdString());
        input.branch = &cell->branch;
        input.branchLabel = QStringLiteral("%1 branch of %2 (%3) from %4 s, %5 s long")
                                .arg(QLatin1String(planning::branchKindName(cell->branch.kind)),
                                     QString::fromStdString(tree->modes[static_cast<std::size_t>(cell->mode)]),
                                     document.shownBranchPlanner())
                                .arg(cell->detectionTime_s, 0, 'f', 2)
                                .arg(cell->branch.duration_s, 0, 'f', 2);
    }
    return input;
}
}  // namespace

void PathView::syncSlider() {
    const planning::PlannerRun* run = document_->selectedPlannerRun();
    double duration = 0;
    if (run)
        duration = run->plan.duration_s;
    else if (document_->project().design)
        duration = document_->project().design->result.comparisonTime_s;
    syncing_ = true;
    slider_->setEnabled(duration > 0);
    slider_->setRange(0, static_cast<int>(std::lround(duration / kSliderResolution_s)));
    slider_->setValue(static_cast<int>(std::lround(document_->currentTime() / kSliderResolution_s)));
    syncing_ = false;
    timeLabel_->setText(duration > 0
                            ? tr("t = %1 s of %2 s").arg(document_->currentTime(), 0, 'f', 2).arg(duration, 0, 'f', 2)
                            : tr("no plan"));
}

void PathView::rebuild() {
    const PathSceneInput input = inputOf(*document_, marginBox_->isChecked(), legendBox_->isChecked());
    scene_->rebuild(input);
    syncSlider();
    if (!cameraInitialised_) {
        scene_->resetCamera();
        cameraInitialised_ = true;
    } else {
        view_->renderer()->ResetCameraClippingRange();
    }
    QString status;
    if (marginBox_->isChecked()) {
        if (scene_->marginColoured()) {
            const auto& m = scene_->margins();
            const auto worst = std::min_element(m.begin(), m.end());
            const auto* run = document_->selectedPlannerRun();
            const double t =
                run && worst != m.end() ? run->plan.samples[static_cast<std::size_t>(worst - m.begin())].t : 0;
            status = tr("%1 vs %2: smallest margin %3 [N, N m] at t = %4 s")
                         .arg(document_->selectedPlanner(),
                              studio::faultCaseName(document_->currentFault(), document_->airframe()))
                         .arg(*worst, 0, 'f', 2)
                         .arg(t, 0, 'f', 2);
        } else {
            status = tr("select a planner with a stored plan to colour its path");
        }
    }
    status_->setText(status);
    view_->update();
}

void PathView::updateVehicle() {
    scene_->updateVehicle(inputOf(*document_, marginBox_->isChecked(), legendBox_->isChecked()));
    view_->update();
}

void PathView::resetCamera() {
    scene_->resetCamera();
    view_->update();
}

QImage PathView::grabImage() {
    QImage image = view_->renderToImage();
    for (int i = 0; i < 16 && labelsPending_; ++i) image = view_->renderToImage();
    return image;
}

int PathView::pathPointCount(const QString& planner) const { return scene_->pathPointCount(planner); }
std::optional<Eigen::Vector3d> PathView::vehiclePosition() const { return scene_->vehiclePosition(); }
QColor PathView::rotorColour(int rotor) const { return scene_->rotorColour(rotor); }
double PathView::sliderTime() const { return slider_->value() * kSliderResolution_s; }

}  // namespace mavrisk::widgets
