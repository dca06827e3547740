#include "widgets/mission/simulation_panel.h"

#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QStyle>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/planning/design_store.h"
#include "core/planning/mission.h"
#include "core/project/contingency_flight.h"
#include "core/project/contingency_store.h"
#include "core/project/flight.h"
#include "core/sim/simulation_json.h"
#include "studio/background_job.h"
#include "studio/document.h"
#include "widgets/mission/contingency_choice.h"
#include "widgets/mission/detection_choice.h"
#include "widgets/mission/simulation_plots.h"

namespace mavrisk::widgets {

namespace {

enum FaultColumn { RotorColumn, TimeColumn, CapacityColumn };

QString fixedText(double v, int decimals = 3) { return QString::number(v, 'f', decimals); }

// The modes a flight's detector can declare, as `mavrisk simulate --contingency tree` asks its tree
// for: every non-empty set of the faulted rotors (a double fault may be declared one rotor at a time).
std::vector<FaultCase> declarableModes(const std::vector<sim::FaultEvent>& faults) {
    std::vector<int> rotors;
    for (const sim::FaultEvent& ev : faults)
        if (std::find(rotors.begin(), rotors.end(), ev.rotor) == rotors.end()) rotors.push_back(ev.rotor);
    std::vector<FaultCase> modes;
    if (rotors.empty() || rotors.size() > 4) return modes;
    for (unsigned mask = 1; mask < (1u << rotors.size()); ++mask) {
        FaultCase f;
        for (std::size_t k = 0; k < rotors.size(); ++k)
            if (mask & (1u << k)) f.faults.push_back({rotors[k], 0.0});
        modes.push_back(f);
    }
    return modes;
}

// The tree flights of `planner` use: the grid step of its stored tree, else the flight default.
ContingencyFlightSettings contingencyFlightSettings(const Project& project, const std::string& planner,
                                                    ContingencyMode mode) {
    ContingencyFlightSettings s;
    s.mode = mode;
    if (project.contingency)
        if (const planning::ContingencyTree* t = project.contingency->treeOf(planner))
            s.treeStep_s = t->settings.step_s;
    return s;
}

}  // namespace

SimulationPanel::SimulationPanel(studio::Document* document, QWidget* parent)
    : QWidget(parent), document_(document), job_(new studio::BackgroundJob<sim::SimulationResult>(this)) {
    auto* controls = new QWidget;
    auto* side = new QVBoxLayout(controls);
    side->setContentsMargins(0, 0, 0, 0);

    // Plan.
    auto* planBox = new QGroupBox(tr("Plan"));
    auto* planLayout = new QVBoxLayout(planBox);
    planCombo_ = new QComboBox;
    planCombo_->setToolTip(tr("The stored comparison's planner whose plan is flown (the selected planner)"));
    planInfo_ = new QLabel;
    planInfo_->setWordWrap(true);
    planLayout->addWidget(planCombo_);
    planLayout->addWidget(planInfo_);
    side->addWidget(planBox);

    // Fault events.
    auto* faultBox = new QGroupBox(tr("Fault events"));
    auto* faultLayout = new QVBoxLayout(faultBox);
    faultTable_ = new QTableWidget(0, 3);
    faultTable_->setHorizontalHeaderLabels({tr("rotor"), tr("time [s]"), tr("capacity [0..1] or stopped")});
    faultTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    faultTable_->verticalHeader()->setVisible(false);
    faultTable_->setToolTip(
        tr("From the given time the rotor (numbered from 1) keeps this capacity: 0 failed, 1 healthy; "
           "\"stopped\": its motor dies and the rotor spins down through the motor lag"));
    faultTable_->setMinimumHeight(90);
    faultLayout->addWidget(faultTable_);
    auto* rowButtons = new QHBoxLayout;
    auto* add = new QPushButton(tr("Add"));
    auto* remove = new QPushButton(tr("Remove"));
    rowButtons->addWidget(add);
    rowButtons->addWidget(remove);
    faultLayout->addLayout(rowButtons);
    auto* fromMap = new QPushButton(tr("Use the readiness map's selection"));
    fromMap->setToolTip(tr("The selected fault at the selected time of the readiness map / path slider"));
    auto* worst = new QPushButton(tr("Worst moment"));
    worst->setToolTip(
        tr("The selected fault at the time of its most negative margin on the plan (no fault selected: "
           "the worst single fault)"));
    faultLayout->addWidget(fromMap);
    faultLayout->addWidget(worst);
    side->addWidget(faultBox);

    // Controller.
    auto* controllerBox = new QGroupBox(tr("Controller"));
    auto* form = new QFormLayout(controllerBox);
    form->setRowWrapPolicy(QFormLayout::WrapLongRows);
    estimation_ = new QCheckBox(tr("RLS capacity estimation"));
    estimation_->setChecked(true);
    estimation_->setToolTip(tr("Off: fault-ignorant (the allocation assumes healthy rotors)"));
    allocation_ = new QComboBox;
    allocation_->addItem(tr("prioritised"), QStringLiteral("prioritised"));
    allocation_->addItem(tr("pinv (clipped, eq. 42)"), QStringLiteral("pinv"));
    allocation_->addItem(tr("bvls (eq. 31)"), QStringLiteral("bvls"));
    allocation_->setToolTip(
        tr("prioritised realises every wrench inside the believed admissible set; outside it keeps thrust and "
           "the thrust axis before yaw. pinv clips the pseudo-inverse, as the paper (and, near the limits, "
           "PX4's allocator) does"));
    detection_ = new DetectionChoice(false);
    detection_->combo()->setToolTip(
        tr("Which capacities the allocation is given. rls: a rotor whose estimate stays below the threshold for "
           "the hold time is declared failed and allocated nothing; estimate allocates the raw RLS estimate (the "
           "paper); ideal tells the true capacities at the fault time, delay the given seconds later (both bypass "
           "the estimator)"));
    attitudeError_ = new QComboBox;
    attitudeError_->addItem(tr("tilt-prioritised"), QStringLiteral("tilt-prioritised"));
    attitudeError_->addItem(tr("geometric"), QStringLiteral("geometric"));
    attitudeError_->setToolTip(
        tr("The exact reference's attitude error. The geometric error hides the thrust axis's error as the yaw "
           "error grows; the tilt-prioritised one keeps it exact and lets yaw lag"));
    attitude_ = new QComboBox;
    attitude_->addItem(tr("exact (thrust-vector inversion)"), QStringLiteral("exact"));
    attitude_->addItem(tr("small-angle (the paper's eq. 26)"), QStringLiteral("small-angle"));
    attitude_->setToolTip(
        tr("Steep plans (such as the calibrated paper mission, ~2 g horizontally) need the exact "
           "reference; the small-angle one loses the vehicle on them"));
    tiltLimit_ = new QDoubleSpinBox;
    tiltLimit_->setRange(10, 89.9);
    tiltLimit_->setDecimals(1);
    tiltLimit_->setValue(89);
    tiltLimit_->setSuffix(tr(" deg"));
    tiltLimit_->setToolTip(tr("The flight ends as a crash when |roll| or |pitch| exceeds this"));
    form->addRow(estimation_);
    form->addRow(tr("Allocation"), allocation_);
    form->addRow(tr("Detection"), detection_);
    form->addRow(tr("Attitude reference"), attitude_);
    form->addRow(tr("Attitude error"), attitudeError_);
    form->addRow(tr("Tilt limit"), tiltLimit_);
    aerodynamics_ = new QCheckBox(tr("Aerodynamics (drag, ground effect)"));
    aerodynamics_->setToolTip(
        tr("Body and rotor drag and ground effect with the airframe's coefficients; off: the paper's vacuum"));
    auto* windRow = new QHBoxLayout;
    for (int k = 0; k < 3; ++k) {
        wind_[k] = new QDoubleSpinBox;
        wind_[k]->setRange(-sim::kMaxWindSpeed_mps, sim::kMaxWindSpeed_mps);
        wind_[k]->setDecimals(1);
        wind_[k]->setToolTip(tr("Steady wind in the world frame (ENU, z up), at most 50 m/s in magnitude"));
        windRow->addWidget(wind_[k]);
    }
    turbulence_ = new QComboBox;
    turbulence_->addItem(tr("none"), QString());
    for (const char* name : {"light", "moderate", "severe"}) turbulence_->addItem(tr(name), QString::fromLatin1(name));
    turbulence_->setToolTip(tr("Dryden turbulence (MIL-F-8785C low altitude): wind at 6 m of 15, 30 or 45 kt"));
    turbulenceSeed_ = new QSpinBox;
    turbulenceSeed_->setRange(0, std::numeric_limits<int>::max());
    turbulenceSeed_->setToolTip(tr("The turbulence's seed: the same seed flies the same air"));
    auto* turbulenceRow = new QHBoxLayout;
    turbulenceRow->addWidget(turbulence_, 1);
    turbulenceRow->addWidget(turbulenceSeed_);
    form->addRow(aerodynamics_);
    form->addRow(tr("Wind x, y, z [m/s]"), windRow);
    form->addRow(tr("Turbulence, seed"), turbulenceRow);
    contingency_ = new QComboBox;
    contingency_->addItem(tr("off"), QStringLiteral("off"));
    contingency_->addItem(tr("tree (stored branches)"), QStringLiteral("tree"));
    contingency_->addItem(tr("online (replanned)"), QStringLiteral("online"));
    contingency_->setToolTip(
        tr("At each fault detection switch the reference to a recovery branch of the detected mode "
           "(CLI: simulate --contingency). tree: the branch of the project's stored contingency tree at the "
           "next grid time; online: a branch planned from the flown state, in effect 0.05 s after the detection"));
    contingencyInfo_ = new QLabel;
    contingencyInfo_->setWordWrap(true);
    contingencyInfo_->setObjectName(QStringLiteral("contingencyInfo"));
    computeTree_ = new QPushButton(tr("Compute the tree..."));
    computeTree_->setToolTip(tr("Plan the contingency tree of this plan in the Contingency dock"));
    form->addRow(tr("Contingency"), contingency_);
    keepReadyPlan_ = makeKeepReadyPlanCheckBox();
    form->addRow(QString(), keepReadyPlan_);
    form->addRow(contingencyInfo_);
    form->addRow(computeTree_);
    side->addWidget(controllerBox);

    // Run.
    auto* runRow = new QHBoxLayout;
    runButton_ = new QPushButton(tr("Run"));
    cancelButton_ = new QPushButton(tr("Cancel"));
    cancelButton_->setEnabled(false);
    runRow->addWidget(runButton_);
    runRow->addWidget(cancelButton_);
    side->addLayout(runRow);
    progress_ = new QProgressBar;
    progress_->setRange(0, 1000);
    progress_->setValue(0);
    progress_->setTextVisible(false);
    side->addWidget(progress_);
    stage_ = new QLabel;
    stage_->setObjectName("simulationStage");
    side->addWidget(stage_);
    message_ = new QLabel;
    message_->setWordWrap(true);
    message_->setVisible(false);
    side->addWidget(message_);
    side->addStretch(1);
    controls->setMaximumWidth(360);

    // Plots.
    auto* right = new QVBoxLayout;
    right->setSpacing(4);
    metrics_ = new QLabel;
    metrics_->setWordWrap(true);
    metrics_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    right->addWidget(metrics_);
    // The plots scroll in a column of their own (as in a flight-log viewer), each at a readable
    // height: on a 1280 x 800 screen the dock is lower than the five together, and the body rates
    // were below its fold. The settings column beside them stays in place.
    auto* plots = new QWidget;
    auto* grid = new QGridLayout(plots);
    grid->setContentsMargins(0, 0, 0, 0);
    grid->setSpacing(4);
    for (int k = 0; k < kCharts; ++k) {
        views_[k] = new QChartView;
        views_[k]->setRenderHint(QPainter::Antialiasing);
        views_[k]->setMinimumSize(220, kPlotMinimumHeight);
        if (k < 4)
            grid->addWidget(views_[k], k / 2, k % 2);
        else if (k == 4)
            grid->addWidget(views_[k], 2, 0, 1, 2);  // body rates across the bottom (in the vacuum)
        else
            grid->addWidget(views_[k], 3, k - 5);  // airspeed, aerodynamic force
    }
    plotScroll_ = new QScrollArea;
    plotScroll_->setObjectName(QStringLiteral("simulationPlots"));
    plotScroll_->setWidget(plots);
    plotScroll_->setWidgetResizable(true);
    plotScroll_->setFrameShape(QFrame::NoFrame);
    plotScroll_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    plotScroll_->setMinimumHeight(kPlotMinimumHeight);
    plotScroll_->viewport()->installEventFilter(this);
    right->addWidget(plotScroll_, 1);

    // The settings column scrolls, so the dock can share the window's height with the editor.
    auto* controlsScroll = new QScrollArea;
    controlsScroll->setWidget(controls);
    controlsScroll->setWidgetResizable(true);
    controlsScroll->setFrameShape(QFrame::NoFrame);
    controlsScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    // Never narrower than the settings need beside a vertical scroll bar (it does not scroll sideways): in a
    // narrow dock the controller's fields go under their labels.
    controlsScroll->setMaximumWidth(380);
    controlsScroll->setMinimumWidth(std::min(
        380,
        controls->minimumSizeHint().width() + controlsScroll->style()->pixelMetric(QStyle::PM_ScrollBarExtent) + 4));
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);  // the plots' column gets the pixels
    layout->addWidget(controlsScroll);
    layout->addLayout(right, 1);

