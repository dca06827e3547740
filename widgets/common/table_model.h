#pragma once
// A core table (core/base/table.h) as a read-only Qt item model: the text as shown, the number
// behind it under Qt::UserRole, the tone as the background, the cell's detail as its tooltip.
#include <QAbstractTableModel>

#include "core/base/table.h"

namespace mavrisk::widgets {

class TableModel : public QAbstractTableModel {
    Q_OBJECT
public:
    explicit TableModel(QObject* parent = nullptr);

    void setTable(Table table);  // resets the model
    const Table& table() const { return table_; }

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    // The column's label over its unit, on two lines when it has one.
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

    // Tab-separated text (one header line, units in brackets) and CSV (numbers at full precision).
    QString text() const;
    QString csv() const;

private:
    Table table_;
};

}  // namespace mavrisk::widgets
