#pragma once
// A QOpenGLWidget hosting a vtkGenericOpenGLRenderWindow: Debian's VTK Qt module is built for Qt5,
// so the studio bridges VTK into Qt6 itself (STACK.md). VTK renders into the widget's framebuffer
// inside paintGL; mouse and wheel events drive a vtkGenericRenderWindowInteractor.
#include <vtkCubeAxesActor.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <QOpenGLWidget>
#include <QRectF>
#include <string>
#include <vector>

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;
class vtkObject;
class vtkCamera;
class vtkCommand;
class vtkAxisActor;

namespace mavrisk::widgets {

class VtkView : public QOpenGLWidget {
    Q_OBJECT
public:
    explicit VtkView(QWidget* parent = nullptr);
    ~VtkView() override;

    vtkRenderer* renderer() const;
    vtkGenericOpenGLRenderWindow* renderWindow() const;
    vtkGenericRenderWindowInteractor* interactor() const;

    // Renders the scene offscreen-of-Qt into an image of the widget's size (for PNG export and
    // tests). Needs a valid GL context, i.e. the widget has been shown once.
    QImage renderToImage();

    // True when the platform cannot host GL widgets (Qt's offscreen platform crashes in them).
    static bool platformSupportsGl();

signals:
    // Emitted after every VTK render; views use it to keep overlays (hover labels) in sync.
    void rendered();

protected:
    void initializeGL() override;
    void resizeGL(int w, int h) override;
    void paintGL() override;

    void mousePressEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseDoubleClickEvent(QMouseEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    void enterEvent(QEnterEvent* e) override;
    void leaveEvent(QEvent* e) override;

private:
    void forwardMouse(QMouseEvent* e, unsigned long vtkEvent);
    void setInteractorPosition(const QPointF& pos, Qt::KeyboardModifiers mods);
    void onWindowEvent(vtkObject* caller, unsigned long eventId, void* callData);

    vtkNew<vtkGenericOpenGLRenderWindow> window_;
    vtkNew<vtkGenericRenderWindowInteractor> interactor_;
    vtkNew<vtkRenderer> renderer_;
    bool initialized_ = false;
};

// The ticks of one cube axis at round values. VTK's vtkCubeAxesActor chooses 4 to 10 ticks from the
// range alone, whatever the axis' length on screen, and on a short or foreshortened axis their labels
// ran together ("20253035"). The studio widens the axis to whole steps and hands VTK the labels.
struct AxisTicks {
    double lo = 0, hi = 1;  // the axis' range: the data's, widened to whole steps
    double step = 1;        // between ticks (1, 2 or 5 times a power of ten)
    int count = 2;          // ticks, both ends included
};

// Ticks for data spanning [lo, hi]: the finest 1-2-5 step with at most seven intervals once widened
// to whole steps, and never finer than the step vtkCubeAxesActor would take for the widened range
// (it spaces custom labels evenly over the range only when it would have drawn more ticks than
// there are labels).
AxisTicks roundAxisTicks(double lo, double hi);

// vtkCubeAxesActor with round tick labels, as many as fit, that tells where it drew its texts:
// display-pixel boxes (origin bottom-left) of the axis titles and tick labels of the axes drawn in
// the last render of `renderer`.
class StudioCubeAxes : public vtkCubeAxesActor {
public:
    static StudioCubeAxes* New();
    vtkTypeMacro(StudioCubeAxes, vtkCubeAxesActor)

        // The data range of axis `axis` (0 x, 1 y, 2 z) and its display scale (world = data * scale): sets
        // the axis' range (widened to whole steps), its part of the bounds and labels on every tick.
        void setAxisData(int axis, double lo, double hi, double scale = 1.0);
    const AxisTicks& ticks(int axis) const { return ticks_[axis]; }
    // Labels are drawn at the ticks whose values are multiples of labelStride * step; on an axis too
    // short for two such labels apart, at its two end ticks. Where an end label meets another axis'
    // labels at a corner of the box it is left out (with end labels only: the tick next to it).
    int labelStride(int axis) const { return endsOnly_[axis] ? 1 : stride_[axis]; }
    bool endLabelsOnly(int axis) const { return endsOnly_[axis]; }
    // After a render: labels fewer ticks of an axis whose drawn labels touch (each other, or another
    // axis' at a corner), more where a finer choice fits with room to spare (so it never flips back
    // and forth). True when labels changed: render again to see them.
    bool adaptLabelDensity(vtkRenderer* renderer);

    std::vector<QRectF> titleBoxes(vtkRenderer* renderer);
    std::vector<QRectF> labelBoxes(vtkRenderer* renderer);
    std::vector<QRectF> labelBoxes(vtkRenderer* renderer, int axis);  // one axis' drawn labels, in order
    std::vector<std::string> labelTexts(int axis) const;              // the labels VTK draws ("" = none)
    // The one of the axis' four parallel edges that carries its labels and title in the last render
    // (null: the axis is hidden).
    vtkAxisActor* drawnAxis(int axis);

private:
    enum class Texts { Titles, Labels };
    std::vector<QRectF> boxes(vtkRenderer* renderer, Texts texts, int onlyAxis);
    void applyLabels(int axis);
    int labelledTicks(int axis, int stride) const;
    bool labelled(int axis, int tick) const;
    bool canThin(int axis) const;  // by a coarser round stride
    int shownLabels(int axis) const;
    std::vector<int> strideChoices(int axis) const;

    AxisTicks ticks_[3];
    int stride_[3] = {1, 1, 1};
    bool thinnedAtCorner_[3] = {false, false, false};  // thinned where it met another axis' labels
    bool endsOnly_[3] = {false, false, false};
    int cornerEnd_[3] = {-1, -1, -1};  // the end label (0 first, 1 last) taken off a corner
    double scale_[3] = {1, 1, 1};
};

// The studio's 3D axes: outer-edge flying, light grid lines, readable fonts; callers set the titles
// and each axis' data (setAxisData).
vtkSmartPointer<StudioCubeAxes> makeStudioCubeAxes(vtkCamera* camera);

}  // namespace mavrisk::widgets