    connect(planCombo_, &QComboBox::currentIndexChanged, this, [this] {
        if (refreshing_) return;
        document_->setSelectedPlanner(planCombo_->currentText());
    });
    connect(add, &QPushButton::clicked, this, [this] {
        const double t = document_->currentTime();
        addFaultEvent(1, std::isfinite(t) ? t : 0.0, 0.0);
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        const int row = faultTable_->currentRow();
        if (faultTable_->rowCount() == 0) return;
        refreshing_ = true;
        faultTable_->removeRow(row >= 0 ? row : faultTable_->rowCount() - 1);
        refreshing_ = false;
        commitSettings(tr("Remove fault event"));
    });
    connect(faultTable_, &QTableWidget::itemChanged, this, [this] {
        if (!refreshing_) commitSettings(tr("Edit fault event"));
    });
    connect(estimation_, &QCheckBox::toggled, this, [this](bool on) {
        if (!refreshing_) commitSettings(on ? tr("RLS estimation on") : tr("RLS estimation off"));
    });
    connect(allocation_, &QComboBox::currentIndexChanged, this, [this] {
        if (!refreshing_) commitSettings(tr("Allocation %1").arg(allocation_->currentData().toString()));
    });
    connect(attitude_, &QComboBox::currentIndexChanged, this, [this] {
        if (!refreshing_) commitSettings(tr("Attitude reference %1").arg(attitude_->currentData().toString()));
    });
    connect(attitudeError_, &QComboBox::currentIndexChanged, this, [this] {
        if (!refreshing_) commitSettings(tr("Attitude error %1").arg(attitudeError_->currentData().toString()));
    });
    connect(detection_->combo(), &QComboBox::currentIndexChanged, this, [this] {
        if (!refreshing_) commitSettings(tr("Detection %1").arg(detection_->combo()->currentData().toString()));
    });
    connect(detection_->delaySpin(), &QDoubleSpinBox::editingFinished, this, [this] {
        if (!refreshing_) commitSettings(tr("Detection delay %1 s").arg(detection_->delaySpin()->value()));
    });
    connect(tiltLimit_, &QDoubleSpinBox::editingFinished, this, [this] {
        if (!refreshing_) commitSettings(tr("Tilt limit %1 deg").arg(tiltLimit_->value(), 0, 'f', 1));
    });
    connect(aerodynamics_, &QCheckBox::toggled, this, [this](bool on) {
        if (!refreshing_) commitSettings(on ? tr("Aerodynamics on") : tr("Aerodynamics off"));
    });
    for (QDoubleSpinBox* spin : wind_)
        connect(spin, &QDoubleSpinBox::editingFinished, this, [this] {
            if (!refreshing_)
                commitSettings(
                    tr("Wind [%1, %2, %3] m/s").arg(wind_[0]->value()).arg(wind_[1]->value()).arg(wind_[2]->value()));
        });
    connect(turbulence_, &QComboBox::currentIndexChanged, this, [this] {
        if (!refreshing_) commitSettings(tr("Turbulence %1").arg(turbulence_->currentText()));
    });
    connect(turbulenceSeed_, &QSpinBox::editingFinished, this, [this] {
        if (!refreshing_) commitSettings(tr("Turbulence seed %1").arg(turbulenceSeed_->value()));
    });
    connect(contingency_, &QComboBox::currentIndexChanged, this, [this] {
        if (refreshing_) return;
        document_->setSimulationContingency(
            parseContingencyMode(contingency_->currentData().toString().toStdString(), "contingency"));
    });
    connect(computeTree_, &QPushButton::clicked, this, [this] {
        const std::optional<std::vector<sim::FaultEvent>> faults = tableFaults(nullptr);
        emit treeRequested(planCombo_->currentText(), faults ? declarableModes(*faults) : std::vector<FaultCase>{});
    });
    connect(document_, &studio::Document::simulationContingencyChanged, this, &SimulationPanel::refreshContingency);
    connect(document_, &studio::Document::contingencyChanged, this, &SimulationPanel::refreshContingency);
    connect(fromMap, &QPushButton::clicked, this, &SimulationPanel::useReadinessSelection);
    connect(worst, &QPushButton::clicked, this, &SimulationPanel::useWorstMoment);
    connect(runButton_, &QPushButton::clicked, this, &SimulationPanel::run);
    connect(cancelButton_, &QPushButton::clicked, this, &SimulationPanel::cancel);

