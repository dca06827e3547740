#include "widgets/common/vtk_view.h"

#include <vtkAxisActor.h>
#include <vtkAxisFollower.h>
#include <vtkCoordinate.h>
#include <vtkCubeAxesActor.h>
#include <vtkDataSet.h>
#include <vtkMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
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
// Access to two private members of vtkCubeAxesActor (which axes its fly mode drew last): an explicit
// instantiation may name private members, and the friend function it defines hands out the pointer.
template <class Tag, typename Tag::type Member>
struct PrivateMember {
    friend typename Tag::type get(Tag) { return Member; }
};
#define MAVRISK_PRIVATE_TAG(name, memberType)        \
    struct name {                                    \
        using type = memberType vtkCubeAxesActor::*; \
        friend type get(name);                       \
    }
using AxisIndices = int[4];
MAVRISK_PRIVATE_TAG(RenderAxesXTag, AxisIndices);
MAVRISK_PRIVATE_TAG(RenderAxesYTag, AxisIndices);
MAVRISK_PRIVATE_TAG(RenderAxesZTag, AxisIndices);
MAVRISK_PRIVATE_TAG(NumberOfAxesXTag, int);
MAVRISK_PRIVATE_TAG(NumberOfAxesYTag, int);
MAVRISK_PRIVATE_TAG(NumberOfAxesZTag, int);
#undef MAVRISK_PRIVATE_TAG
template struct PrivateMember<RenderAxesXTag, &vtkCubeAxesActor::RenderAxesX>;
template struct PrivateMember<RenderAxesYTag, &vtkCubeAxesActor::RenderAxesY>;
template struct PrivateMember<RenderAxesZTag, &vtkCubeAxesActor::RenderAxesZ>;
template struct PrivateMember<NumberOfAxesXTag, &vtkCubeAxesActor::NumberOfAxesX>;
template struct PrivateMember<NumberOfAxesYTag, &vtkCubeAxesActor::NumberOfAxesY>;
template struct PrivateMember<NumberOfAxesZTag, &vtkCubeAxesActor::NumberOfAxesZ>;
}  // namespace

vtkStandardNewMacro(StudioCubeAxes);

std::vector<QRectF> StudioCubeAxes::titleBoxes(vtkRenderer* renderer) { return boxes(renderer, true); }
std::vector<QRectF> StudioCubeAxes::labelBoxes(vtkRenderer* renderer) { return boxes(renderer, false); }

std::vector<QRectF> StudioCubeAxes::boxes(vtkRenderer* renderer, bool titles) {
    std::vector<QRectF> out;
    // A follower's text (its mapper's points) placed by the matrix of its last render, projected.
    auto project = [&](vtkActor* follower) {
        vtkMapper* mapper = follower->GetMapper();
        vtkDataSet* text = mapper ? mapper->GetInput() : nullptr;
        if (!text || text->GetNumberOfPoints() == 0) return;
        vtkMatrix4x4* m = follower->GetMatrix();
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (vtkIdType i = 0; i < text->GetNumberOfPoints(); ++i) {
            double p[4] = {0, 0, 0, 1}, w[4];
            text->GetPoint(i, p);
            p[3] = 1;
            m->MultiplyPoint(p, w);
            renderer->SetWorldPoint(w[0] / w[3], w[1] / w[3], w[2] / w[3], 1.0);
            renderer->WorldToDisplay();
            const double* d = renderer->GetDisplayPoint();
            x0 = std::min(x0, d[0]);
            x1 = std::max(x1, d[0]);
            y0 = std::min(y0, d[1]);
            y1 = std::max(y1, d[1]);
        }
        out.emplace_back(QPointF(x0, y0), QPointF(x1, y1));
    };
    // The axes VTK drew in its last render (chosen by the fly mode): their indices are private to
    // vtkCubeAxesActor, read through the members' pointers taken in the explicit instantiations above.
    const struct {
        vtkAxisActor* const* axes;
        const int* shown;
        int count;
        vtkTypeBool visible;
    } sets[3] = {{XAxes, this->*get(RenderAxesXTag{}), this->*get(NumberOfAxesXTag{}), XAxisVisibility},
                 {YAxes, this->*get(RenderAxesYTag{}), this->*get(NumberOfAxesYTag{}), YAxisVisibility},
                 {ZAxes, this->*get(RenderAxesZTag{}), this->*get(NumberOfAxesZTag{}), ZAxisVisibility}};
    for (const auto& set : sets) {
        if (!set.visible) continue;
        // [0] is the axis with the labels and the title; further ones (the furthest, for the grid
        // lines) draw no text.
        if (set.count > 0) {
            const int index = set.shown[0];
            if (index < 0 || index >= static_cast<int>(NUMBER_OF_ALIGNED_AXIS)) continue;
            vtkAxisActor* axis = set.axes[index];
            if (!axis || !axis->GetVisibility()) continue;
            if (titles) {
                if (axis->GetTitleVisibility() && axis->GetTitle() && *axis->GetTitle()) project(axis->GetTitleActor());
            } else if (axis->GetLabelVisibility()) {
                for (int k = 0; k < axis->GetNumberOfLabelsBuilt(); ++k) project(axis->GetLabelActors()[k]);
            }
        }
    }
    return out;
}

vtkSmartPointer<StudioCubeAxes> makeStudioCubeAxes(vtkCamera* camera) {
    auto axes = vtkSmartPointer<StudioCubeAxes>::New();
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
