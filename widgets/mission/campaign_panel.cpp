#include "widgets/mission/campaign_panel.h"

#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMouseEvent>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStyle>
#include <QTabWidget>
#include <QTableWidget>
#include <QToolTip>
#include <QVBoxLayout>
#include <cmath>
#include <sstream>

#include "core/analysis/faults.h"
#include "core/base/errors.h"
#include "core/planning/design_store.h"
#include "core/project/campaign_json.h"
#include "core/project/contingency_store.h"
#include "core/project/flight.h"
#include "core/sim/simulation_json.h"
#include "studio/background_job.h"
#include "studio/document.h"
#include "widgets/common/plot_frame.h"
#include "widgets/mission/contingency_choice.h"
#include "widgets/mission/detection_choice.h"

namespace mavrisk::widgets {

namespace {
constexpr int kFontPx = 13;
QString pct(double f) { return QString::number(100 * f, 'f', 1); }

const std::optional<sim::TurbulenceIntensity> kTurbulenceLevels[4] = {std::nullopt, sim::TurbulenceIntensity::Light,
                                                                      sim::TurbulenceIntensity::Moderate,
                                                                      sim::TurbulenceIntensity::Severe};

QString windList(const std::vector<double>& values) {
    QStringList items;
    for (double v : values) items << QString::number(v, 'g', 12);
    return items.join(QStringLiteral(", "));
}

// "0, 5, 10" as numbers; throws ValidationError naming `field` on anything else.
std::vector<double> parseWindList(const QString& text, const std::string& field) {
    std::vector<double> values;
    for (const QString& item : text.split(QLatin1Char(','))) {
        bool ok = false;
        const double v = item.trimmed().toDouble(&ok);
        if (!ok || !std::isfinite(v))
            throw ValidationError(
                field, "needs comma-separated numbers (e.g. 0, 5, 10), got \"" + text.left(60).toStdString() + "\"");
        values.push_back(v);
    }
    return values;
}

QString windClassLabel(const campaign::WindClass& c) {
    const QString speed = c.speedLow_mps == c.speedHigh_mps
                              ? QString::number(c.speedLow_mps, 'g', 6)
                              : QStringLiteral("%1-%2").arg(c.speedLow_mps, 0, 'g', 6).arg(c.speedHigh_mps, 0, 'g', 6);
    return QStringLiteral("%1 m/s, %2").arg(speed, QString::fromLatin1(campaign::turbulenceLevelName(c.turbulence)));
}
}  // namespace

// The painted figures, one per plan, stacked; a click on a survival cell flies that case.
class CampaignCanvas : public QWidget {
public:
    explicit CampaignCanvas(CampaignPanel* panel) : QWidget(panel), panel_(panel) {
        setMouseTracking(true);
        setMinimumHeight(120);
    }
    QRectF planArea(int plan) const {
        const int modes = modeCount();
        const int h = campaignPlanHeight(modes, kFontPx);
        return QRectF(8, 4 + plan * (h + 8), width() - 16, h);
    }
    int modeCount() const {
        const auto& d = panel_->mapData_;
        return d && d->campaign ? static_cast<int>(d->campaign->result.modes.size()) : 0;
    }
    int planCount() const {
        const auto& d = panel_->mapData_;
        return d && d->campaign ? static_cast<int>(d->campaign->result.plans.size()) : 0;
    }
    int neededHeight() const {
        const int n = planCount();
        return n ? n * (campaignPlanHeight(modeCount(), kFontPx) + 8) + 8 : 120;
    }
    std::optional<std::size_t> flightAt(const QPointF& pos) const {
        for (int p = 0; p < planCount(); ++p)
            if (const auto k = campaignFlightAt(*panel_->mapData_, p, planArea(p), kFontPx, pos)) return k;
        return std::nullopt;
    }

protected:
    void paintEvent(QPaintEvent*) override {
        QPainter p(this);
        p.fillRect(rect(), Qt::white);
        const auto& d = panel_->mapData_;
        if (!d || !d->campaign) {
            p.setPen(Qt::black);
            p.setFont(pixelFont(kFontPx));
            p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap,
                       panel_->document_->project().campaign
                           ? tr("Computing the readiness margins of the stored campaign...")
                           : tr("No campaign stored: choose plans and modes, then Run. Each survival cell is one "
                                "flight; click it to fly that case in the Simulation dock."));
            return;
        }
        for (int plan = 0; plan < planCount(); ++plan) paintCampaignPlan(p, *d, plan, planArea(plan), kFontPx);
    }
    void mouseMoveEvent(QMouseEvent* e) override {
        const auto k = panel_->mapData_ && panel_->mapData_->campaign ? flightAt(e->position()) : std::nullopt;
        if (!k) {
            QToolTip::hideText();
            return;
        }
        const campaign::CampaignResult& r = panel_->mapData_->campaign->result;
        const campaign::FlightOutcome& f = r.flights[*k];
        QString text = tr("%1, %2 at t = %3 s: %4")
                           .arg(QString::fromStdString(r.plans[static_cast<std::size_t>(f.plan)].planner),
                                QString::fromStdString(r.modes[static_cast<std::size_t>(f.mode)]),
                                QString::number(f.faultTime_s, 'f', 2), QString::fromLatin1(outcomeName(f.outcome)));
        if (f.outcome == campaign::Outcome::Crashed)
            text += tr(" (%1 at %2 s%3)")
                        .arg(QString::fromStdString(f.crashReason))
                        .arg(f.crashTime_s, 0, 'f', 2)
                        .arg(f.crashTime_s < f.faultTime_s ? tr(", before the fault: the plan itself was not flyable")
                                                           : QString());
        text += tr("\nmax error after the fault %1 m, readiness margin %2\nclick to fly it in the Simulation dock")
                    .arg(f.maxErrorAfter_m, 0, 'g', 3)
                    .arg(f.margin, 0, 'g', 3);
        QToolTip::showText(e->globalPosition().toPoint(), text, this);
    }
    void mousePressEvent(QMouseEvent* e) override {
        if (e->button() != Qt::LeftButton || !panel_->mapData_ || !panel_->mapData_->campaign) return;
        if (const auto k = flightAt(e->position())) panel_->flyCase(*k);
    }

private:
    CampaignPanel* panel_;
};