    connect(job_, &studio::JobSignals::progressChanged, this, [this](double fraction, const QString& stage) {
        progress_->setValue(static_cast<int>(std::lround(1000 * fraction)));
        stage_->setText(tr("Running %1: %2").arg(runningPlanner_, stage));
    });
    connect(job_, &studio::JobSignals::busyChanged, this, [this](bool busy) {
        runButton_->setEnabled(!busy);
        cancelButton_->setEnabled(busy);
        // Empty after a cancel or a failure; a delivered run fills it (onJobFinished comes next).
        if (!busy) progress_->setValue(0);
    });
    job_->setOnFinished([this](const auto& outcome) { onJobFinished(outcome); });

    connect(document_, &studio::Document::designChanged, this, &SimulationPanel::refreshPlans);
    // The design's inputs: an edit or its undo makes the plan stale or current again.
    for (auto inputChanged : {&studio::Document::projectChanged, &studio::Document::missionChanged,
                              &studio::Document::plannerSettingsChanged, &studio::Document::wrenchModelChanged})
        connect(document_, inputChanged, this, &SimulationPanel::refreshPlans);
    connect(document_, &studio::Document::selectedPlannerChanged, this, &SimulationPanel::refreshPlans);
    connect(document_, &studio::Document::simulationChanged, this, &SimulationPanel::refreshPlots);
    connect(document_, &studio::Document::simulationSettingsChanged, this, &SimulationPanel::refreshSettings);
    connect(document_, &studio::Document::projectReplaced, this, [this] {
        if (job_->isBusy()) cancel();  // a run of the previous project must not land in the new one
        stage_->clear();               // "Done ... crashed" was about the previous project
        progress_->setValue(0);
        refreshSettings();
        refreshPlans();
    });
    refreshSettings();
    refreshPlans();
    refreshPlots();
}

