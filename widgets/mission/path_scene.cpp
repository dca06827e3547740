#include "widgets/mission/path_scene.h"

#include <vtkActor.h>
#include <vtkArrowSource.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkCoordinate.h>
#include <vtkCubeAxesActor.h>
#include <vtkLookupTable.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRegularPolygonSource.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkScalarBarActorInternal.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkUnsignedCharArray.h>
#include <QStringList>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/analysis/admissible_set.h"
#include "core/planning/contingency.h"
#include "core/planning/flat_map.h"
#include "core/planning/mission_json.h"
#include "core/project/project.h"
#include "core/sim/simulation_json.h"
#include "studio/document.h"
#include "widgets/common/branch_colours.h"
#include "widgets/common/readiness_colours.h"
#include "widgets/common/scene_band.h"
#include "widgets/common/vtk_fonts.h"
#include "widgets/common/vtk_view.h"

namespace mavrisk::widgets {

namespace {

using planning::PlannerRun;

void setColour(vtkProperty* p, const QColor& c) { p->SetColor(c.redF(), c.greenF(), c.blueF()); }

vtkSmartPointer<vtkPolyData> polyline(const std::vector<Eigen::Vector3d>& pts) {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> points;
    for (const Eigen::Vector3d& p : pts) points->InsertNextPoint(p.x(), p.y(), p.z());
    vtkNew<vtkCellArray> lines;
    if (pts.size() >= 2) {
        lines->InsertNextCell(static_cast<vtkIdType>(pts.size()));
        for (vtkIdType i = 0; i < static_cast<vtkIdType>(pts.size()); ++i) lines->InsertCellPoint(i);
    }
    data->SetPoints(points);
    data->SetLines(lines);
    return data;
}

// Dashes of `dash` metres with gaps as long, along the polyline (VTK's OpenGL2 backend has no line stipple).
vtkSmartPointer<vtkPolyData> dashedPolyline(const std::vector<Eigen::Vector3d>& pts, double dash) {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    double s = 0;
    std::vector<vtkIdType> current;
    auto flush = [&] {
        if (current.size() >= 2) {
            lines->InsertNextCell(static_cast<vtkIdType>(current.size()));
            for (vtkIdType id : current) lines->InsertCellPoint(id);
        }
        current.clear();
    };
    for (std::size_t i = 0; i < pts.size(); ++i) {
        if (i > 0) s += (pts[i] - pts[i - 1]).norm();
        const bool on = static_cast<long long>(std::floor(s / dash)) % 2 == 0;
        if (on) {
            current.push_back(points->InsertNextPoint(pts[i].x(), pts[i].y(), pts[i].z()));
        } else {
            if (!current.empty()) current.push_back(points->InsertNextPoint(pts[i].x(), pts[i].y(), pts[i].z()));
            flush();
        }
    }
    flush();
    data->SetPoints(points);
    data->SetLines(lines);
    return data;
}

vtkSmartPointer<vtkActor> actorOf(vtkPolyData* data) {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(data);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    return actor;
}

std::vector<Eigen::Vector3d> pathOf(const PlannerRun& run) {
    std::vector<Eigen::Vector3d> pts;
    if (!run.plan.samples.empty()) {
        pts.reserve(run.plan.samples.size());
        for (const auto& s : run.plan.samples) pts.push_back(s.flat.q.head<3>());
    } else if (run.plan.trajectory) {
        const double T = run.plan.trajectory->duration();
        for (int k = 0; k <= 200; ++k) pts.push_back(run.plan.trajectory->evaluate(T * k / 200.0).q.head<3>());
    }
    return pts;
}

// The plan's flat outputs at t: the spline when stored, else linear between samples.
std::optional<FlatOutputSample> planStateAt(const PlannerRun& run, double t) {
    if (run.plan.trajectory) {
        const double T = run.plan.trajectory->duration();
        return run.plan.trajectory->evaluate(std::clamp(t, 0.0, T));
    }
    const auto& s = run.plan.samples;
    if (s.empty()) return std::nullopt;
    if (t <= s.front().t) return s.front().flat;
    if (t >= s.back().t) return s.back().flat;
    const auto it = std::upper_bound(s.begin(), s.end(), t, [](double v, const auto& x) { return v < x.t; });
    const auto& b = *it;
    const auto& a = *(it - 1);
    const double w = (t - a.t) / std::max(1e-12, b.t - a.t);
    FlatOutputSample out = a.flat;
    out.t = t;
    out.q = (1 - w) * a.flat.q + w * b.flat.q;
    out.dq = (1 - w) * a.flat.dq + w * b.flat.dq;
    out.d2q = (1 - w) * a.flat.d2q + w * b.flat.d2q;
    return out;
}

}  // namespace

// Calls PathScene::layoutOverlay at the start of each render of the scene's renderer (the window's size is known).
class OverlayLayoutCommand : public vtkCommand {
public:
    static OverlayLayoutCommand* New() { return new OverlayLayoutCommand; }
    void Execute(vtkObject*, unsigned long, void*) override {
        if (scene) scene->layoutOverlay();
    }
    PathScene* scene = nullptr;
};

// vtkScalarBarActor that tells where it drew its title (its text actor is protected).
class StudioScalarBar : public vtkScalarBarActor {
public:
    static StudioScalarBar* New();
    vtkTypeMacro(StudioScalarBar, vtkScalarBarActor)