CampaignPanel::CampaignPanel(studio::Document* document, QWidget* parent)
    : QWidget(parent),
      document_(document),
      job_(new studio::BackgroundJob<std::shared_ptr<const campaign::StoredCampaign>>(this)),
      mapJob_(new studio::BackgroundJob<std::shared_ptr<const CampaignMapData>>(this)),
      flyJob_(new studio::BackgroundJob<sim::SimulationResult>(this)) {
    auto* controls = new QWidget;
    auto* side = new QVBoxLayout(controls);
    side->setContentsMargins(0, 0, 0, 0);

    auto* planBox = new QGroupBox(tr("Plans (the stored design's planners)"));
    auto* planLayout = new QVBoxLayout(planBox);
    plans_ = new QListWidget;
    plans_->setToolTip(tr("The comparison planners whose plans are flown"));
    plans_->setMaximumHeight(130);
    planLayout->addWidget(plans_);
    side->addWidget(planBox);

    auto* faultBox = new QGroupBox(tr("Fault events"));
    auto* form = new QFormLayout(faultBox);
    form->setRowWrapPolicy(QFormLayout::WrapLongRows);  // in a narrow dock the fields go under their labels
    modeChoice_ = new QComboBox;
    modeChoice_->addItem(tr("all single faults"));
    modeChoice_->addItem(tr("all double faults"));
    modeChoice_->addItem(tr("the design's modes"));
    modeChoice_->addItem(tr("these modes:"));
    modeSpec_ = new QLineEdit;
    modeSpec_->setPlaceholderText(tr("M1, M3, 2+5, M4:40%"));
    modeSpec_->setToolTip(
        tr("Fault modes in the one fault grammar: M3 (rotor 3 failed), M16 or 1+6 (two rotors), "
           "M4:40% (rotor 4 at 40 % capacity)"));
    sampling_ = new QComboBox;
    sampling_->addItem(tr("grid: every mode x K times"));
    sampling_->addItem(tr("Monte Carlo: N draws"));
    sampling_->setToolTip(
        tr("Grid: fault times t_j = (j + 1/2) T / K. Monte Carlo: modes drawn by the planner "
           "block's rotor failure probabilities, times uniform over the plan"));
    times_ = new QSpinBox;
    times_->setRange(1, 1000);
    times_->setValue(10);
    times_->setSuffix(tr(" times per mode"));
    samples_ = new QSpinBox;
    samples_->setRange(1, 100000);
    samples_->setValue(100);
    samples_->setSuffix(tr(" flights per plan"));
    seed_ = new QSpinBox;
    seed_->setRange(0, 2147483647);
    seed_->setValue(1);
    seed_->setToolTip(tr("Seed of the Monte Carlo draws and of every flight's sensor noise"));
    detection_ = new DetectionChoice(true);
    detection_->combo()->setToolTip(
        tr("Fault detection of every flight (CLI: --detection rls|estimate|ideal|delay:D). Plan default: as the "
           "Simulation dock shows (rls when estimating). ideal was the former \"ideal detection\" box"));
    allocation_ = new QComboBox;
    allocation_->addItem(tr("plan default"), QString());
    allocation_->addItem(tr("prioritised"), QStringLiteral("prioritised"));
    allocation_->addItem(tr("pinv (clipped; PX4-like)"), QStringLiteral("pinv"));
    allocation_->addItem(tr("bvls"), QStringLiteral("bvls"));
    allocation_->setToolTip(
        tr("Control allocation of every flight (CLI: --allocation). Plan default: as the "
           "Simulation dock shows (prioritised unless the simulation block names one)"));
    capacityChoice_ = new QComboBox;
    capacityChoice_->addItem(tr("the mode's own (failed: 0 %)"));
    capacityChoice_->addItem(tr("uniform in [low, high]"));
    capacityChoice_->setToolTip(
        tr("Monte Carlo: the capacity each faulted rotor keeps; uniform draws one per faulted rotor and flight "
           "(CLI: --capacity uniform:LOW:HIGH)"));
    capacityLow_ = new QDoubleSpinBox;
    capacityHigh_ = new QDoubleSpinBox;
    for (QDoubleSpinBox* spin : {capacityLow_, capacityHigh_}) {
        spin->setRange(0, 100);
        spin->setDecimals(1);
        spin->setSuffix(tr(" %"));
    }
    capacityLow_->setValue(0);
    capacityHigh_->setValue(50);
    capacityLow_->setToolTip(tr("Lowest remaining capacity of a faulted rotor"));
    capacityHigh_->setToolTip(tr("Highest remaining capacity of a faulted rotor"));
    auto* capacityRange = new QHBoxLayout;
    capacityRange->addWidget(capacityLow_);
    capacityRange->addWidget(new QLabel(tr("to")));
    capacityRange->addWidget(capacityHigh_);
    degradedThreshold_ = new QDoubleSpinBox;
    degradedThreshold_->setRange(0.01, 1000);
    degradedThreshold_->setDecimals(2);
    degradedThreshold_->setValue(campaign::CampaignSettings{}.degradedThreshold_m);
    degradedThreshold_->setSuffix(tr(" m"));
    degradedThreshold_->setToolTip(
        tr("A flight that did not crash counts as degraded when its largest tracking error after the fault "
           "exceeds this (CLI: --degraded-threshold)"));
    jobs_ = new QSpinBox;
    jobs_->setRange(0, 256);
    jobs_->setSpecialValueText(tr("every core"));
    jobs_->setToolTip(tr("Threads flying the campaign (the result does not depend on it)"));
    form->addRow(tr("Modes"), modeChoice_);
    form->addRow(QString(), modeSpec_);
    form->addRow(tr("Sampling"), sampling_);
    form->addRow(tr("K"), times_);
    form->addRow(tr("N"), samples_);
    form->addRow(tr("Seed"), seed_);
    form->addRow(tr("Capacity"), capacityChoice_);
    form->addRow(QString(), capacityRange);
    form->addRow(tr("Detection"), detection_);
    form->addRow(tr("Allocation"), allocation_);
    form->addRow(tr("Degraded above"), degradedThreshold_);
    contingency_ = new QComboBox;
    contingency_->addItem(tr("off"), QStringLiteral("off"));
    contingency_->addItem(tr("tree"), QStringLiteral("tree"));
    contingency_->addItem(tr("online"), QStringLiteral("online"));
    contingency_->setToolTip(
        tr("At each detection switch to a recovery branch (CLI: --contingency): tree, the plan's contingency "
           "tree over the campaign's modes (the stored one when current, else planned first); online, a branch "
           "planned from the flown state. Outcomes add stopped (a stop branch's hold reached and held); "
           "survival counts survived + stopped"));
    form->addRow(tr("Contingency"), contingency_);
    keepReadyPlan_ = makeKeepReadyPlanCheckBox();
    form->addRow(QString(), keepReadyPlan_);
    connect(contingency_, &QComboBox::currentIndexChanged, this,
            [this] { keepReadyPlan_->setEnabled(contingency_->currentData().toString() != QLatin1String("off")); });
    form->addRow(tr("Jobs"), jobs_);
    side->addWidget(faultBox);

    auto* windBox = new QGroupBox(tr("Wind (campaign dimensions)"));
    auto* windForm = new QFormLayout(windBox);
    windForm->setRowWrapPolicy(QFormLayout::WrapLongRows);
    windOn_ = new QCheckBox(tr("fly in wind"));
    windOn_->setToolTip(
        tr("Every flight in a horizontal steady wind (aerodynamics on): grid, every speed x direction x "
           "turbulence level meets every mode and time; Monte Carlo, each draw takes a speed and direction "
           "uniform in the ranges and one of the levels (CLI: --wind-speeds, --wind-directions, "
           "--turbulence-levels, --wind-speed-bins)"));
    windSpeeds_ = new QLineEdit;
    windSpeeds_->setPlaceholderText(tr("0, 5, 10"));
    windSpeeds_->setToolTip(tr("Grid: the wind speeds flown [m/s], each in [0, 50], distinct"));
    windDirections_ = new QLineEdit;
    windDirections_->setPlaceholderText(tr("0"));
    windDirections_->setToolTip(
        tr("Grid: where the wind blows to [deg], counter-clockwise from +x (0 east, 90 north), each in [0, 360)"));
    windSpeedLow_ = new QDoubleSpinBox;
    windSpeedHigh_ = new QDoubleSpinBox;
    for (QDoubleSpinBox* spin : {windSpeedLow_, windSpeedHigh_}) {
        spin->setRange(0, sim::kMaxWindSpeed_mps);
        spin->setDecimals(1);
        spin->setSuffix(tr(" m/s"));
    }
    windDirectionLow_ = new QDoubleSpinBox;
    windDirectionHigh_ = new QDoubleSpinBox;
    for (QDoubleSpinBox* spin : {windDirectionLow_, windDirectionHigh_}) {
        spin->setRange(0, 360);
        spin->setDecimals(0);
        spin->setSuffix(tr(" deg"));
    }
    windSpeedBins_ = new QSpinBox;
    windSpeedBins_->setRange(1, campaign::kMaxWindValues);
    windSpeedBins_->setSuffix(tr(" speed bins"));
    windSpeedBins_->setToolTip(tr("Monte Carlo: the per-wind tables split the speed range into equal bins"));
    auto* speedRange = new QHBoxLayout;
    speedRange->addWidget(windSpeedLow_);
    speedRange->addWidget(new QLabel(tr("to")));
    speedRange->addWidget(windSpeedHigh_);
    auto* directionRange = new QHBoxLayout;
    directionRange->addWidget(windDirectionLow_);
    directionRange->addWidget(new QLabel(tr("to")));
    directionRange->addWidget(windDirectionHigh_);
    auto* levels = new QHBoxLayout;
    const QString levelNames[4] = {tr("none"), tr("light"), tr("moderate"), tr("severe")};
    for (int l = 0; l < 4; ++l) {
        turbulence_[l] = new QCheckBox(levelNames[l]);
        levels->addWidget(turbulence_[l]);
    }
    windForm->addRow(windOn_);
    windForm->addRow(tr("Speeds [m/s]"), windSpeeds_);
    windForm->addRow(tr("Directions [deg]"), windDirections_);
    windForm->addRow(tr("MC speed"), speedRange);
    windForm->addRow(tr("MC direction"), directionRange);
    windForm->addRow(QString(), windSpeedBins_);
    windForm->addRow(tr("Turbulence"), levels);
    side->addWidget(windBox);

    auto* buttons = new QHBoxLayout;
    runButton_ = new QPushButton(tr("Run"));
    cancelButton_ = new QPushButton(tr("Cancel"));
    cancelButton_->setEnabled(false);
    clearButton_ = new QPushButton(tr("Clear"));
    clearButton_->setToolTip(tr("Remove the stored campaign from the project (undoable)"));
    buttons->addWidget(runButton_);
    buttons->addWidget(cancelButton_);
    buttons->addWidget(clearButton_);
    side->addLayout(buttons);
    progress_ = new QProgressBar;
    progress_->setRange(0, 1000);
    stage_ = new QLabel;
    stage_->setWordWrap(true);
    message_ = new QLabel;
    message_->setWordWrap(true);
    message_->hide();
    status_ = new QLabel;
    status_->setObjectName("campaignStatus");
    status_->setWordWrap(true);
    side->addWidget(progress_);
    side->addWidget(stage_);
    side->addWidget(message_);
    side->addWidget(status_);
    side->addStretch(1);

    // Right: the figures over the tables.
    canvas_ = new CampaignCanvas(this);
    scroll_ = new QScrollArea;
    scroll_->setWidget(canvas_);
    scroll_->setWidgetResizable(true);
    survival_ = new QTableWidget(0, 9);
    survival_->setHorizontalHeaderLabels({tr("plan"), tr("mode"), tr("flights"), tr("survived"), tr("stopped"),
                                          tr("degraded"), tr("crashed"), tr("survival [%]"), tr("95 % interval [%]")});
    survival_->horizontalHeaderItem(4)->setToolTip(
        tr("Contingency: a stop branch was flown and its hold reached and held (within 1 m, under 0.5 m/s)"));
    survival_->horizontalHeaderItem(7)->setToolTip(tr("survived + stopped, of the flights"));
    survival_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    survival_->verticalHeader()->hide();
    survival_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    confusion_ = new QTableWidget(0, 5);
    confusion_->setHorizontalHeaderLabels({tr("plan"), tr("TP: margin >= 0, survived"),
                                           tr("FP: margin >= 0, not survived"), tr("FN: margin < 0, survived"),
                                           tr("TN: margin < 0, not survived")});
    confusion_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    confusion_->verticalHeader()->hide();
    confusion_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    // Tables beside the maps as a second tab, so the maps get the dock's full height.
    auto* tables = new QWidget;
    auto* tableLayout = new QVBoxLayout(tables);
    tableLayout->setContentsMargins(4, 4, 4, 4);
    auto* survivalTitle = new QLabel(tr("<b>Survival</b> per plan and fault mode, with the Wilson 95 % interval"));
    auto* confusionTitle = new QLabel(
        tr("<b>Readiness prediction vs flight</b>: margin >= 0 at the fault time (predicted survivable) against "
           "survived"));
    confusionTitle->setWordWrap(true);
    tableLayout->addWidget(survivalTitle);
    tableLayout->addWidget(survival_, 3);
    tableLayout->addWidget(confusionTitle);
    tableLayout->addWidget(confusion_, 1);
    branchConfusion_ = new QTableWidget(0, 5);
    branchConfusion_->setHorizontalHeaderLabels({tr("plan"), tr("TP: branch, survived"), tr("FP: branch, not survived"),
                                                 tr("FN: no branch, survived"), tr("TN: no branch, not survived")});
    branchConfusion_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    branchConfusion_->verticalHeader()->hide();
    branchConfusion_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    branchConfusionTitle_ = new QLabel(
        tr("<b>Contingency prediction vs flight</b>: a branch existed at the detection (the flight switched) "
           "against survived (survived or stopped)"));
    branchConfusionTitle_->setWordWrap(true);
    tableLayout->addWidget(branchConfusionTitle_);
    tableLayout->addWidget(branchConfusion_, 1);
    branchConfusionTitle_->hide();
    branchConfusion_->hide();
    windChart_ = new QChartView;
    windChart_->setRenderHint(QPainter::Antialiasing);
    windChart_->setMinimumHeight(260);
    windTable_ = new QTableWidget(0, 8);
    windTable_->setHorizontalHeaderLabels({tr("plan"), tr("wind"), tr("flights"), tr("survived"), tr("degraded"),
                                           tr("crashed"), tr("survival [%]"), tr("95 % interval [%]")});
    windTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    windTable_->verticalHeader()->hide();
    windTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    auto* windTab = new QWidget;
    auto* windLayout = new QVBoxLayout(windTab);
    windLayout->setContentsMargins(4, 4, 4, 4);
    windLayout->addWidget(windChart_, 3);
    windLayout->addWidget(windTable_, 2);
    auto* split = new QTabWidget;
    split->addTab(scroll_, tr("Survival and readiness maps"));
    split->addTab(tables, tr("Survival and confusion tables"));
    split->addTab(windTab, tr("Survival against wind"));
    tabs_ = split;

    auto* controlsScroll = new QScrollArea;
    controlsScroll->setWidget(controls);
    controlsScroll->setWidgetResizable(true);
    controlsScroll->setFrameShape(QFrame::NoFrame);
    controlsScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    // Never narrower than the settings need beside a vertical scroll bar (it does not scroll sideways); in a
    // narrow dock their fields go under their labels and the maps keep the width.
    const int scrollBar = controlsScroll->style()->pixelMetric(QStyle::PM_ScrollBarExtent) + 4;
    controlsScroll->setMaximumWidth(std::max(controls->sizeHint().width() + scrollBar, 300));
    controlsScroll->setMinimumWidth(
        std::min(controlsScroll->maximumWidth(), controls->minimumSizeHint().width() + scrollBar));
    auto* layout = new QHBoxLayout(this);
    layout->addWidget(controlsScroll);
    explanation_ = new QLabel;
    explanation_->setObjectName("predictionExplanation");
    explanation_->setWordWrap(true);
    explanation_->setTextFormat(Qt::RichText);
    explanation_->setStyleSheet("QLabel { background: #eef4fb; border: 1px solid #a8c4e0; padding: 3px; }");
    explanation_->hide();
    connect(explanation_, &QLabel::linkActivated, this, [this] { emit userGuideRequested(tr("Campaign")); });
    auto* results = new QVBoxLayout;
    results->addWidget(explanation_);
    results->addWidget(split, 1);
    layout->addLayout(results, 1);

    connect(modeChoice_, &QComboBox::currentIndexChanged, this, &CampaignPanel::updateControls);
    connect(sampling_, &QComboBox::currentIndexChanged, this, &CampaignPanel::updateControls);
    connect(capacityChoice_, &QComboBox::currentIndexChanged, this, &CampaignPanel::updateControls);
    connect(windOn_, &QCheckBox::toggled, this, &CampaignPanel::commitWind);
    for (QLineEdit* edit : {windSpeeds_, windDirections_})
        connect(edit, &QLineEdit::editingFinished, this, &CampaignPanel::commitWind);
    for (QDoubleSpinBox* spin : {windSpeedLow_, windSpeedHigh_, windDirectionLow_, windDirectionHigh_})
        connect(spin, &QDoubleSpinBox::editingFinished, this, &CampaignPanel::commitWind);
    connect(windSpeedBins_, &QSpinBox::editingFinished, this, &CampaignPanel::commitWind);
    for (QCheckBox* box : turbulence_) connect(box, &QCheckBox::toggled, this, &CampaignPanel::commitWind);
    connect(runButton_, &QPushButton::clicked, this, &CampaignPanel::run);
    connect(cancelButton_, &QPushButton::clicked, this, &CampaignPanel::cancel);
    connect(clearButton_, &QPushButton::clicked, this, [this] { document_->clearCampaign(); });
    connect(job_, &studio::JobSignals::progressChanged, this, [this](double fraction, const QString& stage) {
        progress_->setValue(static_cast<int>(std::lround(1000 * fraction)));
        stage_->setText(tr("Running: %1").arg(stage));
    });
    connect(job_, &studio::JobSignals::busyChanged, this, [this] { updateControls(); });
    job_->setOnFinished([this](const auto& outcome) { onRunFinished(outcome); });
    mapJob_->setOnFinished([this](const studio::JobOutcome<std::shared_ptr<const CampaignMapData>>& outcome) {
        if (!outcome.value) {
            showMessage(tr("The readiness margins could not be computed: %1").arg(outcome.error));
            return;
        }
        mapData_ = *outcome.value;
        canvas_->setMinimumHeight(canvas_->neededHeight());
        canvas_->update();
        emit mapUpdated();
    });
    flyJob_->setOnFinished([this](const studio::JobOutcome<sim::SimulationResult>& outcome) {
        if (!outcome.value) {
            showMessage(tr("The flight failed: %1").arg(outcome.error));
            return;
        }
        campaign::FlightOutcome judged = flying_;
        campaign::judgeFlight(*outcome.value, flyingThreshold_, judged);
        lastFlown_ = judged;
        auto run = std::make_shared<studio::SimulationRun>();
        run->planner = flyingPlanner_;
        run->faults = flyingFaults_;
        run->result = *outcome.value;
        const auto& stored = document_->project().campaign;
        if (stored && flying_.mode < static_cast<int>(stored->result.settings.modes.size()))
            document_->setCurrentFault(stored->result.settings.modes[static_cast<std::size_t>(flying_.mode)]);
        document_->setSelectedPlanner(flyingPlanner_);
        document_->setCurrentTime(flying_.faultTime_s);
        document_->setSimulation(std::move(run));
        stage_->setText(
            tr("Flown: %1, %2 at t = %3 s: %4 (the campaign: %5)")
                .arg(flyingPlanner_,
                     stored ? QString::fromStdString(stored->result.modes[static_cast<std::size_t>(flying_.mode)])
                            : QString(),
                     QString::number(flying_.faultTime_s, 'f', 2), QString::fromLatin1(outcomeName(judged.outcome)),
                     QString::fromLatin1(outcomeName(flying_.outcome))));
        emit caseFlown(static_cast<int>(flying_.index));
    });

    connect(document_, &studio::Document::designChanged, this, [this] {
        refreshPlans();
        scheduleMap();
    });
    connect(document_, &studio::Document::campaignChanged, this, [this] {
        refreshResult();
        scheduleMap();
    });
    connect(document_, &studio::Document::projectChanged, this, [this] {
        refreshWind();
        refreshStatus();
    });
    connect(document_, &studio::Document::projectReplaced, this, [this] {
        if (job_->isBusy()) cancel();  // a campaign of the previous project must not land in the new one
        flyJob_->cancel();
    });
    refreshWind();
    refreshPlans();
    refreshResult();
    scheduleMap();
    updateControls();
}

