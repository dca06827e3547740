#include "widgets/common/vtk_view.h"

#include <vtkCoordinate.h>
#include <vtkCubeAxesActor.h>
#include <vtkLegendBoxActor.h>
#include <vtkProperty.h>
#include <vtkTextProperty.h>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>
#include <QGuiApplication>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <algorithm>

namespace mavrisk::widgets {

namespace {

// VTK's OpenGL2 backend needs a 3.2 core context with depth and stencil buffers.
QSurfaceFormat vtkSurfaceFormat() {
    QSurfaceFormat format;
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setRedBufferSize(8);
    format.setGreenBufferSize(8);
    format.setBlueBufferSize(8);
    format.setAlphaBufferSize(8);
    format.setDepthBufferSize(24);
    format.setStencilBufferSize(8);
    format.setSamples(0);  // VTK does its own anti-aliasing where wanted
    return format;
}

}  // namespace

bool VtkView::platformSupportsGl() { return QGuiApplication::platformName() != QLatin1String("offscreen"); }

VtkView::VtkView(QWidget* parent) : QOpenGLWidget(parent) {
    setFormat(vtkSurfaceFormat());
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(200, 160);

    window_->AddRenderer(renderer_);
    interactor_->SetRenderWindow(window_);
    interactor_->EnableRenderOff();  // Qt decides when to paint: a render request becomes update()
    vtkNew<vtkInteractorStyleTrackballCamera> style;
    interactor_->SetInteractorStyle(style);

    // The generic window asks its host about the context through events.
    auto windowEvents = vtkSmartPointer<vtkCallbackCommand>::New();
    windowEvents->SetClientData(this);
    windowEvents->SetCallback([](vtkObject* caller, unsigned long id, void* self, void* data) {
        static_cast<VtkView*>(self)->onWindowEvent(caller, id, data);
    });
    for (unsigned long id :
         {vtkCommand::WindowMakeCurrentEvent, vtkCommand::WindowIsCurrentEvent, vtkCommand::WindowSupportsOpenGLEvent,
          vtkCommand::WindowIsDirectEvent, vtkCommand::WindowFrameEvent})
        window_->AddObserver(id, windowEvents);

    auto renderRequest = vtkSmartPointer<vtkCallbackCommand>::New();
    renderRequest->SetClientData(this);
    renderRequest->SetCallback(
        [](vtkObject*, unsigned long, void* self, void*) { static_cast<VtkView*>(self)->update(); });
    interactor_->AddObserver(vtkCommand::RenderEvent, renderRequest);
}

VtkView::~VtkView() {
    // Release VTK's GL resources while our context still exists.
    if (initialized_ && context()) {
        makeCurrent();
        window_->Finalize();
        doneCurrent();
    }
    window_->RemoveAllObservers();
    interactor_->RemoveAllObservers();
}

vtkRenderer* VtkView::renderer() const { return renderer_; }
vtkGenericOpenGLRenderWindow* VtkView::renderWindow() const { return window_; }
vtkGenericRenderWindowInteractor* VtkView::interactor() const { return interactor_; }

void VtkView::onWindowEvent(vtkObject*, unsigned long eventId, void* callData) {
    switch (eventId) {
        case vtkCommand::WindowMakeCurrentEvent:
            // Only the context: QOpenGLWidget::makeCurrent() would also rebind the widget's FBO
            // behind VTK's state cache, and VTK would then attach its textures to Qt's FBO.
            if (context() && QOpenGLContext::currentContext() != context())
                context()->makeCurrent(context()->surface());
            break;
        case vtkCommand::WindowIsCurrentEvent:
            *static_cast<bool*>(callData) = context() && QOpenGLContext::currentContext() == context();
            break;
        case vtkCommand::WindowSupportsOpenGLEvent:
        case vtkCommand::WindowIsDirectEvent:
            *static_cast<int*>(callData) = 1;
            break;
        default:  // WindowFrameEvent: Qt swaps buffers itself
            break;
    }
}

void VtkView::initializeGL() {
    // VTK renders into its own framebuffer in Qt's context; paintGL blits the result into the
    // widget's FBO (whose id changes on resize and for grabs, so VTK must not cache it).
    window_->SetReadyForRendering(true);
    window_->SetOwnContext(false);
    window_->SetFrameBlitModeToNoBlit();
    window_->SetForceMaximumHardwareLineWidth(1);
    window_->OpenGLInitContext();
    initialized_ = true;
    resizeGL(width(), height());
    interactor_->Initialize();  // enables the interactor; its first render request becomes update()
}

void VtkView::resizeGL(int w, int h) {
    const double ratio = devicePixelRatioF();
    const int pw = std::max(1, static_cast<int>(w * ratio)), ph = std::max(1, static_cast<int>(h * ratio));
    interactor_->UpdateSize(pw, ph);  // resizes the render window too
    window_->SetSize(pw, ph);
}

void VtkView::paintGL() {
    if (!initialized_) return;
    vtkOpenGLState* state = window_->GetState();
    state->Reset();  // Qt changed GL state behind VTK's back
    state->Push();
    state->vtkglDepthFunc(GL_LEQUAL);  // Qt's default is GL_LESS
    window_->Render();
    state->Pop();

    // Copy VTK's image into the framebuffer Qt composes (or grabs) the widget from.
    QOpenGLExtraFunctions* gl = context()->extraFunctions();
    gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
    const GLenum colour = GL_COLOR_ATTACHMENT0;
    gl->glDrawBuffers(1, &colour);
    const bool scissor = gl->glIsEnabled(GL_SCISSOR_TEST);
    if (scissor) {
        state->vtkglDisable(GL_SCISSOR_TEST);
        gl->glDisable(GL_SCISSOR_TEST);
    }
    const int* size = window_->GetSize();
    window_->BlitDisplayFramebuffer(0, 0, 0, size[0], size[1], 0, 0, size[0], size[1], GL_COLOR_BUFFER_BIT, GL_LINEAR);

    // VTK may leave alpha < 1, which composes as a transparent widget and white grabs.
    gl->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
    gl->glClearColor(0, 0, 0, 1);
    gl->glViewport(0, 0, size[0], size[1]);
    gl->glClear(GL_COLOR_BUFFER_BIT);
    gl->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    if (scissor) {
        state->vtkglEnable(GL_SCISSOR_TEST);
        gl->glEnable(GL_SCISSOR_TEST);
    }
    emit rendered();
}

QImage VtkView::renderToImage() {
    // grabFramebuffer() calls paintGL into a fresh FBO and reads it back.
    return grabFramebuffer();
}

void VtkView::setInteractorPosition(const QPointF& pos, Qt::KeyboardModifiers mods) {
    const double ratio = devicePixelRatioF();
    const int x = static_cast<int>(pos.x() * ratio);
    const int y = static_cast<int>((height() - pos.y() - 1) * ratio);  // VTK's origin is bottom-left
    interactor_->SetEventInformation(x, y, (mods & Qt::ControlModifier) ? 1 : 0, (mods & Qt::ShiftModifier) ? 1 : 0);
    interactor_->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
}

void VtkView::forwardMouse(QMouseEvent* e, unsigned long vtkEvent) {
    setInteractorPosition(e->position(), e->modifiers());
    interactor_->InvokeEvent(vtkEvent, e);
}

void VtkView::mousePressEvent(QMouseEvent* e) {
    switch (e->button()) {
        case Qt::LeftButton:
            forwardMouse(e, vtkCommand::LeftButtonPressEvent);
            break;
        case Qt::MiddleButton:
            forwardMouse(e, vtkCommand::MiddleButtonPressEvent);
            break;
        case Qt::RightButton:
            forwardMouse(e, vtkCommand::RightButtonPressEvent);
            break;
        default:
            break;
    }
}

void VtkView::mouseReleaseEvent(QMouseEvent* e) {
    switch (e->button()) {
        case Qt::LeftButton:
            forwardMouse(e, vtkCommand::LeftButtonReleaseEvent);
            break;
        case Qt::MiddleButton:
            forwardMouse(e, vtkCommand::MiddleButtonReleaseEvent);
            break;
        case Qt::RightButton:
            forwardMouse(e, vtkCommand::RightButtonReleaseEvent);
            break;
        default:
            break;
    }
}

void VtkView::mouseMoveEvent(QMouseEvent* e) { forwardMouse(e, vtkCommand::MouseMoveEvent); }

void VtkView::mouseDoubleClickEvent(QMouseEvent* e) {
    setInteractorPosition(e->position(), e->modifiers());
    interactor_->SetRepeatCount(1);
    mousePressEvent(e);
    interactor_->SetRepeatCount(0);
}

void VtkView::wheelEvent(QWheelEvent* e) {
    setInteractorPosition(e->position(), e->modifiers());
    const int delta = e->angleDelta().y();
    if (delta > 0)
        interactor_->InvokeEvent(vtkCommand::MouseWheelForwardEvent, e);
    else if (delta < 0)
        interactor_->InvokeEvent(vtkCommand::MouseWheelBackwardEvent, e);
    e->accept();
}

void VtkView::enterEvent(QEnterEvent* e) {
    interactor_->InvokeEvent(vtkCommand::EnterEvent, e);
    QOpenGLWidget::enterEvent(e);
}

void VtkView::leaveEvent(QEvent* e) {
    interactor_->InvokeEvent(vtkCommand::LeaveEvent, e);
    QOpenGLWidget::leaveEvent(e);
}

namespace {

class LegendPin : public vtkCommand {
public:
    static LegendPin* New() { return new LegendPin; }
    void Execute(vtkObject* caller, unsigned long, void*) override {
        auto* renderer = static_cast<vtkRenderer*>(caller);
        const int* size = renderer->GetSize();
        if (!legend || size[0] <= 0 || size[1] <= 0) return;
        // Rows of ~1.45 font heights; text ~0.58 font heights a character plus the symbol and padding.
        const double hPx = entries * fontPx * 1.45 + 8, wPx = longestChars * fontPx * 0.58 + 3.2 * fontPx + 10;
        const double w = std::min(0.98, wPx / size[0]), h = std::min(0.95, hPx / size[1]);
        legend->GetPositionCoordinate()->SetValue(left, std::max(0.0, top - h));
        legend->GetPosition2Coordinate()->SetValue(w, h);
    }
    vtkLegendBoxActor* legend = nullptr;
    double left = 0, top = 1;
    int entries = 1, longestChars = 10, fontPx = 13;
};

}  // namespace

LegendSizePin::LegendSizePin(vtkRenderer* renderer, vtkLegendBoxActor* legend) : renderer_(renderer) {
    auto pin = vtkSmartPointer<LegendPin>::New();
    pin->legend = legend;
    legend->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    legend->GetPosition2Coordinate()->SetCoordinateSystemToNormalizedViewport();
    tag_ = renderer->AddObserver(vtkCommand::StartEvent, pin);
    command_ = pin;
}

LegendSizePin::~LegendSizePin() { renderer_->RemoveObserver(tag_); }

void LegendSizePin::set(double left, double top, int entries, int longestChars, int fontPx) {
    auto* pin = static_cast<LegendPin*>(command_.Get());
    pin->left = left;
    pin->top = top;
    pin->entries = std::max(1, entries);
    pin->longestChars = std::max(1, longestChars);
    pin->fontPx = fontPx;
    pin->Execute(renderer_, vtkCommand::StartEvent, nullptr);
}

vtkSmartPointer<vtkCubeAxesActor> makeStudioCubeAxes(vtkCamera* camera) {
    auto axes = vtkSmartPointer<vtkCubeAxesActor>::New();
    axes->SetCamera(camera);
    axes->SetFlyModeToOuterEdges();
    axes->SetGridLineLocation(vtkCubeAxesActor::VTK_GRID_LINES_FURTHEST);
    for (int k = 0; k < 3; ++k) {
        axes->GetTitleTextProperty(k)->SetColor(0.1, 0.1, 0.1);
        axes->GetTitleTextProperty(k)->SetFontSize(14);
        axes->GetLabelTextProperty(k)->SetColor(0.2, 0.2, 0.2);
        axes->GetLabelTextProperty(k)->SetFontSize(12);
    }
    axes->GetXAxesLinesProperty()->SetColor(0.3, 0.3, 0.3);
    axes->GetYAxesLinesProperty()->SetColor(0.3, 0.3, 0.3);
    axes->GetZAxesLinesProperty()->SetColor(0.3, 0.3, 0.3);
    axes->SetScreenSize(9);
    axes->SetLabelOffset(14);
    axes->SetTitleOffset(22);
    axes->DrawXGridlinesOn();
    axes->DrawYGridlinesOn();
    axes->DrawZGridlinesOn();
    axes->GetXAxesGridlinesProperty()->SetColor(0.8, 0.8, 0.8);
    axes->GetYAxesGridlinesProperty()->SetColor(0.8, 0.8, 0.8);
    axes->GetZAxesGridlinesProperty()->SetColor(0.8, 0.8, 0.8);
    return axes;
}

}  // namespace mavrisk::widgets
