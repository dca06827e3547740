#include "widgets/mission/planner_results_view.h"

#include <QApplication>
#include <QClipboard>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QPushButton>
#include <QTabBar>
#include <QTabWidget>
#include <QTableView>
#include <QVBoxLayout>

#include "core/base/errors.h"
#include "core/base/output_files.h"
#include "core/planning/design_store.h"
#include "core/planning/plan_report.h"
#include "core/project/project.h"
#include "studio/document.h"
#include "widgets/common/table_model.h"

namespace mavrisk::widgets {

PlannerResultsView::PlannerResultsView(studio::Document* document, QWidget* parent)
    : QWidget(parent), document_(document) {
    auto* rv = new QVBoxLayout(this);
    rv->setContentsMargins(0, 0, 0, 0);
    tabs_ = new QTabWidget;
    tabs_->tabBar()->setUsesScrollButtons(true);
    const char* titles[TableCount] = {"Minimum times", "At comparison time", "Readiness", "RSP vs RSP*",
                                      "RSP* rounds",   "Both wrench models", "Step log"};
    const char* names[TableCount] = {"minimumTimesTable",  "comparisonTable",   "readinessTable", "rspStarTable",
                                     "rspStarRoundsTable", "wrenchModelsTable", "stepLogTable"};
    for (int t = 0; t < TableCount; ++t) {
        auto* page = new QWidget;
        auto* pv = new QVBoxLayout(page);
        pv->setContentsMargins(2, 2, 2, 2);
        captions_[t] = new QLabel;
        captions_[t]->setWordWrap(true);
        captions_[t]->setTextInteractionFlags(Qt::TextSelectableByMouse);
        models_[t] = new TableModel(this);
        views_[t] = new QTableView;
        views_[t]->setModel(models_[t]);
        views_[t]->setObjectName(QLatin1String(names[t]));
        views_[t]->setSelectionBehavior(QAbstractItemView::SelectRows);
        views_[t]->setSelectionMode(QAbstractItemView::SingleSelection);
        views_[t]->setEditTriggers(QAbstractItemView::NoEditTriggers);
        views_[t]->verticalHeader()->hide();
        views_[t]->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
        views_[t]->horizontalHeader()->setStretchLastSection(t == StepLog);
        pv->addWidget(captions_[t]);
        pv->addWidget(views_[t], 1);
        tabs_->addTab(page, tr(titles[t]));
    }
    rv->addWidget(tabs_, 1);
    auto* exportRow = new QHBoxLayout;
    auto* copy = new QPushButton(tr("Copy table"));
    auto* exportCsv = new QPushButton(tr("Export table CSV…"));
    auto* exportJson = new QPushButton(tr("Export result JSON…"));
    exportRow->addWidget(copy);
    exportRow->addWidget(exportCsv);
    exportRow->addWidget(exportJson);
    exportRow->addStretch(1);
    rv->addLayout(exportRow);
    const auto current = [this] { return static_cast<Table>(tabs_->currentIndex()); };
    connect(copy, &QPushButton::clicked, this,
            [this, current] { QApplication::clipboard()->setText(tableText(current())); });
    connect(exportCsv, &QPushButton::clicked, this, [this, current] {
        const QString path = QFileDialog::getSaveFileName(
            this, tr("Export table"), QString::fromStdString(models_[current()]->table().id) + ".csv",
            tr("CSV files (*.csv)"));
        if (path.isEmpty()) return;
        const QString m = exportTable(current(), path);
        if (!m.isEmpty()) emit exportFailed(m);
    });
    connect(exportJson, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export planner result"), "planner-result.json",
                                                          tr("JSON files (*.json)"));
        if (path.isEmpty()) return;
        const QString m = exportTable(MinimumTimes, path);
        if (!m.isEmpty()) emit exportFailed(m);
    });
    for (Table t : {MinimumTimes, AtComparison, Readiness, RspStar, WrenchModels})
        connect(views_[t]->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this, t] {
            if (selecting_) return;
            const auto rows = views_[t]->selectionModel()->selectedRows();
            if (rows.isEmpty()) return;
            document_->setSelectedPlanner(models_[t]->index(rows.front().row(), 0).data().toString());
        });
    connect(document_, &studio::Document::selectedPlannerChanged, this, &PlannerResultsView::selectPlannerRow);
    setResults(nullptr, nullptr);
}