CampaignPanel::~CampaignPanel() {
    job_->cancelAndWait();
    mapJob_->cancelAndWait();
    flyJob_->cancelAndWait();
}

QWidget* CampaignPanel::mapWidget() const { return canvas_; }
QComboBox* CampaignPanel::detectionCombo() const { return detection_->combo(); }
QDoubleSpinBox* CampaignPanel::detectionDelaySpin() const { return detection_->delaySpin(); }
QString CampaignPanel::message() const { return message_->isHidden() ? QString() : message_->text(); }
QString CampaignPanel::statusText() const { return status_->text(); }
bool CampaignPanel::isRunning() const { return job_->isBusy(); }
bool CampaignPanel::isFlying() const { return flyJob_->isBusy(); }

QPoint CampaignPanel::flightCellCentre(std::size_t index) const {
    if (!mapData_ || !mapData_->campaign || index >= mapData_->campaign->result.flights.size()) return {-1, -1};
    const int plan = mapData_->campaign->result.flights[index].plan;
    return campaignFlightCentre(*mapData_, plan, canvas_->planArea(plan), kFontPx, index).toPoint();
}

void CampaignPanel::showMessage(const QString& text, bool error) {
    message_->setText(text);
    message_->setStyleSheet(error ? QStringLiteral("color: #b00000") : QString());
    message_->setVisible(!text.isEmpty());
}

