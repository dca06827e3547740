#pragma once
// The mission's waypoints as a table: #, x, y, z [m], psi [deg shown, rad stored], weight alpha_i,
// time [s] (empty: uniform over the mission time). The model shows a copy of the mission; an edit
// goes to the handler (the mission editor), which makes it one undoable Document command or
// refuses it with a message naming the field.
#include <QAbstractTableModel>
#include <functional>

#include "core/planning/mission.h"

namespace mavrisk::widgets {

class WaypointTableModel : public QAbstractTableModel {
    Q_OBJECT
public:
    enum Column { Number, X, Y, Z, Psi, Weight, Time, ColumnCount };
    // Returns an empty string when the edit was applied, else the message.
    using EditHandler = std::function<QString(const planning::Mission& after, const QString& text)>;

    explicit WaypointTableModel(QObject* parent = nullptr);

    void setMission(const planning::Mission& mission);
    const planning::Mission& mission() const { return mission_; }
    void setEditHandler(EditHandler handler) { handler_ = std::move(handler); }
    // The message of the last refused cell edit (empty after an accepted one).
    QString lastError() const { return lastError_; }

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
    Qt::ItemFlags flags(const QModelIndex& index) const override;
    // Accepts text ("1.5", "" for no time); NaN, inf and non-numbers are refused with a message.
    bool setData(const QModelIndex& index, const QVariant& value, int role) override;

    static QString columnTitle(int column);

signals:
    // A cell edit was refused (bad text, or the handler's validation message).
    void editRefused(const QString& message);

private:
    planning::Mission mission_;
    EditHandler handler_;
    QString lastError_;
};

}  // namespace mavrisk::widgets
