#pragma once
// Fault-readiness map: time along x, fault along y, each planner's signed margin to each fault's admissible set.
// colour = PlannerRun::readiness[sample][mode] (distance in wrench space [N, N m], > 0 inside), diverging: red where
// the fault would be fatal at that moment, blue where the plan keeps a margin. A click on a cell selects that planner,
// time and fault in the Document, so the 3D path view and the simulation panel follow.
#include <QImage>
#include <QSize>
#include <QString>
#include <QWidget>
#include <string>

#include "core/planning/design_store.h"

class QComboBox;
class QLabel;
class QScrollArea;

namespace mavrisk::studio {
class Document;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

// The heat map of one planner run at the comparison time (planner = its name, e.g. "RIP"); empty planner: every
// comparison planner stacked as small multiples. Same drawing as the dock, without the current time/fault markers.
// An unknown planner or a design without comparison runs gives an image with a message.
QImage renderReadinessMap(const planning::StoredDesign& design, const std::string& planner, const QSize& size);

class ReadinessMapView : public QWidget {
    Q_OBJECT
public:
    explicit ReadinessMapView(studio::Document* document, QWidget* parent = nullptr);

    // The choice of the combo: a planner name, or empty for "all planners".
    QString shownPlanner() const;
    void setShownPlanner(const QString& planner);  // empty: all planners
    QComboBox* plannerCombo() const { return combo_; }
    // The painted map (mouse events and tooltips live there).
    QWidget* mapWidget() const { return canvas_; }
    // Centre of a cell in mapWidget() coordinates; (-1, -1) when that planner/sample/mode is not shown.
    QPoint cellCentre(const QString& planner, int sample, int mode) const;
    // The line above the map where the stored campaign's flights disagree with the map's prediction
    // for the planner shown (empty: none).
    QString explanationText() const;

signals:
    void userGuideRequested(const QString& section);

private:
    friend class ReadinessMapCanvas;
    void rebuildCombo();
    void updateCanvasHeight();
    void onCellClicked(const QPoint& pos);
    void refreshExplanation();

    studio::Document* document_;
    QComboBox* combo_;
    QLabel* status_;
    QLabel* explanation_;
    QWidget* canvas_;
    QScrollArea* scroll_;
    bool updatingCombo_ = false;
    bool followSelection_ = true;  // the combo follows the document's selected planner unless "all" was chosen
};

}  // namespace mavrisk::widgets
