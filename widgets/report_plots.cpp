#include "widgets/report_plots.h"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

#include "widgets/report_figures.h"

namespace mavrisk::widgets::report {

namespace {

QFont pixelFont(int px, bool bold = false) {
    QFont f;
    f.setPixelSize(px);
    f.setBold(bold);
    return f;
}

QColor tab10(int i) {
    static const QColor c[10] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},   {148, 103, 189},
                                 {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
    return c[((i % 10) + 10) % 10];
}

void drawPolyline(QPainter& p, const PlotFrame& f, const std::vector<QPointF>& pts, const QPen& pen) {
    if (pts.size() < 2) return;
    QPolygonF poly;
    poly.reserve(static_cast<int>(pts.size()));
    for (const QPointF& q : pts) poly << f.map(q);
    p.setPen(pen);
    p.setBrush(Qt::NoBrush);
    p.drawPolyline(poly);
}

struct Range {
    double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
    void add(double v) {
        if (!std::isfinite(v)) return;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    void pad(double fraction, double minimum) {
        if (!(hi >= lo)) lo = 0, hi = 1;
        double span = hi - lo;
        if (span < minimum) {
            const double c = (lo + hi) / 2;
            lo = c - minimum / 2;
            hi = c + minimum / 2;
            span = minimum;
        }
        lo -= fraction * span;
        hi += fraction * span;
    }
};

// Legend entries in rows below a rectangle.
class Legend {
public:
    Legend(QPainter& p, QRectF area, int fontPx) : p_(p), area_(area), fontPx_(fontPx), x_(area.left()), y_(area.top()) {}
    void item(const QPen& pen, const QString& text) {
        p_.setFont(pixelFont(fontPx_));
        const QFontMetrics fm(p_.font());
        const double w = fontPx_ * 2.4 + fm.horizontalAdvance(text) + fontPx_ * 1.6;
        if (x_ + w > area_.right() && x_ > area_.left()) {
            x_ = area_.left();
            y_ += fontPx_ * 1.5;
        }
        const double cy = y_ + fontPx_ * 0.7;
        p_.setPen(pen);
        p_.drawLine(QPointF(x_, cy), QPointF(x_ + fontPx_ * 1.9, cy));
        p_.setPen(Qt::black);
        p_.drawText(QPointF(x_ + fontPx_ * 2.4, cy + fm.ascent() / 2.6), text);
        x_ += w;
    }

private:
    QPainter& p_;
    QRectF area_;
    int fontPx_;
    double x_, y_;
};

}  // namespace

QColor plannerColour(const std::string& name, int index) {
    if (name == "RIP") return QColor(214, 39, 40);
    if (name == "RSP") return QColor(44, 160, 44);
    if (name == "RSP*") return QColor(148, 103, 189);
    if (name.rfind("RCP", 0) == 0 && name.find('+') != std::string::npos) return QColor(140, 86, 75);
    if (name.rfind("RCP", 0) == 0) return QColor(31, 119, 180);
    return tab10(index);
}

QImage paintPlannedPaths(const planning::DesignResult& r, const planning::Mission& mission, int width) {
    const int fontPx = std::max(14, width / 70);
    const int height = static_cast<int>(width * 0.5);
    QImage image(width, height, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing);

    struct Curve {
        std::string name;
        std::vector<QPointF> xy, tz;
        QPen pen;
    };
    std::vector<Curve> curves;
    Range xr, yr, zr, tr;
    int index = 0;
    int perModeRcp = 0;
    for (const planning::PlannerRun& run : r.atComparison) {
        Curve c;
        c.name = run.name;
        const bool modeRcp = run.name.rfind("RCP", 0) == 0 && run.name.find('+') == std::string::npos;
        perModeRcp += modeRcp;
        const double lw = modeRcp ? std::max(1.5, width / 1200.0) : std::max(2.5, width / 600.0);
        c.pen = QPen(plannerColour(run.name, index++), lw);
        if (run.name == "RSP*") c.pen.setStyle(Qt::DashLine);
        auto add = [&](double t, const Eigen::Vector4d& q) {
            c.xy.emplace_back(q[0], q[1]);
            c.tz.emplace_back(t, q[2]);
            xr.add(q[0]);
            yr.add(q[1]);
            zr.add(q[2]);
            tr.add(t);
        };
        if (run.plan.trajectory) {
            const double T = run.plan.trajectory->duration();
            for (int k = 0; k <= 600; ++k) {
                const double t = T * k / 600.0;
                add(t, run.plan.trajectory->evaluate(t).q);
            }
        } else {
            for (const planning::PlanSample& s : run.plan.samples) add(s.t, s.flat.q);
        }
        curves.push_back(std::move(c));
    }
    for (const planning::Waypoint& w : mission.waypoints) {
        xr.add(w.q[0]);
        yr.add(w.q[1]);
        zr.add(w.q[2]);
    }
    xr.pad(0.06, 1e-3);
    yr.pad(0.06, 1e-3);
    zr.pad(0.08, 1.0);
    tr.pad(0.0, 1e-3);

    const int legendHeight = fontPx * 4;
    const double panelH = height - legendHeight - fontPx * 5.5;
    const QRectF a(fontPx * 5.5, fontPx * 2.6, width * 0.42 - fontPx * 6, panelH);
    const QRectF b(width * 0.5 + fontPx * 5, fontPx * 2.6, width * 0.5 - fontPx * 6.5, panelH);
    // Top view: x right, y up, equal scale.
    PlotFrame top(a, xr.lo, xr.hi, yr.lo, yr.hi);
    top.equalizeScale();
    top.drawAxes(p, QStringLiteral("x [m]"), QStringLiteral("y [m]"), QStringLiteral("(a) top view"), fontPx);
    PlotFrame alt(b, tr.lo, tr.hi, zr.lo, zr.hi);
    alt.drawAxes(p, QStringLiteral("t [s]"), QStringLiteral("z [m]"), QStringLiteral("(b) altitude"), fontPx);
    p.save();
    p.setClipRect(a);
    for (const Curve& c : curves) drawPolyline(p, top, c.xy, c.pen);
    p.setPen(Qt::NoPen);
    p.setBrush(Qt::black);
    for (const planning::Waypoint& w : mission.waypoints) p.drawEllipse(top.map(w.q[0], w.q[1]), fontPx * 0.3, fontPx * 0.3);
    p.restore();
    p.save();
    p.setClipRect(b);
    for (const Curve& c : curves) drawPolyline(p, alt, c.tz, c.pen);
    p.restore();

    Legend legend(p, QRectF(fontPx * 2, height - legendHeight + fontPx * 0.3, width - fontPx * 4, legendHeight), fontPx);
    bool rcpListed = false;
    for (const Curve& c : curves) {
        const bool modeRcp = c.name.rfind("RCP", 0) == 0 && c.name.find('+') == std::string::npos;
        if (modeRcp && perModeRcp > 1) {
            if (!rcpListed) legend.item(c.pen, QStringLiteral("RCP per mode (%1 plans)").arg(perModeRcp));
            rcpListed = true;
            continue;
        }
        legend.item(c.pen, QString::fromStdString(c.name));
    }
    QPen dot(Qt::black, fontPx * 0.5, Qt::SolidLine, Qt::RoundCap);
    legend.item(dot, QStringLiteral("waypoints"));
    return image;
}

QImage paintReadinessMaps(const planning::DesignResult& r, const std::vector<const planning::PlannerRun*>& runs,
                          int width) {
    const int fontPx = std::max(14, width / 70);
    const int modes = static_cast<int>(r.modes.size());
    const int rowPx = std::clamp(360 / std::max(1, modes), 10, fontPx * 2);
    const int mapH = rowPx * std::max(1, modes);
    const int gap = fontPx * 5;
    const int height = static_cast<int>(runs.size()) * (mapH + gap) + fontPx * 2;
    QImage image(width, height, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing, false);

    double limit = 1e-6;
    for (const planning::PlannerRun* run : runs)
        for (const auto& row : run->readiness)
            for (double v : row)
                if (std::isfinite(v)) limit = std::max(limit, std::abs(v));
    auto colourOf = [&](double v) {
        const double s = std::clamp(v / limit, -1.0, 1.0);
        const QColor end = s < 0 ? QColor(200, 30, 30) : QColor(30, 150, 60);
        const double k = std::pow(std::abs(s), 0.6);  // small margins stay visible
        auto mix = [&](int c) { return static_cast<int>(255 + (c - 255) * k); };
        return QColor(mix(end.red()), mix(end.green()), mix(end.blue()));
    };

    const double labelW = fontPx * 6.0, barW = fontPx * 9.0;
    const QRectF bar(width - barW + fontPx * 1.2, fontPx * 2.6, fontPx * 1.5,
                     std::max(120.0, height - fontPx * 7.0));
    for (std::size_t k = 0; k < runs.size(); ++k) {
        const planning::PlannerRun& run = *runs[k];
        const double top = fontPx * 2.6 + k * (mapH + gap);
        const QRectF area(labelW, top, width - labelW - barW, mapH);
        const double T = run.plan.duration_s > 0 ? run.plan.duration_s : 1;
        PlotFrame frame(area, 0, T, 0, std::max(1, modes));
        const int n = static_cast<int>(run.readiness.size());
        for (int s = 0; s < n; ++s) {
            const double t0 = s == 0 ? 0 : 0.5 * (run.plan.samples[s - 1].t + run.plan.samples[s].t);
            const double t1 = s + 1 >= n ? T : 0.5 * (run.plan.samples[s].t + run.plan.samples[s + 1].t);
            for (int m = 0; m < modes && m < static_cast<int>(run.readiness[s].size()); ++m) {
                const QPointF a = frame.map(t0, modes - m), b = frame.map(t1, modes - m - 1);
                p.fillRect(QRectF(a, b).normalized().adjusted(0, 0, 0.6, 0), colourOf(run.readiness[s][m]));
            }
        }
        // Axes: time ticks below, mode names at the left.
        p.setRenderHint(QPainter::Antialiasing);
        p.setPen(QPen(Qt::black, 2));
        p.setBrush(Qt::NoBrush);
        p.drawRect(area);
        p.setFont(pixelFont(fontPx, true));
        p.drawText(QRectF(area.left(), top - fontPx * 1.6, area.width(), fontPx * 1.4), Qt::AlignLeft | Qt::AlignBottom,
                   QStringLiteral("%1 (T = %2 s)").arg(QString::fromStdString(run.name)).arg(T, 0, 'f', 2));
        const int labelPx = std::min(fontPx * 85 / 100, rowPx);
        p.setFont(pixelFont(labelPx));
        const int every = std::max(1, (labelPx + 2) / std::max(1, rowPx) + 1);
        for (int m = 0; m < modes; m += (modes > 12 ? every : 1)) {
            const QPointF c = frame.map(0, modes - m - 0.5);
            p.drawText(QRectF(0, c.y() - rowPx, labelW - fontPx * 0.4, 2 * rowPx), Qt::AlignRight | Qt::AlignVCenter,
                       QString::fromStdString(r.modes[m].name));
        }
        p.setFont(pixelFont(fontPx * 85 / 100));
        const double step = niceStep(T);
        for (double t = 0; t <= T + 1e-9; t += step) {
            const QPointF a = frame.map(t, 0);
            p.drawLine(a, a + QPointF(0, 7));
            p.drawText(QRectF(a.x() - 60, a.y() + 8, 120, fontPx * 1.2), Qt::AlignHCenter | Qt::AlignTop,
                       QString::number(t, 'g', 4));
        }
        p.drawText(QRectF(area.right() - fontPx * 6, area.bottom() + 8, fontPx * 6, fontPx * 1.2),
                   Qt::AlignRight | Qt::AlignTop, QStringLiteral("t [s]"));
        p.setRenderHint(QPainter::Antialiasing, false);
    }
    // Colour bar.
    for (int y = 0; y < static_cast<int>(bar.height()); ++y) {
        const double v = limit * (1 - 2.0 * y / bar.height());
        p.fillRect(QRectF(bar.left(), bar.top() + y, bar.width(), 1.5), colourOf(v));
    }
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(QPen(Qt::black, 1.5));
    p.setBrush(Qt::NoBrush);
    p.drawRect(bar);
    p.setFont(pixelFont(fontPx * 85 / 100));
    for (double f : {1.0, 0.5, 0.0, -0.5, -1.0}) {
        const double y = bar.top() + (1 - f) / 2 * bar.height();
        p.drawLine(QPointF(bar.right(), y), QPointF(bar.right() + 6, y));
        p.drawText(QRectF(bar.right() + 8, y - fontPx, fontPx * 6, 2 * fontPx), Qt::AlignLeft | Qt::AlignVCenter,
                   QString::number(f * limit, 'g', 3));
    }
    p.save();
    p.translate(bar.left() - fontPx * 0.4, bar.center().y());
    p.rotate(-90);
    p.setFont(pixelFont(fontPx));
    p.drawText(QRectF(-bar.height() / 2, -fontPx * 1.4, bar.height(), fontPx * 1.3), Qt::AlignCenter,
               QStringLiteral("margin [N | N m]"));
    p.restore();
    return image;
}

QImage paintSimulationPlots(const Airframe& airframe, const sim::SimulationResult& res, int width) {
    const int fontPx = std::max(14, width / 70);
    const int height = static_cast<int>(width * 0.78);
    QImage image(width, height, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing);
    const auto& S = res.samples;
    if (S.empty()) return image;
    const double t0 = S.front().t_s, t1 = std::max(S.back().t_s, t0 + 1e-3);
    const int n = airframe.rotorCount();
    const double lw = std::max(2.0, width / 800.0);

    const double panelW = width / 2.0, panelH = height / 2.0;
    auto areaOf = [&](int i) {
        const double x = (i % 2) * panelW, y = (i / 2) * panelH;
        return QRectF(x + fontPx * 5.5, y + fontPx * 2.6, panelW - fontPx * 7, panelH - fontPx * 8.5);
    };
    auto faultLines = [&](const PlotFrame& f, double lo, double hi) {
        for (const sim::FaultEvent& e : res.settings.faults)
            if (e.time_s >= t0 && e.time_s <= t1) {
                p.setPen(QPen(QColor(120, 120, 120), lw, Qt::DotLine));
                p.drawLine(f.map(e.time_s, lo), f.map(e.time_s, hi));
            }
    };

    // (a) position
    {
        Range r;
        for (const auto& s : S)
            for (int k = 0; k < 3; ++k) {
                r.add(s.position_m[k]);
                r.add(s.refPosition_m[k]);
            }
        r.pad(0.05, 0.1);
        const QRectF area = areaOf(0);
        PlotFrame f(area, t0, t1, r.lo, r.hi);
        f.drawAxes(p, QStringLiteral("t [s]"), QStringLiteral("position [m]"),
                   QStringLiteral("(a) reference (dashed) and actual position"), fontPx);
        p.save();
        p.setClipRect(area);
        faultLines(f, r.lo, r.hi);
        const QColor axisColour[3] = {QColor(214, 39, 40), QColor(44, 160, 44), QColor(31, 119, 180)};
        for (int k = 0; k < 3; ++k) {
            std::vector<QPointF> ref, act;
            for (const auto& s : S) {
                ref.emplace_back(s.t_s, s.refPosition_m[k]);
                act.emplace_back(s.t_s, s.position_m[k]);
            }
            drawPolyline(p, f, ref, QPen(axisColour[k].lighter(130), lw, Qt::DashLine));
            drawPolyline(p, f, act, QPen(axisColour[k], lw));
        }
        p.restore();
        Legend legend(p, QRectF(area.left(), area.bottom() + fontPx * 3.6, area.width(), fontPx * 2), fontPx);
        legend.item(QPen(axisColour[0], lw), QStringLiteral("x"));
        legend.item(QPen(axisColour[1], lw), QStringLiteral("y"));
        legend.item(QPen(axisColour[2], lw), QStringLiteral("z"));
        legend.item(QPen(QColor(120, 120, 120), lw, Qt::DotLine), QStringLiteral("fault event"));
    }
    // (b) tracking error
    {
        Range r;
        r.add(0);
        std::vector<QPointF> e;
        for (const auto& s : S) {
            e.emplace_back(s.t_s, s.positionError_m.norm());
            r.add(s.positionError_m.norm());
        }
        r.lo = 0;
        r.pad(0.0, 1e-3);
        r.hi *= 1.08;
        const QRectF area = areaOf(1);
        PlotFrame f(area, t0, t1, 0, r.hi);
        f.drawAxes(p, QStringLiteral("t [s]"), QStringLiteral("|r − p| [m]"), QStringLiteral("(b) tracking error"),
                   fontPx);
        p.save();
        p.setClipRect(area);
        faultLines(f, 0, r.hi);
        drawPolyline(p, f, e, QPen(QColor(40, 40, 40), lw));
        p.restore();
    }
    // (c) rotor speeds
    {
        Range r;
        r.add(0);
        double wmax = 0;
        for (const Rotor& rotor : airframe.rotors) wmax = std::max(wmax, rotor.omegaMax_radps);
        r.add(wmax);
        for (const auto& s : S)
            for (Eigen::Index i = 0; i < s.speed_radps.size(); ++i) r.add(s.speed_radps[i]);
        r.lo = 0;
        r.hi *= 1.06;
        const QRectF area = areaOf(2);
        PlotFrame f(area, t0, t1, 0, r.hi);
        f.drawAxes(p, QStringLiteral("t [s]"), QStringLiteral("ω [rad/s]"),
                   QStringLiteral("(c) rotor speeds and limit ω_max (dashed)"), fontPx);
        p.save();
        p.setClipRect(area);
        faultLines(f, 0, r.hi);
        for (int i = 0; i < n; ++i) {
            std::vector<QPointF> w;
            for (const auto& s : S)
                if (i < s.speed_radps.size()) w.emplace_back(s.t_s, s.speed_radps[i]);
            drawPolyline(p, f, w, QPen(tab10(i), lw * 0.8));
            const double lim = airframe.rotors[i].omegaMax_radps;
            drawPolyline(p, f, {QPointF(t0, lim), QPointF(t1, lim)}, QPen(Qt::black, lw, Qt::DashLine));
        }
        p.restore();
        Legend legend(p, QRectF(area.left(), area.bottom() + fontPx * 3.6, area.width(), fontPx * 2), fontPx);
        for (int i = 0; i < n; ++i) legend.item(QPen(tab10(i), lw * 1.5), QStringLiteral("%1").arg(i + 1));
    }
    // (d) capacities
    {
        const QRectF area = areaOf(3);
        PlotFrame f(area, t0, t1, -0.1, 1.2);
        f.drawAxes(p, QStringLiteral("t [s]"), QStringLiteral("θ [–]"),
                   res.settings.estimation.enabled ? QStringLiteral("(d) capacity θ (dashed) and estimate θ̂")
                                                   : QStringLiteral("(d) capacity θ (estimation off)"),
                   fontPx);
        p.save();
        p.setClipRect(area);
        faultLines(f, -0.1, 1.2);
        for (int i = 0; i < n; ++i) {
            std::vector<QPointF> truth, est;
            for (const auto& s : S) {
                if (i < s.thetaTrue.size()) truth.emplace_back(s.t_s, s.thetaTrue[i]);
                if (i < s.thetaHat.size()) est.emplace_back(s.t_s, s.thetaHat[i]);
            }
            if (res.settings.estimation.enabled) drawPolyline(p, f, est, QPen(tab10(i), lw * 0.8));
            drawPolyline(p, f, truth, QPen(tab10(i).darker(130), lw * 1.2, Qt::DashLine));
        }
        p.restore();
        Legend legend(p, QRectF(area.left(), area.bottom() + fontPx * 3.6, area.width(), fontPx * 2), fontPx);
        legend.item(QPen(Qt::black, lw * 1.2, Qt::DashLine), QStringLiteral("true θ"));
        if (res.settings.estimation.enabled) legend.item(QPen(Qt::black, lw), QStringLiteral("estimate θ̂"));
        legend.item(QPen(Qt::gray, lw), QStringLiteral("colours: rotors as in (c)"));
    }
    if (res.crashed) {
        p.setFont(pixelFont(fontPx, true));
        p.setPen(QColor(190, 20, 20));
        p.drawText(QRectF(0, height - fontPx * 1.6, width, fontPx * 1.5), Qt::AlignCenter,
                   QStringLiteral("crashed at t = %1 s: %2")
                       .arg(res.crashTime_s, 0, 'f', 2)
                       .arg(QString::fromStdString(res.crashMessage)));
    }
    return image;
}

}  // namespace mavrisk::widgets::report
