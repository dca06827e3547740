#include "widgets/common/vtk_view.h"

#include "widgets/common/plot_frame.h"

#include <vtkAxisActor.h>
#include <vtkAxisFollower.h>
#include <vtkCoordinate.h>
#include <vtkCubeAxesActor.h>
#include <vtkDataSet.h>
#include <vtkMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkProperty.h>
#include <vtkStringArray.h>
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
#include <cmath>
#include <cstdio>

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
// Access to private members of vtkCubeAxesActor (which axes its fly mode drew last, and the ranges it
// last built the labels for): an explicit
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
using AxisRange = double[2];
MAVRISK_PRIVATE_TAG(RenderAxesXTag, AxisIndices);
MAVRISK_PRIVATE_TAG(RenderAxesYTag, AxisIndices);
MAVRISK_PRIVATE_TAG(RenderAxesZTag, AxisIndices);
MAVRISK_PRIVATE_TAG(NumberOfAxesXTag, int);
MAVRISK_PRIVATE_TAG(NumberOfAxesYTag, int);
MAVRISK_PRIVATE_TAG(NumberOfAxesZTag, int);
MAVRISK_PRIVATE_TAG(LastXRangeTag, AxisRange);
MAVRISK_PRIVATE_TAG(LastYRangeTag, AxisRange);
MAVRISK_PRIVATE_TAG(LastZRangeTag, AxisRange);
#undef MAVRISK_PRIVATE_TAG
template struct PrivateMember<RenderAxesXTag, &vtkCubeAxesActor::RenderAxesX>;
template struct PrivateMember<RenderAxesYTag, &vtkCubeAxesActor::RenderAxesY>;
template struct PrivateMember<RenderAxesZTag, &vtkCubeAxesActor::RenderAxesZ>;
template struct PrivateMember<NumberOfAxesXTag, &vtkCubeAxesActor::NumberOfAxesX>;
template struct PrivateMember<NumberOfAxesYTag, &vtkCubeAxesActor::NumberOfAxesY>;
template struct PrivateMember<NumberOfAxesZTag, &vtkCubeAxesActor::NumberOfAxesZ>;
template struct PrivateMember<LastXRangeTag, &vtkCubeAxesActor::LastXRange>;
template struct PrivateMember<LastYRangeTag, &vtkCubeAxesActor::LastYRange>;
template struct PrivateMember<LastZRangeTag, &vtkCubeAxesActor::LastZRange>;
}  // namespace

namespace {

// vtkCubeAxesActor::AdjustTicksComputeRange's own major step for an axis range (VTK 9.1): a power of
// ten below the range, halved when that gives fewer than five ticks and fifthed when fewer than three.
double vtkMajorStep(double range) {
    double pow10 = std::log10(range);
    if (pow10 != 0.) pow10 = std::copysign(std::abs(pow10) + 10.0e-10, pow10);
    if (pow10 < 0.) pow10 -= 1.;
    const double fxt = std::pow(10., std::trunc(pow10));
    const double whole = std::trunc(range / fxt);
    const int numTicks = whole <= 0.5 ? static_cast<int>(whole) : static_cast<int>(whole) + 1;
    double div = 1.;
    if (numTicks < 5) div = 2.;
    if (numTicks <= 2) div = 5.;
    return fxt / div;
}

// The 1-2-5 steps: index i is {1, 2, 5}[i mod 3] * 10^(i div 3).
double ladderStep(int index) {
    const int decade = index >= 0 ? index / 3 : -((-index + 2) / 3);
    static const double kMantissa[3] = {1, 2, 5};
    return kMantissa[index - 3 * decade] * std::pow(10.0, decade);
}
int ladderIndexAtLeast(double step) {
    int i = 3 * static_cast<int>(std::floor(std::log10(step))) - 3;
    while (ladderStep(i) < step * (1 - 1e-9)) ++i;
    return i;
}
bool onLadder(double step) { return std::abs(ladderStep(ladderIndexAtLeast(step)) - step) <= 1e-9 * step; }

}  // namespace