void CampaignPanel::updateControls() {
    const bool busy = job_->isBusy();
    modeSpec_->setEnabled(modeChoice_->currentIndex() == ModeSpec);
    times_->setEnabled(sampling_->currentIndex() == 0);
    samples_->setEnabled(sampling_->currentIndex() == 1);
    capacityChoice_->setEnabled(sampling_->currentIndex() == 1);
    capacityLow_->setEnabled(sampling_->currentIndex() == 1 && capacityChoice_->currentIndex() == 1);
    capacityHigh_->setEnabled(capacityLow_->isEnabled());
    const bool wind = windOn_->isChecked();
    windSpeeds_->setEnabled(wind && sampling_->currentIndex() == 0);
    windDirections_->setEnabled(windSpeeds_->isEnabled());
    for (QWidget* w : std::initializer_list<QWidget*>{windSpeedLow_, windSpeedHigh_, windDirectionLow_,
                                                      windDirectionHigh_, windSpeedBins_})
        w->setEnabled(wind && sampling_->currentIndex() == 1);
    for (QCheckBox* box : turbulence_) box->setEnabled(wind);
    runButton_->setEnabled(!busy && plans_->count() > 0);
    cancelButton_->setEnabled(busy);
    clearButton_->setEnabled(!busy && document_->project().campaign != nullptr);
}