        // Width in pixels of the title as last drawn (VTK centres it over the bar's box); 0 before a render.
        double titleWidth(vtkViewport* viewport) {
        if (!TitleActor || !GetTitle() || !*GetTitle()) return 0;
        double b[4] = {0, 0, 0, 0};
        TitleActor->GetBoundingBox(viewport, b);
        return b[1] - b[0];
    }
    // The boxes of the last layout, in viewport pixels: the title's as VTK laid it out, each label's
    // text box at its position.
    QRectF titleBox() {
        if (!GetTitle() || !*GetTitle()) return {};
        return QRectF(P->TitleBox.Posn[0], P->TitleBox.Posn[1], P->TitleBox.Size[0], P->TitleBox.Size[1]);
    }
    std::vector<QRectF> labelBoxes(vtkViewport* viewport) {
        std::vector<QRectF> out;
        for (vtkTextActor* label : P->TextActors) {
            double b[4] = {0, 0, 0, 0};
            label->GetBoundingBox(viewport, b);
            const double* at = label->GetPosition();
            out.emplace_back(QPointF(at[0] + b[0], at[1] + b[2]), QPointF(at[0] + b[1], at[1] + b[3]));
        }
        return out;
    }
};
vtkStandardNewMacro(StudioScalarBar);

QColor PathScene::plannerColour(int index) {
    // Tableau-like, without pure red (red means "fatal" in the margin colouring and the heat map).
    static const QColor palette[] = {QColor(31, 119, 180),  QColor(255, 127, 14), QColor(44, 160, 44),
                                     QColor(148, 103, 189), QColor(140, 86, 75),  QColor(227, 119, 194),
                                     QColor(127, 127, 127), QColor(188, 189, 34), QColor(23, 190, 207),
                                     QColor(60, 60, 150),   QColor(0, 110, 90),   QColor(170, 110, 0)};
    constexpr int n = sizeof(palette) / sizeof(palette[0]);
    return palette[((index % n) + n) % n];
}

PathScene::PathScene(vtkRenderer* renderer) : renderer_(renderer) {
    axes_ = makeStudioCubeAxes(renderer_->GetActiveCamera());
    axes_->SetXTitle("x [m]");
    axes_->SetYTitle("y [m]");
    axes_->SetZTitle("z [m]");
    axes_->SetLabelScaling(false, 0, 0, 0);
    // Smaller tick labels than the set view's: the path's box is narrow on screen (and labels that
    // would still touch are thinned after each render, adaptAxisLabels).
    axes_->SetScreenSize(8);
    renderer_->AddActor(axes_);

    // The legend: a translucent box, the symbols and one text actor per entry (laid out before each render).
    auto make2d = [this](vtkSmartPointer<vtkActor2D>& actor) {
        actor = vtkSmartPointer<vtkActor2D>::New();
        vtkNew<vtkPolyDataMapper2D> mapper;
        vtkNew<vtkCoordinate> coordinate;
        coordinate->SetCoordinateSystemToViewport();
        mapper->SetTransformCoordinate(coordinate);
        mapper->SetInputData(vtkSmartPointer<vtkPolyData>::New());
        actor->SetMapper(mapper);
        renderer_->AddViewProp(actor);
    };
    make2d(legendBackground_);
    legendBackground_->GetProperty()->SetColor(1, 1, 1);
    legendBackground_->GetProperty()->SetOpacity(0.85);
    make2d(legendBorder_);
    legendBorder_->GetProperty()->SetColor(0.55, 0.55, 0.55);
    legendBorder_->GetProperty()->SetLineWidth(1);
    make2d(legendSymbols_);
    legendSymbols_->GetProperty()->SetLineWidth(3);
    legendFoldText_ = vtkSmartPointer<vtkTextActor>::New();
    legendFoldText_->SetTextScaleModeToNone();
    useStudioFont(legendFoldText_->GetTextProperty());
    legendFoldText_->GetTextProperty()->SetFontSize(kLegendFontPx);
    legendFoldText_->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
    legendFoldText_->GetTextProperty()->SetJustificationToLeft();
    legendFoldText_->GetTextProperty()->SetVerticalJustificationToCentered();
    legendFoldText_->GetTextProperty()->ShadowOff();
    legendFoldText_->GetPositionCoordinate()->SetCoordinateSystemToViewport();
    legendFoldText_->VisibilityOff();
    renderer_->AddViewProp(legendFoldText_);

    // The title in a band of its own above the scene (same colour as the gradient's top), not interactive.
    band_ = std::make_unique<SceneBand>(renderer_, 14);

    colourBar_ = vtkSmartPointer<StudioScalarBar>::New();
    colourBar_->GetPositionCoordinate()->SetCoordinateSystemToViewport();
    colourBar_->GetPosition2Coordinate()->SetCoordinateSystemToViewport();
    colourBar_->SetNumberOfLabels(5);
    colourBar_->SetLabelFormat("%.2f");
    useStudioFont(colourBar_->GetTitleTextProperty());
    useStudioFont(colourBar_->GetLabelTextProperty());
    colourBar_->GetTitleTextProperty()->SetColor(0.1, 0.1, 0.1);
    colourBar_->GetTitleTextProperty()->SetFontSize(13);
    colourBar_->GetTitleTextProperty()->ItalicOff();
    colourBar_->GetTitleTextProperty()->BoldOff();
    colourBar_->GetTitleTextProperty()->ShadowOff();
    colourBar_->GetLabelTextProperty()->SetColor(0.1, 0.1, 0.1);
    colourBar_->GetLabelTextProperty()->ItalicOff();
    colourBar_->GetLabelTextProperty()->ShadowOff();
    colourBar_->GetLabelTextProperty()->SetFontSize(12);
    colourBar_->UnconstrainedFontSizeOn();
    colourBar_->SetVerticalTitleSeparation(8);  // the top tick's label reaches above the bar's end
    colourBar_->VisibilityOff();
    renderer_->AddViewProp(colourBar_);

    layoutCommand_ = vtkSmartPointer<OverlayLayoutCommand>::New();
    static_cast<OverlayLayoutCommand*>(layoutCommand_.Get())->scene = this;
    layoutTag_ = renderer_->AddObserver(vtkCommand::StartEvent, layoutCommand_);
}

PathScene::~PathScene() {
    renderer_->RemoveObserver(layoutTag_);
    clear();
    for (auto& t : legendTexts_) renderer_->RemoveViewProp(t);
    for (vtkProp* p : {static_cast<vtkProp*>(axes_.Get()), static_cast<vtkProp*>(legendBackground_.Get()),
                       static_cast<vtkProp*>(legendBorder_.Get()), static_cast<vtkProp*>(legendSymbols_.Get()),
                       static_cast<vtkProp*>(legendFoldText_.Get()), static_cast<vtkProp*>(colourBar_.Get())})
        renderer_->RemoveViewProp(p);
    band_.reset();
    renderer_->SetViewport(0, 0, 1, 1);
}

void PathScene::add(vtkProp* prop, std::vector<vtkSmartPointer<vtkProp>>& list) {
    renderer_->AddViewProp(prop);
    list.emplace_back(prop);
}

void PathScene::clearVehicle() {
    for (auto& p : vehicleProps_) renderer_->RemoveViewProp(p);
    vehicleProps_.clear();
    vehiclePosition_.reset();
    rotorColours_.clear();
}

void PathScene::clear() {
    for (auto& p : props_) renderer_->RemoveViewProp(p);
    props_.clear();
    clearVehicle();
    paths_.clear();
    order_.clear();
    waypointCount_ = referencePoints_ = simulatedPoints_ = 0;
    branchPoints_.clear();
    branchLabel_.clear();
    marginColoured_ = false;
    margins_.clear();
}

int PathScene::pathPointCount(const QString& planner) const {
    const auto it = paths_.find(planner);
    return it == paths_.end() ? -1 : static_cast<int>(it->second.size());
}

std::vector<Eigen::Vector3d> PathScene::pathPoints(const QString& planner) const {
    const auto it = paths_.find(planner);
    return it == paths_.end() ? std::vector<Eigen::Vector3d>{} : it->second;
}

QStringList PathScene::plannersDrawn() const { return order_; }

QColor PathScene::rotorColour(int rotor) const {
    if (rotor < 0 || rotor >= static_cast<int>(rotorColours_.size())) return {};
    return rotorColours_[static_cast<std::size_t>(rotor)];
}

void PathScene::rebuild(const PathSceneInput& input) {
    clear();
    if (!input.project) return;
    const Project& project = *input.project;
    const planning::MissionBlock mission = projectMission(project);
    const auto* design = project.design.get();

    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    auto extend = [&](const Eigen::Vector3d& p) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    };

