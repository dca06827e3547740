#pragma once
// Planner comparison (dock "Planners"): the settings form (planner_settings_form.h), Run
// / Cancel with the progress, and the results view (planner_results_view.h). The design procedure
// (b)-(f) runs in a BackgroundJob on a snapshot of the project through the same core call as
// `mavrisk plan` (planProject), with progress naming the step and planner and a Cancel that stops
// at once. The result is stored in the project (Document::setDesign, undoable). On request ("both
// wrench models") the same job also runs the design on the other wrench model; that second design
// is kept in the panel beside the stored one, not in the project.
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "widgets/mission/planner_results_view.h"
#include "widgets/mission/planner_settings_form.h"

class QLabel;
class QProgressBar;
class QPushButton;
class QTableView;

namespace mavrisk::planning {
struct DesignResult;
struct StoredDesign;
}  // namespace mavrisk::planning

namespace mavrisk::studio {
template <class T>
class BackgroundJob;
class Document;
template <class T>
struct JobOutcome;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

class PlannerPanel : public QWidget {
    Q_OBJECT
public:
    using Table = PlannerResultsView::Table;
    using enum PlannerResultsView::Table;  // PlannerPanel::MinimumTimes, ...

    explicit PlannerPanel(studio::Document* document, QWidget* parent = nullptr);
    ~PlannerPanel() override;

    // The run's settings (modes, FMEA, time, RSP* rounds, wrench model; each setter returns the
    // refusal shown).
    PlannerSettingsForm* settings() const { return form_; }
    PlannerResultsView* results() const { return results_; }

    // The other model's design of the last run with both models, while the stored design is the
    // one it was run with (else null: undo, clear or another run replaced it).
    std::shared_ptr<const planning::DesignResult> otherModelDesign() const;

    // Starts the comparison in the background; false (with the message shown) when the settings
    // are unusable. Cancel stops it at once; the previous result stays.
    bool run();
    void cancel();
    bool isRunning() const;
    struct JobResult {
        std::shared_ptr<const planning::StoredDesign> stored;  // the project's wrench model
        std::shared_ptr<const planning::DesignResult> other;   // the other model (both models only)
    };
    using Job = studio::BackgroundJob<JobResult>;
    Job* job() const { return job_; }

    QString message() const;
    QString banner() const;
    QString stageText() const;
    QProgressBar* progressBar() const { return progress_; }

    // The results (forwarded to the results view).
    QTableView* table(Table t) const { return results_->table(t); }
    QString caption(Table t) const { return results_->caption(t); }
    void showTable(Table t) { results_->showTable(t); }
    QString tableText(Table t) const { return results_->tableText(t); }
    QString tableCsv(Table t) const { return results_->tableCsv(t); }
    QString exportTable(Table t, const QString& path);

signals:
    // A run ended: stored (true) or failed / cancelled (false).
    void runFinished(bool stored);

public slots:
    void refresh();

private:
    void refreshResults();
    void setStage(const QString& text);
    void refreshBanner();
    void onJobFinished(const studio::JobOutcome<JobResult>& outcome);
    void showMessage(const QString& message);

    studio::Document* document_;
    Job* job_;
    PlannerSettingsForm* form_ = nullptr;
    PlannerResultsView* results_ = nullptr;
    QLabel* banner_ = nullptr;
    QLabel* message_ = nullptr;
    // The other model's design and the stored design it belongs to.
    std::shared_ptr<const planning::StoredDesign> otherPairedWith_;
    std::shared_ptr<const planning::DesignResult> other_;
    QPushButton *runButton_ = nullptr, *cancelButton_ = nullptr, *clearButton_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QLabel* stage_ = nullptr;
    // The stored design the stage line speaks of ("Done ...", "Cancelled ..."): once the project holds
    // another (undo, clear, open), the line is cleared.
    std::shared_ptr<const planning::StoredDesign> stageDesign_;
};

}  // namespace mavrisk::widgets
