#pragma once
// The simulation's plots (Figs. 5, 11, 12 style), built in one place for the simulation panel and
// the report: reference vs flown position per axis, tracking-error norm, rotor speeds with their
// limit, rotor capacity theta true vs estimated; fault and crash times marked on each.
#include <QImage>
#include <QSize>
#include <QString>

class QChart;

namespace mavrisk::sim {
struct FaultEvent;
struct SimulationResult;
}  // namespace mavrisk::sim

namespace mavrisk::studio {
struct SimulationRun;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

// Series names (tests and the report find series by them):
//   position: "x ref", "x", "y ref", "y", "z ref", "z"
//   error:    "|e|"
//   speeds:   "rotor 1" ... "rotor m", "omega_max = 874 rad/s" (one per distinct limit)
//   theta:    "theta_hat 1" ... and "theta 1" ... (true, dashed)
//   rates:    "P", "Q", "R" (body rates)
//   air:      "airspeed", "wind" (magnitudes; aerodynamics on only)
//   aero:     "F_x", "F_y", "F_z" (the aerodynamic force in the body frame; aerodynamics on only)
//   markers:  "fault 1" ... (one per event), "crash"; with contingency "detection 1" ... and
//             "switch 1" ... (the reference switched to a recovery branch, at its effective time)
// Each returns a new chart the caller owns (or hands to a QChartView / QGraphicsScene).
QChart* makePositionChart(const studio::SimulationRun& run);
QChart* makeTrackingErrorChart(const studio::SimulationRun& run);
QChart* makeRotorSpeedChart(const studio::SimulationRun& run);
QChart* makeCapacityChart(const studio::SimulationRun& run);
QChart* makeBodyRateChart(const studio::SimulationRun& run);
// The air (the run's aerodynamics on): the speed through the air and the wind speed; the drag,
// ground effect and rotor drag force in the body frame. Off: an empty chart that says so.
QChart* makeAirspeedChart(const studio::SimulationRun& run);
QChart* makeAerodynamicForceChart(const studio::SimulationRun& run);

// The four charts in a 2x2 grid (position, error / speeds, theta), rendered offscreen (works on
// the offscreen QPA platform; needs a QApplication).
QImage renderSimulationPlots(const studio::SimulationRun& run, const QSize& size);

// One line of metrics: RMS and max error, e_R, crash reason and time, theta settling.
QString simulationMetricsText(const studio::SimulationRun& run);
// The first fault event of a flight, or nullptr when it has none.
const sim::FaultEvent* firstFault(const sim::SimulationResult& result);
// "CRASHED (attitude-limit) at t = 16.120 s", and when that was before the first fault event,
// "..., 0.600 s before the fault (M6 at 16.720 s): the plan itself was not flyable" (not a fault's outcome).
QString crashText(const sim::SimulationResult& result);
// A flight that switched to a recovery branch, judged as a campaign judges it
// (campaign::judgeFlight): "stopped (hold reached and held)", "completed on the branch",
// "degraded ..." or "crashed"; empty for a flight that did not switch.
QString contingencyOutcomeText(const sim::SimulationResult& result);

}  // namespace mavrisk::widgets