SimulationPanel::~SimulationPanel() { job_->cancelAndWait(); }

bool SimulationPanel::eventFilter(QObject* watched, QEvent* event) {
    if (watched == plotScroll_->viewport() && event->type() == QEvent::Resize) fitPlotHeights();
    return QWidget::eventFilter(watched, event);
}

void SimulationPanel::fitPlotHeights() {
    const auto* grid = static_cast<QGridLayout*>(plotScroll_->widget()->layout());
    const int rows = views_[kCharts - 1]->isHidden() ? 3 : 4;  // the air's plots: a fourth row
    const int share = (plotScroll_->viewport()->height() - (rows - 1) * grid->verticalSpacing()) / rows;
    const int height = share >= kPlotFitHeight ? kPlotFitHeight : kPlotMinimumHeight;
    for (QChartView* v : views_)
        if (v->minimumHeight() != height) v->setMinimumHeight(height);
}

QComboBox* SimulationPanel::detectionCombo() const { return detection_->combo(); }
QDoubleSpinBox* SimulationPanel::detectionDelaySpin() const { return detection_->delaySpin(); }
QString SimulationPanel::message() const { return message_->isHidden() ? QString() : message_->text(); }
QString SimulationPanel::metricsText() const { return metrics_->text(); }
QChart* SimulationPanel::chart(int index) const {
    return index >= 0 && index < kCharts ? views_[index]->chart() : nullptr;
}
bool SimulationPanel::isRunning() const { return job_->isBusy(); }

void SimulationPanel::showMessage(const QString& text, bool error) {
    message_->setText(text);
    message_->setStyleSheet(error ? QStringLiteral("color: #b00000") : QString());
    message_->setVisible(!text.isEmpty());
}

