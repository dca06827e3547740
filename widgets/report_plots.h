#pragma once
// Painted (non-GL) figures of the planner comparison and the simulation for the report: planned
// paths in projection, fault-readiness heat maps and the simulated flight's time series.
#include <QImage>
#include <vector>

#include "core/airframe.h"
#include "core/planning/design_procedure.h"
#include "core/sim/simulation.h"

namespace mavrisk::widgets::report {

// (a) top view x, y [m] with the mission's waypoints, (b) altitude z [m] over t [s]; one colour per
// planner at the comparison time (the per-mode RCP runs thin, sharing one legend entry).
QImage paintPlannedPaths(const planning::DesignResult& result, const planning::Mission& mission, int widthPx = 1800);

// One heat map per run, stacked: time [s] along x, the result's modes along y, colour the signed
// margin [N | N m] (red outside, green inside) on one symmetric scale for all maps.
QImage paintReadinessMaps(const planning::DesignResult& result, const std::vector<const planning::PlannerRun*>& runs,
                          int widthPx = 1800);

// 2 x 2 panels: reference vs actual position, tracking error, rotor speeds with limits, true vs
// estimated capacities; fault events as vertical lines.
QImage paintSimulationPlots(const Airframe& airframe, const sim::SimulationResult& result, int widthPx = 1800);

// The colour of a planner in every report figure ("RIP", "RCP M1", "RSP", "RSP*").
QColor plannerColour(const std::string& name, int index);

}  // namespace mavrisk::widgets::report