AxisTicks roundAxisTicks(double lo, double hi) {
    AxisTicks t;
    if (!std::isfinite(lo) || !std::isfinite(hi)) return t;
    if (hi < lo) std::swap(lo, hi);
    double span = hi - lo;
    if (!(span > 1e-12 * std::max(1.0, std::max(std::abs(lo), std::abs(hi))))) {  // a point: a unit around it
        const double half = std::max(0.5, 0.05 * std::abs(lo));
        lo -= half, hi += half, span = hi - lo;
    }
    // The finest step with at most seven intervals once widened (labels that would touch are thinned
    // after a render), and not finer than VTK's own.
    int index = ladderIndexAtLeast(span / 8);
    for (int guard = 0; guard < 12; ++guard, ++index) {
        t.step = ladderStep(index);
        t.lo = t.step * std::floor(lo / t.step + 1e-9);
        t.hi = t.step * std::ceil(hi / t.step - 1e-9);
        t.count = static_cast<int>(std::lround((t.hi - t.lo) / t.step)) + 1;
        if (t.count <= 8 && vtkMajorStep(t.hi - t.lo) <= t.step * (1 + 1e-9)) break;
    }
    return t;
}

vtkStandardNewMacro(StudioCubeAxes);

void StudioCubeAxes::setAxisData(int axis, double lo, double hi, double scale) {
    if (axis < 0 || axis > 2) return;
    ticks_[axis] = roundAxisTicks(lo, hi);
    stride_[axis] = 1;
    thinnedAtCorner_[axis] = false;
    endsOnly_[axis] = false;
    cornerEnd_[axis] = -1;
    scale_[axis] = scale;
    const AxisTicks& t = ticks_[axis];
    double b[6];
    GetBounds(b);
    b[2 * axis] = t.lo * scale;
    b[2 * axis + 1] = t.hi * scale;
    SetBounds(b);
    if (axis == 0) SetXAxisRange(t.lo, t.hi);
    if (axis == 1) SetYAxisRange(t.lo, t.hi);
    if (axis == 2) SetZAxisRange(t.lo, t.hi);
    applyLabels(axis);
}

int StudioCubeAxes::labelledTicks(int axis, int stride) const {
    const AxisTicks& t = ticks_[axis];
    int n = 0;
    for (int i = 0; i < t.count; ++i) {
        const double multiple = (t.lo / t.step + i) / stride;
        n += std::abs(multiple - std::round(multiple)) < 1e-6;
    }
    return n;
}

bool StudioCubeAxes::labelled(int axis, int tick) const {
    const AxisTicks& t = ticks_[axis];
    std::vector<int> ticks;  // labelled by the stride (or the ends)...
    for (int i = 0; i < t.count; ++i) {
        const double multiple = (t.lo / t.step + i) / stride_[axis];
        if (endsOnly_[axis] ? i == 0 || i == t.count - 1 : std::abs(multiple - std::round(multiple)) < 1e-6)
            ticks.push_back(i);
    }
    if (cornerEnd_[axis] >= 0 && !ticks.empty()) {  // ...but for the end at a corner
        const bool first = cornerEnd_[axis] == 0;
        const int end = first ? ticks.front() : ticks.back();
        ticks.erase(first ? ticks.begin() : ticks.end() - 1);
        if (endsOnly_[axis]) ticks.push_back(first ? end + 1 : end - 1);
    }
    return std::find(ticks.begin(), ticks.end(), tick) != ticks.end();
}

int StudioCubeAxes::shownLabels(int axis) const {
    int n = 0;
    for (int i = 0; i < ticks_[axis].count; ++i) n += labelled(axis, i);
    return n;
}

bool StudioCubeAxes::canThin(int axis) const {
    if (endsOnly_[axis]) return false;
    const std::vector<int> choices = strideChoices(axis);
    const auto at = std::find(choices.begin(), choices.end(), stride_[axis]);
    for (auto next = at + 1; next < choices.end(); ++next)
        if (labelledTicks(axis, *next) - (cornerEnd_[axis] >= 0) >= 2) return true;
    return false;
}