void SimulationPanel::refreshSettings() {
    // The defaults of every plan flight (core/project/flight.h): the project's simulation block, with the
    // exact attitude reference and an 89 deg tilt limit unless the block names others.
    const sim::SimulationSettings settings = planFlightSettings(document_->project());
    refreshing_ = true;
    estimation_->setChecked(settings.estimation.enabled);
    allocation_->setCurrentIndex(
        allocation_->findData(QString::fromLatin1(sim::allocationMethodName(settings.allocation))));
    attitude_->setCurrentIndex(
        attitude_->findData(QString::fromLatin1(sim::attitudeReferenceName(settings.attitudeReference))));
    attitudeError_->setCurrentIndex(
        attitudeError_->findData(QString::fromLatin1(sim::attitudeErrorLawName(settings.attitudeError))));
    detection_->setSettings(settings.detection);
    tiltLimit_->setValue(settings.limits.maxTilt_rad * 180 / std::numbers::pi);
    const sim::AerodynamicsSettings& air = settings.air;
    aerodynamics_->setChecked(air.enabled);
    for (int k = 0; k < 3; ++k) {
        wind_[k]->setValue(air.wind_mps[k]);
        wind_[k]->setEnabled(air.enabled);
    }
    turbulence_->setCurrentIndex(air.turbulence.enabled ? turbulence_->findData(QString::fromLatin1(
                                                              sim::turbulenceIntensityName(air.turbulence.intensity)))
                                                        : 0);
    turbulence_->setEnabled(air.enabled);
    turbulenceSeed_->setValue(
        static_cast<int>(std::min<std::uint64_t>(air.turbulence.seed.value_or(1), std::numeric_limits<int>::max())));
    turbulenceSeed_->setEnabled(air.turbulence.enabled);
    static const std::vector<sim::FaultEvent> none;
    const std::vector<sim::FaultEvent>& events =
        document_->project().simulation ? document_->project().simulation->settings.faults : none;
    const std::optional<std::vector<sim::FaultEvent>> shown = tableFaults(nullptr);
    if (!shown || *shown != events) {
        // Texts are set in place when the row count matches: this may run inside the table's own
        // itemChanged (a refused cell), where removing its items is not allowed.
        if (faultTable_->rowCount() != static_cast<int>(events.size()))
            faultTable_->setRowCount(static_cast<int>(events.size()));
        for (int row = 0; row < faultTable_->rowCount(); ++row) {
            const sim::FaultEvent& ev = events[static_cast<std::size_t>(row)];
            const QString texts[3] = {
                QString::number(ev.rotor + 1), QString::number(ev.time_s, 'g', 10),
                ev.kind == sim::FaultKind::Stopped ? QStringLiteral("stopped") : QString::number(ev.capacity, 'g', 10)};
            for (int column = 0; column < 3; ++column) {
                if (QTableWidgetItem* item = faultTable_->item(row, column))
                    item->setText(texts[column]);
                else
                    faultTable_->setItem(row, column, new QTableWidgetItem(texts[column]));
            }
        }
    }
    refreshing_ = false;
}

sim::SimulationSettings SimulationPanel::formSettings(sim::SimulationSettings base) const {
    base.allocation = sim::parseAllocationMethod(allocation_->currentData().toString().toStdString(), "allocation");
    base.attitudeError =
        sim::parseAttitudeErrorLaw(attitudeError_->currentData().toString().toStdString(), "attitude_error");
    base.detection = detection_->settings(base.detection);
    return base;
}

bool SimulationPanel::commitSettings(const QString& text) {
    const auto refuse = [&](const QString& message) {
        showMessage(message);
        refreshSettings();
        return false;
    };
    QString error;
    std::optional<std::vector<sim::FaultEvent>> faults = tableFaults(&error);
    if (!faults) return refuse(error);
    const Project& project = document_->project();
    sim::SimulationSetup setup = project.simulation.value_or(sim::SimulationSetup{});
    const sim::SimulationSettings shown = planFlightSettings(project);  // what the form showed
    setup.settings.estimation.enabled = estimation_->isChecked();
    const sim::SimulationSettings chosen = formSettings(shown);
    // A plan-flight default becomes the block's own value only when the user changes it.
    if (chosen.allocation != shown.allocation) {
        setup.settings.allocation = chosen.allocation;
        setup.allocationGiven = true;
    }
    if (chosen.detection != shown.detection) {
        setup.settings.detection = chosen.detection;
        setup.detectionGiven = true;
    }
    setup.settings.attitudeError = chosen.attitudeError;
    const sim::AttitudeReference attitude = attitude_->currentData().toString() == QStringLiteral("exact")
                                                ? sim::AttitudeReference::Exact
                                                : sim::AttitudeReference::SmallAngle;
    if (attitude != shown.attitudeReference) {
        setup.settings.attitudeReference = attitude;
        setup.attitudeReferenceGiven = true;
    }
    if (std::abs(tiltLimit_->value() - shown.limits.maxTilt_rad * 180 / std::numbers::pi) > 0.05) {
        setup.settings.limits.maxTilt_rad = tiltLimit_->value() * std::numbers::pi / 180;
        setup.maxTiltGiven = true;
    }
    setup.settings.faults = std::move(*faults);
    // The air: off is the vacuum, whatever the other fields show.
    sim::AerodynamicsSettings air;
    if (aerodynamics_->isChecked()) {
        air = setup.settings.air;
        air.enabled = true;
        air.wind_mps = {wind_[0]->value(), wind_[1]->value(), wind_[2]->value()};
        const QString intensity = turbulence_->currentData().toString();
        air.turbulence = {};
        if (!intensity.isEmpty()) {
            air.turbulence.enabled = true;
            air.turbulence.intensity = sim::parseTurbulenceIntensity(intensity.toStdString(), "turbulence");
            air.turbulence.seed = static_cast<std::uint64_t>(turbulenceSeed_->value());
        }
    }
    setup.settings.air = air;
    if (project.simulation ? setup == *project.simulation : setup == sim::SimulationSetup{}) return true;
    const QString m = document_->editSimulation(setup, text).message();
    if (!m.isEmpty()) return refuse(m);
    showMessage({});
    return true;
}

