#include "widgets/common/plot_frame.h"

#include <QPainter>
#include <algorithm>
#include <cmath>

namespace mavrisk::widgets {

QFont pixelFont(int px, bool bold) {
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

double niceStep(double range, int targetTicks) {
    if (!(range > 0) || !std::isfinite(range)) return 1;
    const double raw = range / std::max(1, targetTicks);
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

}  // namespace mavrisk::widgets
