// Contingency trees of a project's plans and the supervisor that flies them (contingency_flight.h).
#include "core/project/contingency_flight.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/base/errors.h"
#include "core/base/parallel.h"
#include "core/project/contingency_store.h"
#include "core/project/design_requests.h"
#include "core/sim/message_number.h"
#include "core/sim/reference.h"

namespace mavrisk {

const char* contingencyModeName(ContingencyMode mode) {
    switch (mode) {
        case ContingencyMode::Tree:
            return "tree";
        case ContingencyMode::Online:
            return "online";
        case ContingencyMode::Off:
            break;
    }
    return "off";
}

const char* treeJoinName(TreeJoin join) { return join == TreeJoin::Earlier ? "earlier" : "next"; }

TreeJoin parseTreeJoin(const std::string& text, const std::string& field) {
    if (text == "next") return TreeJoin::Next;
    if (text == "earlier") return TreeJoin::Earlier;
    throw ValidationError(field, "must be next or earlier, got \"" + text + "\"");
}

ContingencyMode parseContingencyMode(const std::string& text, const std::string& field) {
    for (ContingencyMode m : {ContingencyMode::Off, ContingencyMode::Tree, ContingencyMode::Online})
        if (text == contingencyModeName(m)) return m;
    throw ValidationError(field, "must be off, tree or online, got \"" + text + "\"");
}

std::string contingencyDescription(const ContingencyFlightSettings& s) {
    std::string text = contingencyModeName(s.mode);
    if (s.mode == ContingencyMode::Off) return text;
    if (s.branch.continuePace != planning::ContinuePace::Minimum)
        text += std::string(", ") + planning::continuePaceName(s.branch.continuePace) + " pace";
    if (s.branch.stopStretch != 1.0) text += ", stop x" + sim::messageNumber(s.branch.stopStretch);
    if (s.keepReadyPlan) text += ", ready plan kept";
    return text;
}

void validateContingencyFlightSettings(const ContingencyFlightSettings& s, const std::string& path) {
    auto range = [&](double v, const char* key, double hi) {
        if (!(v >= 0) || !std::isfinite(v) || v > hi)
            throw ValidationError(path + "." + key, "must be between 0 and " + sim::messageNumber(hi) + " s, got " +
                                                        sim::messageNumber(v));
    };
    range(s.latency_s, "latency", 10);
    range(s.blend_s, "blend", 10);
    range(s.hold_s, "hold", 600);
    planning::validateBranchSettings(s.branch, path);
}

planning::PlanningContext designPlanningContext(const Project& project, const planning::StoredDesign& design) {
    planning::PlannerSettings settings = project.planner ? project.planner->settings : planning::PlannerSettings{};
    settings.wrenchModel = design.result.wrenchModel;
    settings.aerodynamics = design.result.aerodynamics;
    return planning::makePlanningContext(project.airframe, projectMission(project).mission, settings, {});
}

namespace {

// A fault case whose rotors are those declared, each failed.
FaultCase declaredCase(const std::vector<bool>& declared) {
    FaultCase f;
    for (std::size_t i = 0; i < declared.size(); ++i)
        if (declared[i]) f.faults.push_back({static_cast<int>(i), 0.0});
    return f;
}

bool sameRotors(const FaultCase& a, const FaultCase& b) {
    if (a.faults.size() != b.faults.size()) return false;
    for (const RotorFault& f : a.faults)
        if (std::none_of(b.faults.begin(), b.faults.end(), [&](const RotorFault& g) { return g.rotor == f.rotor; }))
            return false;
    return true;
}

std::string branchLabel(const char* how, const planning::Branch& b, const std::string& mode) {
    return std::string(how) + " " + planning::branchKindName(b.kind) + " branch of " + mode + " from " +
           sim::messageNumber(b.startTime_s) + " s (" + sim::messageNumber(b.duration_s) + " s)";
}

// A stop branch is held for hold_s after it ends; a continue branch ends where the mission does, in
// motion when the plan's does (rest_at_ends off): the flight ends with it, as a plan's flight ends at T.
double holdAfter(const planning::Branch& b, const ContingencyFlightSettings& s) {
    return b.kind == planning::BranchKind::Stop ? s.hold_s : 0.0;
}

// keepReadyPlan: the plan is itself a way out of the detected mode when what is left of it stays in
// that mode's set (it was certified for it); the flight then goes on with it, as without contingency.
class ReadyPlanKeeper {
public:
    ReadyPlanKeeper(const Airframe& airframe, planning::Plan plan, double tolerance, bool enabled)
        : airframe_(airframe), plan_(std::move(plan)), tolerance_(tolerance), enabled_(enabled) {}
    // Only while the plan is followed (a branch taken earlier is not the plan).
    bool applies(const FaultCase& detected, const Trajectory& current) const {
        return enabled_ && !detected.faults.empty() && plan_.trajectory && &current == plan_.trajectory.get();
    }
    // Builds the detected mode's set only when the keeper applies.
    std::optional<sim::ReferenceSwitch> keep(double t, const FaultCase& detected, const Trajectory& current) const {
        if (!applies(detected, current)) return std::nullopt;
        return keep(t, planning::makeModeSet(airframe_, detected), current);
    }
    std::optional<sim::ReferenceSwitch> keep(double t, const planning::ModeSet& mode, const Trajectory& current) const {
        if (!applies(mode.fault, current)) return std::nullopt;
        const double margin = planning::readinessFrom(plan_, mode, t, planning::WrenchModel::Exact);
        if (!(margin >= -tolerance_)) return std::nullopt;
        sim::ReferenceSwitch sw;
        sw.keepsReference = true;
        sw.effectiveTime_s = t;
        sw.endTime_s = plan_.duration_s;
        sw.label = "plan kept: ready for " + mode.name + " from " + sim::messageNumber(t) + " s (margin " +
                   (std::isfinite(margin) ? sim::messageNumber(margin) : std::string("none left")) + ")";
        return sw;
    }

private:
    Airframe airframe_;
    planning::Plan plan_;
    double tolerance_ = 0;
    bool enabled_ = false;
};

class TreeSupervisor final : public sim::ReferenceSupervisor {
public:
    TreeSupervisor(std::shared_ptr<const planning::ContingencyTree> tree, const ContingencyFlightSettings& s,
                   ReadyPlanKeeper keeper)
        : tree_(std::move(tree)), settings_(s), keeper_(std::move(keeper)) {}
    std::optional<sim::ReferenceSwitch> onDetection(double t, const std::vector<bool>& declared,
                                                    const FlatOutputSample&, const Trajectory& current) const override {
        const FaultCase detected = declaredCase(declared);
        if (std::optional<sim::ReferenceSwitch> kept = keeper_.keep(t, detected, current)) return kept;
        for (std::size_t m = 0; m < tree_->faults.size(); ++m) {
            if (!sameRotors(tree_->faults[m], detected)) continue;
            const bool next = settings_.treeJoin == TreeJoin::Next;
            const planning::ContingencyCell* cell =
                next ? tree_->nextCellFor(static_cast<int>(m), t) : tree_->cellFor(static_cast<int>(m), t);
            if (!cell || !cell->branch.exists() || !cell->branch.plan.trajectory) return std::nullopt;
            const planning::Branch& b = cell->branch;
            sim::ReferenceSwitch sw;
            // next: the plan until the branch starts on it (no join needed); earlier: joined now.
            sw.effectiveTime_s = next ? std::max(t, b.startTime_s) : t;
            sw.reference = sim::makeRejoinedTrajectory(
                b.plan.trajectory, b.startTime_s, current.evaluate(std::min(sw.effectiveTime_s, current.duration())),
                sw.effectiveTime_s, next ? 0.0 : settings_.blend_s);
            sw.endTime_s = std::max(sw.effectiveTime_s, b.startTime_s + b.duration_s) + holdAfter(b, settings_);
            sw.label = branchLabel("tree", b, tree_->modes[m]);
            if (b.kind == planning::BranchKind::Stop) sw.holdPoint_m = b.end.head<3>();
            return sw;
        }
        return std::nullopt;
    }

private:
    std::shared_ptr<const planning::ContingencyTree> tree_;
    ContingencyFlightSettings settings_;
    ReadyPlanKeeper keeper_;
};

class OnlineSupervisor final : public sim::ReferenceSupervisor {
public:
    OnlineSupervisor(planning::PlanningContext context, planning::Plan plan, const ContingencyFlightSettings& s)
        : context_(std::move(context)),
          plan_(std::move(plan)),
          settings_(s),
          keeper_(context_.airframe, plan_, context_.settings.violationTolerance, s.keepReadyPlan) {}
    std::optional<sim::ReferenceSwitch> onDetection(double t, const std::vector<bool>& declared,
                                                    const FlatOutputSample& flown,
                                                    const Trajectory& current) const override {
        const auto clockStart = std::chrono::steady_clock::now();
        const FaultCase detected = declaredCase(declared);
        if (detected.faults.empty()) return std::nullopt;
        const planning::ModeSet mode = planning::makeModeSet(context_.airframe, detected);  // kept or branched on
        if (std::optional<sim::ReferenceSwitch> kept = keeper_.keep(t, mode, current)) {
            kept->solveTime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - clockStart).count();
            return kept;
        }
        const planning::Branch b =
            planning::planBranch(context_, plan_, mode, std::min(t, plan_.duration_s), flown, settings_.branch);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - clockStart).count();
        if (!b.exists() || !b.plan.trajectory) return std::nullopt;
        sim::ReferenceSwitch sw;
        sw.effectiveTime_s = t + settings_.latency_s;
        // The branch starts at the flown state: followed as it is (no join from the old reference).
        sw.reference = sim::makeRejoinedTrajectory(b.plan.trajectory, t, flown, sw.effectiveTime_s, 0.0);
        sw.endTime_s = std::max(sw.effectiveTime_s, t + b.duration_s) + holdAfter(b, settings_);
        sw.label = branchLabel("online", b, mode.name);
        if (b.kind == planning::BranchKind::Stop) sw.holdPoint_m = b.end.head<3>();
        sw.solveTime_s = wall;
        return sw;
    }

private:
    planning::PlanningContext context_;
    planning::Plan plan_;
    ContingencyFlightSettings settings_;
    ReadyPlanKeeper keeper_;
};

}  // namespace