QString SimulationPanel::planInfoText() const { return planInfo_->text(); }

void SimulationPanel::refreshPlans() {
    refreshing_ = true;
    planCombo_->clear();
    const auto& design = document_->project().design;
    if (design)
        for (const planning::PlannerRun& r : design->result.atComparison)
            if (r.plan.trajectory) planCombo_->addItem(QString::fromStdString(r.name));
    const int index = planCombo_->findText(document_->selectedPlanner());
    planCombo_->setCurrentIndex(index >= 0 ? index : (planCombo_->count() ? 0 : -1));
    refreshing_ = false;
    const planning::PlannerRun* run =
        design ? planning::findComparisonRun(design->result, planCombo_->currentText().toStdString()) : nullptr;
    if (!design)
        planInfo_->setText(tr("No planner comparison in the project: run one in the Planners dock."));
    else if (!run)
        planInfo_->setText(tr("Choose a plan."));
    else
        planInfo_->setText(tr("T = %1 s, %2 samples%3")
                               .arg(fixedText(run->plan.duration_s, 2))
                               .arg(run->plan.samples.size())
                               .arg(document_->designIsCurrent()
                                        ? QString()
                                        : tr("; stale: the inputs changed since it was computed")));
    runButton_->setEnabled(run && !job_->isBusy());
    refreshContingency();
}

QString SimulationPanel::contingencyText() const { return contingencyInfo_->text(); }

void SimulationPanel::refreshContingency() {
    const ContingencyMode mode = document_->simulationContingency();
    refreshing_ = true;
    contingency_->setCurrentIndex(contingency_->findData(QString::fromLatin1(contingencyModeName(mode))));
    refreshing_ = false;
    keepReadyPlan_->setEnabled(mode != ContingencyMode::Off);
    bool needTree = false;
    QString text;
    const Project& project = document_->project();
    const std::string planner = planCombo_->currentText().toStdString();
    if (mode == ContingencyMode::Online) {
        text = tr("A branch is planned from the flown state at each detection (continue, else stop).");
    } else if (mode == ContingencyMode::Tree) {
        const planning::ContingencyTree* tree = project.contingency ? project.contingency->treeOf(planner) : nullptr;
        if (!tree) {
            text = tr("Tree mode needs the contingency tree of %1: none is stored.").arg(planCombo_->currentText());
            needTree = !planner.empty();
        } else if (!document_->contingencyIsCurrent()) {
            text = tr("Tree mode needs a current contingency tree of %1: the stored one is stale (the design or its "
                      "inputs changed).")
                       .arg(planCombo_->currentText());
            needTree = true;
        } else {
            text = tr("Flies the stored tree of %1 (%2 s grid, %3 cells, detection %4).")
                       .arg(planCombo_->currentText())
                       .arg(tree->settings.step_s, 0, 'g', 4)
                       .arg(tree->cells.size())
                       .arg(QString::fromStdString(tree->settings.detection));
        }
    }
    contingencyInfo_->setText(text);
    contingencyInfo_->setVisible(!text.isEmpty());
    computeTree_->setVisible(needTree);
}

void SimulationPanel::refreshPlots() {
    const auto& run = document_->simulation();
    QChart* charts[kCharts];
    if (run) {
        charts[0] = makePositionChart(*run);
        charts[1] = makeTrackingErrorChart(*run);
        charts[2] = makeRotorSpeedChart(*run);
        charts[3] = makeCapacityChart(*run);
        charts[4] = makeBodyRateChart(*run);
        charts[5] = makeAirspeedChart(*run);
        charts[6] = makeAerodynamicForceChart(*run);
        metrics_->setText(simulationMetricsText(*run));
    } else {
        const char* titles[] = {"Position [m]",          "Tracking error [m]", "Rotor speeds [rad/s]",
                                "Rotor capacity [0..1]", "Body rates [rad/s]", "Airspeed [m/s]",
                                "Aerodynamic force [N]"};
        for (int k = 0; k < kCharts; ++k) {
            charts[k] = new QChart;
            charts[k]->setTitle(tr("%1: no simulation yet").arg(QString::fromLatin1(titles[k])));
        }
        metrics_->setText(tr("No simulation yet: choose a plan and fault events, then Run."));
    }
    for (int k = 0; k < kCharts; ++k) {
        QChart* old = views_[k]->chart();
        // QChartView raises its own minimum to its chart's and never lowers it: after a second run the
        // plots grew wider than their column (no horizontal scrolling) and were cut at the right.
        charts[k]->setMinimumSize(0, 0);
        views_[k]->setMinimumWidth(220);
        views_[k]->setChart(charts[k]);  // the view owns the new chart; the old one is ours to delete
        delete old;
    }
    // The air's plots only for a flight in the air (the vacuum has none to show).
    const bool air = run && run->result.settings.air.enabled;
    for (int k = 5; k < kCharts; ++k) views_[k]->setHidden(!air);
    fitPlotHeights();
}

void SimulationPanel::addFaultEvent(int rotor, double time_s, double capacity, sim::FaultKind kind) {
    refreshing_ = true;
    const int row = faultTable_->rowCount();
    faultTable_->insertRow(row);
    faultTable_->setItem(row, RotorColumn, new QTableWidgetItem(QString::number(rotor)));
    faultTable_->setItem(row, TimeColumn, new QTableWidgetItem(fixedText(time_s)));
    faultTable_->setItem(
        row, CapacityColumn,
        new QTableWidgetItem(kind == sim::FaultKind::Stopped ? QStringLiteral("stopped") : QString::number(capacity)));
    refreshing_ = false;
    commitSettings(tr("Add fault event"));
}

