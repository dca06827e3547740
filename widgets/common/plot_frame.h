#pragma once
// The painted plot frame shared by the report figures and the studio's painted views: data ranges
// mapped to a pixel area, axes with ticks (one tick rule for every plot), labels with units.
#include <QFont>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <vector>

class QPainter;

namespace mavrisk::widgets {

// A font of `px` pixels (figures are laid out in pixels, whatever the screen's dpi).
QFont pixelFont(int px, bool bold = false);

// Tick spacing of 1, 2 or 5 times a power of ten giving about `targetTicks` ticks over `range`
// (1 for an empty or non-finite range).
double niceStep(double range, int targetTicks = 5);

// A tick value printed with as many decimals as the step needs (exact zero as "0").
QString tickText(double value, double step);

// Convex hull (Andrew's monotone chain), counter-clockwise; fewer than 3 distinct points are
// returned as they are (a segment or a point).
std::vector<QPointF> convexHull(std::vector<QPointF> points);

// A plot area with data ranges and labelled axes, shared by the painted figures.
class PlotFrame {
public:
    PlotFrame(const QRectF& area, double x0, double x1, double y0, double y1);
    QPointF map(double x, double y) const;
    QPointF map(const QPointF& p) const { return map(p.x(), p.y()); }
    const QRectF& area() const { return area_; }
    // Grid, ticks with numbers, axis labels (with units) and a title above the area.
    void drawAxes(QPainter& painter, const QString& xLabel, const QString& yLabel, const QString& title,
                  int fontPx) const;
    // Same scale in x and y (for sets whose axes share a unit): widens the tighter range.
    void equalizeScale();

private:
    QRectF area_;
    double x0_, x1_, y0_, y1_;
};

}  // namespace mavrisk::widgets
