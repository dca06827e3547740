#pragma once
// The open project: owns the Project, the undo stack, the current fault case and the latest
// analysis. Views read it and change it only through the edit methods below, each of which pushes
// one undoable command (drags merge into one). Analysis re-runs in a background job after each
// change; results arrive by signal on the GUI thread.
#include <QObject>
#include <QString>
#include <QUndoStack>
#include <memory>

#include "core/analysis/admissible_set.h"
#include "core/analysis/controllability.h"
#include "core/analysis/faults.h"
#include "core/planning/contingency.h"
#include "core/project/contingency_settings.h"
#include "core/project/project.h"
#include "core/sim/simulation.h"
#include "studio/messages.h"

namespace mavrisk::studio {

template <class T>
class BackgroundJob;
template <class T>
struct JobOutcome;
struct FaultTableResult;
struct SectionResult;
}  // namespace mavrisk::studio

namespace mavrisk {
struct StoredContingency;  // core/project/contingency_store.h
}

namespace mavrisk::studio {

// Everything the fault views show for one airframe state.
struct FaultTableResult {
    Airframe airframe;  // the state that was analysed
    int maxOrder = 2;
    WrenchModel wrench = WrenchModel::Planar4D;  // the model it was analysed with
    FaultTable table;
    double elapsed_ms = 0;
};

struct SectionResult {
    Airframe airframe;
    FaultCase fault;
    // Under 6d the meshes are sections of the 6-D sets with F_x = F_y = 0 (docs/wrench-6d.md) and `hover` is
    // the 6-D analysis; healthySet / faultSet stay the 4-D sets.
    WrenchModel wrench = WrenchModel::Planar4D;
    AdmissibleSet healthySet, faultSet;
    PolytopeMesh healthyYawFree, faultYawFree;  // tau_z = 0, coordinates (T, tau_x, tau_y)
    PolytopeMesh healthyHover, faultHover;      // T = m g, tau_z = 0, coordinates (tau_x, tau_y)
    double hoverThrust_N = 0;
    HoverAnalysis hover;  // the current fault's class, margin and weak directions
};

// A closed-loop flight of one planner's plan (its result is not saved with the project; the
// settings and fault events it was flown with are, in the simulation block).
struct SimulationRun {
    QString planner;  // the planner run whose plan was flown ("RIP", "RCP M1", ...)
    std::vector<sim::FaultEvent> faults;
    sim::SimulationResult result;
};

class Document : public QObject {
    Q_OBJECT
public:
    explicit Document(QObject* parent = nullptr);
    ~Document() override;

    const Project& project() const { return project_; }
    const Airframe& airframe() const { return project_.airframe; }
    QUndoStack* undoStack() { return &undoStack_; }
    QString filePath() const { return filePath_; }
    QString displayName() const;  // project name, or the file name
    bool isModified() const { return !undoStack_.isClean(); }

    // Replacing the project clears the undo history. Throws the loader's FileError/ValidationError
    // and leaves the document untouched when the file is bad.
    void openFile(const QString& path);
    void saveAs(const QString& path);  // atomic (core saveProject); marks the stack clean
    void newProject(const Project& project);
    // A project recovered after a crash: shown with `path` as its file (empty: untitled) and marked
    // modified, so nothing is written until the user saves.
    void recoverProject(const Project& project, const QString& path);

    // --- Edits: each one undoable command; an invalid result is refused and nothing is changed ---
    // The result says which: accepted, or refused with the field and message (also emitted as
    // editRejected).
    EditResult editAirframe(const Airframe& after, const QString& text);
    EditResult editProject(const Project& after, const QString& text);
    // `dragId` > 0 merges all moves of one drag gesture into one command.
    EditResult moveRotor(int rotor, const Eigen::Vector3d& position_m, int dragId = 0);
    EditResult flipSpin(int rotor);
    EditResult setRotorCapacity(int rotor, double capacity);
    EditResult editRotor(int rotor, const Rotor& after, const QString& text);
    EditResult addRotor(const Rotor& rotor);
    EditResult removeRotor(int rotor);
    EditResult applySymmetricFrame(const SymmetricFrameSpec& spec);
    // Mission and planner blocks (validated: mission.waypoints[2].q[1] ... in the message).
    EditResult editMission(const planning::MissionBlock& mission, const QString& text);
    EditResult editPlanner(const planning::PlannerBlock& planner, const QString& text);
    // The simulation block: the Simulation dock's controller settings and fault events (saved with
    // the project, flown by `mavrisk simulate --plan` too). Validated like the file's block.
    EditResult editSimulation(const sim::SimulationSetup& simulation, const QString& text);
    // The planner comparison is part of the project: storing or clearing it is undoable.
    EditResult setDesign(std::shared_ptr<const planning::StoredDesign> design, const QString& text);
    EditResult clearDesign();
    // The hover analysis's wrench model (the project's analysis block): undoable like every project edit.
    WrenchModel wrenchModel() const { return projectWrenchModel(project_); }
    EditResult setWrenchModel(WrenchModel model);
    // The fault campaign stored in the project (core/project/campaign_json.h); undoable like the design.
    EditResult setCampaign(std::shared_ptr<const campaign::StoredCampaign> campaign, const QString& text);
    EditResult clearCampaign();
    // The contingency trees stored in the project (results.contingency, core/project/contingency_store.h);
    // undoable like the design and the campaign.
    EditResult setContingency(std::shared_ptr<const StoredContingency> contingency, const QString& text);
    EditResult clearContingency();
    // How the Simulation dock's flights use contingency (off, the stored tree, online branches): one
    // undoable edit of the document per change, like the dock's other settings. Not a block of the
    // project file (`mavrisk simulate` takes it as --contingency), so a project opens with it off.
    ContingencyMode simulationContingency() const { return simulationContingency_; }
    EditResult setSimulationContingency(ContingencyMode mode);
    // Called by its command only.
    void applySimulationContingency(ContingencyMode mode);
    // The Campaign dock's wind dimensions (the project's campaign block; none: no wind sweep).
    EditResult editCampaignWind(const std::optional<campaign::WindSweep>& wind, const QString& text = {});
    // The project's mission, or the paper's Viviani mission when it has none (what the planner runs).
    planning::MissionBlock missionOrDefault() const;
    planning::PlannerBlock plannerOrDefault() const;
    int newDragId() { return ++lastDragId_; }