std::vector<std::string> StudioCubeAxes::labelTexts(int axis) const {
    const AxisTicks& t = ticks_[axis];
    std::vector<std::string> out;
    for (int i = 0; i < t.count; ++i)
        out.push_back(labelled(axis, i) ? tickText(t.lo + i * t.step, t.step * labelStride(axis)).toStdString()
                                        : std::string());
    return out;
}

void StudioCubeAxes::applyLabels(int axis) {
    vtkNew<vtkStringArray> labels;
    for (const std::string& text : labelTexts(axis)) labels->InsertNextValue(text);
    SetAxisLabels(axis, labels);
    // vtkCubeAxesActor rebuilds an axis' labels only when it sees the axis' range change: make it
    // forget the range it last built them for.
    AxisRange& last = axis == 0   ? this->*get(LastXRangeTag{})
                      : axis == 1 ? this->*get(LastYRangeTag{})
                                  : this->*get(LastZRangeTag{});
    last[0] = last[1] = VTK_FLOAT_MAX;
    Modified();
}

// Strides that keep the labelled values round: 2, then those whose labelled step is again 1, 2 or 5
// times a power of ten (for a step of 5: 2, 4, 10, 20, ...).
std::vector<int> StudioCubeAxes::strideChoices(int axis) const {
    std::vector<int> out{1};
    for (int k = 2; k <= ticks_[axis].count; ++k)
        if (k == 2 || onLadder(k * ticks_[axis].step)) out.push_back(k);
    return out;
}

vtkAxisActor* StudioCubeAxes::drawnAxis(int axis) {
    vtkAxisActor* const* all = axis == 0 ? XAxes : axis == 1 ? YAxes : ZAxes;
    const int* shown = axis == 0   ? this->*get(RenderAxesXTag{})
                       : axis == 1 ? this->*get(RenderAxesYTag{})
                                   : this->*get(RenderAxesZTag{});
    const int count = axis == 0   ? this->*get(NumberOfAxesXTag{})
                      : axis == 1 ? this->*get(NumberOfAxesYTag{})
                                  : this->*get(NumberOfAxesZTag{});
    const vtkTypeBool visible = axis == 0 ? XAxisVisibility : axis == 1 ? YAxisVisibility : ZAxisVisibility;
    // [0] is the axis with the labels and the title; further ones (the furthest, for the grid lines)
    // draw no text.
    if (!visible || count <= 0) return nullptr;
    const int index = shown[0];
    if (index < 0 || index >= static_cast<int>(NUMBER_OF_ALIGNED_AXIS)) return nullptr;
    vtkAxisActor* a = all[index];
    return a && a->GetVisibility() ? a : nullptr;
}