void CampaignPanel::refreshWind() {
    const std::optional<campaign::WindSweep>& wind = document_->project().campaignWind;
    const campaign::WindSweep w = wind ? *wind : campaign::WindSweep{.speeds_mps = {0, 5, 10}};
    const QSignalBlocker blockers[] = {QSignalBlocker(windOn_),
                                       QSignalBlocker(windSpeeds_),
                                       QSignalBlocker(windDirections_),
                                       QSignalBlocker(windSpeedLow_),
                                       QSignalBlocker(windSpeedHigh_),
                                       QSignalBlocker(windDirectionLow_),
                                       QSignalBlocker(windDirectionHigh_),
                                       QSignalBlocker(windSpeedBins_),
                                       QSignalBlocker(turbulence_[0]),
                                       QSignalBlocker(turbulence_[1]),
                                       QSignalBlocker(turbulence_[2]),
                                       QSignalBlocker(turbulence_[3])};
    windOn_->setChecked(wind.has_value());
    if (wind || windSpeeds_->text().isEmpty()) {  // off: the last values stay for the next time on
        windSpeeds_->setText(windList(w.speeds_mps));
        windDirections_->setText(windList(w.directions_deg));
        windSpeedLow_->setValue(w.speedLow_mps);
        windSpeedHigh_->setValue(w.speedHigh_mps);
        windDirectionLow_->setValue(w.directionLow_deg);
        windDirectionHigh_->setValue(w.directionHigh_deg);
        windSpeedBins_->setValue(w.speedBins);
        for (int l = 0; l < 4; ++l)
            turbulence_[l]->setChecked(std::find(w.turbulence.begin(), w.turbulence.end(), kTurbulenceLevels[l]) !=
                                       w.turbulence.end());
    }
    updateControls();
}

