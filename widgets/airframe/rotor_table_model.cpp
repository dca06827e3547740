#include "widgets/airframe/rotor_table_model.h"

#include <QBrush>
#include <QFont>
#include <QLocale>
#include <QRegularExpression>

#include "studio/document.h"
#include "widgets/common/number_text.h"
#include "widgets/common/style.h"

namespace mavrisk::widgets {

RotorTableModel::RotorTableModel(studio::Document* document, QObject* parent)
    : QAbstractTableModel(parent), document_(document), shownRows_(document->airframe().rotorCount()) {
    // The table is tiny: a reset on each change keeps it trivially in sync (edits, undo, open).
    connect(document_, &studio::Document::projectChanged, this, [this] {
        if (document_->airframe().rotorCount() != shownRows_) {
            beginResetModel();
            shownRows_ = document_->airframe().rotorCount();
            endResetModel();
        } else if (shownRows_ > 0) {
            // Same rows: dataChanged keeps an open editor and the selection valid.
            emit dataChanged(index(0, 0), index(shownRows_ - 1, ColumnCount - 1));
        }
    });
    connect(document_, &studio::Document::currentFaultChanged, this, [this] {
        if (rowCount() > 0) emit dataChanged(index(0, 0), index(rowCount() - 1, ColumnCount - 1));
    });
}

int RotorTableModel::rowCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : shownRows_; }
int RotorTableModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : ColumnCount; }

namespace {

QString axisText(const Eigen::Vector3d& a) {
    return QStringLiteral("%1, %2, %3").arg(generalNumber(a.x()), generalNumber(a.y()), generalNumber(a.z()));
}

const char* columnUnitTip(int column) {
    switch (column) {
        case RotorTableModel::X:
            return "Rotor position x (forward) [m]";
        case RotorTableModel::Y:
            return "Rotor position y (left) [m]";
        case RotorTableModel::Z:
            return "Rotor position z (up) [m]";
        case RotorTableModel::Axis:
            return "Thrust axis direction (x, y, z), normalised by the model [unitless]";
        case RotorTableModel::SpinColumn:
            return "Spin seen from above: CW (N, yaw sign +1) or CCW (P, yaw sign -1)";
        case RotorTableModel::B:
            return "Thrust coefficient b [N s²/rad²]: thrust = b ω²";
        case RotorTableModel::D:
            return "Drag coefficient d [N m s²/rad²]: yaw torque = ±d ω²";
        case RotorTableModel::OmegaMax:
            return "Maximum rotor speed ω_max [rad/s]";
        case RotorTableModel::Capacity:
            return "Remaining capacity θ [%]: 100 healthy, 0 failed";
        default:
            return "Rotor number (M1 is the first rotor)";
    }
}

}  // namespace

QVariant RotorTableModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid() || index.row() >= rowCount()) return {};
    const Rotor& r = document_->airframe().rotors[index.row()];
    const bool failedInFault = document_->isRotorFailedInCurrentFault(index.row());
    if (role == Qt::DisplayRole || role == Qt::EditRole) {
        const bool edit = role == Qt::EditRole;
        switch (index.column()) {
            case Name:
                return QStringLiteral("M%1").arg(index.row() + 1);
            case X:
                return edit ? QString::number(r.position_m.x(), 'g', 17) : fixedNumber(r.position_m.x(), 4);
            case Y:
                return edit ? QString::number(r.position_m.y(), 'g', 17) : fixedNumber(r.position_m.y(), 4);
            case Z:
                return edit ? QString::number(r.position_m.z(), 'g', 17) : fixedNumber(r.position_m.z(), 4);
            case Axis:
                return axisText(r.axis);
            case SpinColumn:
                return QString::fromLatin1(spinName(r.spin));
            case B:
                return QString::number(r.thrustCoefficient, 'g', edit ? 17 : 4);
            case D:
                return QString::number(r.dragCoefficient, 'g', edit ? 17 : 4);
            case OmegaMax:
                return QString::number(r.omegaMax_radps, 'g', edit ? 17 : 6);
            case Capacity:
                if (!edit && failedInFault) return tr("0 (fault)");
                return QString::number(r.capacity * 100, 'g', edit ? 17 : 4);
        }
    }
    if (role == Qt::ToolTipRole) {
        QString tip = tr(columnUnitTip(index.column()));
        if (failedInFault) tip += tr("\nM%1 is failed in the selected fault case").arg(index.row() + 1);
        return tip;
    }
    if (role == Qt::ForegroundRole && index.column() == SpinColumn)
        return QBrush(r.spin == Spin::CW ? style::cwColour().darker(120) : style::ccwColour().darker(120));
    if (role == Qt::BackgroundRole && (failedInFault || r.capacity == 0)) return QBrush(QColor(225, 225, 225));
    if (role == Qt::FontRole && index.column() == Name) {
        QFont f;
        f.setBold(true);
        f.setStrikeOut(failedInFault || r.capacity == 0);
        return f;
    }
    if (role == Qt::TextAlignmentRole && index.column() != Axis && index.column() != Name)
        return int(Qt::AlignRight | Qt::AlignVCenter);
    return {};
}

