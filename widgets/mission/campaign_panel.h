#pragma once
// Campaign dock: a fault campaign (core/campaign) over the stored design's plans, run in the
// background with progress and cancel; per plan the survival map beside the readiness map
// (widgets/mission/campaign_map.h), the survival fractions with Wilson 95 % intervals per plan and
// mode, the confusion table "readiness margin >= 0" vs "survived". The result is stored in the
// project through an undoable command (Document::setCampaign). Clicking a survival cell flies that
// case (campaignCaseFlight: the campaign's own flight) and shows it in the Simulation dock. Wind
// speed, direction and turbulence can be campaign dimensions (the project's campaign block, edited
// through the Document); a campaign flown in wind adds survival against wind speed per plan.
#include <QWidget>
#include <memory>
#include <optional>

#include "core/campaign/campaign.h"
#include "core/project/flight.h"
#include "widgets/mission/campaign_map.h"

class QChartView;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;
class QScrollArea;
class QSpinBox;
class QTableWidget;
class QTabWidget;

namespace mavrisk::studio {
template <class T>
class BackgroundJob;
class Document;
template <class T>
struct JobOutcome;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

class DetectionChoice;
class CampaignCanvas;

class CampaignPanel : public QWidget {
    Q_OBJECT
public:
    explicit CampaignPanel(studio::Document* document, QWidget* parent = nullptr);
    ~CampaignPanel() override;

    // Everything one run needs, as the panel submits it.
    struct Request {
        Project project;  // a snapshot (its stored design holds the plans)
        campaign::CampaignSettings settings;
    };
    // Reads the panel's inputs; an error (naming the field and value) leaves `message` set.
    std::optional<Request> buildRequest(QString* message) const;

    bool run();  // false (message shown) when the inputs are bad
    void cancel();
    bool isRunning() const;
    // Flies flight `index` of the stored campaign in the background; its result goes to the
    // Document's simulation (the Simulation dock) with the planner, fault and time selected.
    bool flyCase(std::size_t index);
    bool isFlying() const;

    // Mode choices of modeCombo().
    enum ModeChoice { AllSingle = 0, AllDouble = 1, DesignModes = 2, ModeSpec = 3 };

    // --- For tests ---
    QListWidget* planList() const { return plans_; }
    QComboBox* modeCombo() const { return modeChoice_; }
    QLineEdit* modeSpecEdit() const { return modeSpec_; }
    QComboBox* samplingCombo() const { return sampling_; }  // 0 grid, 1 Monte Carlo
    QSpinBox* timesSpin() const { return times_; }
    QSpinBox* samplesSpin() const { return samples_; }
    QSpinBox* seedSpin() const { return seed_; }
    QComboBox* detectionCombo() const;
    QDoubleSpinBox* detectionDelaySpin() const;
    QComboBox* allocationCombo() const { return allocation_; }
    // Monte Carlo capacities: 0 the mode's own, 1 uniform in [low, high] (percent spins).
    QComboBox* capacityCombo() const { return capacityChoice_; }
    QDoubleSpinBox* capacityLowSpin() const { return capacityLow_; }
    QDoubleSpinBox* capacityHighSpin() const { return capacityHigh_; }
    QDoubleSpinBox* degradedThresholdSpin() const { return degradedThreshold_; }
    QSpinBox* jobsSpin() const { return jobs_; }
    QPushButton* runButton() const { return runButton_; }
    QPushButton* cancelButton() const { return cancelButton_; }
    QProgressBar* progressBar() const { return progress_; }
    QTableWidget* survivalTable() const { return survival_; }
    QTableWidget* confusionTable() const { return confusion_; }
    // Contingency of every flight (off, tree, online; CLI: campaign --contingency) and, for a
    // campaign flown with it, "a branch existed" against survived (hidden otherwise).
    QComboBox* contingencyCombo() const { return contingency_; }
    QCheckBox* keepReadyPlanCheck() const { return keepReadyPlan_; }
    QTableWidget* branchConfusionTable() const { return branchConfusion_; }
    QTabWidget* resultTabs() const { return tabs_; }  // 0: the maps, 1: the tables, 2: survival against wind
    // Wind dimensions (the project's campaign block, each edit one undo step): on/off, grid lists
    // "0, 5, 10" [m/s] and [deg], Monte Carlo ranges and speed bins, the turbulence levels flown.
    QCheckBox* windCheck() const { return windOn_; }
    QLineEdit* windSpeedsEdit() const { return windSpeeds_; }
    QLineEdit* windDirectionsEdit() const { return windDirections_; }
    QDoubleSpinBox* windSpeedLowSpin() const { return windSpeedLow_; }
    QDoubleSpinBox* windSpeedHighSpin() const { return windSpeedHigh_; }
    QDoubleSpinBox* windDirectionLowSpin() const { return windDirectionLow_; }
    QDoubleSpinBox* windDirectionHighSpin() const { return windDirectionHigh_; }
    QSpinBox* windSpeedBinsSpin() const { return windSpeedBins_; }
    QCheckBox* turbulenceCheck(int level) const { return turbulence_[level]; }  // 0 none .. 3 severe
    QChartView* windChartView() const { return windChart_; }                    // survival against wind speed
    QTableWidget* windTable() const { return windTable_; }                      // per plan and wind class
    QWidget* mapWidget() const;
    QString message() const;
    QString statusText() const;
    QString explanationText() const;  // empty when predicted and flown outcomes agree
    // The figure data shown now (null until the margins are computed) and where flight `index`'s
    // cell sits in mapWidget() coordinates ((-1, -1): not shown).
    std::shared_ptr<const CampaignMapData> mapData() const { return mapData_; }
    QPoint flightCellCentre(std::size_t index) const;
    // The last case flown by a click, judged as the campaign judges its flights.
    std::optional<campaign::FlightOutcome> lastFlownCase() const { return lastFlown_; }

signals:
    void runFinished(bool stored);  // after each finished run (false: failed or cancelled)
    void mapUpdated();              // the figure data was recomputed
    // A case was flown and stored as the Document's simulation (index into the campaign's flights).
    void caseFlown(int index);
    // The explanation line's link: the user guide, at the section named ("Campaign").
    void userGuideRequested(const QString& section);

private:
    friend class CampaignCanvas;
    void refreshPlans();
    void refreshResult();
    void refreshExplanation();
    void refreshWind();  // the wind widgets from the project's campaign block
    void commitWind();   // the wind widgets into the project (one undoable edit)
    void refreshStatus();
    void scheduleMap();
    void updateControls();
    void onRunFinished(const studio::JobOutcome<std::shared_ptr<const campaign::StoredCampaign>>& outcome);
    void showMessage(const QString& text, bool error = true);