    // Waypoints: black points with their numbers.
    std::vector<Eigen::Vector3d> waypoints;
    for (const auto& w : mission.mission.waypoints) waypoints.push_back(w.q.head<3>());
    waypointCount_ = static_cast<int>(waypoints.size());
    for (const auto& p : waypoints) extend(p);

    // Reference: the generating Viviani curve, else the waypoint polyline.
    std::vector<Eigen::Vector3d> reference;
    if (mission.generator) {
        const VivianiCurveParams& curve = mission.generator->curve;
        for (int k = 0; k <= 400; ++k) reference.push_back(vivianiPoint(curve, 4 * M_PI * k / 400.0));
        referenceLabel_ = QStringLiteral("reference: Viviani curve a = %1 m").arg(curve.radius_m, 0, 'g', 4);
    } else {
        reference = waypoints;
        referenceLabel_ = QStringLiteral("reference: waypoint polyline");
    }
    referencePoints_ = static_cast<int>(reference.size());
    for (const auto& p : reference) extend(p);

    // Paths.
    std::vector<std::pair<const PlannerRun*, int>> runs;
    if (design)
        for (std::size_t i = 0; i < design->result.atComparison.size(); ++i)
            runs.emplace_back(&design->result.atComparison[i], static_cast<int>(i));
    for (const auto& [run, index] : runs) {
        const QString name = QString::fromStdString(run->name);
        paths_[name] = pathOf(*run);
        order_ << name;
        for (const auto& p : paths_[name]) extend(p);
    }
    pathSpread_m_ = 0;
    for (const QString& a : order_)
        for (const QString& b : order_) {
            const auto &pa = paths_[a], &pb = paths_[b];
            if (a >= b || pa.size() != pb.size()) continue;
            for (std::size_t k = 0; k < pa.size(); ++k) pathSpread_m_ = std::max(pathSpread_m_, (pa[k] - pb[k]).norm());
        }
    std::vector<Eigen::Vector3d> flight;
    if (input.simulation) {
        const auto& samples = input.simulation->result.samples;
        const std::size_t stride = std::max<std::size_t>(1, samples.size() / 4000);
        for (std::size_t k = 0; k < samples.size(); k += stride) flight.push_back(samples[k].position_m);
        if (!samples.empty() && (samples.size() - 1) % stride != 0) flight.push_back(samples.back().position_m);
        simulatedPoints_ = static_cast<int>(flight.size());
        for (const auto& p : flight) extend(p);
    }
    // The branch, sampled along its own clock from the switch point (t = 0) to its end.
    if (input.branch && input.branch->plan.trajectory) {
        const Trajectory& b = *input.branch->plan.trajectory;
        const int n = 300;
        for (int k = 0; k <= n; ++k) branchPoints_.push_back(b.evaluate(b.duration() * k / n).q.head<3>());
        branchLabel_ = input.branchLabel;
        for (const auto& p : branchPoints_) extend(p);
    }
    if (!(lo.array() <= hi.array()).all()) {
        lo = Eigen::Vector3d::Zero();
        hi = Eigen::Vector3d::Ones();
    }
    const double extent = std::max(1.0, (hi - lo).maxCoeff());
    // The box: the paths' extent widened to whole tick steps (round labels at its ends).
    for (int k = 0; k < 3; ++k) axes_->setAxisData(k, lo[k], hi[k]);
    axes_->GetBounds(bounds_);
    vehicleScale_ = input.vehicleScale;
    if (!(vehicleScale_ > 0)) {
        double span = 0;
        for (const Rotor& r : project.airframe.rotors) span = std::max(span, 2 * r.position_m.head<2>().norm());
        const double wanted = span > 0 ? 0.08 * extent / span : 10;
        vehicleScale_ = 1;
        for (double f : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0})
            if (std::abs(std::log(f / wanted)) < std::abs(std::log(vehicleScale_ / wanted))) vehicleScale_ = f;
    }

    {
        auto data = polyline(reference);
        auto actor = actorOf(data);
        actor->GetProperty()->SetColor(0.45, 0.45, 0.45);
        actor->GetProperty()->SetLineWidth(1.5);
        actor->GetProperty()->LightingOff();
        add(actor, props_);
    }
    {
        auto data = vtkSmartPointer<vtkPolyData>::New();
        vtkNew<vtkPoints> points;
        vtkNew<vtkCellArray> verts;
        for (const auto& p : waypoints) {
            const vtkIdType id = points->InsertNextPoint(p.x(), p.y(), p.z());
            verts->InsertNextCell(1, &id);
        }
        data->SetPoints(points);
        data->SetVerts(verts);
        auto actor = actorOf(data);
        actor->GetProperty()->SetColor(0.05, 0.05, 0.05);
        actor->GetProperty()->SetPointSize(9);
        actor->GetProperty()->RenderPointsAsSpheresOn();
        add(actor, props_);
        for (std::size_t i = 0; i < waypoints.size(); ++i) {
            vtkNew<vtkBillboardTextActor3D> label;
            label->SetInput(std::to_string(i + 1).c_str());
            label->SetPosition(waypoints[i].x(), waypoints[i].y(), waypoints[i].z());
            label->SetDisplayOffset(6, 6);
            label->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
            label->GetTextProperty()->SetFontSize(12);
            label->GetTextProperty()->BoldOn();
            add(label, props_);
        }
    }

    // Each planner in its colour; the selected one thick (or coloured by its margin), the others thin and lighter.
    std::optional<AdmissibleSet> faultSet;
    vtkSmartPointer<vtkActor> selectedActor;
    for (const auto& [run, index] : runs) {
        const QString name = QString::fromStdString(run->name);
        const auto& pts = paths_[name];
        if (pts.size() < 2) continue;
        const bool selected = name == input.selectedPlanner;
        auto data = polyline(pts);
        auto actor = actorOf(data);
        setColour(actor->GetProperty(), plannerColour(index));
        actor->GetProperty()->LightingOff();
        if (selected) {
            // Under a simulated flight the plan stays a flat line, so the flight's wider dashes drawn after it win the
            // depth test (a tube would bulge towards the camera and hide them).
            actor->GetProperty()->SetLineWidth(input.simulation ? 3 : 5);
            actor->GetProperty()->SetRenderLinesAsTubes(input.simulation == nullptr);
            if (input.colourByMargin && pts.size() == run->plan.samples.size()) {
                if (!faultSet)
                    faultSet =
                        computeAdmissibleSet(project.airframe, input.fault.capacity(project.airframe.capacities()));
                margins_.clear();
                for (const auto& s : run->plan.samples) margins_.push_back(faultSet->signedDistance(s.wrench));
                double neg = 0, pos = 0;
                for (double v : margins_) {
                    neg = std::min(neg, v);
                    pos = std::max(pos, v);
                }
                const double negScale = neg < readiness::kNegativeThreshold ? -neg : 0, posScale = pos > 0 ? pos : 1;
                vtkNew<vtkUnsignedCharArray> colours;
                colours->SetNumberOfComponents(3);
                colours->SetName("margin colour");
                for (double v : margins_) {
                    const QColor c = readiness::marginColour(v, negScale, posScale);
                    const unsigned char rgb[3] = {static_cast<unsigned char>(c.red()),
                                                  static_cast<unsigned char>(c.green()),
                                                  static_cast<unsigned char>(c.blue())};
                    colours->InsertNextTypedTuple(rgb);
                }
                data->GetPointData()->SetScalars(colours);
                auto* mapper = vtkPolyDataMapper::SafeDownCast(actor->GetMapper());
                mapper->SetColorModeToDirectScalars();
                mapper->SetScalarModeToUsePointData();
                mapper->ScalarVisibilityOn();
                actor->GetProperty()->SetLineWidth(input.simulation ? 4 : 7);
                marginColoured_ = true;

                // The bar: a table sampled from the same two-slope map over [most negative, largest].
                const double barLo = negScale > 0 ? -negScale : 0, barHi = posScale;
                vtkNew<vtkLookupTable> lut;
                const int n = 256;
                lut->SetNumberOfTableValues(n);
                lut->SetRange(barLo, barHi);
                for (int i = 0; i < n; ++i) {
                    const double v = barLo + (barHi - barLo) * (i + 0.5) / n;
                    const QColor c = readiness::marginColour(v, negScale, posScale);
                    lut->SetTableValue(i, c.redF(), c.greenF(), c.blueF(), 1);
                }
                lut->Build();
                colourBar_->SetLookupTable(lut);
                // Short lines: the bar sits at the right edge and its title is not clipped there.
                // (The plan and the fault are named in the title above.) The margins are on the
                // plan's own wrench model (samples[].wrench), which the title names.
                colourBarTitle_ = QStringLiteral("margin,\n%1\nwrench [N, N m]\n%2")
                                      .arg(QLatin1String(planning::wrenchModelName(run->plan.wrenchModel)),
                                           QLatin1String(negScale > 0 ? "< 0: fatal" : "never < 0"));
                colourBar_->SetTitle(colourBarTitle_.toStdString().c_str());
            }
        } else {
            actor->GetProperty()->SetLineWidth(2);
            actor->GetProperty()->SetOpacity(input.selectedPlanner.isEmpty() ? 1.0 : 0.55);
        }
        if (selected)
            selectedActor = actor;
        else
            add(actor, props_);
    }
    if (selectedActor) add(selectedActor, props_);  // last: on top of the paths it coincides with
    colourBar_->SetVisibility(marginColoured_);

    if (!flight.empty()) {
        auto actor = actorOf(dashedPolyline(flight, extent / 90));
        actor->GetProperty()->SetColor(0.05, 0.05, 0.05);
        actor->GetProperty()->SetLineWidth(5);
        actor->GetProperty()->LightingOff();
        add(actor, props_);
        const auto& result = input.simulation->result;
        if (result.crashed) {  // where the flight ended, and why
            const Eigen::Vector3d& end = flight.back();
            auto marker = vtkSmartPointer<vtkPolyData>::New();
            vtkNew<vtkPoints> points;
            vtkNew<vtkCellArray> verts;
            const vtkIdType id = points->InsertNextPoint(end.x(), end.y(), end.z());
            verts->InsertNextCell(1, &id);
            marker->SetPoints(points);
            marker->SetVerts(verts);
            auto dot = actorOf(marker);
            dot->GetProperty()->SetColor(0.75, 0.05, 0.05);
            dot->GetProperty()->SetPointSize(16);
            dot->GetProperty()->RenderPointsAsSpheresOn();
            add(dot, props_);
            // Its time and reason are in the legend: as a label beside the point it ran over the x ticks.
        }
    }

    if (branchPoints_.size() >= 2) {
        const QColor c = branches::drawnBranchColour();
        auto actor = actorOf(polyline(branchPoints_));
        setColour(actor->GetProperty(), c);
        actor->GetProperty()->SetLineWidth(5);
        actor->GetProperty()->SetRenderLinesAsTubes(true);
        actor->GetProperty()->LightingOff();
        add(actor, props_);
        // The switch point and the branch's end (a stop's hold point).
        auto marker = vtkSmartPointer<vtkPolyData>::New();
        vtkNew<vtkPoints> points;
        vtkNew<vtkCellArray> verts;
        for (const Eigen::Vector3d& p : {branchPoints_.front(), branchPoints_.back()}) {
            const vtkIdType id = points->InsertNextPoint(p.x(), p.y(), p.z());
            verts->InsertNextCell(1, &id);
        }
        marker->SetPoints(points);
        marker->SetVerts(verts);
        auto dots = actorOf(marker);
        setColour(dots->GetProperty(), c.darker(130));
        dots->GetProperty()->SetPointSize(13);
        dots->GetProperty()->RenderPointsAsSpheresOn();
        add(dots, props_);
    }

    buildWindArrow(input, extent);

    QString title;
    if (!design) {
        // In the title's band: drawn in the scene, the hint ran over the waypoints and the axes.
        title = QStringLiteral(
                    "Mission: %1 waypoints, no planner comparison yet\n(run it in the Planner dock to "
                    "see the paths)")
                    .arg(waypointCount_);
    } else {
        // One short clause a line: a long line ran out of the view at the right.
        title = QStringLiteral("Planned paths at T = %1 s").arg(design->result.comparisonTime_s, 0, 'f', 2);
        if (!input.selectedPlanner.isEmpty()) title += QStringLiteral(", selected ") + input.selectedPlanner;
        title += QStringLiteral("; fault ") + QString::fromStdString(input.fault.name());
        if (order_.size() > 1)
            title +=
                QStringLiteral("\nthe planners' paths lie within %1 m of each other").arg(pathSpread_m_, 0, 'f', 2);
        if (input.simulation)
            title += QStringLiteral("\nsimulated flight of ") + input.simulation->planner + QStringLiteral(" (dashed)");
        if (!designIsCurrent(project)) title += QStringLiteral("\n(computed from other inputs: re-run the comparison)");
    }
    title_ = title;
    band_->setTitle(title);

    buildVehicle(input);
    buildLegend(input);
}