void CampaignPanel::commitWind() {
    std::optional<campaign::WindSweep> wind;
    if (windOn_->isChecked()) {
        campaign::WindSweep w;
        try {
            w.speeds_mps = parseWindList(windSpeeds_->text(), "campaign.wind.speeds");
            w.directions_deg = parseWindList(windDirections_->text(), "campaign.wind.directions");
        } catch (const ValidationError& e) {
            const studio::EditError error = studio::editError(e);
            showMessage(error.message);
            emit document_->editRejected(error);
            refreshWind();  // back to what the project holds
            return;
        }
        w.speedLow_mps = windSpeedLow_->value();
        w.speedHigh_mps = windSpeedHigh_->value();
        w.directionLow_deg = windDirectionLow_->value();
        w.directionHigh_deg = windDirectionHigh_->value();
        w.speedBins = windSpeedBins_->value();
        w.turbulence.clear();
        for (int l = 0; l < 4; ++l)
            if (turbulence_[l]->isChecked()) w.turbulence.push_back(kTurbulenceLevels[l]);
        wind = w;
    }
    const QString refused = document_->editCampaignWind(wind).message();
    showMessage(refused);
    if (!refused.isEmpty()) refreshWind();  // back to what the project holds
}

void CampaignPanel::refreshPlans() {
    // Keep the ticks of planners that stay; new planners start ticked.
    QStringList unticked;
    for (int i = 0; i < plans_->count(); ++i)
        if (plans_->item(i)->checkState() != Qt::Checked) unticked << plans_->item(i)->text();
    plans_->clear();
    const auto& design = document_->project().design;
    if (design)
        for (const planning::PlannerRun& r : design->result.atComparison)
            if (r.plan.trajectory) {
                auto* item = new QListWidgetItem(QString::fromStdString(r.name), plans_);
                item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
                item->setCheckState(unticked.contains(item->text()) ? Qt::Unchecked : Qt::Checked);
            }
    updateControls();
    refreshStatus();
}

void CampaignPanel::refreshStatus() {
    const auto& stored = document_->project().campaign;
    QString text;
    if (!document_->project().design)
        text = tr("No planner comparison in the project: run one in the Planners dock first.");
    else if (!stored)
        text = tr("No campaign stored.");
    else {
        const campaign::CampaignResult& r = stored->result;
        text =
            tr("Stored: %1 flights (%2 plans x %3 modes, %4, seed %5, %6, degraded above %7 m)")
                .arg(r.totalFlights)
                .arg(r.plans.size())
                .arg(r.modes.size())
                .arg(r.settings.sampling == campaign::Sampling::Grid ? tr("K = %1").arg(r.settings.times)
                                                                     : tr("Monte Carlo N = %1").arg(r.settings.samples))
                .arg(r.settings.seed)
                .arg(tr("%1 allocation, detection %2")
                         .arg(QString::fromLatin1(sim::allocationMethodName(r.simulation.allocation)))
                         .arg(QString::fromStdString(sim::detectionSpec(r.simulation.detection))))
                .arg(r.settings.degradedThreshold_m);
        if (r.settings.sampling == campaign::Sampling::MonteCarlo &&
            r.settings.capacity.kind == campaign::CapacityDistribution::Kind::Uniform)
            text += tr("; faulted rotors keep %1-%2 % (uniform)")
                        .arg(100 * r.settings.capacity.low)
                        .arg(100 * r.settings.capacity.high);
        if (r.settings.contingency.mode != ContingencyMode::Off)
            text += tr("; contingency %1 (survival counts survived + stopped)")
                        .arg(QString::fromStdString(contingencyDescription(r.settings.contingency)));
        if (!r.winds.empty())
            text += tr("; in wind: %1 conditions (speed x turbulence, directions pooled)").arg(r.winds.size());
        if (!document_->campaignIsCurrent())
            text +=
                tr("; stale: the airframe, mission, planner, simulation block or design changed since it was "
                   "flown");
    }
    status_->setText(text);
    if (mapData_ && mapData_->campaign == stored && stored && mapData_->current != document_->campaignIsCurrent()) {
        auto d = std::make_shared<CampaignMapData>(*mapData_);
        d->current = document_->campaignIsCurrent();
        mapData_ = d;
        canvas_->update();
    }
    updateControls();
}