void SimulationPanel::clearFaultEvents() {
    if (faultTable_->rowCount() == 0) return;
    refreshing_ = true;
    faultTable_->setRowCount(0);
    refreshing_ = false;
    commitSettings(tr("Clear fault events"));
}

void SimulationPanel::setFaultRows(const std::vector<sim::FaultEvent>& events, const QString& text) {
    refreshing_ = true;
    faultTable_->setRowCount(0);
    for (const sim::FaultEvent& ev : events) {
        const int row = faultTable_->rowCount();
        faultTable_->insertRow(row);
        faultTable_->setItem(row, RotorColumn, new QTableWidgetItem(QString::number(ev.rotor + 1)));
        faultTable_->setItem(row, TimeColumn, new QTableWidgetItem(fixedText(ev.time_s)));
        faultTable_->setItem(row, CapacityColumn, new QTableWidgetItem(QString::number(ev.capacity)));
    }
    refreshing_ = false;
    commitSettings(text);
}

bool SimulationPanel::useReadinessSelection() {
    const FaultCase& fault = document_->currentFault();
    if (fault.faults.empty()) {
        showMessage(tr("The readiness map has no fault selected (the current fault case is healthy)."));
        return false;
    }
    std::vector<sim::FaultEvent> events;
    for (const RotorFault& f : fault.faults) events.push_back({document_->currentTime(), f.rotor, f.capacity});
    setFaultRows(events, tr("Fault events from the readiness map"));
    showMessage(tr("Fault %1 at t = %2 s (the readiness map's selection).")
                    .arg(QString::fromStdString(fault.name()), fixedText(document_->currentTime(), 2)),
                false);
    return true;
}

bool SimulationPanel::useWorstMoment() {
    const auto& design = document_->project().design;
    const planning::PlannerRun* run =
        design ? planning::findComparisonRun(design->result, planCombo_->currentText().toStdString()) : nullptr;
    if (!run) {
        showMessage(tr("No plan chosen: the worst moment is looked up on the chosen plan's readiness margins."));
        return false;
    }
    const FaultCase current = document_->currentFault();
    // The modes to search: the current fault when it is a mode of interest; none selected: every single fault.
    std::vector<std::size_t> modes;
    for (std::size_t m = 0; m < design->modes.size(); ++m)
        if (current.faults.empty() ? design->modes[m].order() == 1 : design->modes[m] == current) modes.push_back(m);
    if (modes.empty()) {
        showMessage(current.faults.empty()
                        ? tr("The stored design has no single-fault mode of interest.")
                        : tr("Fault %1 is not a mode of interest of the stored design: it has no margins on the plan.")
                              .arg(QString::fromStdString(current.name())));
        return false;
    }
    const std::optional<planning::WorstMoment> worst = planning::worstMoment(*design, *run, modes);
    if (!worst) {
        showMessage(tr("The plan of %1 has no readiness margins.").arg(planCombo_->currentText()));
        return false;
    }
    const FaultCase& fault = design->modes[worst->mode];
    const double t = worst->time_s;
    std::vector<sim::FaultEvent> events;
    for (const RotorFault& f : fault.faults) events.push_back({t, f.rotor, f.capacity});
    setFaultRows(events, tr("Fault events at the worst moment"));
    if (fault != current) document_->setCurrentFault(fault);
    document_->setCurrentTime(t);
    showMessage(tr("Fault %1 at t = %2 s: its most negative margin on %3 (%4).")
                    .arg(QString::fromStdString(fault.name()), fixedText(t, 2), planCombo_->currentText(),
                         QString::number(worst->margin, 'g', 4)),
                false);
    return true;
}

sim::SimulationResult SimulationPanel::Request::fly(ProgressSink* progress) const {
    if (!supervisor) return flyPlan(airframe, flight, progress);
    PlanFlight f = flight;
    f.options.supervisor = supervisor();
    return flyPlan(airframe, f, progress);
}

