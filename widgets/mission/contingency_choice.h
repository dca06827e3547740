#pragma once
// Contingency controls shared by the Simulation and Campaign docks.
class QCheckBox;
class QWidget;

namespace mavrisk::widgets {

// "keep a ready plan" (ContingencyFlightSettings::keepReadyPlan, `--keep-ready-plan`), disabled
// until a contingency mode is chosen; object name "keepReadyPlan".
QCheckBox* makeKeepReadyPlanCheckBox(QWidget* parent = nullptr);

}  // namespace mavrisk::widgets
