#pragma once
// 3D view (VTK) of a section of the admissible set: tau_z = 0 by default (Fig. 6), coordinates
// (T, tau_x, tau_y), or any one wrench coordinate fixed at a value the user chooses (T = 30 N,
// tau_x = 0, ...): the healthy set translucent with a wireframe, the current fault's set solid, the
// hover point [m g, 0, 0, 0] marked when it lies in the section, cube axes labelled with units, the
// title and legend in a band above the scene (they never cover the sets), camera reset and standard
// views. A camera reset fits the axes' titles and tick labels inside the view too (it zooms out,
// render by render, until they are), and follows resizes until the user moves the camera.
// T and the torques differ by an order of magnitude, so each axis is scaled for display (the
// horizontal ones to unit length, the vertical one to 0.6); the axis labels show the true values.
#include <vtkSmartPointer.h>
#include <QWidget>
#include <memory>

#include "core/analysis/admissible_set.h"
#include "widgets/common/vtk_view.h"  // StudioCubeAxes (held in a smart pointer)

class QComboBox;
class QLabel;
class QLineEdit;
class vtkActor;
class vtkCommand;
class vtkPolyData;

namespace mavrisk::studio {
class Document;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

class SceneBand;

class AdmissibleSetView : public QWidget {
    Q_OBJECT
public:
    enum class StandardView { Isometric, AlongT, AlongTauX, AlongTauY };

    explicit AdmissibleSetView(studio::Document* document, QWidget* parent = nullptr);
    ~AdmissibleSetView() override;

    VtkView* vtkView() const { return view_; }
    SceneBand* band() const { return band_.get(); }       // the title and legend
    StudioCubeAxes* axes() const { return axes_.Get(); }  // for the positions of its texts
    // The standard view (isometric), framed: from any orientation the user turned it to.
    void resetCamera();
    void setStandardView(StandardView v);
    QImage grabImage();  // after the renders a pending fit of the axes' texts needs
    // Writes healthy and current-fault sections (tau_z = 0 and hover) as .vtp or .obj by suffix.
    void exportMeshes(const QString& path) const;
    // Display scale of the section's three coordinates used for the current scene.
    const double* displayScale() const { return scale_; }

    // The section shown: wrench coordinate `axis` (0 T, 1 tau_x, 2 tau_y, 3 tau_z) fixed at `value`
    // [N or N m]; the view shows the other three in order. Default tau_z = 0 (Fig. 6). Returns an
    // empty string, or why the section was refused (nothing changes then).
    QString setSection(int axis, double value);
    int sectionAxis() const { return sectionAxis_; }
    double sectionValue() const { return sectionValue_; }
    QString sectionName() const;  // "τz = 0 N m", "T = 30 N"
    // The meshes shown (coordinates: the free axes in order).
    const PolytopeMesh& shownHealthySection() const { return healthySection_; }
    const PolytopeMesh& shownFaultSection() const { return faultSection_; }

signals:
    void sectionChanged(const QString& name);  // another coordinate or value fixed (sectionName())

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void rebuildScene();
    void fitCamera();     // frames the scene in the current orientation
    void fitAxesTexts();  // after a render: zoom out when an axis title or label leaves the view

    studio::Document* document_;
    VtkView* view_;
    vtkSmartPointer<vtkActor> healthySurface_, healthyEdges_, faultSurface_, faultEdges_, hoverPoint_;
    vtkSmartPointer<StudioCubeAxes> axes_;
    std::unique_ptr<SceneBand> band_;
    vtkSmartPointer<vtkCommand> fitCommand_;
    unsigned long fitTag_ = 0;
    int fitRenders_ = 0;
    bool labelsPending_ = false;    // the last render changed the tick labels: not drawn yet            // renders left
                                    // to fit the axes' texts in after a camera reset
    bool userMovedCamera_ = false;  // since the last reset: then resizes keep the user's camera
    double scale_[3] = {1, 1, 1};
    int sectionAxis_ = 3;
    double sectionValue_ = 0;
    PolytopeMesh healthySection_, faultSection_;
    QComboBox* sectionAxisBox_ = nullptr;
    QLineEdit* sectionValueEdit_ = nullptr;
    QLabel* sectionUnit_ = nullptr;
    bool cameraInitialised_ = false;
};

}  // namespace mavrisk::widgets