std::optional<SimulationPanel::Request> SimulationPanel::buildRequest(QString* message) const {
    const auto fail = [&](const QString& text) -> std::optional<Request> {
        if (message) *message = text;
        return std::nullopt;
    };
    const auto& design = document_->project().design;
    if (!design) return fail(tr("No planner comparison in the project: run one in the Planners dock."));
    const QString planner = planCombo_->currentText();
    const planning::PlannerRun* run = planning::findComparisonRun(design->result, planner.toStdString());
    if (!run || !run->plan.trajectory)
        return fail(tr("plan: no planner '%1' with a plan in the stored design").arg(planner));

    Request r;
    r.planner = planner;
    r.airframe = document_->airframe();
    sim::SimulationSettings settings = planFlightSettings(document_->project());
    std::optional<std::vector<sim::FaultEvent>> faults = tableFaults(message);
    if (!faults) return std::nullopt;
    settings = formSettings(settings);
    settings.estimation.enabled = estimation_->isChecked();
    settings.attitudeReference = attitude_->currentData().toString() == QStringLiteral("exact")
                                     ? sim::AttitudeReference::Exact
                                     : sim::AttitudeReference::SmallAngle;
    settings.limits.maxTilt_rad = tiltLimit_->value() * std::numbers::pi / 180;
    try {
        const Project& project = document_->project();
        r.flight = planFlight(project, *run, std::move(*faults), std::move(settings));
        const ContingencyMode mode = document_->simulationContingency();
        if (mode != ContingencyMode::Off) {
            // The engine calls of `mavrisk simulate --contingency`: the stored tree when current (tree),
            // and the supervisor that switches at each detection.
            ContingencyFlightSettings contingency = contingencyFlightSettings(project, run->name, mode);
            contingency.keepReadyPlan = keepReadyPlan_->isChecked();
            std::shared_ptr<const planning::ContingencyTree> tree;
            if (mode == ContingencyMode::Tree) {
                const std::vector<FaultCase> modes = declarableModes(r.flight.settings.faults);
                if (modes.empty())
                    return fail(
                        tr("contingency: tree needs one to four faulted rotors to branch for (add a fault "
                           "event)"));
                tree = storedTreeFor(project, run->name, modes, contingency.treeStep_s, contingency.branch,
                                     r.flight.settings.detection);
                if (!tree)
                    return fail(tr("contingency: tree mode needs a current contingency tree of %1 for %2 with "
                                   "detection %3; compute it in the Contingency dock (or fly online)")
                                    .arg(planner, QString::fromStdString(modes.back().name()),
                                         QString::fromStdString(sim::detectionSpec(r.flight.settings.detection))));
            }
            validateContingencyFlightSettings(contingency, "contingency");
            r.supervisor = [project, design, runName = run->name, contingency, tree] {
                const planning::PlannerRun* flown = planning::findComparisonRun(design->result, runName);
                return makeContingencySupervisor(project, *design, *flown, contingency, tree);
            };
        }
    } catch (const std::exception& e) {
        return fail(QString::fromStdString(e.what()));
    }
    return r;
}

std::optional<std::vector<sim::FaultEvent>> SimulationPanel::tableFaults(QString* message) const {
    const auto fail = [&](const QString& text) -> std::optional<std::vector<sim::FaultEvent>> {
        if (message) *message = text;
        return std::nullopt;
    };
    std::vector<sim::FaultEvent> faults;
    const int rotors = document_->airframe().rotorCount();
    for (int row = 0; row < faultTable_->rowCount(); ++row) {
        const auto text = [&](int column) {
            const QTableWidgetItem* item = faultTable_->item(row, column);
            return item ? item->text().trimmed() : QString();
        };
        const QString where = tr("fault %1").arg(row + 1);
        bool ok = false;
        const int rotor = text(RotorColumn).toInt(&ok);
        if (!ok || rotor < 1 || rotor > rotors)
            return fail(tr("%1: rotor '%2' does not exist (the airframe has %3 rotors, numbered from 1)")
                            .arg(where, text(RotorColumn))
                            .arg(rotors));
        const double time = text(TimeColumn).toDouble(&ok);
        if (!ok || !std::isfinite(time) || time < 0)
            return fail(tr("%1: time [s] '%2' must be a number >= 0").arg(where, text(TimeColumn)));
        if (text(CapacityColumn).compare(QStringLiteral("stopped"), Qt::CaseInsensitive) == 0) {
            faults.push_back({time, rotor - 1, 0.0, sim::FaultKind::Stopped});
            continue;
        }
        const double capacity = text(CapacityColumn).toDouble(&ok);
        if (!ok || !std::isfinite(capacity) || capacity < 0 || capacity > 1)
            return fail(tr("%1: capacity '%2' must be in [0, 1] (0 failed, 1 healthy) or \"stopped\"")
                            .arg(where, text(CapacityColumn)));
        faults.push_back({.time_s = time, .rotor = rotor - 1, .capacity = capacity});
    }
    return faults;
}

bool SimulationPanel::run() {
    QString error;
    const std::optional<Request> request = buildRequest(&error);
    if (!request) {
        showMessage(error);
        return false;
    }
    showMessage({});
    runningPlanner_ = request->planner;
    runningFaults_ = request->flight.settings.faults;
    progress_->setValue(0);
    stage_->setText(tr("Running %1: starting").arg(runningPlanner_));
    const Request r = *request;
    job_->submit([r](ProgressSink& progress) -> sim::SimulationResult { return r.fly(&progress); }, true);
    return true;
}

void SimulationPanel::cancel() {
    if (!job_->isBusy()) return;
    job_->cancel();
    stage_->setText(tr("Cancelled; the previous run is kept."));
    emit runFinished(false);
}

void SimulationPanel::onJobFinished(const studio::JobOutcome<sim::SimulationResult>& outcome) {
    if (!outcome.error.isEmpty()) {
        showMessage(tr("The simulation failed: %1").arg(outcome.error));
        stage_->setText(tr("Failed; the previous run is kept."));
        emit runFinished(false);
        return;
    }
    auto run = std::make_shared<studio::SimulationRun>();
    run->planner = runningPlanner_;
    run->faults = runningFaults_;
    run->result = *outcome.value;
    progress_->setValue(1000);
    const QString contingencyOutcome = contingencyOutcomeText(run->result);
    stage_->setText(tr("Done in %1 s: %2 %3")
                        .arg(outcome.elapsed_ms / 1000, 0, 'f', 2)
                        .arg(runningPlanner_)
                        .arg(!contingencyOutcome.isEmpty() ? contingencyOutcome
                             : !run->result.crashed        ? tr("completed")
                             : firstFault(run->result) && run->result.crashTime_s < firstFault(run->result)->time_s
                                 ? tr("crashed before the fault")
                                 : tr("crashed")));
    document_->setSimulation(std::move(run));
    emit runFinished(true);
}

}  // namespace mavrisk::widgets