std::shared_ptr<const planning::ContingencyTree> storedTreeFor(const Project& project, const std::string& planner,
                                                               const std::vector<FaultCase>& modes, double step_s,
                                                               const planning::BranchSettings& branch,
                                                               const sim::DetectionSettings& detection) {
    if (!contingencyIsCurrent(project)) return nullptr;
    const planning::ContingencyTree* tree = project.contingency->treeOf(planner);
    if (!tree || std::abs(tree->settings.step_s - step_s) > 1e-12 || !(tree->settings.branch == branch) ||
        tree->settings.detection != sim::detectionSpec(detection))
        return nullptr;
    for (const FaultCase& m : modes)
        if (std::none_of(tree->faults.begin(), tree->faults.end(),
                         [&](const FaultCase& f) { return sameRotors(f, m); }))
            return nullptr;
    return std::shared_ptr<const planning::ContingencyTree>(project.contingency, tree);  // shares the store
}

std::shared_ptr<const sim::ReferenceSupervisor> makeContingencySupervisor(
    const Project& project, const planning::StoredDesign& design, const planning::PlannerRun& run,
    const ContingencyFlightSettings& settings, std::shared_ptr<const planning::ContingencyTree> tree) {
    validateContingencyFlightSettings(settings, "contingency");
    switch (settings.mode) {
        case ContingencyMode::Off:
            return nullptr;
        case ContingencyMode::Tree:
            if (!tree) throw ValidationError("contingency", "tree mode needs the contingency tree of " + run.name);
            if (tree->planner != run.name)
                throw ValidationError("contingency", "the tree is of " + tree->planner + ", not of " + run.name);
            {
                const double tolerance = project.planner ? project.planner->settings.violationTolerance
                                                         : planning::PlannerSettings{}.violationTolerance;
                return std::make_shared<TreeSupervisor>(
                    std::move(tree), settings,
                    ReadyPlanKeeper(project.airframe, run.plan, tolerance, settings.keepReadyPlan));
            }
        case ContingencyMode::Online:
            if (!run.plan.trajectory) throw ValidationError("plan", run.name + " holds no trajectory");
            return std::make_shared<OnlineSupervisor>(designPlanningContext(project, design), run.plan, settings);
    }
    return nullptr;
}

