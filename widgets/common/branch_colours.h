#pragma once
// The colours of contingency branch kinds, shared by the contingency map, its legend, the report's
// figure and the 3D path view's drawn branch: continue green, stop amber, none red (no way out).
#include <QColor>
#include <QString>

#include "core/planning/contingency.h"

namespace mavrisk::widgets::branches {

inline QColor kindColour(planning::BranchKind kind) {
    switch (kind) {
        case planning::BranchKind::Continue:
            return QColor(46, 150, 80);
        case planning::BranchKind::Stop:
            return QColor(235, 170, 40);
        case planning::BranchKind::None:
            break;
    }
    return QColor(200, 45, 45);
}

// What a kind means, for legends.
inline QString kindLegend(planning::BranchKind kind) {
    switch (kind) {
        case planning::BranchKind::Continue:
            return QStringLiteral("continue (to the mission's end)");
        case planning::BranchKind::Stop:
            return QStringLiteral("stop (brake and hold)");
        case planning::BranchKind::None:
            break;
    }
    return QStringLiteral("none (no way out)");
}

// The drawn branch in the 3D path view: violet, apart from the plans' palette and the flight.
inline QColor drawnBranchColour() { return QColor(150, 40, 200); }

}  // namespace mavrisk::widgets::branches