    // Called by commands only: installs a state without touching the undo stack.
    void applyProjectState(const Project& state);

    // --- Analysis view state (not undoable: it is how one looks, not what the project is) ---
    int maxFaultOrder() const { return maxFaultOrder_; }
    void setMaxFaultOrder(int order);
    const FaultCase& currentFault() const { return currentFault_; }
    void setCurrentFault(const FaultCase& fault);
    // Rotors (0-based) failed or weakened in the current fault case.
    bool isRotorFailedInCurrentFault(int rotor) const;

    // Time along the plans [s] (the 3D path view's slider, the readiness map's column) and the
    // planner run selected for the path view and the simulation (empty: none).
    double currentTime() const { return currentTime_s_; }
    void setCurrentTime(double t_s);
    QString selectedPlanner() const { return selectedPlanner_; }
    void setSelectedPlanner(const QString& name);
    // The stored comparison run of the selected planner, or nullptr.
    const planning::PlannerRun* selectedPlannerRun() const;
    // True when the stored design was computed from the current airframe, mission and planner.
    bool designIsCurrent() const { return mavrisk::designIsCurrent(project_); }
    // True when the stored campaign was flown on the current airframe, mission, planner,
    // simulation block and stored design.
    bool campaignIsCurrent() const;
    // True when the stored contingency trees were planned from the current inputs and stored design.
    bool contingencyIsCurrent() const;

    // The branch drawn in the 3D path view: a cell of the stored tree of `planner` (index into its
    // cells). View state, not undoable; cleared when the stored trees no longer hold it.
    void setShownBranch(const QString& planner, int cell);
    void clearShownBranch();
    QString shownBranchPlanner() const { return shownBranchPlanner_; }
    int shownBranchCellIndex() const { return shownBranchCell_; }
    // The shown cell (with its branch), or nullptr when none is shown.
    const planning::ContingencyCell* shownBranchCell() const;

    const std::shared_ptr<const SimulationRun>& simulation() const { return simulation_; }
    void setSimulation(std::shared_ptr<const SimulationRun> run);

    const std::shared_ptr<const FaultTableResult>& faultTable() const { return faultTable_; }
    const std::shared_ptr<const SectionResult>& sections() const { return sections_; }
    // True when both results describe the current airframe, order and fault.
    bool analysisIsCurrent() const;
    QString lastAnalysisError() const { return lastAnalysisError_; }

signals:
    void projectChanged();   // any change of name or airframe (edit, undo, redo, open, new)
    void projectReplaced();  // a different project was opened or created
    void filePathChanged();
    void modifiedChanged(bool modified);
    void currentFaultChanged();
    void missionChanged();                // the mission block changed (edit, undo, open)
    void plannerSettingsChanged();        // the planner block changed
    void simulationSettingsChanged();     // the simulation block changed
    void designChanged();                 // the stored planner comparison was set, cleared or restored
    void wrenchModelChanged();            // the analysis block's wrench model changed (edit, undo, open)
    void campaignChanged();               // the stored fault campaign was set, cleared or restored
    void contingencyChanged();            // the stored contingency trees were set, cleared or restored
    void simulationContingencyChanged();  // the Simulation dock's contingency choice changed
    void shownBranchChanged();            // the branch drawn in the path view changed
    void currentTimeChanged(double t_s);
    void selectedPlannerChanged(const QString& name);
    void simulationChanged();
    void maxFaultOrderChanged(int order);
    void faultTableUpdated();
    void sectionsUpdated();
    void analysisBusyChanged(bool busy);
    void analysisFailed(const QString& message);
    // An edit was refused: by the document's validation, or by a panel's own check of what was
    // typed (the panels emit it too, so every refusal reaches the window the same way).
    void editRejected(const mavrisk::studio::EditError& error);

private:
    EditResult push(const Project& after, const QString& text, int mergeKey = 0);
    EditResult refuseMissingRotor(int rotor);
    void scheduleFaultTable();
    void scheduleSections();
    void replaceProject(const Project& project, const QString& path);
    void onFaultTableJob(const JobOutcome<std::shared_ptr<const FaultTableResult>>& outcome);
    void onSectionJob(const JobOutcome<std::shared_ptr<const SectionResult>>& outcome);

    Project project_;
    QString filePath_;
    QUndoStack undoStack_;
    int maxFaultOrder_ = 2;
    FaultCase currentFault_;
    int lastDragId_ = 0;
    double currentTime_s_ = 0;
    QString selectedPlanner_;
    ContingencyMode simulationContingency_ = ContingencyMode::Off;
    QString shownBranchPlanner_;
    int shownBranchCell_ = -1;
    std::shared_ptr<const SimulationRun> simulation_;
    std::shared_ptr<const FaultTableResult> faultTable_;
    std::shared_ptr<const SectionResult> sections_;
    QString lastAnalysisError_;
    BackgroundJob<std::shared_ptr<const FaultTableResult>>* tableJob_;
    BackgroundJob<std::shared_ptr<const SectionResult>>* sectionJob_;
};

}  // namespace mavrisk::studio