void PathScene::updateVehicle(const PathSceneInput& input) {
    clearVehicle();
    buildVehicle(input);
    buildLegend(input);
}

void PathScene::buildVehicle(const PathSceneInput& input) {
    if (!input.project || !input.showVehicle || !input.project->design || input.selectedPlanner.isEmpty()) return;
    const Project& project = *input.project;
    const PlannerRun* run = planning::findComparisonRun(project.design->result, input.selectedPlanner.toStdString());
    if (!run) return;
    const auto state = planStateAt(*run, input.time_s);
    if (!state) return;
    const Airframe& airframe = project.airframe;
    if (airframe.rotors.empty()) return;

    // Attitude of the plan: yaw from psi, roll and pitch from the flat mapping of eq. (26) (small angles from the
    // planned acceleration, as core/sim/controller.cpp references them).
    const double g = airframe.gravity_mps2 > 0 ? airframe.gravity_mps2 : 9.81;
    const double psi = state->q[3];
    const double ax = state->d2q[0], ay = state->d2q[1];
    const double roll = (std::sin(psi) * ax - std::cos(psi) * ay) / g;
    const double pitch = (std::cos(psi) * ax + std::sin(psi) * ay) / g;
    vehicleEuler_ = Eigen::Vector3d(roll, pitch, psi);
    vehiclePosition_ = state->q.head<3>();

    // Body frame R = Rz(psi) Ry(theta) Rx(phi), scaled up, at the plan's position.
    vtkNew<vtkTransform> pose;
    pose->PostMultiply();
    pose->Scale(vehicleScale_, vehicleScale_, vehicleScale_);
    pose->RotateX(roll * 180 / M_PI);
    pose->RotateY(pitch * 180 / M_PI);
    pose->RotateZ(psi * 180 / M_PI);
    pose->Translate(vehiclePosition_->x(), vehiclePosition_->y(), vehiclePosition_->z());

    double minArm = std::numeric_limits<double>::infinity(), minGap = minArm, maxArm = 0;
    for (std::size_t i = 0; i < airframe.rotors.size(); ++i) {
        const double arm = airframe.rotors[i].position_m.head<2>().norm();
        minArm = std::min(minArm, arm);
        maxArm = std::max(maxArm, arm);
        for (std::size_t j = i + 1; j < airframe.rotors.size(); ++j)
            minGap = std::min(minGap, (airframe.rotors[i].position_m - airframe.rotors[j].position_m).norm());
    }
    if (!std::isfinite(minGap)) minGap = 2 * std::max(0.1, maxArm);
    if (!(maxArm > 0)) maxArm = 0.25;
    const double discRadius = std::max(0.02, std::min(0.45 * minGap, 0.6 * std::max(minArm, 0.05)));

    // Arms and a nose line along body x.
    {
        auto data = vtkSmartPointer<vtkPolyData>::New();
        vtkNew<vtkPoints> points;
        vtkNew<vtkCellArray> lines;
        const vtkIdType centre = points->InsertNextPoint(0, 0, 0);
        for (const Rotor& r : airframe.rotors) {
            const vtkIdType ids[2] = {centre,
                                      points->InsertNextPoint(r.position_m.x(), r.position_m.y(), r.position_m.z())};
            lines->InsertNextCell(2, ids);
        }
        data->SetPoints(points);
        data->SetLines(lines);
        auto arms = actorOf(data);
        arms->SetUserTransform(pose);
        arms->GetProperty()->SetColor(0.15, 0.15, 0.15);
        arms->GetProperty()->SetLineWidth(4);
        arms->GetProperty()->LightingOff();
        add(arms, vehicleProps_);

        auto nose = actorOf(polyline({Eigen::Vector3d::Zero(), Eigen::Vector3d(1.3 * maxArm, 0, 0)}));
        nose->SetUserTransform(pose);
        nose->GetProperty()->SetColor(0.1, 0.1, 0.6);
        nose->GetProperty()->SetLineWidth(5);
        nose->GetProperty()->LightingOff();
        add(nose, vehicleProps_);

        vtkNew<vtkSphereSource> hub;
        hub->SetRadius(0.25 * discRadius);
        hub->Update();
        auto hubActor = actorOf(hub->GetOutput());
        hubActor->SetUserTransform(pose);
        hubActor->GetProperty()->SetColor(0.15, 0.15, 0.15);
        add(hubActor, vehicleProps_);
    }

    // Rotor discs, coloured by the fault: failed, weakened or healthy.
    const Eigen::VectorXd base = airframe.capacities();
    const Eigen::VectorXd capacity = input.fault.capacity(base);
    for (int i = 0; i < airframe.rotorCount(); ++i) {
        const Rotor& r = airframe.rotors[static_cast<std::size_t>(i)];
        vtkNew<vtkRegularPolygonSource> disc;
        disc->SetNumberOfSides(32);
        disc->SetRadius(discRadius);
        disc->SetCenter(r.position_m.x(), r.position_m.y(), r.position_m.z());
        const Eigen::Vector3d axis = r.axis.norm() > 0 ? r.axis.normalized() : Eigen::Vector3d::UnitZ();
        disc->SetNormal(axis.x(), axis.y(), axis.z());
        disc->GeneratePolygonOn();
        disc->GeneratePolylineOff();
        disc->Update();
        auto actor = actorOf(disc->GetOutput());
        actor->SetUserTransform(pose);
        const double c = i < capacity.size() ? capacity[i] : 1;
        const QColor colour =
            c <= 1e-9 ? failedRotorColour() : (c < 1 - 1e-9 ? weakenedRotorColour() : healthyRotorColour());
        setColour(actor->GetProperty(), colour);
        actor->GetProperty()->SetOpacity(0.9);
        actor->GetProperty()->SetAmbient(0.5);
        rotorColours_.push_back(colour);
        add(actor, vehicleProps_);
    }
}

