#pragma once
// The VTK scene of the 3D path view, shared by the dock (PathView) and the report's offscreen pictures
// (renderPathPicture): waypoints with numbers, the reference, every comparison planner's path at the comparison time
// with a legend, the selected planner emphasised (optionally coloured by its margin to a fault's admissible set), the
// vehicle's frame at a time (arms and rotor discs, healthy / failed colours, scaled up), the simulated flight, cube
// axes in metres.
#include <vtkSmartPointer.h>
#include <Eigen/Core>
#include <QColor>
#include <QRect>
#include <QString>
#include <QStringList>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "core/analysis/faults.h"
#include "core/project/project.h"

class vtkActor;
class vtkActor2D;
class vtkBillboardTextActor3D;
class vtkCommand;
class vtkCubeAxesActor;
class vtkPolyData;
class vtkProp;
class vtkRenderer;
class vtkScalarBarActor;
class vtkTextActor;

namespace mavrisk::studio {
struct SimulationRun;
}  // namespace mavrisk::studio

namespace mavrisk::planning {
struct Branch;
}

namespace mavrisk::widgets {
class StudioCubeAxes;
}

namespace mavrisk::widgets {

class SceneBand;

struct PathSceneInput {
    const Project* project = nullptr;
    const studio::SimulationRun* simulation = nullptr;  // drawn dashed when given
    FaultCase fault;                                    // rotor colours; the margin colouring's admissible set
    QString selectedPlanner;                            // emphasised; carries the vehicle (empty: none)
    double time_s = 0;                                  // the vehicle's time along the selected plan
    bool showVehicle = true;
    bool colourByMargin = false;  // the selected path coloured by its signed distance to `fault`'s set
    // The airframe is drawn this many times its size; 0: a round factor that makes it about 8 % of the scene.
    double vehicleScale = 0;
    // The legend names every plan; otherwise (compact) the selected one and "N other plans".
    bool fullLegend = false;
    // A contingency branch (the Contingency map's clicked cell), drawn from its switch point in its own
    // colour with a legend entry; its clock starts at the switch. None: no branch drawn.
    const planning::Branch* branch = nullptr;
    QString branchLabel;  // the legend's text ("stop branch of M3 from 9.50 s")
};

class PathScene {
public:
    explicit PathScene(vtkRenderer* renderer);
    ~PathScene();
    PathScene(const PathScene&) = delete;
    PathScene& operator=(const PathScene&) = delete;

    // Everything from scratch (paths, legend, axes, vehicle).
    void rebuild(const PathSceneInput& input);
    // The vehicle and the legend line that names its time only (the time slider).
    void updateVehicle(const PathSceneInput& input);
    // Isometric camera fitted to the paths.
    void resetCamera();

    // --- What is drawn (tests, tooltips) ---
    int pathPointCount(const QString& planner) const;  // -1: no such path
    std::vector<Eigen::Vector3d> pathPoints(const QString& planner) const;
    QStringList plannersDrawn() const;
    int waypointCount() const { return waypointCount_; }
    int referencePointCount() const { return referencePoints_; }
    int simulatedPointCount() const { return simulatedPoints_; }
    // The drawn contingency branch's points (empty: none drawn); the first is its switch point.
    const std::vector<Eigen::Vector3d>& branchPoints() const { return branchPoints_; }
    std::optional<Eigen::Vector3d> vehiclePosition() const { return vehiclePosition_; }
    Eigen::Vector3d vehicleEuler() const { return vehicleEuler_; }  // [roll, pitch, yaw] [rad] drawn
    int rotorDiscCount() const { return static_cast<int>(rotorColours_.size()); }
    QColor rotorColour(int rotor) const;
    bool marginColoured() const { return marginColoured_; }
    // Signed distances [N, N m] of the selected path's samples to the fault's set (empty when not coloured).
    const std::vector<double>& margins() const { return margins_; }
    // The colour bar's title (names the wrench model of the margins; empty when not coloured).
    QString colourBarTitle() const { return marginColoured_ ? colourBarTitle_ : QString(); }
    QString title() const { return title_; }
    double vehicleScaleUsed() const { return vehicleScale_; }
    // The steady wind drawn as an arrow [m/s] (none: aerodynamics off or calm air) and its legend text.
    std::optional<Eigen::Vector3d> windShown() const { return wind_mps_; }
    QString windLabel() const { return windLabel_; }
    // Largest distance [m] between two planners' paths at the same sample (they overlap at this scale when small).
    double pathSpread_m() const { return pathSpread_m_; }

