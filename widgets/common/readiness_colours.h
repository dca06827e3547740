#pragma once
// The diverging colour map of fault-readiness margins, shared by the heat map and the 3D path view's "colour by
// margin": two slopes, so any negative margin (that fault would be fatal there) is visibly red, darker the deeper, and
// positive margins go from white to blue, each side scaled to its own extreme.
#include <QColor>
#include <algorithm>
#include <cmath>

namespace mavrisk::widgets::readiness {

// Margins below this count as negative (the planner's violation tolerance is 1e-6 N).
constexpr double kNegativeThreshold = -1e-6;

inline QColor marginColour(double v, double negativeScale, double positiveScale) {
    auto mix = [](const QColor& a, const QColor& b, double t) {
        t = std::clamp(t, 0.0, 1.0);
        return QColor::fromRgbF(static_cast<float>(a.redF() + (b.redF() - a.redF()) * t),
                                static_cast<float>(a.greenF() + (b.greenF() - a.greenF()) * t),
                                static_cast<float>(a.blueF() + (b.blueF() - a.blueF()) * t));
    };
    if (!std::isfinite(v)) return QColor(150, 150, 150);
    if (v < kNegativeThreshold)
        return mix(QColor(244, 165, 130), QColor(165, 0, 38), negativeScale > 0 ? -v / negativeScale : 1);
    return mix(QColor(247, 247, 247), QColor(33, 102, 172), positiveScale > 0 ? v / positiveScale : 0);
}

}  // namespace mavrisk::widgets::readiness
