#include "widgets/report_figures.h"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

#include "widgets/style.h"

namespace mavrisk::widgets::report {

namespace {

constexpr double kPi = 3.14159265358979323846;

QFont pixelFont(int px, bool bold = false) {
    QFont f;
    f.setPixelSize(px);
    f.setBold(bold);
    return f;
}

QString tickText(double v, double step) {
    if (std::abs(v) < step * 1e-6) v = 0;
    const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    return QString::number(v, 'f', decimals);
}

// A polygon (or segment / point) in data coordinates drawn through a frame.
QPolygonF mapped(const PlotFrame& frame, const std::vector<QPointF>& pts) {
    QPolygonF out;
    for (const QPointF& p : pts) out << frame.map(p);
    return out;
}

void drawSet(QPainter& p, const PlotFrame& frame, const std::vector<QPointF>& hull, const QColor& colour, bool filled,
             double lineWidth) {
    if (hull.empty()) return;
    const QPolygonF poly = mapped(frame, hull);
    if (hull.size() == 1) {
        p.setPen(QPen(colour.darker(130), lineWidth));
        p.setBrush(colour);
        p.drawEllipse(poly.front(), 3 * lineWidth, 3 * lineWidth);
        return;
    }
    QColor fill = colour;
    fill.setAlpha(filled ? 150 : 0);
    p.setBrush(filled ? QBrush(fill) : Qt::NoBrush);
    QPen pen(filled ? colour.darker(140) : colour.darker(110), lineWidth);
    if (!filled) pen.setStyle(Qt::DashLine);
    p.setPen(pen);
    if (hull.size() == 2)
        p.drawLine(poly[0], poly[1]);
    else
        p.drawPolygon(poly);
}

void drawMarker(QPainter& p, const QPointF& at, double size) {
    p.setPen(QPen(Qt::black, std::max(2.0, size / 4)));
    p.drawLine(at + QPointF(-size, 0), at + QPointF(size, 0));
    p.drawLine(at + QPointF(0, -size), at + QPointF(0, size));
}

std::vector<QPointF> projectYawFree(const PolytopeMesh& mesh, int torqueAxis) {
    // Mesh coordinates (T, tau_x, tau_y); panel coordinates (torque, T).
    std::vector<QPointF> pts;
    for (const Eigen::Vector3d& v : mesh.vertices) pts.emplace_back(v[torqueAxis], v[0]);
    return convexHull(pts);
}

std::vector<QPointF> hoverPolygon(const PolytopeMesh& mesh) {
    std::vector<QPointF> pts;
    for (const Eigen::Vector3d& v : mesh.vertices) pts.emplace_back(v.x(), v.y());
    return convexHull(pts);
}

}  // namespace

double niceStep(double range) {
    if (!(range > 0) || !std::isfinite(range)) return 1;
    const double raw = range / 5;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw * 0.999) return m * p;
    return 10 * p;
}

std::vector<QPointF> convexHull(std::vector<QPointF> pts) {
    std::sort(pts.begin(), pts.end(),
              [](const QPointF& a, const QPointF& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    double scale = 0;
    for (const QPointF& q : pts) scale = std::max({scale, std::abs(q.x()), std::abs(q.y())});
    const double eps = 1e-12 * std::max(1.0, scale);
    pts.erase(std::unique(pts.begin(), pts.end(),
                          [eps](const QPointF& a, const QPointF& b) {
                              return std::abs(a.x() - b.x()) <= eps && std::abs(a.y() - b.y()) <= eps;
                          }),
              pts.end());
    if (pts.size() < 3) return pts;
    auto cross = [](const QPointF& o, const QPointF& a, const QPointF& b) {
        return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
    };
    std::vector<QPointF> hull(2 * pts.size());
    std::size_t k = 0;
    for (const QPointF& q : pts) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], q) <= eps * scale) --k;
        hull[k++] = q;
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= eps * scale) --k;
        hull[k++] = pts[i];
    }
    hull.resize(k - 1);
    return hull;
}

PlotFrame::PlotFrame(const QRectF& area, double x0, double x1, double y0, double y1)
    : area_(area), x0_(x0), x1_(x1 > x0 ? x1 : x0 + 1), y0_(y0), y1_(y1 > y0 ? y1 : y0 + 1) {}

QPointF PlotFrame::map(double x, double y) const {
    return QPointF(area_.left() + (x - x0_) / (x1_ - x0_) * area_.width(),
                   area_.bottom() - (y - y0_) / (y1_ - y0_) * area_.height());
}

