#pragma once
// A QOpenGLWidget hosting a vtkGenericOpenGLRenderWindow: Debian's VTK Qt module is built for Qt5,
// so the studio bridges VTK into Qt6 itself (STACK.md). VTK renders into the widget's framebuffer
// inside paintGL; mouse and wheel events drive a vtkGenericRenderWindowInteractor.
#include <vtkCubeAxesActor.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <QOpenGLWidget>
#include <QRectF>
#include <vector>

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;
class vtkObject;
class vtkCamera;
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

// vtkCubeAxesActor that tells where it drew its texts: display-pixel boxes (origin bottom-left) of
// the axis titles and tick labels of the axes drawn in the last render of `renderer`.
class StudioCubeAxes : public vtkCubeAxesActor {
public:
    static StudioCubeAxes* New();
    vtkTypeMacro(StudioCubeAxes, vtkCubeAxesActor) std::vector<QRectF> titleBoxes(vtkRenderer* renderer);
    std::vector<QRectF> labelBoxes(vtkRenderer* renderer);

private:
    std::vector<QRectF> boxes(vtkRenderer* renderer, bool titles);
};

// The studio's 3D axes: outer-edge flying, light grid lines, readable fonts; callers set titles and
// label formats.
vtkSmartPointer<StudioCubeAxes> makeStudioCubeAxes(vtkCamera* camera);

}  // namespace mavrisk::widgets