QString CampaignPanel::explanationText() const { return explanation_->isHidden() ? QString() : explanation_->text(); }

void CampaignPanel::refreshExplanation() {
    const QString text = predictionDisagreementText(document_->project());
    explanation_->setText(text);
    explanation_->setVisible(!text.isEmpty());
}

void CampaignPanel::refreshResult() {
    survival_->setRowCount(0);
    confusion_->setRowCount(0);
    branchConfusion_->setRowCount(0);
    const auto& stored = document_->project().campaign;
    const bool withContingency = stored && stored->result.settings.contingency.mode != ContingencyMode::Off;
    branchConfusionTitle_->setVisible(withContingency);
    branchConfusion_->setVisible(withContingency);
    if (stored) {
        const campaign::CampaignResult& r = stored->result;
        const auto addRow = [this](const QString& plan, const QString& mode, const campaign::OutcomeCounts& c) {
            const int row = survival_->rowCount();
            survival_->insertRow(row);
            const QStringList cells = {plan,
                                       mode,
                                       QString::number(c.flights),
                                       QString::number(c.survived),
                                       QString::number(c.stopped),
                                       QString::number(c.degraded),
                                       QString::number(c.crashed),
                                       pct(c.survival.fraction),
                                       tr("%1 - %2").arg(pct(c.survival.low), pct(c.survival.high))};
            for (int col = 0; col < cells.size(); ++col) survival_->setItem(row, col, new QTableWidgetItem(cells[col]));
        };
        for (const campaign::PlanSummary& p : r.plans) {
            const QString plan = QString::fromStdString(p.planner);
            addRow(plan, tr("all"), p.overall);
            for (std::size_t m = 0; m < p.perMode.size(); ++m)
                addRow(plan, QString::fromStdString(r.modes[m]), p.perMode[m]);
            const int row = confusion_->rowCount();
            confusion_->insertRow(row);
            const QStringList cells = {
                plan, QString::number(p.confusion.truePositive), QString::number(p.confusion.falsePositive),
                QString::number(p.confusion.falseNegative), QString::number(p.confusion.trueNegative)};
            for (int col = 0; col < cells.size(); ++col)
                confusion_->setItem(row, col, new QTableWidgetItem(cells[col]));
            if (withContingency) {
                const campaign::Confusion& b = p.branchConfusion;
                const int brow = branchConfusion_->rowCount();
                branchConfusion_->insertRow(brow);
                const QStringList bcells = {plan, QString::number(b.truePositive), QString::number(b.falsePositive),
                                            QString::number(b.falseNegative), QString::number(b.trueNegative)};
                for (int col = 0; col < bcells.size(); ++col)
                    branchConfusion_->setItem(brow, col, new QTableWidgetItem(bcells[col]));
            }
        }
    }
    refreshExplanation();
    windTable_->setRowCount(0);
    if (stored)
        for (const campaign::PlanSummary& p : stored->result.plans)
            for (std::size_t w = 0; w < p.perWind.size(); ++w) {
                const campaign::OutcomeCounts& c = p.perWind[w];
                const int row = windTable_->rowCount();
                windTable_->insertRow(row);
                const QStringList cells = {QString::fromStdString(p.planner),
                                           windClassLabel(stored->result.winds[w]),
                                           QString::number(c.flights),
                                           QString::number(c.survived),
                                           QString::number(c.degraded),
                                           QString::number(c.crashed),
                                           c.flights ? pct(c.survival.fraction) : QStringLiteral("-"),
                                           tr("%1 - %2").arg(pct(c.survival.low), pct(c.survival.high))};
                for (int col = 0; col < cells.size(); ++col)
                    windTable_->setItem(row, col, new QTableWidgetItem(cells[col]));
            }
    QChart* chart = stored ? makeWindSurvivalChart(stored->result) : nullptr;
    if (!chart) {
        chart = new QChart;
        chart->setTitle(stored ? tr("The stored campaign was flown without a wind sweep.") : tr("No campaign stored."));
    }
    QChart* old = windChart_->chart();
    windChart_->setChart(chart);
    delete old;
    refreshStatus();
}

void CampaignPanel::scheduleMap() {
    const Project snapshot = document_->project();
    if (!snapshot.campaign) {
        mapJob_->cancel();
        mapData_.reset();
        canvas_->setMinimumHeight(120);
        canvas_->update();
        emit mapUpdated();
        return;
    }
    if (mapData_ && mapData_->campaign != snapshot.campaign) {
        mapData_.reset();  // the figure of another campaign is not shown meanwhile
        canvas_->update();
    }
    mapJob_->submit(
        [snapshot](ProgressSink& progress) -> std::shared_ptr<const CampaignMapData> {
            return std::make_shared<const CampaignMapData>(campaignMapData(snapshot, &progress));
        },
        true);
}