void PlotFrame::equalizeScale() {
    const double sx = (x1_ - x0_) / area_.width(), sy = (y1_ - y0_) / area_.height();
    if (sx > sy) {
        const double c = (y0_ + y1_) / 2, h = sx * area_.height() / 2;
        y0_ = c - h;
        y1_ = c + h;
    } else {
        const double c = (x0_ + x1_) / 2, h = sy * area_.width() / 2;
        x0_ = c - h;
        x1_ = c + h;
    }
}

void PlotFrame::drawAxes(QPainter& p, const QString& xLabel, const QString& yLabel, const QString& title,
                         int fontPx) const {
    p.save();
    const QFont small = pixelFont(fontPx * 85 / 100), normal = pixelFont(fontPx), bold = pixelFont(fontPx, true);
    const QFontMetrics sm(small);
    p.setFont(small);
    const double xs = niceStep(x1_ - x0_), ys = niceStep(y1_ - y0_);
    for (double t = std::ceil(x0_ / xs - 1e-9) * xs; t <= x1_ + 1e-9 * xs; t += xs) {
        const QPointF a = map(t, y0_), b = map(t, y1_);
        p.setPen(QPen(QColor(225, 225, 225), 1));
        p.drawLine(a, b);
        p.setPen(QPen(Qt::black, 2));
        p.drawLine(a, a + QPointF(0, 8));
        const QString s = tickText(t, xs);
        p.drawText(QRectF(a.x() - 100, a.y() + 10, 200, sm.height()), Qt::AlignHCenter | Qt::AlignTop, s);
    }
    for (double t = std::ceil(y0_ / ys - 1e-9) * ys; t <= y1_ + 1e-9 * ys; t += ys) {
        const QPointF a = map(x0_, t), b = map(x1_, t);
        p.setPen(QPen(QColor(225, 225, 225), 1));
        p.drawLine(a, b);
        p.setPen(QPen(Qt::black, 2));
        p.drawLine(a, a - QPointF(8, 0));
        const QString s = tickText(t, ys);
        p.drawText(QRectF(a.x() - 212, a.y() - sm.height() / 2.0, 200, sm.height()), Qt::AlignRight | Qt::AlignVCenter,
                   s);
    }
    // Zero lines help reading torques.
    p.setPen(QPen(QColor(170, 170, 170), 1.5));
    if (x0_ < 0 && x1_ > 0) p.drawLine(map(0, y0_), map(0, y1_));
    if (y0_ < 0 && y1_ > 0) p.drawLine(map(x0_, 0), map(x1_, 0));
    p.setPen(QPen(Qt::black, 2));
    p.setBrush(Qt::NoBrush);
    p.drawRect(area_);
    p.setFont(normal);
    const QFontMetrics nm(normal);
    p.drawText(QRectF(area_.left(), area_.bottom() + 14 + sm.height(), area_.width(), nm.height() + 4),
               Qt::AlignHCenter | Qt::AlignTop, xLabel);
    p.save();
    p.translate(area_.left() - 24 - sm.horizontalAdvance(QStringLiteral("-00.00")) - nm.height(), area_.center().y());
    p.rotate(-90);
    p.drawText(QRectF(-area_.height() / 2, 0, area_.height(), nm.height() + 4), Qt::AlignHCenter | Qt::AlignTop,
               yLabel);
    p.restore();
    p.setFont(bold);
    const QFontMetrics bm(bold);
    p.drawText(QRectF(area_.left() - 60, area_.top() - bm.height() - 12, area_.width() + 120, bm.height() + 4),
               Qt::AlignHCenter | Qt::AlignBottom, title);
    p.restore();
}