// The steady wind of the flight shown (else of the simulation block, when its aerodynamics is on): an
// arrow along it above the middle of the box, 15 % of the scene per 5 m/s (at most a third).
void PathScene::buildWindArrow(const PathSceneInput& input, double extent) {
    wind_mps_.reset();
    windLabel_.clear();
    const sim::AerodynamicsSettings* air = nullptr;
    if (input.simulation)
        air = &input.simulation->result.settings.air;
    else if (input.project && input.project->simulation)
        air = &input.project->simulation->settings.air;
    if (!air || !air->enabled) return;
    const Eigen::Vector3d wind = air->wind_mps;
    const double speed = wind.norm();
    const bool turbulent = air->turbulence.enabled;
    if (!(speed > 1e-9) && !turbulent) return;
    wind_mps_ = wind;
    const double direction_deg = std::atan2(wind.y(), wind.x()) * 180 / M_PI;
    windLabel_ = speed > 1e-9 ? QStringLiteral("wind %1 m/s towards %2° from +x")
                                    .arg(speed, 0, 'f', 1)
                                    .arg(std::fmod(direction_deg + 360, 360), 0, 'f', 0)
                              : QStringLiteral("wind: calm");
    if (turbulent)
        windLabel_ += QStringLiteral(", %1 turbulence")
                          .arg(QLatin1String(sim::turbulenceIntensityName(air->turbulence.intensity)));
    if (!(speed > 1e-9)) return;
    const double length = std::min(extent / 3, 0.15 * extent * speed / 5);
    const Eigen::Vector3d d = wind / speed;
    const Eigen::Vector3d centre(0.5 * (bounds_[0] + bounds_[1]), 0.5 * (bounds_[2] + bounds_[3]), bounds_[5]);
    const Eigen::Vector3d start = centre - 0.5 * length * d;
    vtkNew<vtkArrowSource> arrow;  // along +x, length 1
    arrow->SetTipResolution(24);
    arrow->SetShaftResolution(24);
    arrow->SetShaftRadius(0.05);
    arrow->SetTipRadius(0.12);
    arrow->SetTipLength(0.25);
    arrow->Update();
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->DeepCopy(arrow->GetOutput());
    auto actor = actorOf(data);
    vtkNew<vtkTransform> t;
    t->Translate(start.x(), start.y(), start.z());
    const Eigen::Vector3d axis = Eigen::Vector3d::UnitX().cross(d);
    const double angle = std::atan2(axis.norm(), d.x()) * 180 / M_PI;
    if (axis.norm() > 1e-12)
        t->RotateWXYZ(angle, axis.x(), axis.y(), axis.z());
    else if (d.x() < 0)
        t->RotateZ(180);
    t->Scale(length, length, length);
    actor->SetUserTransform(t);
    actor->GetProperty()->SetColor(0.10, 0.45, 0.80);
    add(actor, props_);
    vtkNew<vtkBillboardTextActor3D> label;
    label->SetInput(windLabel_.toStdString().c_str());
    const Eigen::Vector3d tip = start + length * d;
    label->SetPosition(tip.x(), tip.y(), tip.z());
    label->SetDisplayOffset(8, 8);
    label->GetTextProperty()->SetColor(0.05, 0.30, 0.60);
    label->GetTextProperty()->SetFontSize(12);
    label->GetTextProperty()->BoldOn();
    add(label, props_);
}

