#include "widgets/common/table_model.h"

#include <QColor>
#include <QStringList>

#include "core/analysis/controllability.h"
#include "widgets/common/style.h"

namespace mavrisk::widgets {

TableModel::TableModel(QObject* parent) : QAbstractTableModel(parent) {}

void TableModel::setTable(Table table) {
    beginResetModel();
    table_ = std::move(table);
    endResetModel();
}

int TableModel::rowCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : static_cast<int>(table_.rows.size());
}

int TableModel::columnCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : static_cast<int>(table_.columns.size());
}

QVariant TableModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid() || index.row() >= rowCount() || index.column() >= columnCount()) return {};
    const auto& row = table_.rows[static_cast<std::size_t>(index.row())];
    if (static_cast<std::size_t>(index.column()) >= row.size()) return {};
    const TableCell& c = row[static_cast<std::size_t>(index.column())];
    switch (role) {
        case Qt::DisplayRole:
            return QString::fromStdString(c.text);
        case Qt::UserRole:
            return c.value ? QVariant(*c.value) : QVariant();
        case Qt::ToolTipRole:
            return c.detail.empty() ? QVariant() : QVariant(QString::fromStdString(c.detail));
        case Qt::TextAlignmentRole:
            return c.value ? QVariant(Qt::AlignRight | Qt::AlignVCenter) : QVariant();
        case Qt::BackgroundRole:
            if (c.tone == CellTone::Good) return style::classBackground(HoverClass::Controllable);
            if (c.tone == CellTone::Bad) return style::classBackground(HoverClass::Unstable);
            return {};
        default:
            return {};
    }
}

QVariant TableModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (role != Qt::DisplayRole || orientation != Qt::Horizontal || section < 0 || section >= columnCount())
        return QAbstractTableModel::headerData(section, orientation, role);
    const TableColumn& c = table_.columns[static_cast<std::size_t>(section)];
    return c.unit.empty()
               ? QString::fromStdString(c.label)
               : QStringLiteral("%1\n[%2]").arg(QString::fromStdString(c.label), QString::fromStdString(c.unit));
}

QString TableModel::text() const {
    QStringList lines, header;
    for (const TableColumn& c : table_.columns) header << QString::fromStdString(c.header());
    lines << header.join('\t');
    for (const auto& row : table_.rows) {
        QStringList cells;
        for (const TableCell& c : row) cells << QString::fromStdString(c.text);
        lines << cells.join('\t');
    }
    return lines.join('\n') + '\n';
}

QString TableModel::csv() const { return QString::fromStdString(tableToCsv(table_)); }

}  // namespace mavrisk::widgets
