#pragma once
// 3D view (VTK) of the admissible set's section tau_z = 0 (Fig. 6), coordinates (T, tau_x, tau_y):
// the healthy set translucent with a wireframe, the current fault's set solid, the hover point
// [m g, 0, 0] marked, cube axes labelled with units, a legend, camera reset and standard views.
// T and the torques differ by an order of magnitude, so each axis is scaled to a unit box for
// display; the axis labels show the true values.
#include <vtkSmartPointer.h>
#include <QWidget>

class vtkActor;
class vtkCubeAxesActor;
class vtkLegendBoxActor;
class vtkTextActor;
class vtkCaptionActor2D;
class vtkPolyData;

namespace mavrisk::widgets {

class Document;
class VtkView;

class AdmissibleSetView : public QWidget {
    Q_OBJECT
public:
    enum class StandardView { Isometric, AlongT, AlongTauX, AlongTauY };

    explicit AdmissibleSetView(Document* document, QWidget* parent = nullptr);
    ~AdmissibleSetView() override;

    VtkView* vtkView() const { return view_; }
    void resetCamera();
    void setStandardView(StandardView v);
    QImage grabImage();
    // Writes healthy and current-fault sections (tau_z = 0 and hover) as .vtp or .obj by suffix.
    void exportMeshes(const QString& path) const;
    // Display scale of (T, tau_x, tau_y) used for the current scene.
    const double* displayScale() const { return scale_; }

private:
    void rebuildScene();

    Document* document_;
    VtkView* view_;
    vtkSmartPointer<vtkActor> healthySurface_, healthyEdges_, faultSurface_, faultEdges_, hoverPoint_;
    vtkSmartPointer<vtkCubeAxesActor> axes_;
    vtkSmartPointer<vtkLegendBoxActor> legend_;
    vtkSmartPointer<vtkTextActor> title_;
    vtkSmartPointer<vtkCaptionActor2D> hoverCaption_;
    double scale_[3] = {1, 1, 1};
    bool cameraInitialised_ = false;
};

}  // namespace mavrisk::widgets