    studio::Document* document_;
    studio::BackgroundJob<std::shared_ptr<const campaign::StoredCampaign>>* job_;
    studio::BackgroundJob<std::shared_ptr<const CampaignMapData>>* mapJob_;
    studio::BackgroundJob<sim::SimulationResult>* flyJob_;
    QListWidget* plans_;
    QComboBox* modeChoice_;
    QLineEdit* modeSpec_;
    QComboBox* sampling_;
    QSpinBox* times_;
    QSpinBox* samples_;
    QSpinBox* seed_;
    DetectionChoice* detection_;
    QComboBox* allocation_;
    QComboBox* contingency_;
    QCheckBox* keepReadyPlan_;
    QComboBox* capacityChoice_;
    QDoubleSpinBox* capacityLow_;
    QDoubleSpinBox* capacityHigh_;
    QDoubleSpinBox* degradedThreshold_;
    QSpinBox* jobs_;
    QPushButton* runButton_;
    QPushButton* cancelButton_;
    QPushButton* clearButton_;
    QProgressBar* progress_;
    QLabel* stage_;
    QLabel* message_;
    QLabel* status_;
    QLabel* explanation_;  // why predicted and flown outcomes disagree, when they do
    QTableWidget* survival_;
    QTableWidget* confusion_;
    QLabel* branchConfusionTitle_;
    QTableWidget* branchConfusion_;
    QCheckBox* windOn_;
    QLineEdit* windSpeeds_;
    QLineEdit* windDirections_;
    QDoubleSpinBox* windSpeedLow_;
    QDoubleSpinBox* windSpeedHigh_;
    QDoubleSpinBox* windDirectionLow_;
    QDoubleSpinBox* windDirectionHigh_;
    QSpinBox* windSpeedBins_;
    QCheckBox* turbulence_[4];
    QChartView* windChart_;
    QTableWidget* windTable_;
    CampaignCanvas* canvas_;
    QTabWidget* tabs_;
    QScrollArea* scroll_;
    std::shared_ptr<const CampaignMapData> mapData_;
    std::optional<campaign::FlightOutcome> lastFlown_;
    // The case being flown: its stored outcome (index, time, mode) and planner.
    campaign::FlightOutcome flying_;
    QString flyingPlanner_;
    std::vector<sim::FaultEvent> flyingFaults_;
    double flyingThreshold_ = 1.0;
};

}  // namespace mavrisk::widgets