bool StudioCubeAxes::adaptLabelDensity(vtkRenderer* renderer) {
    constexpr double kGapPx = 6;  // about half a digit: closer labels read as one number
    auto touch = [](const QRectF& a, const QRectF& b) {
        return a.adjusted(-kGapPx, -kGapPx, kGapPx, kGapPx).intersects(b);
    };
    std::vector<QRectF> boxes[3];
    bool crowded[3] = {false, false, false};
    for (int axis = 0; axis < 3; ++axis) {
        vtkAxisActor* drawn = drawnAxis(axis);
        if (!drawn || !drawn->GetLabelVisibility()) continue;
        boxes[axis] = labelBoxes(renderer, axis);
        for (std::size_t i = 1; i < boxes[axis].size(); ++i) crowded[axis] |= touch(boxes[axis][i - 1], boxes[axis][i]);
    }
    bool changed = false;
    // Two axes meet at a corner of the box: "-3" beside "0" read as "-30". Leave out the end label
    // there of the axis with more labels (with end labels only: label the tick next to it); where
    // neither can spare one, thin the one with more labels (or the other, if it cannot) and do not
    // thicken it again for this data.
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b) {
            int meetA = -1, meetB = -1;  // the labels that touch, by index
            for (std::size_t i = 0; i < boxes[a].size(); ++i)
                for (std::size_t j = 0; j < boxes[b].size(); ++j)
                    if (touch(boxes[a][i], boxes[b][j])) meetA = int(i), meetB = int(j);
            if (meetA < 0) continue;
            int moved = -1;
            for (const auto& [axis, index] : {std::pair{a, meetA}, std::pair{b, meetB}}) {
                const int n = static_cast<int>(boxes[axis].size());
                const bool atEnd = index == 0 || index == n - 1;
                const bool keepsTwo = n >= 3 || (endsOnly_[axis] && ticks_[axis].count >= 4);
                if (atEnd && keepsTwo && cornerEnd_[axis] < 0 &&
                    (moved < 0 || n > static_cast<int>(boxes[moved].size())))
                    moved = axis;
            }
            if (moved >= 0) {
                const int index = moved == a ? meetA : meetB;
                cornerEnd_[moved] = index == 0 ? 0 : 1;
                applyLabels(moved);
                changed = true;
                boxes[moved].clear();  // no more changes to it in this pass
                continue;
            }
            int thin = boxes[a].size() >= boxes[b].size() ? a : b;
            if (!canThin(thin)) thin = thin == a ? b : a;
            if (!canThin(thin)) continue;
            crowded[thin] = true;
            thinnedAtCorner_[thin] = true;
        }
    for (int axis = 0; axis < 3; ++axis) {
        if (boxes[axis].size() < 2) continue;
        double widest = 0, tallest = 0;
        for (const QRectF& box : boxes[axis]) {
            widest = std::max(widest, box.width());
            tallest = std::max(tallest, box.height());
        }
        const std::vector<int> choices = strideChoices(axis);
        const auto at = std::find(choices.begin(), choices.end(), stride_[axis]);
        if (crowded[axis]) {
            if (endsOnly_[axis]) continue;
            bool thinned = false;
            for (auto next = at + 1; next < choices.end() && !thinned; ++next)
                if (labelledTicks(axis, *next) - (cornerEnd_[axis] >= 0) >= 2) {
                    stride_[axis] = *next;
                    thinned = true;
                }
            // No round stride leaves two labels apart: the two ends, further apart than any others.
            if (!thinned && shownLabels(axis) > 2) thinned = endsOnly_[axis] = true;
            if (thinned) {
                changed = true;
                applyLabels(axis);
            }
        } else if (at != choices.begin() && !thinnedAtCorner_[axis] && !endsOnly_[axis]) {
            // Room for the next finer stride? Its labels would be closer by the ratio of the strides;
            // they need their extent along the axis' screen direction, with room to spare.
            const int finer = *(at - 1);
            const QPointF along = boxes[axis].back().center() - boxes[axis].front().center();
            const double length = std::hypot(along.x(), along.y());
            if (length <= 0) continue;
            const double spacing = length / (boxes[axis].size() - 1) * finer / stride_[axis];
            const double need = 1.3 * (widest * std::abs(along.x()) + tallest * std::abs(along.y())) / length + kGapPx;
            if (spacing >= 1.5 * need) {
                stride_[axis] = finer;
                changed = true;
                applyLabels(axis);
            }
        }
    }
    return changed;
}

std::vector<QRectF> StudioCubeAxes::titleBoxes(vtkRenderer* renderer) { return boxes(renderer, Texts::Titles, -1); }
std::vector<QRectF> StudioCubeAxes::labelBoxes(vtkRenderer* renderer) { return boxes(renderer, Texts::Labels, -1); }
std::vector<QRectF> StudioCubeAxes::labelBoxes(vtkRenderer* renderer, int axis) {
    return boxes(renderer, Texts::Labels, axis);
}

std::vector<QRectF> StudioCubeAxes::boxes(vtkRenderer* renderer, Texts texts, int onlyAxis) {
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
    for (int axis = 0; axis < 3; ++axis) {
        if (onlyAxis >= 0 && axis != onlyAxis) continue;
        vtkAxisActor* drawn = drawnAxis(axis);
        if (!drawn) continue;
        if (texts == Texts::Titles) {
            if (drawn->GetTitleVisibility() && drawn->GetTitle() && *drawn->GetTitle()) project(drawn->GetTitleActor());
        } else if (drawn->GetLabelVisibility()) {
            for (int k = 0; k < drawn->GetNumberOfLabelsBuilt(); ++k) project(drawn->GetLabelActors()[k]);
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