DetectionDelay expectedDetectionDelay(const Project& project, const PlanFlight& flight,
                                      const std::vector<FaultCase>& modes, ProgressSink* progress) {
    const sim::DetectionSettings& d = flight.settings.detection;
    DetectionDelay out;
    if (d.mode == sim::DetectionMode::Ideal) {
        out.how = "ideal: 0 s";
        return out;
    }
    if (d.mode == sim::DetectionMode::Delay) {
        out.delay_s = d.delay_s;
        out.how = "delay: " + sim::messageNumber(d.delay_s) + " s";
        return out;
    }
    if (d.mode == sim::DetectionMode::Estimate || !flight.settings.estimation.enabled)
        throw ValidationError("detection",
                              "contingency needs a detector that declares faults (rls, ideal or delay:D), got " +
                                  std::string(sim::detectionModeName(d.mode)));
    struct Probe {
        FaultCase mode;
        double time_s;
    };
    std::vector<Probe> probes;
    for (const FaultCase& m : modes)
        for (double f : {0.25, 0.5, 0.75}) probes.push_back({m, f * flight.planDuration_s});
    std::vector<double> delays(probes.size(), -1);
    ParallelSettings ps;
    ps.itemName = "probe flight";
    parallelFor(probes.size(), ps, progress, [&](std::size_t i, ProgressSink* sink) {
        PlanFlight f = flight;
        f.settings.faults = sim::faultEvents(TimedFault{probes[i].mode, probes[i].time_s});
        const sim::SimulationResult r = flyPlan(project.airframe, f, sink);
        double last = -1;  // the latest first declaration among the mode's rotors
        for (const RotorFault& rf : probes[i].mode.faults) {
            double first = -1;
            for (const sim::Detection& det : r.detections)
                if (det.rotor == rf.rotor && det.time_s >= probes[i].time_s) {
                    first = det.time_s - probes[i].time_s;
                    break;
                }
            if (first < 0) return;
            last = std::max(last, first);
        }
        delays[i] = last;
    });
    std::vector<double> found;
    for (double v : delays)
        if (v >= 0) found.push_back(v);
    out.probes = static_cast<int>(probes.size());
    out.detected = static_cast<int>(found.size());
    if (found.empty()) {
        out.delay_s = d.hold_s;
        out.how = "rls: no probe flight detected its fault; the hold time " + sim::messageNumber(d.hold_s) + " s";
        return out;
    }
    std::sort(found.begin(), found.end());
    const std::size_t n = found.size();
    out.delay_s = n % 2 ? found[n / 2] : 0.5 * (found[n / 2 - 1] + found[n / 2]);
    out.how = "rls: median of " + std::to_string(out.probes) + " probe flights (" + std::to_string(out.detected) +
              " detected)";
    return out;
}

