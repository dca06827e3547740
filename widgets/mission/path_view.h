#pragma once
// 3D path view (VTK): waypoints, reference, each planner's trajectory, the vehicle at the chosen time, margin
// colouring, the simulated flight.
#include <Eigen/Core>
#include <QImage>
#include <QPointF>
#include <QSize>
#include <QString>
#include <QWidget>
#include <memory>
#include <optional>

#include "core/analysis/faults.h"
#include "core/project/project.h"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QSlider;

namespace mavrisk::studio {
class Document;
struct SimulationRun;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

class PathScene;
class VtkView;

// Offscreen VTK picture (needs an X server / GL: run under xvfb-run) of the waypoints, the reference, every planner's
// path with a legend, and the simulated flight if given. With a simulation, its planner is emphasised and the
// vehicle is drawn at its first fault event with the rotors coloured by `fault`.
QImage renderPathPicture(const Project& project, const studio::SimulationRun* simulation, const FaultCase& fault,
                         const QSize& size);

// The same with every choice of the dock: emphasised planner, vehicle time, margin colouring.
struct PathPictureOptions {
    const studio::SimulationRun* simulation = nullptr;
    FaultCase fault;
    QString planner;             // emphasised; empty: none
    std::optional<double> time;  // vehicle on `planner` at this time [s]; none: no vehicle
    bool colourByMargin = false;
    bool fullLegend = false;  // the legend names every plan
};
QImage renderPathPicture(const Project& project, const PathPictureOptions& options, const QSize& size);

class PathView : public QWidget {
    Q_OBJECT
public:
    explicit PathView(studio::Document* document, QWidget* parent = nullptr);
    ~PathView() override;

    VtkView* vtkView() const { return view_; }
    QSlider* timeSlider() const { return slider_; }
    QCheckBox* marginCheckBox() const { return marginBox_; }
    QCheckBox* fullLegendCheckBox() const { return legendBox_; }
    QImage grabImage();
    void resetCamera();

    // What the scene holds (tests).
    const PathScene& scene() const { return *scene_; }
    int pathPointCount(const QString& planner) const;  // -1: not drawn
    std::optional<Eigen::Vector3d> vehiclePosition() const;
    QColor rotorColour(int rotor) const;
    // The slider's time [s] (its resolution: 0.01 s).
    double sliderTime() const;
    static constexpr double kSliderResolution_s = 0.01;

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void rebuild();
    void updateVehicle();
    void syncSlider();

    studio::Document* document_;
    VtkView* view_;
    std::unique_ptr<PathScene> scene_;
    QSlider* slider_;
    QLabel* timeLabel_;
    QCheckBox* marginBox_;
    QCheckBox* legendBox_;
    std::optional<QPointF> pressedAt_;  // a left press on the scene, to tell a click from a drag
    QLabel* status_;
    bool syncing_ = false;
    bool cameraInitialised_ = false;
    bool labelsPending_ = false;  // the last render changed the tick labels: not drawn yet
};

}  // namespace mavrisk::widgets
