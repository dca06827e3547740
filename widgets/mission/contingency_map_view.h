#pragma once
// Contingency map: for one plan, fault time along x [s] and fault mode along y, each cell coloured by
// the kind of recovery branch its tree found (continue / stop / none, core/planning/contingency.h),
// beside the readiness map. The tree is computed in the background (planContingency, the engine call
// of `mavrisk contingency`) with progress and cancel, and stored in the project's results through an
// undoable edit (Document::setContingency), so it saves, loads back and goes stale with the design.
// A click on a cell draws its branch in the 3D path view (Document::setShownBranch).
#include <QImage>
#include <QSize>
#include <QString>
#include <QStringList>
#include <QWidget>
#include <memory>
#include <optional>

#include "core/planning/contingency.h"
#include "core/project/contingency_flight.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;

namespace mavrisk {
struct StoredContingency;
}

namespace mavrisk::studio {
template <class T>
class BackgroundJob;
class Document;
template <class T>
struct JobOutcome;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

// The map of one tree, as the dock paints it without the selection (the report's figure).
QImage renderContingencyMap(const planning::ContingencyTree& tree, const QSize& size);

class ContingencyMapCanvas;

class ContingencyMapView : public QWidget {
    Q_OBJECT
public:
    explicit ContingencyMapView(studio::Document* document, QWidget* parent = nullptr);
    ~ContingencyMapView() override;

    // What one computation needs, as the dock submits it.
    struct Request {
        Project project;  // a snapshot (its stored design holds the plan)
        ContingencyRequest request;
    };
    // Reads the dock's inputs; an error (naming the field and value) leaves `message` set.
    std::optional<Request> buildRequest(QString* message) const;
    // The stored trees after `computed` is added to the project's current ones (the same planner's replaced).
    static std::shared_ptr<const StoredContingency> mergedStore(const Project& project,
                                                                const ContingencyResult& computed);

    bool compute();  // false (message shown) when the inputs are bad
    void cancel();
    bool isComputing() const;

    // The shown plan's stored tree (null: none stored for it).
    const planning::ContingencyTree* shownTree() const;
    // Centre of cell `index` of the shown tree in mapWidget() coordinates ((-1, -1): not shown) and
    // the cell under a point (-1: none).
    QPoint cellCentre(int index) const;
    int cellAt(const QPoint& pos) const;
    // The tooltip text of cell `index` of the shown tree.
    QString cellToolTip(int index) const;

    // --- For tests ---
    QComboBox* plannerCombo() const { return planner_; }
    QDoubleSpinBox* stepSpin() const { return step_; }
    QLineEdit* modesEdit() const { return modes_; }
    QPushButton* computeButton() const { return computeButton_; }
    QPushButton* cancelButton() const { return cancelButton_; }
    QPushButton* clearBranchButton() const { return clearBranch_; }
    QProgressBar* progressBar() const { return progress_; }
    QWidget* mapWidget() const;
    QString bannerText() const;  // the stale / missing tree line (empty: the tree is current)
    QString message() const;
    QString summaryText() const;
    // Painted texts that did not fit where the last paint drew them (empty: none cut).
    QStringList cutTexts() const;

public slots:
    // Shows `planner` and computes its tree with the form's modes and `needed` besides (the
    // Simulation dock's "Compute the tree": the modes its flight can declare).
    void computeFor(const QString& planner, const std::vector<mavrisk::FaultCase>& needed = {});

signals:
    void computeFinished(bool stored);  // false: failed or cancelled

private:
    friend class ContingencyMapCanvas;
    void refresh();
    void rebuildCombo();
    void onFinished(const studio::JobOutcome<ContingencyResult>& outcome);
    void showMessage(const QString& text, bool error = true);
    void setStage(const QString& text);  // the progress line; hidden when empty
    void onCellClicked(const QPoint& pos);

    studio::Document* document_;
    studio::BackgroundJob<ContingencyResult>* job_;
    QComboBox* planner_;
    QDoubleSpinBox* step_;
    QLineEdit* modes_;
    QPushButton* computeButton_;
    QPushButton* cancelButton_;
    QPushButton* clearBranch_;
    QProgressBar* progress_;
    QLabel* stage_;
    QLabel* banner_;
    QLabel* message_;
    QLabel* summary_;
    ContingencyMapCanvas* canvas_;
    Project submitted_;  // the project the running job plans from
    QString runningPlanner_;
    bool updatingCombo_ = false;
    const planning::ContingencyTree* formShows_ = nullptr;  // the tree whose step and modes the form shows
};

}  // namespace mavrisk::widgets
