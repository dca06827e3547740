#include "widgets/airframe/fault_matrix_view.h"

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QSpinBox>
#include <QTableView>
#include <QToolButton>
#include <QVBoxLayout>
#include <functional>

#include "core/base/errors.h"
#include "core/project/project.h"
#include "studio/document.h"
#include "studio/messages.h"
#include "widgets/airframe/fault_table_model.h"
#include "widgets/common/csv.h"

namespace mavrisk::widgets {

FaultMatrixView::FaultMatrixView(studio::Document* document, QWidget* parent) : QWidget(parent), document_(document) {
    model_ = new FaultTableModel(document, this);
    proxy_ = new FaultFilterProxy(this);
    proxy_->setSourceModel(model_);
    proxy_->setSortRole(FaultTableModel::SortRole);

    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    auto* controls = new QHBoxLayout;
    auto label = [&](const QString& text) { controls->addWidget(new QLabel(text)); };

    label(tr("Faults up to order"));
    maxOrder_ = new QComboBox;
    maxOrder_->addItems({QStringLiteral("1"), QStringLiteral("2"), QStringLiteral("3")});
    maxOrder_->setCurrentIndex(document->maxFaultOrder() - 1);
    maxOrder_->setToolTip(tr("Analyse the healthy case and every combination of up to this many failed rotors"));
    controls->addWidget(maxOrder_);

    label(tr("Sign"));
    sign_ = new QComboBox;
    sign_->addItem(tr("eq. (31): u_ref − AΩ*"));
    sign_->addItem(tr("paper tables: AΩ* − u_ref"));
    sign_->setToolTip(tr("The paper's tables print the opposite of eq. (31)'s residual (docs/paper-errata.md)"));
    controls->addWidget(sign_);

    controls->addSpacing(12);
    label(tr("Show order"));
    orderFilter_ = new QComboBox;
    orderFilter_->addItems(
        {tr("all"), tr("0 (healthy)"), QStringLiteral("1"), QStringLiteral("2"), QStringLiteral("3")});
    orderFilter_->setToolTip(tr("Show only faults of this order"));
    controls->addWidget(orderFilter_);
    label(tr("class"));
    classFilter_ = new QComboBox;
    classFilter_->addItem(tr("all"));
    for (HoverClass c :
         {HoverClass::Controllable, HoverClass::Marginal, HoverClass::Stabilizable, HoverClass::Unstable})
        classFilter_->addItem(QString::fromLatin1(hoverClassName(c)));  // item i + 1 is HoverClass i
    classFilter_->setToolTip(
        tr("Show only faults of this class (marginal: hover reachable only on the boundary of the set)"));
    controls->addWidget(classFilter_);
    label(tr("rotor"));
    rotorFilter_ = new QSpinBox;
    rotorFilter_->setRange(0, kMaxRotors);
    rotorFilter_->setSpecialValueText(tr("any"));
    rotorFilter_->setPrefix(QStringLiteral("M"));
    rotorFilter_->setToolTip(tr("Show only faults in which this rotor is failed"));
    controls->addWidget(rotorFilter_);
    controls->addStretch();

    auto* copy = new QToolButton;
    copy->setText(tr("Copy"));
    copy->setToolTip(tr("Copy the selected rows as tab-separated text (Ctrl+C)"));
    connect(copy, &QToolButton::clicked, this, &FaultMatrixView::copySelection);
    controls->addWidget(copy);
    layout->addLayout(controls);

    table_ = new QTableView;
    table_->setModel(proxy_);
    table_->setSortingEnabled(true);
    table_->sortByColumn(FaultTableModel::FaultName, Qt::AscendingOrder);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
    table_->setItemDelegateForColumn(FaultTableModel::Margin, new MarginBarDelegate(table_));
    table_->verticalHeader()->hide();
    table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->horizontalHeader()->setSectionResizeMode(FaultTableModel::FaultName, QHeaderView::Interactive);
    auto* copyAction = new QAction(tr("Copy"), table_);
    copyAction->setShortcut(QKeySequence::Copy);
    copyAction->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    connect(copyAction, &QAction::triggered, this, &FaultMatrixView::copySelection);
    table_->addAction(copyAction);
    layout->addWidget(table_);

    summary_ = new QLabel;
    summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    summary_->setToolTip(tr("Share of each class per fault order (the paper's percentages)"));
    layout->addWidget(summary_);

    connect(maxOrder_, &QComboBox::currentIndexChanged, document,
            [document](int i) { document->setMaxFaultOrder(i + 1); });
    connect(document, &studio::Document::maxFaultOrderChanged, this, [this](int order) {
        QSignalBlocker block(maxOrder_);
        maxOrder_->setCurrentIndex(order - 1);
    });
    connect(sign_, &QComboBox::currentIndexChanged, this, [this](int i) {
        model_->setSign(i == 0 ? FaultTableModel::Sign::Eq31 : FaultTableModel::Sign::PaperPrinted);
    });
    connect(orderFilter_, &QComboBox::currentIndexChanged, this,
            [this](int i) { applyFilter([this, i] { proxy_->setOrder(i - 1); }); });
    connect(classFilter_, &QComboBox::currentIndexChanged, this,
            [this](int i) { applyFilter([this, i] { proxy_->setHoverClass(i - 1); }); });
    connect(rotorFilter_, &QSpinBox::valueChanged, this,
            [this](int v) { applyFilter([this, v] { proxy_->setRotor(v); }); });

    connect(table_->selectionModel(), &QItemSelectionModel::currentRowChanged, this, &FaultMatrixView::onRowSelected);
    connect(document, &studio::Document::currentFaultChanged, this, &FaultMatrixView::selectCurrentFault);
    connect(document, &studio::Document::currentFaultChanged, this, &FaultMatrixView::updateSummary);
    connect(model_, &QAbstractItemModel::modelReset, this, [this] {
        fitNameColumn();
        selectCurrentFault();
        updateSummary();
    });
    connect(model_, &QAbstractItemModel::dataChanged, this, &FaultMatrixView::updateSummary);
    connect(model_, &QAbstractItemModel::dataChanged, this, &FaultMatrixView::fitNameColumn);
    connect(document, &studio::Document::projectChanged, this,
            [this] { rotorFilter_->setMaximum(document_->airframe().rotorCount()); });
    rotorFilter_->setMaximum(document->airframe().rotorCount());
    updateSummary();
}

void FaultMatrixView::applyFilter(const std::function<void()>& change) {
    // Filtering moves Qt's current row when the current fault's row is hidden: that is not the
    // user's choice, so the document's current fault stays. Its row is selected again (and scrolled
    // to) when shown; while it is hidden the table shows no selection and the note says so.
    selecting_ = true;
    change();
    selecting_ = false;
    table_->horizontalHeader()->resizeSections(QHeaderView::ResizeToContents);  // widths of the rows shown
    fitNameColumn();
    const int row = model_->rowOfFault(document_->currentFault());
    const QModelIndex i = row < 0 ? QModelIndex() : proxy_->mapFromSource(model_->index(row, 0));
    if (!i.isValid()) {
        selecting_ = true;
        table_->selectionModel()->clearSelection();
        table_->selectionModel()->setCurrentIndex(QModelIndex(), QItemSelectionModel::NoUpdate);
        selecting_ = false;
    } else {
        selectCurrentFault();
        table_->scrollTo(i);
    }
    updateSummary();
}

void FaultMatrixView::fitNameColumn() {
    // As wide as the fault names, not the base case's: "base (M5 failed)" widened the column until
    // Facets was cut at 1280 x 800. That row is elided; its tooltip names it whole.
    const QFontMetrics fm(table_->font());
    int widest = fm.horizontalAdvance(QStringLiteral("healthy"));
    for (int r = 0; r < proxy_->rowCount(); ++r) {
        const QModelIndex i = proxy_->index(r, FaultTableModel::FaultName);
        if (i.data(FaultTableModel::OrderRole).toInt() > 0)
            widest = std::max(widest, fm.horizontalAdvance(i.data().toString()));
    }
    table_->resizeColumnToContents(FaultTableModel::FaultName);
    const int natural = table_->columnWidth(FaultTableModel::FaultName);
    const int cap = std::max(widest + 16, table_->horizontalHeader()->sectionSizeHint(FaultTableModel::FaultName));
    table_->setColumnWidth(FaultTableModel::FaultName, std::min(natural, cap));
}

void FaultMatrixView::onRowSelected() {
    if (selecting_) return;
    const QModelIndex current = table_->selectionModel()->currentIndex();
    if (!current.isValid()) return;
    const HoverAnalysis* h = model_->analysis(proxy_->mapToSource(current).row());
    if (h) document_->setCurrentFault(h->fault);
}

void FaultMatrixView::selectCurrentFault() {
    const int row = model_->rowOfFault(document_->currentFault());
    if (row < 0) return;
    const QModelIndex i = proxy_->mapFromSource(model_->index(row, 0));
    if (!i.isValid()) return;
    if (table_->selectionModel()->currentIndex().row() == i.row() && table_->selectionModel()->isRowSelected(i.row()))
        return;
    selecting_ = true;
    table_->selectionModel()->setCurrentIndex(i, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    table_->scrollTo(i);
    selecting_ = false;
}

void FaultMatrixView::updateSummary() {
    const QStringList lines = model_->summaryLines();
    const auto& result = document_->faultTable();
    QString text = lines.join(QLatin1Char('\n'));
    const QString note = model_->wrenchNote();
    if (!note.isEmpty()) text += QLatin1Char('\n') + note;
    if (result)
        text += tr("\nAnalysed %1 case(s) in %2 ms").arg(result->table.cases.size()).arg(result->elapsed_ms, 0, 'f', 1);
    const int row = model_->rowOfFault(document_->currentFault());
    if (row >= 0 && !proxy_->mapFromSource(model_->index(row, 0)).isValid())
        text += tr("\nThe current fault %1 is hidden by the filter (it stays current in every view).")
                    .arg(studio::faultCaseName(document_->currentFault(), document_->airframe()));
    summary_->setText(text);
}

QString FaultMatrixView::selectionAsText() const {
    QStringList header;
    for (int c = 0; c < FaultTableModel::ColumnCount; ++c) header << model_->headerText(c);
    QStringList lines{header.join(QLatin1Char('\t'))};
    QModelIndexList rows = table_->selectionModel()->selectedRows();
    std::sort(rows.begin(), rows.end(), [](const QModelIndex& a, const QModelIndex& b) { return a.row() < b.row(); });
    for (const QModelIndex& r : rows) {
        const int source = proxy_->mapToSource(r).row();
        QStringList cells;
        for (int c = 0; c < FaultTableModel::ColumnCount; ++c) cells << model_->cellText(source, c);
        lines << cells.join(QLatin1Char('\t'));
    }
    return lines.join(QLatin1Char('\n')) + QLatin1Char('\n');
}

void FaultMatrixView::copySelection() { QApplication::clipboard()->setText(selectionAsText()); }

QString FaultMatrixView::visibleRowsAsCsv() const {
    QString out =
        QStringLiteral("# airframe: %1; sign: %2\n")
            .arg(QString::fromStdString(document_->airframe().name),
                 model_->sign() == FaultTableModel::Sign::Eq31 ? QStringLiteral("eq. (31) e_p = u_ref - A Omega*")
                                                               : QStringLiteral("paper tables A Omega* - u_ref"));
    QStringList header;
    for (int c = 0; c < FaultTableModel::ColumnCount; ++c) header << csvField(model_->headerText(c));
    out += header.join(QLatin1Char(',')) + QLatin1Char('\n');
    for (int r = 0; r < proxy_->rowCount(); ++r) {
        const int source = proxy_->mapToSource(proxy_->index(r, 0)).row();
        QStringList cells;
        for (int c = 0; c < FaultTableModel::ColumnCount; ++c) cells << csvField(model_->cellText(source, c));
        out += cells.join(QLatin1Char(',')) + QLatin1Char('\n');
    }
    return out;
}

void FaultMatrixView::exportCsv(const QString& path) {
    try {
        writeFileAtomically(std::filesystem::path(path.toStdString()), visibleRowsAsCsv().toStdString());
    } catch (const Error& e) {
        emit exportFailed(QString::fromStdString(e.what()));
    }
}

}  // namespace mavrisk::widgets