void PlannerResultsView::setTable(Table t, mavrisk::Table table, const QString& emptyCaption) {
    captions_[t]->setText(emptyCaption.isEmpty() ? QString::fromStdString(table.caption) : emptyCaption);
    models_[t]->setTable(std::move(table));
}

void PlannerResultsView::setResults(const std::shared_ptr<const planning::StoredDesign>& stored,
                                    const std::shared_ptr<const planning::DesignResult>& otherModel) {
    stored_ = stored;
    selecting_ = true;
    if (!stored) {
        for (int t = 0; t < TableCount; ++t) setTable(static_cast<Table>(t), {});
        selecting_ = false;
        return;
    }
    const planning::DesignResult& r = stored->result;
    const planning::PlannerBlock block = document_->plannerOrDefault();
    planning::DesignTableOptions o;
    o.violationTolerance = block.settings.violationTolerance;
    o.timeTolerance_s = block.settings.timeSearch.tolerance_s;
    setTable(MinimumTimes, planning::minimumTimesTable(r, o));
    setTable(AtComparison, planning::comparisonTable(r, o));
    setTable(Readiness, planning::readinessTable(r, o));
    setTable(RspStar, planning::rspComparisonTable(r, o));
    setTable(RspStarRounds, planning::rspStarRoundsTable(r));
    mavrisk::Table steps = planning::designStepsTable(r);
    steps.caption += " Computed " + stored->createdAt + ".";
    setTable(StepLog, steps);
    if (!otherModel) {
        setTable(WrenchModels, {},
                 tr("Not computed for this result: tick 'both wrench models side by side' and run the comparison. It "
                    "runs the design procedure on the linearised and on the exact wrench model and shows each planner "
                    "on both (the exact design takes minutes on the default project)."));
    } else {
        const bool ownLinearised = r.wrenchModel == planning::WrenchModel::Linearised;
        try {
            mavrisk::Table models =
                planning::wrenchModelTable(ownLinearised ? r : *otherModel, ownLinearised ? *otherModel : r, o);
            models.caption +=
                std::string(" The project uses the ") + (ownLinearised ? "linearised" : "exact") + " model.";
            setTable(WrenchModels, std::move(models));
        } catch (const Error& e) {
            setTable(WrenchModels, {}, QString::fromStdString(e.what()));
        }
    }
    selecting_ = false;
    selectPlannerRow(document_->selectedPlanner());
}

QString PlannerResultsView::caption(Table t) const { return captions_[t]->text(); }
void PlannerResultsView::showTable(Table t) { tabs_->setCurrentIndex(t); }
QString PlannerResultsView::tableText(Table t) const { return models_[t]->text(); }
QString PlannerResultsView::tableCsv(Table t) const { return models_[t]->csv(); }

void PlannerResultsView::selectPlannerRow(const QString& name) {
    const bool was = selecting_;
    selecting_ = true;
    for (Table t : {MinimumTimes, AtComparison, Readiness, RspStar, WrenchModels}) {
        views_[t]->clearSelection();
        const int row = models_[t]->table().rowNamed(name.toStdString());
        if (row >= 0) views_[t]->selectRow(row);
    }
    selecting_ = was;
}

QString PlannerResultsView::exportTable(Table t, const QString& path) const {
    try {
        if (path.endsWith(".json", Qt::CaseInsensitive)) {
            if (!stored_) throw Error("no planner result to export");
            nlohmann::json j = planning::designResultToJson(stored_->result);
            j["project"] = document_->project().name;
            writeFileAtomically(path.toStdString(), j.dump(1) + "\n");
        } else {
            writeFileAtomically(path.toStdString(), tableCsv(t).toStdString());
        }
    } catch (const Error& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

}  // namespace mavrisk::widgets
