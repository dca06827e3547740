#pragma once
// The planner comparison's results: the design's tables (core/planning/design_tables.h, the same
// the CLI prints and the report typesets), one tab each, with their captions, Copy and Export.
// Selecting a planner's row selects it everywhere (Document::setSelectedPlanner).
#include <QWidget>
#include <memory>

#include "core/planning/design_tables.h"

class QLabel;
class QTabWidget;
class QTableView;

namespace mavrisk::planning {
struct StoredDesign;
}
namespace mavrisk::studio {
class Document;
}

namespace mavrisk::widgets {

class TableModel;

class PlannerResultsView : public QWidget {
    Q_OBJECT
public:
    enum Table { MinimumTimes, AtComparison, Readiness, RspStar, RspStarRounds, WrenchModels, StepLog, TableCount };

    explicit PlannerResultsView(studio::Document* document, QWidget* parent = nullptr);

    // Shows the stored design, and the other wrench model's design beside it when there is one.
    void setResults(const std::shared_ptr<const planning::StoredDesign>& stored,
                    const std::shared_ptr<const planning::DesignResult>& otherModel);

    QTableView* table(Table t) const { return views_[t]; }
    const TableModel* model(Table t) const { return models_[t]; }
    QString caption(Table t) const;
    void showTable(Table t);
    // Tab-separated text as shown (header line, then rows) and CSV (numbers at full precision).
    QString tableText(Table t) const;
    QString tableCsv(Table t) const;
    // Writes the table as CSV, or (".json") the whole stored result as `mavrisk plan --json` does;
    // the refusal, or empty when written.
    QString exportTable(Table t, const QString& path) const;

signals:
    void exportFailed(const QString& message);

private:
    void selectPlannerRow(const QString& name);
    void setTable(Table t, mavrisk::Table table, const QString& emptyCaption = {});

    studio::Document* document_;
    QTabWidget* tabs_ = nullptr;
    QTableView* views_[TableCount] = {};
    TableModel* models_[TableCount] = {};
    QLabel* captions_[TableCount] = {};
    std::shared_ptr<const planning::StoredDesign> stored_;
    bool selecting_ = false;
};

}  // namespace mavrisk::widgets