planning::ContingencyRequirement contingencyRequirement(const Project& project,
                                                        const planning::ContingencyRequirementBlock& block,
                                                        const std::vector<FaultCase>& modes, const std::string& path) {
    planning::validateContingencyRequirementBlock(block, path);
    planning::ContingencyRequirement r;
    r.enabled = block.enabled;
    r.tree.step_s = block.step_s;
    r.tree.branch = block.branch;
    r.tolerance_s = block.tolerance_s;
    sim::SimulationSettings flight = planFlightSettings(project);
    if (!block.detection.empty())
        flight.detection = sim::parseDetection(block.detection, path + ".detection", flight.detection);
    r.tree.detection = sim::detectionSpec(flight.detection);
    if (block.detectionDelay_s) {
        r.tree.detectionDelay_s = *block.detectionDelay_s;
        return r;
    }
    const sim::DetectionSettings& d = flight.detection;
    if (d.mode == sim::DetectionMode::Estimate || (d.mode == sim::DetectionMode::Rls && !flight.estimation.enabled))
        throw ValidationError(path + ".detection",
                              "contingency needs a detector that declares faults (rls, ideal or delay:D), got " +
                                  std::string(sim::detectionModeName(d.mode)));
    if (d.mode == sim::DetectionMode::Ideal) return r;
    if (d.mode == sim::DetectionMode::Delay) {
        r.tree.detectionDelay_s = d.delay_s;
        return r;
    }
    r.detectionDelay = [project, modes, flight](const std::string& planner, const planning::Plan& plan,
                                                ProgressSink* progress) {
        planning::PlannerRun run;
        run.name = planner;
        run.plan = plan;
        const DetectionDelay d = expectedDetectionDelay(project, planFlight(project, run, {}, flight), modes, progress);
        return planning::ExpectedDetectionDelay{d.delay_s, d.how};
    };
    return r;
}

