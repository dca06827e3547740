#include "studio/document.h"
#include "studio/messages.h"

#include <QFileInfo>
#include <algorithm>
#include <cmath>

#include "core/base/errors.h"
#include "core/planning/mission_json.h"
#include "core/project/campaign_json.h"
#include "core/project/contingency_store.h"
#include "studio/background_job.h"
#include "studio/commands.h"

namespace mavrisk::studio {

Document::Document(QObject* parent)
    : QObject(parent),
      tableJob_(new BackgroundJob<std::shared_ptr<const FaultTableResult>>(this)),
      sectionJob_(new BackgroundJob<std::shared_ptr<const SectionResult>>(this)) {
    connect(&undoStack_, &QUndoStack::cleanChanged, this, [this](bool clean) { emit modifiedChanged(!clean); });
    tableJob_->setOnFinished([this](const auto& outcome) { onFaultTableJob(outcome); });
    sectionJob_->setOnFinished([this](const auto& outcome) { onSectionJob(outcome); });
    auto busy = [this](bool) { emit analysisBusyChanged(tableJob_->isBusy() || sectionJob_->isBusy()); };
    connect(tableJob_, &JobSignals::busyChanged, this, busy);
    connect(sectionJob_, &JobSignals::busyChanged, this, busy);
}

Document::~Document() {
    // Jobs hold snapshots only, but wait for them before members go away.
    tableJob_->cancelAndWait();
    sectionJob_->cancelAndWait();
    undoStack_.disconnect(this);
}

QString Document::displayName() const {
    if (!project_.name.empty()) return QString::fromStdString(project_.name);
    if (!filePath_.isEmpty()) return QFileInfo(filePath_).completeBaseName();
    return tr("Untitled");
}

void Document::openFile(const QString& path) {
    // Throws before anything changes when the file is bad.
    Project loaded = loadProject(std::filesystem::path(path.toStdString()));
    replaceProject(loaded, QFileInfo(path).absoluteFilePath());
}

void Document::saveAs(const QString& path) {
    saveProject(project_, std::filesystem::path(path.toStdString()));
    const QString absolute = QFileInfo(path).absoluteFilePath();
    if (absolute != filePath_) {
        filePath_ = absolute;
        emit filePathChanged();
    }
    undoStack_.setClean();
}

void Document::newProject(const Project& project) {
    validateAirframe(project.airframe);
    replaceProject(project, QString());
}

void Document::recoverProject(const Project& project, const QString& path) {
    validateAirframe(project.airframe);
    replaceProject(project, path.isEmpty() ? QString() : QFileInfo(path).absoluteFilePath());
    undoStack_.resetClean();  // no saved state in this session: modified until saved
    emit modifiedChanged(true);
}

void Document::replaceProject(const Project& project, const QString& path) {
    tableJob_->cancelAndWait();
    sectionJob_->cancelAndWait();
    undoStack_.clear();
    project_ = project;
    filePath_ = path;
    currentFault_ = FaultCase{};
    faultTable_.reset();
    sections_.reset();
    simulation_.reset();
    simulationContingency_ = ContingencyMode::Off;
    shownBranchPlanner_.clear();
    shownBranchCell_ = -1;
    currentTime_s_ = 0;
    selectedPlanner_.clear();
    if (project_.design && !project_.design->result.atComparison.empty())
        selectedPlanner_ = QString::fromStdString(project_.design->result.atComparison.front().name);
    emit filePathChanged();
    emit projectReplaced();
    emit projectChanged();
    emit currentFaultChanged();
    emit missionChanged();
    emit plannerSettingsChanged();
    emit simulationSettingsChanged();
    emit designChanged();
    emit wrenchModelChanged();
    emit campaignChanged();
    emit contingencyChanged();
    emit simulationContingencyChanged();
    emit shownBranchChanged();
    emit currentTimeChanged(currentTime_s_);
    emit selectedPlannerChanged(selectedPlanner_);
    emit simulationChanged();
    emit modifiedChanged(false);
    scheduleFaultTable();
    scheduleSections();
}

void Document::applyProjectState(const Project& state) {
    const bool rotorCountChanged = state.airframe.rotors.size() != project_.airframe.rotors.size();
    // The fault table and the sections depend on the airframe only: a mission, planner or result
    // edit does not re-run them.
    const bool airframeDiffers = state.airframe != project_.airframe;
    const bool missionDiffers = state.mission != project_.mission;
    const bool plannerDiffers = state.planner != project_.planner;
    const bool designDiffers = state.design != project_.design;
    const bool wrenchDiffers = projectWrenchModel(state) != projectWrenchModel(project_);
    const bool campaignDiffers = state.campaign != project_.campaign;
    const bool simulationDiffers = state.simulation != project_.simulation;
    const bool contingencyDiffers = state.contingency != project_.contingency;
    project_ = state;
    emit projectChanged();
    if (missionDiffers) emit missionChanged();
    if (plannerDiffers) emit plannerSettingsChanged();
    if (simulationDiffers) emit simulationSettingsChanged();
    if (designDiffers) {
        emit designChanged();
        // Keep the selection when the new result has the same planner, else pick its first.
        if (!selectedPlannerRun()) {
            const QString first = project_.design && !project_.design->result.atComparison.empty()
                                      ? QString::fromStdString(project_.design->result.atComparison.front().name)
                                      : QString();
            setSelectedPlanner(first);
        }
    }
    if (campaignDiffers) emit campaignChanged();
    if (contingencyDiffers) {
        emit contingencyChanged();
        if (shownBranchCell_ >= 0 && !shownBranchCell()) clearShownBranch();
    }
    if (rotorCountChanged) {
        const int m = project_.airframe.rotorCount();
        const bool valid = std::all_of(currentFault_.faults.begin(), currentFault_.faults.end(),
                                       [m](const RotorFault& f) { return f.rotor < m; });
        if (!valid) {
            currentFault_ = FaultCase{};
            emit currentFaultChanged();
        }
    }
    if (wrenchDiffers) emit wrenchModelChanged();
    if (airframeDiffers || wrenchDiffers) {
        scheduleFaultTable();
        scheduleSections();
    }
}

EditResult Document::push(const Project& after, const QString& text, int mergeKey) {
    try {
        validateAirframe(after.airframe);
        if (after.mission) planning::validateMission(after.mission->mission);
        if (after.planner) {
            planning::validatePlannerSettings(after.planner->settings);
            (void)planning::plannerModes(*after.planner, after.airframe.rotorCount(), "planner");
        }
        if (after.simulation) sim::validateSimulationSettings(after.simulation->settings, after.airframe.rotorCount());
        if (after.campaignWind) campaign::validateWindSettings(*after.campaignWind, "campaign.wind");
    } catch (const Error& e) {
        const EditError error = editError(e);
        emit editRejected(error);
        return error;
    }
    undoStack_.push(new ProjectEditCommand(this, project_, after, text, mergeKey));
    return {};
}

EditResult Document::editProject(const Project& after, const QString& text) { return push(after, text); }

EditResult Document::editAirframe(const Airframe& after, const QString& text) {
    Project p = project_;
    p.airframe = after;
    return push(p, text);
}

namespace {
QString rotorLabel(int rotor) { return QStringLiteral("M%1").arg(rotor + 1); }
std::string rotorField(int rotor) { return "airframe.rotors[" + std::to_string(rotor) + "]"; }
}  // namespace

EditResult Document::refuseMissingRotor(int rotor) {
    const EditError error = editError(
        rotorField(rotor), tr("no rotor %1: the airframe has %2").arg(rotorLabel(rotor)).arg(airframe().rotorCount()));
    emit editRejected(error);
    return error;
}

EditResult Document::moveRotor(int rotor, const Eigen::Vector3d& position_m, int dragId) {
    if (rotor < 0 || rotor >= airframe().rotorCount()) return refuseMissingRotor(rotor);
    Project p = project_;
    p.airframe.rotors[rotor].position_m = position_m;
    return push(p, tr("Move %1").arg(rotorLabel(rotor)), dragId);
}

EditResult Document::flipSpin(int rotor) {
    if (rotor < 0 || rotor >= airframe().rotorCount()) return refuseMissingRotor(rotor);
    Project p = project_;
    Spin& s = p.airframe.rotors[rotor].spin;
    s = s == Spin::CW ? Spin::CCW : Spin::CW;
    return push(p, tr("Flip spin of %1 to %2").arg(rotorLabel(rotor), QString::fromLatin1(spinName(s))));
}

EditResult Document::setRotorCapacity(int rotor, double capacity) {
    if (rotor < 0 || rotor >= airframe().rotorCount()) return refuseMissingRotor(rotor);
    Project p = project_;
    p.airframe.rotors[rotor].capacity = capacity;
    const QString text = capacity == 0 ? tr("Fail %1").arg(rotorLabel(rotor))
                         : capacity == 1
                             ? tr("Restore %1").arg(rotorLabel(rotor))
                             : tr("Set %1 capacity to %2 %").arg(rotorLabel(rotor)).arg(capacity * 100, 0, 'g', 4);
    return push(p, text);
}

EditResult Document::editRotor(int rotor, const Rotor& after, const QString& text) {
    if (rotor < 0 || rotor >= airframe().rotorCount()) return refuseMissingRotor(rotor);
    Project p = project_;
    p.airframe.rotors[rotor] = after;
    return push(p, text.isEmpty() ? tr("Edit %1").arg(rotorLabel(rotor)) : text);
}

EditResult Document::addRotor(const Rotor& rotor) {
    Project p = project_;
    p.airframe.rotors.push_back(rotor);
    return push(p, tr("Add %1").arg(rotorLabel(p.airframe.rotorCount() - 1)));
}

EditResult Document::removeRotor(int rotor) {
    if (rotor < 0 || rotor >= airframe().rotorCount()) return refuseMissingRotor(rotor);
    Project p = project_;
    p.airframe.rotors.erase(p.airframe.rotors.begin() + rotor);
    return push(p, tr("Remove %1").arg(rotorLabel(rotor)));
}

EditResult Document::applySymmetricFrame(const SymmetricFrameSpec& spec) {
    Project p = project_;
    try {
        p.airframe = makeSymmetricAirframe(spec);
    } catch (const Error& e) {
        const EditError error = editError(e);
        emit editRejected(error);
        return error;
    }
    return push(p, tr("Symmetric frame %1 (%2 rotors)").arg(QString::fromStdString(spec.spins)).arg(spec.rotorCount));
}

EditResult Document::editMission(const planning::MissionBlock& mission, const QString& text) {
    Project p = project_;
    p.mission = mission;
    return push(p, text.isEmpty() ? tr("Edit mission") : text);
}

EditResult Document::editPlanner(const planning::PlannerBlock& planner, const QString& text) {
    Project p = project_;
    p.planner = planner;
    return push(p, text.isEmpty() ? tr("Edit planner settings") : text);
}

EditResult Document::editSimulation(const sim::SimulationSetup& simulation, const QString& text) {
    if (project_.simulation == simulation) return {};
    Project p = project_;
    p.simulation = simulation;
    return push(p, text.isEmpty() ? tr("Edit simulation settings") : text);
}

EditResult Document::setDesign(std::shared_ptr<const planning::StoredDesign> design, const QString& text) {
    Project p = project_;
    p.design = std::move(design);
    return push(p, text.isEmpty() ? tr("Planner comparison") : text);
}

EditResult Document::clearDesign() {
    if (!project_.design) return {};
    Project p = project_;
    p.design.reset();
    return push(p, tr("Clear planner results"));
}

EditResult Document::setWrenchModel(WrenchModel model) {
    if (model == wrenchModel()) return {};
    Project p = project_;
    p.analysis = AnalysisBlock{model};
    return push(p, model == WrenchModel::Full6D ? tr("Wrench model 6-D (lateral forces)")
                                                : tr("Wrench model 4-D (the paper's)"));
}

EditResult Document::setCampaign(std::shared_ptr<const campaign::StoredCampaign> campaign, const QString& text) {
    Project p = project_;
    p.campaign = std::move(campaign);
    return push(p, text.isEmpty() ? tr("Fault campaign") : text);
}

EditResult Document::clearCampaign() {
    if (!project_.campaign) return {};
    Project p = project_;
    p.campaign.reset();
    return push(p, tr("Clear fault campaign"));
}

EditResult Document::setContingency(std::shared_ptr<const StoredContingency> contingency, const QString& text) {
    Project p = project_;
    p.contingency = std::move(contingency);
    return push(p, text.isEmpty() ? tr("Contingency trees") : text);
}

EditResult Document::clearContingency() {
    if (!project_.contingency) return {};
    Project p = project_;
    p.contingency.reset();
    return push(p, tr("Clear contingency trees"));
}

EditResult Document::setSimulationContingency(ContingencyMode mode) {
    if (mode == simulationContingency_) return {};
    undoStack_.push(new ContingencyChoiceCommand(
        this, simulationContingency_, mode,
        tr("Simulation contingency %1").arg(QString::fromLatin1(contingencyModeName(mode)))));
    return {};
}

void Document::applySimulationContingency(ContingencyMode mode) {
    if (mode == simulationContingency_) return;
    simulationContingency_ = mode;
    emit simulationContingencyChanged();
}

bool Document::contingencyIsCurrent() const { return mavrisk::contingencyIsCurrent(project_); }

void Document::setShownBranch(const QString& planner, int cell) {
    if (planner == shownBranchPlanner_ && cell == shownBranchCell_) return;
    shownBranchPlanner_ = planner;
    shownBranchCell_ = cell;
    if (!shownBranchCell()) {
        shownBranchPlanner_.clear();
        shownBranchCell_ = -1;
    }
    emit shownBranchChanged();
}

void Document::clearShownBranch() {
    if (shownBranchCell_ < 0 && shownBranchPlanner_.isEmpty()) return;
    shownBranchPlanner_.clear();
    shownBranchCell_ = -1;
    emit shownBranchChanged();
}

const planning::ContingencyCell* Document::shownBranchCell() const {
    if (!project_.contingency || shownBranchCell_ < 0) return nullptr;
    const planning::ContingencyTree* tree = project_.contingency->treeOf(shownBranchPlanner_.toStdString());
    if (!tree || shownBranchCell_ >= static_cast<int>(tree->cells.size())) return nullptr;
    return &tree->cells[static_cast<std::size_t>(shownBranchCell_)];
}

EditResult Document::editCampaignWind(const std::optional<campaign::WindSweep>& wind, const QString& text) {
    if (project_.campaignWind == wind) return {};
    Project p = project_;
    p.campaignWind = wind;
    return push(p, text.isEmpty() ? tr("Campaign wind") : text);
}

bool Document::campaignIsCurrent() const { return mavrisk::campaign::campaignIsCurrent(project_); }

planning::MissionBlock Document::missionOrDefault() const { return projectMission(project_); }

planning::PlannerBlock Document::plannerOrDefault() const {
    return project_.planner ? *project_.planner : planning::PlannerBlock{};
}

void Document::setCurrentTime(double t_s) {
    if (!std::isfinite(t_s)) return;
    t_s = std::max(0.0, t_s);
    if (t_s == currentTime_s_) return;
    currentTime_s_ = t_s;
    emit currentTimeChanged(t_s);
}

void Document::setSelectedPlanner(const QString& name) {
    if (name == selectedPlanner_) return;
    selectedPlanner_ = name;
    emit selectedPlannerChanged(name);
}

const planning::PlannerRun* Document::selectedPlannerRun() const {
    if (!project_.design || selectedPlanner_.isEmpty()) return nullptr;
    return planning::findComparisonRun(project_.design->result, selectedPlanner_.toStdString());
}

void Document::setSimulation(std::shared_ptr<const SimulationRun> run) {
    simulation_ = std::move(run);
    emit simulationChanged();
}

void Document::setMaxFaultOrder(int order) {
    order = std::clamp(order, 1, 3);
    if (order == maxFaultOrder_) return;
    maxFaultOrder_ = order;
    emit maxFaultOrderChanged(order);
    scheduleFaultTable();
}

void Document::setCurrentFault(const FaultCase& fault) {
    if (fault == currentFault_) return;
    currentFault_ = fault;
    emit currentFaultChanged();
    scheduleSections();
}

bool Document::isRotorFailedInCurrentFault(int rotor) const {
    return std::any_of(currentFault_.faults.begin(), currentFault_.faults.end(),
                       [rotor](const RotorFault& f) { return f.rotor == rotor; });
}

bool Document::analysisIsCurrent() const {
    return faultTable_ && sections_ && !tableJob_->isBusy() && !sectionJob_->isBusy() &&
           faultTable_->airframe == airframe() && faultTable_->maxOrder == maxFaultOrder_ &&
           faultTable_->wrench == wrenchModel() && sections_->wrench == wrenchModel() &&
           sections_->airframe == airframe() && sections_->fault == currentFault_;
}

void Document::scheduleFaultTable() {
    const Airframe snapshot = airframe();
    const int order = std::min(maxFaultOrder_, snapshot.rotorCount());
    const WrenchModel wrench = wrenchModel();
    tableJob_->submit([snapshot, order, wrench](ProgressSink& progress) -> std::shared_ptr<const FaultTableResult> {
        auto result = std::make_shared<FaultTableResult>();
        result->airframe = snapshot;
        result->maxOrder = order;
        result->wrench = wrench;
        const std::vector<FaultCase> cases = enumerateFaultCases(snapshot.rotorCount(), order);
        ControllabilitySettings settings;
        settings.wrench = wrench;
        result->table = analyzeFaultTable(snapshot, cases, settings, &progress);
        return std::shared_ptr<const FaultTableResult>(result);
    });
}

void Document::scheduleSections() {
    const Airframe snapshot = airframe();
    const FaultCase fault = currentFault_;
    const WrenchModel wrench = wrenchModel();
    sectionJob_->submit([snapshot, fault, wrench](ProgressSink& progress) -> std::shared_ptr<const SectionResult> {
        auto result = std::make_shared<SectionResult>();
        result->airframe = snapshot;
        result->fault = fault;
        result->wrench = wrench;
        result->hoverThrust_N = snapshot.hoverThrust_N();
        const Eigen::VectorXd base = snapshot.capacities();
        result->healthySet = computeAdmissibleSet(snapshot, base);
        throwIfCancelled(&progress);
        result->faultSet =
            fault.order() == 0 ? result->healthySet : computeAdmissibleSet(snapshot, fault.capacity(base));
        throwIfCancelled(&progress);
        ControllabilitySettings settings;
        settings.wrench = wrench;
        if (wrench == WrenchModel::Full6D) {
            // The same pictures with F_x = F_y = 0 held (on a planar frame they are the 4-D ones).
            const AdmissibleSet6 healthy6 = computeAdmissibleSet6(snapshot, base);
            const AdmissibleSet6 fault6 =
                fault.order() == 0 ? healthy6 : computeAdmissibleSet6(snapshot, fault.capacity(base));
            throwIfCancelled(&progress);
            result->healthyYawFree = sectionYawFree6(healthy6);
            result->faultYawFree = sectionYawFree6(fault6);
            result->healthyHover = sectionHover6(healthy6, result->hoverThrust_N);
            result->faultHover = sectionHover6(fault6, result->hoverThrust_N);
        } else {
            result->healthyYawFree = sectionYawFree(result->healthySet);
            result->faultYawFree = sectionYawFree(result->faultSet);
            result->healthyHover = sectionHover(result->healthySet, result->hoverThrust_N);
            result->faultHover = sectionHover(result->faultSet, result->hoverThrust_N);
        }
        throwIfCancelled(&progress);
        result->hover = analyzeHover(snapshot, fault, settings);
        return std::shared_ptr<const SectionResult>(result);
    });
}

void Document::onFaultTableJob(const JobOutcome<std::shared_ptr<const FaultTableResult>>& outcome) {
    if (!outcome.error.isEmpty()) {
        lastAnalysisError_ = outcome.error;
        emit analysisFailed(outcome.error);
        return;
    }
    auto copy = std::make_shared<FaultTableResult>(**outcome.value);
    copy->elapsed_ms = outcome.elapsed_ms;
    faultTable_ = copy;
    lastAnalysisError_.clear();
    emit faultTableUpdated();
}

void Document::onSectionJob(const JobOutcome<std::shared_ptr<const SectionResult>>& outcome) {
    if (!outcome.error.isEmpty()) {
        lastAnalysisError_ = outcome.error;
        emit analysisFailed(outcome.error);
        return;
    }
    sections_ = *outcome.value;
    emit sectionsUpdated();
}

}  // namespace mavrisk::studio
