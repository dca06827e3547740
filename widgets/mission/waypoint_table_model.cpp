#include "widgets/mission/waypoint_table_model.h"

#include "widgets/common/number_text.h"
#include "widgets/common/units.h"

#include <cmath>
#include <numbers>

namespace mavrisk::widgets {

WaypointTableModel::WaypointTableModel(QObject* parent) : QAbstractTableModel(parent) {}

void WaypointTableModel::setMission(const planning::Mission& mission) {
    // Same rows: change the cells in place. A reset would destroy the open cell editor while the view
    // is still committing it ("closeEditor called with an editor that does not belong to this view").
    if (mission.waypoints.size() == mission_.waypoints.size() && !mission_.waypoints.empty()) {
        mission_ = mission;
        emit dataChanged(index(0, 0), index(rowCount() - 1, columnCount() - 1));
        return;
    }
    beginResetModel();
    mission_ = mission;
    endResetModel();
}

int WaypointTableModel::rowCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : static_cast<int>(mission_.waypoints.size());
}
int WaypointTableModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : ColumnCount; }

QString WaypointTableModel::columnTitle(int column) {
    switch (column) {
        case Number:
            return tr("#");
        case X:
            return tr("x [m]");
        case Y:
            return tr("y [m]");
        case Z:
            return tr("z [m]");
        case Psi:
            return tr("psi [deg]");
        case Weight:
            return tr("weight alpha_i");
        case Time:
            return tr("time [s]");
    }
    return {};
}

QVariant WaypointTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation != Qt::Horizontal) return {};
    if (role == Qt::DisplayRole) return columnTitle(section);
    if (role == Qt::ToolTipRole) {
        switch (section) {
            case Psi:
                return tr("Yaw in degrees (stored in radians)");
            case Weight:
                return tr("Weight alpha_i in [0, 1] of the waypoint in eq. (47); 0: not passed");
            case Time:
                return tr(
                    "Optional time on the mission's nominal duration [s]; empty: uniform. "
                    "Give a time for every waypoint or for none.");
        }
    }
    return {};
}

QVariant WaypointTableModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid() || index.row() >= rowCount()) return {};
    const planning::Waypoint& w = mission_.waypoints[static_cast<std::size_t>(index.row())];
    const int c = index.column();
    double value = 0;
    switch (c) {
        case Number:
            return role == Qt::DisplayRole ? QVariant(index.row() + 1) : QVariant();
        case X:
        case Y:
        case Z:
            value = w.q[c - X];
            break;
        case Psi:
            value = w.q[3] * kDegPerRad;
            break;
        case Weight:
            value = w.weight;
            break;
        case Time:
            if (!w.time_s) return role == Qt::DisplayRole || role == Qt::EditRole ? QVariant(QString()) : QVariant();
            value = *w.time_s;
            break;
    }
    if (role == Qt::DisplayRole) return fixedNumber(value, c == Weight ? 3 : c == Psi ? 2 : 3);
    // Full precision as text: a QLineEdit editor (not a spin box), so any text can be typed and checked.
    if (role == Qt::EditRole) return QString::number(value, 'g', 17);
    if (role == Qt::UserRole) return value;
    if (role == Qt::TextAlignmentRole) return QVariant(Qt::AlignRight | Qt::AlignVCenter);
    return {};
}

Qt::ItemFlags WaypointTableModel::flags(const QModelIndex& index) const {
    if (!index.isValid()) return Qt::NoItemFlags;
    Qt::ItemFlags f = Qt::ItemIsSelectable | Qt::ItemIsEnabled;
    if (index.column() != Number) f |= Qt::ItemIsEditable;
    return f;
}

bool WaypointTableModel::setData(const QModelIndex& index, const QVariant& value, int role) {
    if (role != Qt::EditRole || !index.isValid() || index.column() == Number || !handler_) return false;
    const int row = index.row(), c = index.column();
    const QString text = value.toString().trimmed();
    const QString field = tr("waypoint %1, %2").arg(row + 1).arg(columnTitle(c));
    planning::Mission after = mission_;
    planning::Waypoint& w = after.waypoints[static_cast<std::size_t>(row)];
    if (c == Time && text.isEmpty()) {
        w.time_s.reset();
    } else {
        bool ok = false;
        const double v = text.toDouble(&ok);
        if (!ok || !std::isfinite(v)) {
            lastError_ = studio::editError(fieldPath(row, c), !ok ? tr("%1: '%2' is not a number").arg(field, text)
                                                                  : tr("%1: '%2' is not finite").arg(field, text));
            emit editRefused(lastError_);
            return false;
        }
        switch (c) {
            case X:
            case Y:
            case Z:
                w.q[c - X] = v;
                break;
            case Psi:
                w.q[3] = v / kDegPerRad;
                break;
            case Weight:
                w.weight = v;
                break;
            case Time:
                w.time_s = v;
                break;
        }
    }
    const studio::EditResult result = handler_(after, tr("Edit %1").arg(field));
    lastError_ = result.error();
    return result.accepted();
}

std::string WaypointTableModel::fieldPath(int row, int column) {
    const std::string waypoint = "mission.waypoints[" + std::to_string(row) + "]";
    switch (column) {
        case X:
        case Y:
        case Z:
            return waypoint + ".q[" + std::to_string(column - X) + "]";
        case Psi:
            return waypoint + ".q[3]";
        case Weight:
            return waypoint + ".weight";
        case Time:
            return waypoint + ".time";
    }
    return waypoint;
}

}  // namespace mavrisk::widgets