QImage paintAirframeLayout(const Airframe& airframe, const FaultCase& fault, int side) {
    QImage image(side, side, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing);
    const int n = airframe.rotorCount();
    double reach = 0, minGap = 1e300;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& a = airframe.rotors[i].position_m;
        reach = std::max(reach, std::hypot(a.x(), a.y()));
        for (int j = i + 1; j < n; ++j)
            minGap = std::min(minGap, (a.head<2>() - airframe.rotors[j].position_m.head<2>()).norm());
    }
    if (reach <= 0) reach = 0.1;
    const double disc = std::clamp(n > 1 ? 0.42 * minGap : 0.3 * reach, 0.05 * reach, 0.45 * reach);
    const int legendHeight = side / 11;
    const double plotSide = side - legendHeight;
    const double scale = 0.5 * plotSide * 0.86 / (reach + disc);  // pixels per metre
    const QPointF centre(side / 2.0, plotSide / 2.0);
    // Body x forward is up, y left is left.
    auto screen = [&](const Eigen::Vector3d& b) { return centre + QPointF(-b.y() * scale, -b.x() * scale); };

    std::vector<bool> failed(static_cast<std::size_t>(n), false);
    std::vector<double> capacity(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) capacity[i] = airframe.rotors[i].capacity;
    for (const RotorFault& f : fault.faults)
        if (f.rotor >= 0 && f.rotor < n) capacity[f.rotor] = std::min(capacity[f.rotor], f.capacity);
    for (int i = 0; i < n; ++i) failed[i] = capacity[i] <= 0;

    // Body: arms and a hub.
    p.setPen(QPen(QColor(90, 90, 90), side / 90.0, Qt::SolidLine, Qt::RoundCap));
    for (const Rotor& r : airframe.rotors) p.drawLine(centre, screen(r.position_m));
    p.setBrush(QColor(70, 70, 70));
    p.setPen(Qt::NoPen);
    p.drawEllipse(centre, side / 30.0, side / 30.0);

    const double discPx = disc * scale;
    const QFont numberFont = pixelFont(std::max(14, static_cast<int>(discPx * 0.55)), true);
    const QFont smallFont = pixelFont(std::max(12, static_cast<int>(discPx * 0.28)));
    for (int i = 0; i < n; ++i) {
        const Rotor& r = airframe.rotors[i];
        const QPointF c = screen(r.position_m);
        const bool ccw = r.spin == Spin::CCW;
        const QColor colour = failed[i] ? QColor(160, 160, 160) : (ccw ? style::ccwColour() : style::cwColour());
        QColor fill = colour;
        fill.setAlpha(failed[i] ? 60 : 70);
        p.setBrush(fill);
        p.setPen(QPen(colour, side / 300.0));
        p.drawEllipse(c, discPx, discPx);
        // Spin arrow: an arc of 270 degrees (Qt's angles are counter-clockwise on screen, and
        // the top view shows counter-clockwise about body z as counter-clockwise).
        const double ar = discPx * 0.78;
        const double start = 45, sweep = ccw ? 270 : -270;
        QPainterPath arc;
        const QRectF box(c.x() - ar, c.y() - ar, 2 * ar, 2 * ar);
        arc.arcMoveTo(box, start);
        arc.arcTo(box, start, sweep);
        p.setBrush(Qt::NoBrush);
        p.setPen(QPen(colour.darker(120), side / 220.0, Qt::SolidLine, Qt::RoundCap));
        p.drawPath(arc);
        const double endDeg = (start + sweep) * kPi / 180;
        const QPointF tip = c + QPointF(ar * std::cos(endDeg), -ar * std::sin(endDeg));
        QPointF tangent(-std::sin(endDeg), -std::cos(endDeg));  // direction of increasing angle
        if (!ccw) tangent = -tangent;
        const QPointF normal(-tangent.y(), tangent.x());
        const double head = discPx * 0.22;
        QPolygonF arrow;
        arrow << tip + tangent * head << tip - tangent * head * 0.3 + normal * head * 0.6
              << tip - tangent * head * 0.3 - normal * head * 0.6;
        p.setBrush(colour.darker(120));
        p.setPen(Qt::NoPen);
        p.drawPolygon(arrow);
        if (failed[i]) {
            p.setPen(QPen(QColor(200, 40, 40), side / 160.0));
            p.drawLine(c + QPointF(-discPx, -discPx) * 0.7, c + QPointF(discPx, discPx) * 0.7);
            p.drawLine(c + QPointF(-discPx, discPx) * 0.7, c + QPointF(discPx, -discPx) * 0.7);
        }
        p.setPen(Qt::black);
        p.setFont(numberFont);
        p.drawText(QRectF(c.x() - discPx, c.y() - discPx * 0.6, 2 * discPx, discPx * 1.0), Qt::AlignCenter,
                   QString::number(i + 1));
        p.setFont(smallFont);
        const QString sub = capacity[i] < 1 ? QStringLiteral("θ = %1").arg(capacity[i], 0, 'g', 3)
                                            : QString::fromLatin1(ccw ? "CCW" : "CW");
        p.drawText(QRectF(c.x() - discPx, c.y() + discPx * 0.25, 2 * discPx, discPx * 0.45), Qt::AlignCenter, sub);
    }

    // Body axes at the hub: x forward (up), y left (left).
    const double axisLen = std::max(0.6 * (reach - disc), 0.15 * reach) * scale;
    const QFont axisFont = pixelFont(side / 32, true);
    p.setFont(axisFont);
    auto axis = [&](const QPointF& dir, const QColor& c, const QString& label) {
        const QPointF end = centre + dir * axisLen;
        p.setPen(QPen(c, side / 200.0));
        p.drawLine(centre, end);
        const QPointF nrm(-dir.y(), dir.x());
        QPolygonF head;
        head << end + dir * side / 50.0 << end + nrm * side / 110.0 << end - nrm * side / 110.0;
        p.setBrush(c);
        p.setPen(Qt::NoPen);
        p.drawPolygon(head);
        p.setPen(c);
        const QPointF at = end + dir * side / 25.0 + nrm * side / 40.0;
        p.drawText(QRectF(at.x() - 40, at.y() - 25, 80, 50), Qt::AlignCenter, label);
    };
    axis(QPointF(0, -1), QColor(200, 30, 30), QStringLiteral("x"));
    axis(QPointF(-1, 0), QColor(30, 150, 30), QStringLiteral("y"));

    // Scale bar (bottom right of the plot area).
    const double bar = niceStep(reach * 1.25);
    const double barPx = bar * scale;
    const QPointF barEnd(side - side * 0.05, plotSide - side * 0.03);
    p.setPen(QPen(Qt::black, side / 250.0));
    p.drawLine(barEnd - QPointF(barPx, 0), barEnd);
    p.drawLine(barEnd - QPointF(barPx, side / 80.0), barEnd - QPointF(barPx, -side / 80.0));
    p.drawLine(barEnd - QPointF(0, side / 80.0), barEnd + QPointF(0, side / 80.0));
    p.setFont(pixelFont(side / 36));
    p.drawText(QRectF(barEnd.x() - barPx - 100, barEnd.y() - side / 16.0, barPx + 200, side / 22.0),
               Qt::AlignHCenter | Qt::AlignBottom, QStringLiteral("%1 m").arg(bar, 0, 'g', 3));

    // Legend.
    const QFont legendFont = pixelFont(side / 36);
    p.setFont(legendFont);
    const QFontMetrics lm(legendFont);
    const double ly = plotSide + legendHeight / 2.0;
    double lx = side * 0.06;
    auto legendItem = [&](const QColor& c, const QString& text, bool cross) {
        QColor f = c;
        f.setAlpha(90);
        p.setBrush(f);
        p.setPen(QPen(c, side / 300.0));
        const double rr = side / 55.0;
        p.drawEllipse(QPointF(lx + rr, ly), rr, rr);
        if (cross) {
            p.setPen(QPen(QColor(200, 40, 40), side / 300.0));
            p.drawLine(QPointF(lx + rr * 0.3, ly - rr * 0.7), QPointF(lx + rr * 1.7, ly + rr * 0.7));
            p.drawLine(QPointF(lx + rr * 0.3, ly + rr * 0.7), QPointF(lx + rr * 1.7, ly - rr * 0.7));
        }
        p.setPen(Qt::black);
        p.drawText(QPointF(lx + 2.6 * rr, ly + lm.ascent() / 2.5), text);
        lx += 2.6 * rr + lm.horizontalAdvance(text) + side / 20.0;
    };
    legendItem(style::cwColour(), QStringLiteral("CW (N), yaw sign +1"), false);
    legendItem(style::ccwColour(), QStringLiteral("CCW (P), yaw sign −1"), false);
    legendItem(QColor(160, 160, 160), QStringLiteral("failed"), true);
    return image;
}