void PathScene::buildLegend(const PathSceneInput& input) {
    std::vector<LegendEntry> entries;
    entries.push_back({LegendEntry::Square, {QColor(20, 20, 20)}, QStringLiteral("waypoints (numbered)")});
    entries.push_back({LegendEntry::Line, {QColor(100, 100, 100)}, referenceLabel_});
    const auto* design = input.project ? input.project->design.get() : nullptr;
    if (design) {
        // Compact: the selected plan by name, the others as one entry with their colours (they lie within a few
        // centimetres of each other at this scale); full: every plan.
        std::vector<QColor> others;
        int infeasible = 0;
        for (std::size_t i = 0; i < design->result.atComparison.size(); ++i) {
            const PlannerRun& r = design->result.atComparison[i];
            const QColor colour = plannerColour(static_cast<int>(i)).darker(115);
            const QString name = QString::fromStdString(r.name);
            const bool selected = name == input.selectedPlanner;
            if (!selected && !input.fullLegend) {
                others.push_back(colour);
                infeasible += !r.plan.feasible();
                continue;
            }
            QString text = name;
            // "RCP M1+M2+...+M8" would make the legend half the view wide.
            if (text.count(QLatin1Char('+')) > 2)
                text = text.left(text.indexOf(QLatin1Char('+')) + 1) + QStringLiteral("...") +
                       text.mid(text.lastIndexOf(QLatin1Char('+')));
            if (selected)
                text +=
                    marginColoured_ ? QStringLiteral(" (selected, coloured by margin)") : QStringLiteral(" (selected)");
            if (!r.plan.feasible()) text += QStringLiteral(", infeasible");
            entries.push_back({LegendEntry::Line, {colour}, text});
        }
        if (!others.empty()) {
            QString text = input.selectedPlanner.isEmpty() ? QStringLiteral("%1 plans").arg(others.size())
                                                           : QStringLiteral("%1 other plans").arg(others.size());
            if (infeasible > 0) text += QStringLiteral(" (%1 infeasible)").arg(infeasible);
            entries.push_back({LegendEntry::Colours, others, text});
        }
    }
    if (input.simulation && simulatedPoints_ > 0)
        entries.push_back({LegendEntry::Dashed,
                           {QColor(20, 20, 20)},
                           QStringLiteral("simulated flight of %1").arg(input.simulation->planner)});
    if (input.simulation && simulatedPoints_ > 0 && input.simulation->result.crashed) {
        const sim::SimulationResult& flown = input.simulation->result;
        double firstFault_s = std::numeric_limits<double>::infinity();
        for (const sim::FaultEvent& e : input.simulation->faults) firstFault_s = std::min(firstFault_s, e.time_s);
        // Before the fault it is not the fault's outcome but the plan's (the Simulation dock gives the reason).
        const bool beforeFault = !input.simulation->faults.empty() && flown.crashTime_s < firstFault_s;
        const QString when = QStringLiteral("crash at t = %1 s").arg(flown.crashTime_s, 0, 'f', 2);
        const QString text =
            beforeFault
                ? when + QStringLiteral(", before the fault")
                : when + QStringLiteral(" (%1)").arg(QString::fromLatin1(sim::crashReasonName(flown.crashReason)));
        entries.push_back({LegendEntry::Square, {QColor(191, 13, 13)}, text});
    }
    if (branchPoints_.size() >= 2)
        entries.push_back({LegendEntry::Line, {branches::drawnBranchColour()}, branchLabel_});
    if (!windLabel_.isEmpty()) entries.push_back({LegendEntry::Line, {QColor(26, 115, 204)}, windLabel_});
    if (vehiclePosition_)
        entries.push_back({LegendEntry::Square,
                           {QColor(30, 110, 45)},
                           QStringLiteral("vehicle x%1 at t = %2 s (red: failed rotor)")
                               .arg(vehicleScale_, 0, 'g', 4)
                               .arg(input.time_s, 0, 'f', 2)});

    for (auto& t : legendTexts_) renderer_->RemoveViewProp(t);
    legendTexts_.clear();
    for (const LegendEntry& e : entries) {
        auto text = vtkSmartPointer<vtkTextActor>::New();
        const QByteArray utf8 = vtkDrawableText(e.text).toUtf8();
        text->SetInput(utf8.constData());
        text->SetTextScaleModeToNone();
        vtkTextProperty* tp = text->GetTextProperty();
        useStudioFont(tp);
        tp->SetFontSize(kLegendFontPx);
        tp->SetColor(0.1, 0.1, 0.1);
        tp->SetJustificationToLeft();
        tp->SetVerticalJustificationToCentered();
        tp->ShadowOff();
        text->GetPositionCoordinate()->SetCoordinateSystemToViewport();
        renderer_->AddViewProp(text);
        legendTexts_.push_back(text);
    }
    legendEntries_ = std::move(entries);
}