ContingencyResult planContingency(const Project& project, const planning::StoredDesign& design,
                                  const ContingencyRequest& request, ProgressSink* progress) {
    planning::validateContingencySettings(request.tree, "contingency");
    std::vector<const planning::PlannerRun*> runs;
    if (request.planners.empty()) {
        for (const planning::PlannerRun& r : design.result.atComparison)
            if (r.plan.trajectory) runs.push_back(&r);
    } else {
        for (const std::string& name : request.planners) {
            const planning::PlannerRun* r = planning::findComparisonRun(design.result, name);
            if (!r || !r->plan.trajectory)
                throw ValidationError("--planners", "no planner \"" + name + "\" with a plan in the design");
            runs.push_back(r);
        }
    }
    if (runs.empty()) throw ValidationError("--planners", "the design holds no plan");
    const std::vector<FaultCase> modes = request.modes ? *request.modes : design.modes;
    if (modes.empty()) throw ValidationError("--modes", "no fault mode to plan for");
    for (std::size_t i = 0; i < modes.size(); ++i)
        for (const RotorFault& f : modes[i].faults)
            if (f.rotor < 0 || f.rotor >= project.airframe.rotorCount())
                throw ValidationError("--modes", modes[i].name() + " names rotor " + std::to_string(f.rotor + 1) +
                                                     " of " + std::to_string(project.airframe.rotorCount()));
    const planning::PlanningContext context = designPlanningContext(project, design);
    std::vector<planning::ModeSet> sets;
    for (const FaultCase& m : modes) sets.push_back(planning::makeModeSet(project.airframe, m));

    sim::SimulationSettings flightSettings = planFlightSettings(project);
    if (request.detection) flightSettings.detection = *request.detection;
    ContingencyResult out;
    const double share = 1.0 / static_cast<double>(runs.size());
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const planning::PlannerRun& run = *runs[i];
        const double from = share * static_cast<double>(i);
        DetectionDelay delay;
        if (request.detectionDelay_s) {
            delay.delay_s = *request.detectionDelay_s;
            delay.how = "given: " + sim::messageNumber(delay.delay_s) + " s";
        } else {
            SubProgress part(progress, from, from + 0.1 * share, run.name + ": detection delay: ");
            delay = expectedDetectionDelay(project, planFlight(project, run, {}, flightSettings), modes, &part);
        }
        planning::ContingencySettings ts = request.tree;
        ts.detectionDelay_s = delay.delay_s;
        ts.detection = sim::detectionSpec(flightSettings.detection);
        SubProgress part(progress, from + 0.1 * share, from + share, run.name + ": ");
        out.trees.push_back(planning::planContingencyTree(context, run.name, run.plan, sets, ts, &part));
        out.delays.push_back(delay);
    }
    return out;
}

}  // namespace mavrisk