    // --- The 2D overlay as last drawn, in the render window's pixels (VTK display coordinates, y up) ---
    // The title has a band of its own above the 3D scene's viewport, so the cube axes (clipped to that
    // viewport) never run under it; the legend and the colour bar sit inside the scene's viewport.
    static constexpr int kLegendFontPx = 11;  // whatever the view's size
    QStringList legendTexts() const;
    int legendFontPx() const;  // the font size the legend's texts are drawn with
    QRect legendBox() const;   // empty: no legend
    // The legend folds to one line ("legend: N entries, click to show") where it would cover more than
    // kLegendFoldShare of the scene or, after a camera reset, an axis text that a few zoom steps do not
    // clear, unless the user chose; a click on it (PathView) flips the choice.
    static constexpr double kLegendFoldShare = 0.25;
    static constexpr int kLegendZoomSteps = 3;           // of 0.93 each
    bool legendFolded() const { return legendFolded_; }  // as last drawn
    void setLegendFolded(bool folded);                   // the user's choice, kept until clearLegendChoice
    void clearLegendChoice();                            // back to folding by size
    bool hasLegendChoice() const { return legendChoice_.has_value(); }
    QRect titleBox() const;   // the title's text
    QRect titleBand() const;  // the title's viewport
    QRect sceneViewport() const;
    QRect colourBarBox() const;          // bar, labels and title (empty when hidden)
    double colourBarTitleWidth() const;  // of the title as last drawn, centred over the box (0: hidden)
    // The colour bar's title and tick labels as last drawn, display pixels (empty: hidden).
    QRectF colourBarTitleBox() const;
    std::vector<QRectF> colourBarLabelBoxes() const;
    // After a render: thins or thickens the cube axes' tick labels to what fits (true: they changed,
    // render again to draw them).
    bool adaptAxisLabels();
    // After a render following resetCamera: zooms out a step when an axis title or tick label lies
    // outside the scene's viewport (true: render again).
    bool fitAxesTexts();
    StudioCubeAxes* axes() const { return axes_.Get(); }
    // A point of the scene projected to display coordinates (x, y up).
    Eigen::Vector2d toDisplay(const Eigen::Vector3d& p) const;

    static QColor healthyRotorColour() { return QColor(46, 160, 67); }
    static QColor failedRotorColour() { return QColor(215, 40, 40); }
    static QColor weakenedRotorColour() { return QColor(235, 160, 20); }
    static QColor plannerColour(int index);

private:
    void clear();
    void clearVehicle();
    void buildVehicle(const PathSceneInput& input);
    void buildLegend(const PathSceneInput& input);
    void buildWindArrow(const PathSceneInput& input, double extent);
    void add(vtkProp* prop, std::vector<vtkSmartPointer<vtkProp>>& list);
    // Before each render: the title band's height, the legend's rows and columns, the colour bar at the right.
    void layoutOverlay();
    friend class OverlayLayoutCommand;

    vtkRenderer* renderer_;
    std::vector<vtkSmartPointer<vtkProp>> props_, vehicleProps_;
    vtkSmartPointer<StudioCubeAxes> axes_;
    std::unique_ptr<SceneBand> band_;  // the title's viewport, above the scene's
    vtkSmartPointer<vtkCommand> layoutCommand_;
    unsigned long layoutTag_ = 0;
    struct LegendEntry {
        enum Symbol { Line, Dashed, Square, Colours } symbol;
        std::vector<QColor> colours;  // one; several for Colours (a line in segments)
        QString text;
    };
    std::vector<LegendEntry> legendEntries_;
    std::vector<vtkSmartPointer<vtkTextActor>> legendTexts_;
    vtkSmartPointer<vtkActor2D> legendSymbols_, legendBackground_, legendBorder_;
    vtkSmartPointer<vtkTextActor> legendFoldText_;  // the folded legend's one line
    std::optional<bool> legendChoice_;              // folded or not, as the user clicked; none: by size
    bool legendFolded_ = false;
    QRect legendBox_, sceneViewport_, colourBarBox_;
    int legendTextPx_ = 0;
    vtkSmartPointer<vtkScalarBarActor> colourBar_;

    std::map<QString, std::vector<Eigen::Vector3d>> paths_;
    std::vector<Eigen::Vector3d> branchPoints_;
    QString branchLabel_;
    QStringList order_;
    int waypointCount_ = 0, referencePoints_ = 0, simulatedPoints_ = 0;
    std::optional<Eigen::Vector3d> vehiclePosition_;
    Eigen::Vector3d vehicleEuler_ = Eigen::Vector3d::Zero();
    std::vector<QColor> rotorColours_;
    bool marginColoured_ = false;
    std::vector<double> margins_;
    QString title_;
    int fitRenders_ = 0;             // renders left to fit the axes' texts in after a camera reset
    int legendZoomsLeft_ = 0;        // of them, zoom steps to clear the open legend before it folds
    bool legendCoversAxes_ = false;  // it did not clear: folded until the next camera reset
    QString colourBarTitle_;
    QString referenceLabel_;
    std::optional<Eigen::Vector3d> wind_mps_;
    QString windLabel_;
    double bounds_[6] = {0, 1, 0, 1, 0, 1};
    double vehicleScale_ = 10, pathSpread_m_ = 0;
};

}  // namespace mavrisk::widgets