bool PathScene::adaptAxisLabels() { return axes_->adaptLabelDensity(renderer_); }

bool PathScene::fitAxesTexts() {
    if (fitRenders_ <= 0) return false;
    --fitRenders_;
    // Every axis title and tick label of the last render inside the scene's viewport, or zoom out a step.
    // An open legend covers none of them either: a few more steps, then the legend folds (unless the user chose).
    const QRectF room = QRectF(sceneViewport_).adjusted(2, 2, -2, -2);
    const bool legendOpen = !legendFolded_ && !legendBox_.isEmpty();
    bool inside = true, clear = true;
    auto check = [&](const QRectF& t) {
        inside &= room.contains(t);
        if (legendOpen) clear &= !QRectF(legendBox_).intersects(t);
    };
    for (const QRectF& t : axes_->titleBoxes(renderer_)) check(t);
    for (const QRectF& l : axes_->labelBoxes(renderer_)) check(l);
    if ((inside && clear) || room.isEmpty()) {
        fitRenders_ = 0;
        return false;
    }
    if (inside && !clear) {
        if (legendChoice_) {  // the user opened it over the axes
            fitRenders_ = 0;
            return false;
        }
        if (legendZoomsLeft_ <= 0) {
            // Folded at the next layout, with the scene as large as before these steps.
            legendCoversAxes_ = true;
            renderer_->GetActiveCamera()->Zoom(std::pow(0.93, -kLegendZoomSteps));
            renderer_->ResetCameraClippingRange();
            return true;
        }
        --legendZoomsLeft_;
    }
    renderer_->GetActiveCamera()->Zoom(0.93);
    renderer_->ResetCameraClippingRange();
    return true;
}

void PathScene::layoutOverlay() {
    vtkRenderWindow* window = renderer_->GetRenderWindow();
    if (!window) return;
    const int W = window->GetSize()[0], H = window->GetSize()[1];
    if (W <= 0 || H <= 0) return;
    double bb[4] = {0, 0, 0, 0};

    // The title's band: as high as its lines (laid out here too, so the scene's height is known).
    band_->layout();
    sceneViewport_ = band_->sceneViewport();
    const int sceneH = sceneViewport_.height();

    // The legend at the scene's top-left, in columns when the rows would not fit the height.
    const int n = static_cast<int>(legendTexts_.size());
    const int pad = 5, symbolW = 20, gap = 5, rowH = kLegendFontPx + 5;
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines, polys;
    std::vector<QColor> lineColours, polyColours;
    auto boxData = vtkSmartPointer<vtkPolyData>::New(), borderData = vtkSmartPointer<vtkPolyData>::New();
    legendBox_ = QRect();
    legendTextPx_ = 0;
    legendFolded_ = false;
    legendFoldText_->VisibilityOff();
    if (n > 0) {
        const int fit = std::max(1, (sceneH - 12 - 2 * pad) / rowH);
        const int cols = (n + fit - 1) / fit, rows = (n + cols - 1) / cols;
        std::vector<int> widths(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
            legendTexts_[static_cast<std::size_t>(i)]->GetBoundingBox(renderer_, bb);
            widths[static_cast<std::size_t>(i)] = static_cast<int>(std::ceil(bb[1] - bb[0]));
            legendTextPx_ = std::max(legendTextPx_, static_cast<int>(std::ceil(bb[3] - bb[2])));
        }
        std::vector<int> colX(static_cast<std::size_t>(cols) + 1, 0);
        for (int c = 0; c < cols; ++c) {
            int widest = 0;
            for (int i = c * rows; i < std::min(n, (c + 1) * rows); ++i)
                widest = std::max(widest, widths[static_cast<std::size_t>(i)]);
            colX[static_cast<std::size_t>(c) + 1] =
                colX[static_cast<std::size_t>(c)] + symbolW + gap + widest + 3 * gap;
        }
        const int left = 6, top = sceneH - 6;
        const int boxW = colX.back() - 3 * gap + 2 * pad, boxH = rows * rowH + 2 * pad;
        legendBox_ = QRect(left, top - boxH, boxW, boxH);
        const double sceneArea = static_cast<double>(sceneViewport_.width()) * sceneH;
        legendFolded_ = legendChoice_.value_or(legendCoversAxes_ ||
                                               static_cast<double>(boxW) * boxH > kLegendFoldShare * sceneArea);
        for (auto& t : legendTexts_) t->SetVisibility(!legendFolded_);
        legendFoldText_->SetVisibility(legendFolded_);
        if (legendFolded_) {
            const QByteArray line = QStringLiteral("legend (%1 entries): click to show").arg(n).toUtf8();
            legendFoldText_->SetInput(line.constData());
            legendFoldText_->GetBoundingBox(renderer_, bb);
            const int textW = static_cast<int>(std::ceil(bb[1] - bb[0]));
            legendFoldText_->GetPositionCoordinate()->SetValue(left + pad, top - pad - rowH / 2.0);
            legendBox_ = QRect(left, top - rowH - 2 * pad, textW + 2 * pad, rowH + 2 * pad);
        }
        auto segment = [&](double x0, double x1, double y, const QColor& c) {
            const vtkIdType ids[2] = {points->InsertNextPoint(x0, y, 0), points->InsertNextPoint(x1, y, 0)};
            lines->InsertNextCell(2, ids);
            lineColours.push_back(c);
        };
        for (int i = 0; i < n && !legendFolded_; ++i) {
            const LegendEntry& e = legendEntries_[static_cast<std::size_t>(i)];
            const int c = i / rows, r = i % rows;
            const double x = left + pad + colX[static_cast<std::size_t>(c)];
            const double y = top - pad - r * rowH - rowH / 2.0;
            legendTexts_[static_cast<std::size_t>(i)]->GetPositionCoordinate()->SetValue(x + symbolW + gap, y);
            switch (e.symbol) {
                case LegendEntry::Line:
                    segment(x, x + symbolW, y, e.colours.front());
                    break;
                case LegendEntry::Dashed:
                    for (int k = 0; k < 3; ++k) segment(x + k * 7.5, x + k * 7.5 + 5, y, e.colours.front());
                    break;
                case LegendEntry::Colours: {
                    const double w = static_cast<double>(symbolW) / static_cast<double>(e.colours.size());
                    for (std::size_t k = 0; k < e.colours.size(); ++k)
                        segment(x + k * w, x + (k + 1) * w, y, e.colours[k]);
                    break;
                }
                case LegendEntry::Square: {
                    const double h = kLegendFontPx * 0.35;
                    const vtkIdType ids[4] = {points->InsertNextPoint(x + symbolW / 2.0 - h, y - h, 0),
                                              points->InsertNextPoint(x + symbolW / 2.0 + h, y - h, 0),
                                              points->InsertNextPoint(x + symbolW / 2.0 + h, y + h, 0),
                                              points->InsertNextPoint(x + symbolW / 2.0 - h, y + h, 0)};
                    polys->InsertNextCell(4, ids);
                    polyColours.push_back(e.colours.front());
                    break;
                }
            }
        }
        // Box and border.
        vtkNew<vtkPoints> corners;
        const double x0 = legendBox_.left(), x1 = legendBox_.left() + legendBox_.width(),
                     y0 = top - legendBox_.height(), y1 = top;
        const vtkIdType c[5] = {corners->InsertNextPoint(x0, y0, 0), corners->InsertNextPoint(x1, y0, 0),
                                corners->InsertNextPoint(x1, y1, 0), corners->InsertNextPoint(x0, y1, 0), 0};
        vtkNew<vtkCellArray> quad, outline;
        quad->InsertNextCell(4, c);
        outline->InsertNextCell(5, c);
        boxData->SetPoints(corners);
        boxData->SetPolys(quad);
        borderData->SetPoints(corners);
        borderData->SetLines(outline);
    }
    auto symbolData = vtkSmartPointer<vtkPolyData>::New();
    symbolData->SetPoints(points);
    symbolData->SetLines(lines);
    symbolData->SetPolys(polys);
    vtkNew<vtkUnsignedCharArray> colours;  // cells: the lines first, then the polygons
    colours->SetNumberOfComponents(3);
    for (const auto* list : {&lineColours, &polyColours})
        for (const QColor& q : *list) {
            const unsigned char rgb[3] = {static_cast<unsigned char>(q.red()), static_cast<unsigned char>(q.green()),
                                          static_cast<unsigned char>(q.blue())};
            colours->InsertNextTypedTuple(rgb);
        }
    symbolData->GetCellData()->SetScalars(colours);
    static_cast<vtkPolyDataMapper2D*>(legendSymbols_->GetMapper())->SetInputData(symbolData);
    static_cast<vtkPolyDataMapper2D*>(legendSymbols_->GetMapper())->SetScalarModeToUseCellData();
    static_cast<vtkPolyDataMapper2D*>(legendBackground_->GetMapper())->SetInputData(boxData);
    static_cast<vtkPolyDataMapper2D*>(legendBorder_->GetMapper())->SetInputData(borderData);

    // The colour bar at the scene's right edge, its title's lines short enough for its box.
    colourBarBox_ = QRect();
    if (colourBar_->GetVisibility()) {
        // 112 px: the title's longest line ("wrench [N, N m]") at 13 px ("margin, linearised" ran over).
        const int boxW = 112, boxH = std::max(60, static_cast<int>(0.62 * sceneH));
        const int x = W - boxW - 6, y = static_cast<int>(0.08 * sceneH);
        colourBar_->GetPositionCoordinate()->SetValue(x, y);
        colourBar_->GetPosition2Coordinate()->SetValue(boxW, boxH);
        colourBarBox_ = QRect(x, y, boxW, boxH);
    }
}

