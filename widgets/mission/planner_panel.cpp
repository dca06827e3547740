#include "widgets/mission/planner_panel.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSplitter>
#include <QVBoxLayout>
#include <cmath>

#include "core/base/errors.h"
#include "core/planning/design_store.h"
#include "core/project/design_requests.h"
#include "core/project/project.h"
#include "studio/background_job.h"
#include "studio/document.h"

namespace mavrisk::widgets {

PlannerPanel::PlannerPanel(studio::Document* document, QWidget* parent)
    : QWidget(parent), document_(document), job_(new Job(this)) {
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(4, 4, 4, 4);
    banner_ = new QLabel;
    banner_->setObjectName("plannerBanner");
    banner_->setWordWrap(true);
    banner_->setStyleSheet("QLabel { background: #fff4d6; border: 1px solid #e0c070; padding: 3px; }");
    message_ = new QLabel;
    message_->setObjectName("plannerMessage");
    message_->setWordWrap(true);
    message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    message_->setStyleSheet("QLabel { color: #b00020; background: #fde8e8; border: 1px solid #e8a0a0; padding: 3px; }");
    message_->hide();

    auto* runRow = new QHBoxLayout;
    runButton_ = new QPushButton(tr("Run comparison"));
    runButton_->setObjectName("runComparison");
    cancelButton_ = new QPushButton(tr("Cancel"));
    cancelButton_->setObjectName("cancelComparison");
    cancelButton_->setEnabled(false);
    clearButton_ = new QPushButton(tr("Clear results"));
    clearButton_->setObjectName("clearResults");
    runRow->addWidget(runButton_);
    runRow->addWidget(cancelButton_);
    runRow->addWidget(clearButton_);
    progress_ = new QProgressBar;
    progress_->setRange(0, 1000);
    progress_->setValue(0);
    progress_->setTextVisible(false);
    runRow->addWidget(progress_, 1);
    stage_ = new QLabel;
    stage_->setObjectName("plannerStage");
    connect(runButton_, &QPushButton::clicked, this, [this] { run(); });
    connect(cancelButton_, &QPushButton::clicked, this, &PlannerPanel::cancel);
    connect(clearButton_, &QPushButton::clicked, this, [this] { document_->clearDesign(); });

    // Run / Cancel and the progress stay above the scrolled settings: in a short dock (the mission
    // layout of a 1280 x 800 window) they were below the fold.
    outer->addLayout(runRow);
    outer->addWidget(stage_);

    auto* splitter = new QSplitter(Qt::Vertical);
    outer->addWidget(splitter, 1);
    form_ = new PlannerSettingsForm(document_);
    connect(form_, &PlannerSettingsForm::messageChanged, this, &PlannerPanel::showMessage);
    auto* scroll = new QScrollArea;  // the dock may be short
    scroll->setObjectName("plannerSettingsScroll");
    scroll->setWidgetResizable(true);
    scroll->setWidget(form_);
    scroll->setFrameShape(QFrame::NoFrame);
    splitter->addWidget(scroll);
    results_ = new PlannerResultsView(document_);
    connect(results_, &PlannerResultsView::exportFailed, this, &PlannerPanel::showMessage);
    // The banner and the message come and go with the settings (a stale result, a refusal): above the
    // results, so that Run and the settings never move under the pointer as they appear.
    auto* bottom = new QWidget;
    auto* bottomLayout = new QVBoxLayout(bottom);
    bottomLayout->setContentsMargins(0, 0, 0, 0);
    bottomLayout->addWidget(banner_);
    bottomLayout->addWidget(message_);
    bottomLayout->addWidget(results_, 1);
    splitter->addWidget(bottom);
    splitter->setStretchFactor(0, 0);
    splitter->setStretchFactor(1, 1);
    splitter->setSizes({250, 550});

    // --- Job ---
    connect(job_, &studio::JobSignals::progressChanged, this, [this](double fraction, const QString& stage) {
        progress_->setValue(static_cast<int>(std::lround(1000 * fraction)));
        stage_->setText(tr("Running: %1").arg(stage));
    });
    connect(job_, &studio::JobSignals::busyChanged, this, [this](bool busy) {
        runButton_->setEnabled(!busy);
        cancelButton_->setEnabled(busy);
        if (!busy && stage_->text().startsWith(tr("Running"))) setStage(tr("Cancelled; the previous result is kept."));
        // Empty after a cancel or a failure; a delivered result fills it (onJobFinished comes next).
        if (!busy) progress_->setValue(0);
    });
    job_->setOnFinished([this](const auto& outcome) { onJobFinished(outcome); });

    connect(document_, &studio::Document::plannerSettingsChanged, this, &PlannerPanel::refreshBanner);
    connect(document_, &studio::Document::projectChanged, this, &PlannerPanel::refreshBanner);
    connect(document_, &studio::Document::missionChanged, this, &PlannerPanel::refreshBanner);
    connect(document_, &studio::Document::wrenchModelChanged, this, &PlannerPanel::refreshBanner);
    connect(document_, &studio::Document::designChanged, this, &PlannerPanel::refreshResults);
    connect(document_, &studio::Document::projectReplaced, this, [this] {
        // A run of the previous project must not land in the new one.
        if (job_->isBusy()) cancel();
        showMessage({});  // a message about the previous project does not apply to this one
        stage_->clear();
        stageDesign_.reset();
        refresh();
    });
    refresh();
}

PlannerPanel::~PlannerPanel() { job_->cancelAndWait(); }

void PlannerPanel::refresh() {
    form_->refresh();
    refreshResults();
}

QString PlannerPanel::message() const { return message_->text(); }
QString PlannerPanel::banner() const { return banner_->text(); }
QString PlannerPanel::stageText() const { return stage_->text(); }
bool PlannerPanel::isRunning() const { return job_->isBusy(); }

void PlannerPanel::showMessage(const QString& message) {
    message_->setText(message);
    message_->setVisible(!message.isEmpty());
}

std::shared_ptr<const planning::DesignResult> PlannerPanel::otherModelDesign() const {
    const auto& stored = document_->project().design;
    return stored && stored == otherPairedWith_ ? other_ : nullptr;
}

QString PlannerPanel::exportTable(Table t, const QString& path) {
    const QString m = results_->exportTable(t, path);
    if (!m.isEmpty()) showMessage(m);
    return m;
}

// ---------------------------------------------------------------- run

bool PlannerPanel::run() {
    const Project snapshot = document_->project();
    PlanRequest request;
    try {
        (void)projectDesignSettings(snapshot);  // the planner block's modes, checked before the job starts
    } catch (const Error& e) {
        showMessage(QString::fromStdString(e.what()));
        return false;
    }
    if (const QString refused = form_->fillRequest(request); !refused.isEmpty()) {
        showMessage(refused);
        return false;
    }
    showMessage({});
    progress_->setValue(0);
    stage_->setText(tr("Running: starting"));
    job_->submit(
        [snapshot, request](ProgressSink& progress) -> JobResult {
            // The same core call as `mavrisk plan`.
            PlanOutcome planned = planProject(snapshot, request, &progress);
            JobResult out;
            out.stored = planned.planned.design;
            if (planned.otherModel)
                out.other = std::make_shared<const planning::DesignResult>(std::move(*planned.otherModel));
            return out;
        },
        true);
    return true;
}

void PlannerPanel::cancel() {
    if (!job_->isBusy()) return;
    job_->cancel();
    setStage(tr("Cancelled; the previous result is kept."));
}

void PlannerPanel::onJobFinished(const studio::JobOutcome<JobResult>& outcome) {
    if (!outcome.error.isEmpty()) {
        showMessage(tr("The comparison failed: %1").arg(outcome.error));
        setStage(tr("Failed; the previous result is kept."));
        emit runFinished(false);
        return;
    }
    const std::shared_ptr<const planning::StoredDesign>& stored = outcome.value->stored;
    const QString text = tr("Planner comparison (%1 modes, T = %2 s)")
                             .arg(stored->result.modes.size())
                             .arg(stored->result.comparisonTime_s, 0, 'f', 2);
    // Paired before storing: the tables are filled when the design changes. A run without the other
    // model keeps the previous pair, which shows again when undo brings its design back.
    if (outcome.value->other) {
        otherPairedWith_ = stored;
        other_ = outcome.value->other;
    }
    const QString m = document_->setDesign(stored, text).message();
    if (!m.isEmpty()) {
        showMessage(tr("The result could not be stored: %1").arg(m));
        emit runFinished(false);
        return;
    }
    progress_->setValue(1000);
    setStage(tr("Done in %1 s: %2").arg(outcome.elapsed_ms / 1000, 0, 'f', 2).arg(text));
    emit runFinished(true);
}

// ---------------------------------------------------------------- results

void PlannerPanel::refreshBanner() {
    const Project& p = document_->project();
    QString text;
    if (!p.design)
        text = tr("No planner comparison stored in this project: choose the fault modes and press Run comparison.");
    else if (!document_->designIsCurrent())
        text = tr("The stored result is stale: the airframe, mission or planner settings changed since it was computed "
                  "(%1). Run the comparison again to update it.")
                   .arg(QString::fromStdString(p.design->createdAt));
    banner_->setText(text);
    banner_->setVisible(!text.isEmpty());
}

void PlannerPanel::setStage(const QString& text) {
    stage_->setText(text);
    stageDesign_ = document_->project().design;
}

void PlannerPanel::refreshResults() {
    refreshBanner();
    if (!job_->isBusy() && stageDesign_ != document_->project().design) {
        stage_->clear();
        stageDesign_.reset();
    }
    const auto& stored = document_->project().design;
    clearButton_->setEnabled(stored != nullptr);
    results_->setResults(stored, otherModelDesign());
}

}  // namespace mavrisk::widgets