QVariant RotorTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation == Qt::Vertical) return {};
    if (role == Qt::ToolTipRole) return tr(columnUnitTip(section));
    if (role != Qt::DisplayRole) return {};
    // The unit on a second line: the columns are as wide as their numbers, and every column fits
    // beside the layout view in a 1280-pixel window.
    return headerText(section).replace(QStringLiteral(" ["), QStringLiteral("\n["));
}

QString RotorTableModel::headerText(int section) const {
    switch (section) {
        case Name:
            return tr("Rotor");
        case X:
            return tr("x [m]");
        case Y:
            return tr("y [m]");
        case Z:
            return tr("z [m]");
        case Axis:
            return tr("Axis");
        case SpinColumn:
            return tr("Spin");
        case B:
            return tr("b [N s²/rad²]");
        case D:
            return tr("d [N m s²/rad²]");
        case OmegaMax:
            return tr("ω_max [rad/s]");
        case Capacity:
            return tr("Capacity [%]");
    }
    return {};
}

Qt::ItemFlags RotorTableModel::flags(const QModelIndex& index) const {
    Qt::ItemFlags f = QAbstractTableModel::flags(index);
    if (index.isValid() && index.column() != Name) f |= Qt::ItemIsEditable;
    return f;
}

bool RotorTableModel::setData(const QModelIndex& index, const QVariant& value, int role) {
    if (role != Qt::EditRole || !index.isValid() || index.row() >= rowCount()) return false;
    const int row = index.row();
    Rotor r = document_->airframe().rotors[row];
    const QString text = value.toString().trimmed();
    bool ok = true;
    const double number = QLocale::c().toDouble(text, &ok);
    QString what;
    // The editor's own check of the text; the document's validation refuses the rest itself.
    const std::string rotorPath = "airframe.rotors[" + std::to_string(row) + "].";
    auto refuse = [&](const std::string& key, const QString& message) {
        emit document_->editRejected(studio::editError(rotorPath + key, message));
        return false;
    };
    switch (index.column()) {
        case X:
        case Y:
        case Z:
            if (!ok)
                return refuse("position[" + std::to_string(index.column() - X) + "]",
                              tr("M%1 position: '%2' is not a number [m]").arg(row + 1).arg(text));
            r.position_m[index.column() - X] = number;
            what = tr("position");
            break;
        case Axis: {
            const QStringList parts = text.split(QRegularExpression(QStringLiteral("[,;\\s]+")), Qt::SkipEmptyParts);
            Eigen::Vector3d axis;
            bool all = parts.size() == 3;
            for (int k = 0; all && k < 3; ++k) axis[k] = QLocale::c().toDouble(parts[k], &all);
            if (!all) return refuse("axis", tr("M%1 axis: '%2' is not three numbers 'x, y, z'").arg(row + 1).arg(text));
            r.axis = axis;
            what = tr("axis");
            break;
        }
        case SpinColumn: {
            const QString s = text.toUpper();
            if (s == QLatin1String("CW") || s == QLatin1String("N"))
                r.spin = Spin::CW;
            else if (s == QLatin1String("CCW") || s == QLatin1String("P"))
                r.spin = Spin::CCW;
            else
                return refuse("spin", tr("M%1 spin: '%2' is not CW (N) or CCW (P)").arg(row + 1).arg(text));
            what = tr("spin");
            break;
        }
        case B:
            if (!ok)
                return refuse("thrust_coefficient",
                              tr("M%1 b: '%2' is not a number [N s²/rad²]").arg(row + 1).arg(text));
            r.thrustCoefficient = number;
            what = tr("b");
            break;
        case D:
            if (!ok)
                return refuse("drag_coefficient",
                              tr("M%1 d: '%2' is not a number [N m s²/rad²]").arg(row + 1).arg(text));
            r.dragCoefficient = number;
            what = tr("d");
            break;
        case OmegaMax:
            if (!ok) return refuse("omega_max", tr("M%1 ω_max: '%2' is not a number [rad/s]").arg(row + 1).arg(text));
            r.omegaMax_radps = number;
            what = tr("ω_max");
            break;
        case Capacity:
            if (!ok) return refuse("capacity", tr("M%1 capacity: '%2' is not a number [%]").arg(row + 1).arg(text));
            r.capacity = number / 100;
            what = tr("capacity");
            break;
        default:
            return false;
    }
    return document_->editRotor(row, r, tr("Set M%1 %2").arg(row + 1).arg(what)).accepted();
}

}  // namespace mavrisk::widgets
