#pragma once
// Simulation panel: closed-loop flight of the selected plan with fault events, in the background, with plots.
// The plan is one of the stored design's comparison planners (the document's selected planner);
// fault events come from the table (or the readiness map's selection, or the worst moment of the
// current fault on that plan); the run is stored in the document (setSimulation) and the plots
// (widgets/simulation_plots.h) show the document's simulation.
#include <QWidget>
#include <functional>
#include <memory>
#include <optional>

#include "core/project/flight.h"
#include "core/sim/simulation.h"

class QChart;
class QChartView;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QScrollArea;
class QTableWidget;

namespace mavrisk {
class Trajectory;
}

namespace mavrisk::studio {
template <class T>
class BackgroundJob;
class Document;
template <class T>
struct JobOutcome;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

class DetectionChoice;
class SimulationPanel : public QWidget {
    Q_OBJECT
public:
    explicit SimulationPanel(studio::Document* document, QWidget* parent = nullptr);
    ~SimulationPanel() override;

    // Everything one run needs, as the panel would submit it (for tests: the same inputs give the
    // same, deterministic result).
    struct Request {
        QString planner;
        Airframe airframe;
        PlanFlight flight;  // core/project/flight.h: the plan, settings and options
        // Contingency on: makes the flight's supervisor (the online one builds its planning
        // context, the modes' admissible sets), called by fly() on the worker thread.
        std::function<std::shared_ptr<const sim::ReferenceSupervisor>()> supervisor;
        // The flight, with its supervisor when there is one.
        sim::SimulationResult fly(ProgressSink* progress = nullptr) const;
    };
    // Reads the panel's inputs; an error (naming the field and value) leaves `message` set.
    std::optional<Request> buildRequest(QString* message) const;

    // Starts the run (returns false with the message shown when the inputs are bad) / cancels it.
    bool run();
    void cancel();
    bool isRunning() const;

    // The controller settings and fault rows are the project's simulation block: every change is
    // one undoable edit of it, refused (message shown, the form back to the block) when invalid.
    // Fault rows: rotor from 1, time [s], capacity or "stopped".
    void addFaultEvent(int rotor, double time_s, double capacity, sim::FaultKind kind = sim::FaultKind::Capacity);
    void clearFaultEvents();
    // Fills the events from the readiness map's selection (current fault at the current time) /
    // with the current fault at its most negative margin on the selected plan. False: message shown.
    bool useReadinessSelection();
    bool useWorstMoment();

    // --- For tests ---
    QComboBox* planCombo() const { return planCombo_; }
    QTableWidget* faultTable() const { return faultTable_; }
    QCheckBox* estimationCheck() const { return estimation_; }
    QComboBox* allocationCombo() const { return allocation_; }
    QComboBox* attitudeCombo() const { return attitude_; }
    QComboBox* attitudeErrorCombo() const { return attitudeError_; }
    QComboBox* detectionCombo() const;
    QDoubleSpinBox* detectionDelaySpin() const;
    QDoubleSpinBox* tiltLimitSpin() const { return tiltLimit_; }
    QCheckBox* aerodynamicsCheck() const { return aerodynamics_; }
    QDoubleSpinBox* windSpin(int axis) const { return wind_[axis]; }
    QComboBox* turbulenceCombo() const { return turbulence_; }
    QSpinBox* turbulenceSeedSpin() const { return turbulenceSeed_; }
    // Contingency (off, tree, online; the document's undoable choice) and, in tree mode without a
    // current stored tree of the plan, the button that asks for one (treeRequested).
    QComboBox* contingencyCombo() const { return contingency_; }
    QCheckBox* keepReadyPlanCheck() const { return keepReadyPlan_; }
    QPushButton* computeTreeButton() const { return computeTree_; }
    QString contingencyText() const;  // the line under the choice: which tree is flown, or why none
    QPushButton* runButton() const { return runButton_; }
    QPushButton* cancelButton() const { return cancelButton_; }
    QProgressBar* progressBar() const { return progress_; }
    QString message() const;
    QString metricsText() const;
    QString planInfoText() const;  // the chosen plan's duration, samples and whether it is stale
    // The charts shown now: 0 position, 1 tracking error, 2 rotor speeds, 3 capacity, 4 body rates.
    QChart* chart(int index) const;
    QChartView* chartView(int index) const { return index >= 0 && index < kCharts ? views_[index] : nullptr; }
    QScrollArea* plotScroll() const { return plotScroll_; }  // the plots' column
    static constexpr int kPlotCount = 7;  // the last two: the air (shown when the run had aerodynamics on)
    // The plots' heights: when the column is high enough for all three rows at kPlotFitHeight or more
    // they share it (no scrolling, as on a 1600 x 1000 screen); lower, each is kPlotMinimumHeight
    // high and the column scrolls (on a 1280 x 800 screen the five did not fit).
    static constexpr int kPlotFitHeight = 150;  // lower, the body rates' axis title is elided
    static constexpr int kPlotMinimumHeight = 200;

signals:
    void runFinished(bool stored);  // after each finished job (false: failed or cancelled)
    // Tree mode needs the contingency tree of `planner` with at least `modes` (the modes the flight's
    // detector can declare): the Contingency dock computes it.
    void treeRequested(const QString& planner, const std::vector<mavrisk::FaultCase>& modes);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void fitPlotHeights();
    // The form from the project's block (with the plan-flight defaults of core/project/flight.h).
    void refreshSettings();
    // The form into the block as one edit named `text`; false (message shown, form reset) when refused.
    // The allocation, attitude error and detection the form shows, onto `base`.
    sim::SimulationSettings formSettings(sim::SimulationSettings base) const;
    bool commitSettings(const QString& text);
    std::optional<std::vector<sim::FaultEvent>> tableFaults(QString* message) const;
    void refreshPlans();
    void refreshPlots();
    void refreshContingency();
    void onJobFinished(const studio::JobOutcome<sim::SimulationResult>& outcome);
    void showMessage(const QString& text, bool error = true);
    void setFaultRows(const std::vector<sim::FaultEvent>& events, const QString& text);

    studio::Document* document_;
    studio::BackgroundJob<sim::SimulationResult>* job_;
    QComboBox* planCombo_;
    QLabel* planInfo_;
    QTableWidget* faultTable_;
    QCheckBox* estimation_;
    QComboBox* allocation_;
    QComboBox* attitude_;
    QComboBox* attitudeError_;
    DetectionChoice* detection_;
    QDoubleSpinBox* tiltLimit_;
    QCheckBox* aerodynamics_;
    QDoubleSpinBox* wind_[3];
    QComboBox* turbulence_;
    QSpinBox* turbulenceSeed_;
    QComboBox* contingency_;
    QCheckBox* keepReadyPlan_;
    QLabel* contingencyInfo_;
    QPushButton* computeTree_;
    QPushButton* runButton_;
    QPushButton* cancelButton_;
    QProgressBar* progress_;
    QLabel* stage_;
    QLabel* message_;
    QLabel* metrics_;
    static constexpr int kCharts = kPlotCount;
    QScrollArea* plotScroll_;
    QChartView* views_[kCharts];
    bool refreshing_ = false;
    QString runningPlanner_;
    std::vector<sim::FaultEvent> runningFaults_;
};

}  // namespace mavrisk::widgets