QImage paintAdmissibleSetPanels(const Airframe& airframe, const AdmissibleSet& healthySet,
                                const AdmissibleSet* faultSet, const QString& faultName, int width) {
    const int panelWidth = width / 3;
    const int fontPx = std::max(14, width / 70);
    const int legendHeight = fontPx * 3;
    const int height = static_cast<int>(panelWidth * 1.02) + legendHeight;
    QImage image(width, height, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing);
    const double mg = airframe.hoverThrust_N();

    const PolytopeMesh healthyYaw = sectionYawFree(healthySet);
    const PolytopeMesh healthyHover = sectionHover(healthySet, mg);
    PolytopeMesh faultYaw, faultHover;
    if (faultSet) {
        faultYaw = sectionYawFree(*faultSet);
        faultHover = sectionHover(*faultSet, mg);
    }
    const QColor healthyColour = style::healthySetColour(), faultColour = style::faultSetColour();
    const double lineWidth = std::max(2.0, width / 700.0);

    // Common ranges: the healthy set contains every fault set (capacities only shrink it).
    double torqueHalf = 1e-3, thrustMax = mg * 1.2;
    for (const Eigen::Vector3d& v : healthyYaw.vertices) {
        torqueHalf = std::max({torqueHalf, std::abs(v[1]), std::abs(v[2])});
        thrustMax = std::max(thrustMax, v[0]);
    }
    torqueHalf *= 1.08;
    thrustMax *= 1.05;

    const QString tauLabel[2] = {QStringLiteral("τx [N m]"), QStringLiteral("τy [N m]")};
    for (int panel = 0; panel < 3; ++panel) {
        const double left = panel * panelWidth;
        const QRectF area(left + fontPx * 5.2, fontPx * 2.6, panelWidth - fontPx * 6.4, panelWidth - fontPx * 7.0);
        if (panel < 2) {
            const int axisIndex = panel + 1;  // tau_x or tau_y in the mesh's (T, tau_x, tau_y)
            PlotFrame frame(area, -torqueHalf, torqueHalf, 0, thrustMax);
            frame.drawAxes(
                p, tauLabel[panel], QStringLiteral("T [N]"),
                QStringLiteral("(%1) τz = 0, seen along %2").arg(QChar('a' + panel)).arg(panel == 0 ? "τy" : "τx"),
                fontPx);
            p.save();
            p.setClipRect(area);
            const auto h = projectYawFree(healthyYaw, axisIndex);
            drawSet(p, frame, h, healthyColour, faultSet == nullptr, lineWidth);
            if (faultSet) drawSet(p, frame, projectYawFree(faultYaw, axisIndex), faultColour, true, lineWidth);
            drawMarker(p, frame.map(0, mg), fontPx * 0.6);
            p.restore();
        } else {
            auto hh = hoverPolygon(healthyHover);
            double half = 1e-3;
            for (const QPointF& q : hh) half = std::max({half, std::abs(q.x()), std::abs(q.y())});
            half *= 1.1;
            PlotFrame frame(area, -half, half, -half, half);
            frame.equalizeScale();
            frame.drawAxes(p, tauLabel[0], tauLabel[1],
                           QStringLiteral("(c) hover: T = %1 N, τz = 0").arg(mg, 0, 'f', 2), fontPx);
            p.save();
            p.setClipRect(area);
            drawSet(p, frame, hh, healthyColour, faultSet == nullptr, lineWidth);
            if (faultSet) {
                const auto fh = hoverPolygon(faultHover);
                drawSet(p, frame, fh, faultColour, true, lineWidth);
                if (fh.empty()) {
                    p.setFont(pixelFont(fontPx));
                    p.setPen(QColor(200, 40, 40));
                    p.drawText(area.adjusted(10, 10, -10, -10), Qt::AlignTop | Qt::AlignHCenter,
                               QStringLiteral("empty: hover thrust not reachable"));
                }
            }
            drawMarker(p, frame.map(0, 0), fontPx * 0.6);
            p.restore();
        }
    }

    // Legend.
    p.setFont(pixelFont(fontPx));
    const QFontMetrics fm(p.font());
    const double ly = height - legendHeight / 2.0;
    double lx = fontPx * 4;
    auto swatch = [&](const QColor& c, bool filled, const QString& text) {
        QColor f = c;
        f.setAlpha(filled ? 150 : 0);
        QPen pen(filled ? c.darker(140) : c.darker(110), lineWidth);
        if (!filled) pen.setStyle(Qt::DashLine);
        p.setPen(pen);
        p.setBrush(filled ? QBrush(f) : Qt::NoBrush);
        p.drawRect(QRectF(lx, ly - fontPx * 0.5, fontPx * 2, fontPx));
        p.setPen(Qt::black);
        p.drawText(QPointF(lx + fontPx * 2.6, ly + fm.ascent() / 2.5), text);
        lx += fontPx * 2.6 + fm.horizontalAdvance(text) + fontPx * 2.5;
    };
    if (faultSet) {
        swatch(faultColour, true, QStringLiteral("fault %1").arg(faultName));
        swatch(healthyColour, false, QStringLiteral("healthy"));
    } else {
        swatch(healthyColour, true, QStringLiteral("healthy"));
    }
    drawMarker(p, QPointF(lx + fontPx * 0.6, ly), fontPx * 0.6);
    p.setPen(Qt::black);
    p.drawText(QPointF(lx + fontPx * 1.8, ly + fm.ascent() / 2.5),
               QStringLiteral("hover wrench [m g, 0, 0, 0] (T in N, torques in N m)"));
    return image;
}

}  // namespace mavrisk::widgets::report
