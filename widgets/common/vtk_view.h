#pragma once
// A QOpenGLWidget hosting a vtkGenericOpenGLRenderWindow: Debian's VTK Qt module is built for Qt5,
// so the studio bridges VTK into Qt6 itself (STACK.md). VTK renders into the widget's framebuffer
// inside paintGL; mouse and wheel events drive a vtkGenericRenderWindowInteractor.
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <QOpenGLWidget>

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;
class vtkObject;
class vtkCubeAxesActor;
class vtkCamera;
class vtkLegendBoxActor;
class vtkCommand;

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

// The studio's 3D axes: outer-edge flying, light grid lines, readable fonts; callers set titles and
// label formats.
vtkSmartPointer<vtkCubeAxesActor> makeStudioCubeAxes(vtkCamera* camera);

// vtkLegendBoxActor scales its text to its box, and the box is given in viewport fractions: the
// text grows and shrinks with the dock. A pin keeps the box (and so the text) at a fixed size in
// pixels: `entries` rows of `fontPx` text, `longestChars` wide, its top-left corner at (left, top)
// in viewport fractions, recomputed before every render of the renderer.
class LegendSizePin {
public:
    LegendSizePin(vtkRenderer* renderer, vtkLegendBoxActor* legend);
    ~LegendSizePin();
    LegendSizePin(const LegendSizePin&) = delete;
    LegendSizePin& operator=(const LegendSizePin&) = delete;
    void set(double left, double top, int entries, int longestChars, int fontPx = 13);

private:
    vtkRenderer* renderer_;
    vtkSmartPointer<vtkCommand> command_;
    unsigned long tag_ = 0;
};

}  // namespace mavrisk::widgets
