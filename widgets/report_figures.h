#pragma once
// Figures of the project report painted with QPainter (no GL, so they work on the offscreen
// platform): the airframe's top view and 2-D pictures of admissible sets. Images are made for
// print (about 250 dpi at the report's figure widths); every axis is labelled with its unit.
#include <QImage>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <vector>

#include "core/admissible_set.h"
#include "core/airframe.h"
#include "core/faults.h"

namespace mavrisk::widgets::report {

// Top view (body x forward = up, y left = left): arms, rotor discs coloured by spin with a spin
// arrow and the rotor number, rotors of `fault` greyed and crossed, body axes and a metre scale.
QImage paintAirframeLayout(const Airframe& airframe, const FaultCase& fault = {}, int sidePx = 1100);

// Three panels: the yaw-free section tau_z = 0 projected onto (tau_x, T) and (tau_y, T), and the
// hover section T = m g, tau_z = 0 in (tau_x, tau_y). `fault` null: only the healthy set (filled);
// else the fault's set filled over the healthy outline. The hover wrench is marked.
QImage paintAdmissibleSetPanels(const Airframe& airframe, const AdmissibleSet& healthy, const AdmissibleSet* fault,
                                const QString& faultName, int widthPx = 1800);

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
    void drawAxes(class QPainter& painter, const QString& xLabel, const QString& yLabel, const QString& title,
                  int fontPx) const;
    // Same scale in x and y (for sets whose axes share a unit): widens the tighter range.
    void equalizeScale();

private:
    QRectF area_;
    double x0_, x1_, y0_, y1_;
};

// Tick spacing of 1, 2 or 5 times a power of ten giving about five ticks over `range`.
double niceStep(double range);

}  // namespace mavrisk::widgets::report