std::optional<CampaignPanel::Request> CampaignPanel::buildRequest(QString* message) const {
    const auto fail = [&](const QString& text) -> std::optional<Request> {
        if (message) *message = text;
        return std::nullopt;
    };
    Request r;
    r.project = document_->project();
    if (!r.project.design) return fail(tr("No planner comparison in the project: run one in the Planners dock."));
    campaign::CampaignSettings& s = r.settings;
    for (int i = 0; i < plans_->count(); ++i)
        if (plans_->item(i)->checkState() == Qt::Checked) s.planners.push_back(plans_->item(i)->text().toStdString());
    if (s.planners.empty()) return fail(tr("plans: tick at least one plan to fly"));
    const int rotors = r.project.airframe.rotorCount();
    switch (modeChoice_->currentIndex()) {
        case AllSingle:
        case AllDouble: {
            const int order = modeChoice_->currentIndex() == AllSingle ? 1 : 2;
            if (order > rotors) return fail(tr("modes: the airframe has only %1 rotor").arg(rotors));
            s.modes = faultCasesOfOrder(rotors, order);
            break;
        }
        case DesignModes:
            s.modes = r.project.design->modes;
            if (s.modes.empty()) return fail(tr("modes: the stored design has no modes of interest"));
            break;
        default:
            try {
                s.modes = parseFaultList(modeSpec_->text().toStdString(), rotors);
            } catch (const std::exception& e) {
                return fail(tr("modes: %1").arg(QString::fromStdString(e.what())));
            }
            for (const FaultCase& f : s.modes)
                if (f.order() == 0)
                    return fail(tr("modes: %1 names no failed rotor").arg(QString::fromStdString(f.name())));
    }
    if (sampling_->currentIndex() == 0) {
        s.sampling = campaign::Sampling::Grid;
        s.times = times_->value();
    } else {
        s.sampling = campaign::Sampling::MonteCarlo;
        s.samples = samples_->value();
        if (r.project.planner) s.rotorFailureProbability = r.project.planner->rotorFailureProbability;
        if (capacityChoice_->currentIndex() == 1) {
            s.capacity.kind = campaign::CapacityDistribution::Kind::Uniform;
            s.capacity.low = capacityLow_->value() / 100;
            s.capacity.high = capacityHigh_->value() / 100;
            if (s.capacity.low > s.capacity.high)
                return fail(tr("capacity: the low end %1 % is above the high end %2 %")
                                .arg(capacityLow_->value())
                                .arg(capacityHigh_->value()));
        }
    }
    s.degradedThreshold_m = degradedThreshold_->value();
    s.seed = static_cast<std::uint64_t>(seed_->value());
    try {
        if (detection_->mode()) s.detection = detection_->settings(planFlightSettings(document_->project()).detection);
        const QString allocation = allocation_->currentData().toString();
        if (!allocation.isEmpty()) s.allocation = sim::parseAllocationMethod(allocation.toStdString(), "allocation");
    } catch (const std::exception& e) {
        return fail(QString::fromStdString(e.what()));
    }
    s.contingency.mode = parseContingencyMode(contingency_->currentData().toString().toStdString(), "contingency");
    s.contingency.keepReadyPlan = s.contingency.mode != ContingencyMode::Off && keepReadyPlan_->isChecked();
    // Tree: the grid of the project's stored trees, so a current stored tree is flown as it is.
    if (s.contingency.mode == ContingencyMode::Tree && r.project.contingency && !r.project.contingency->trees.empty())
        s.contingency.treeStep_s = r.project.contingency->trees.front().settings.step_s;
    s.threads = jobs_->value();
    s.wind = r.project.campaignWind;
    try {
        campaign::checkInputs(r.project, s);
    } catch (const std::exception& e) {
        return fail(QString::fromStdString(e.what()));
    }
    return r;
}

bool CampaignPanel::run() {
    QString error;
    std::optional<Request> request = buildRequest(&error);
    if (!request) {
        showMessage(error);
        return false;
    }
    showMessage({});
    progress_->setValue(0);
    stage_->setText(tr("Running: starting"));
    const Request r = std::move(*request);
    job_->submit(
        [r](ProgressSink& progress) -> std::shared_ptr<const campaign::StoredCampaign> {
            campaign::CampaignResult result =
                campaign::runCampaign(r.project, *r.project.design, r.settings, &progress);
            return std::make_shared<const campaign::StoredCampaign>(
                campaign::makeStoredCampaign(r.project, std::move(result)));
        },
        true);
    return true;
}

void CampaignPanel::cancel() {
    if (!job_->isBusy()) return;
    job_->cancel();
    stage_->setText(tr("Cancelled; the stored campaign is kept."));
    emit runFinished(false);
}

void CampaignPanel::onRunFinished(const studio::JobOutcome<std::shared_ptr<const campaign::StoredCampaign>>& outcome) {
    if (!outcome.value) {
        showMessage(tr("The campaign failed: %1").arg(outcome.error));
        stage_->setText(tr("Failed; the stored campaign is kept."));
        emit runFinished(false);
        return;
    }
    const campaign::CampaignResult& r = (*outcome.value)->result;
    progress_->setValue(1000);
    stage_->setText(tr("Done in %1 s: %2 flights").arg(outcome.elapsed_ms / 1000, 0, 'f', 2).arg(r.totalFlights));
    const QString refused =
        document_->setCampaign(*outcome.value, tr("Fault campaign (%1 flights)").arg(r.totalFlights)).message();
    if (!refused.isEmpty()) showMessage(refused);
    emit runFinished(refused.isEmpty());
}

bool CampaignPanel::flyCase(std::size_t index) {
    const Project& project = document_->project();
    if (!project.campaign || index >= project.campaign->result.flights.size()) {
        showMessage(tr("No stored campaign flight %1.").arg(index));
        return false;
    }
    if (!project.design) {
        showMessage(tr("The project has no stored design: its plans are needed to fly a case."));
        return false;
    }
    const campaign::CampaignResult& r = project.campaign->result;
    const campaign::FlightOutcome& f = r.flights[index];
    PlanFlight flight;
    try {
        flight = campaign::campaignCaseFlight(project, *project.design, r, f);
    } catch (const std::exception& e) {
        showMessage(QString::fromStdString(e.what()));
        return false;
    }
    showMessage(document_->campaignIsCurrent()
                    ? QString()
                    : tr("The stored campaign is stale: this flight uses the project as it is now and may differ "
                         "from the campaign's."),
                true);
    flying_ = f;
    flyingPlanner_ = QString::fromStdString(r.plans[static_cast<std::size_t>(f.plan)].planner);
    flyingFaults_ = flight.settings.faults;
    flyingThreshold_ = r.settings.degradedThreshold_m;
    stage_->setText(tr("Flying %1, %2 at t = %3 s...")
                        .arg(flyingPlanner_, QString::fromStdString(r.modes[static_cast<std::size_t>(f.mode)]),
                             QString::number(f.faultTime_s, 'f', 2)));
    const Airframe airframe = project.airframe;
    flyJob_->submit([airframe, flight](ProgressSink& progress) { return flyPlan(airframe, flight, &progress); }, true);
    return true;
}

}  // namespace mavrisk::widgets