void PathScene::setLegendFolded(bool folded) { legendChoice_ = folded; }
void PathScene::clearLegendChoice() { legendChoice_.reset(); }

QStringList PathScene::legendTexts() const {
    QStringList out;
    for (const LegendEntry& e : legendEntries_) out << e.text;
    return out;
}
int PathScene::legendFontPx() const { return legendTextPx_; }
QRect PathScene::legendBox() const { return legendBox_; }
QRect PathScene::titleBox() const { return band_->titleBox(); }
QRect PathScene::titleBand() const { return band_->band(); }
QRect PathScene::sceneViewport() const { return sceneViewport_; }
QRect PathScene::colourBarBox() const { return colourBarBox_; }
QRectF PathScene::colourBarTitleBox() const {
    return colourBar_->GetVisibility() ? static_cast<StudioScalarBar*>(colourBar_.Get())->titleBox() : QRectF();
}
std::vector<QRectF> PathScene::colourBarLabelBoxes() const {
    if (!colourBar_->GetVisibility()) return {};
    return static_cast<StudioScalarBar*>(colourBar_.Get())->labelBoxes(renderer_);
}
double PathScene::colourBarTitleWidth() const {
    return colourBar_->GetVisibility() ? static_cast<StudioScalarBar*>(colourBar_.Get())->titleWidth(renderer_) : 0.0;
}

Eigen::Vector2d PathScene::toDisplay(const Eigen::Vector3d& p) const {
    renderer_->SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
    renderer_->WorldToDisplay();
    const double* d = renderer_->GetDisplayPoint();
    return Eigen::Vector2d(d[0], d[1]);
}

void PathScene::resetCamera() {
    vtkCamera* camera = renderer_->GetActiveCamera();
    const double cx = (bounds_[0] + bounds_[1]) / 2, cy = (bounds_[2] + bounds_[3]) / 2,
                 cz = (bounds_[4] + bounds_[5]) / 2;
    camera->SetFocalPoint(cx, cy, cz);
    camera->SetPosition(cx - 1.0, cy - 1.6, cz + 0.9);
    camera->SetViewUp(0, 0, 1);
    renderer_->ResetCamera(bounds_);
    // Leave the top-left corner to the legend: the scene a little smaller, right of centre. (The title has a band of
    // its own above the scene's viewport.)
    // (The box is widened to whole tick steps: centred vertically, the x axis' title stays in view.)
    camera->SetWindowCenter(-0.27, 0.0);  // > 0 moves the scene down
    camera->Zoom(0.8);
    renderer_->ResetCameraClippingRange();
    fitRenders_ = 10;  // the next renders zoom out until the axes' texts are in view (fitAxesTexts)
    legendZoomsLeft_ = kLegendZoomSteps;
    legendCoversAxes_ = false;
}

}  // namespace mavrisk::widgets
