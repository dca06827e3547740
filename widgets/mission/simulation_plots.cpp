#include "widgets/mission/simulation_plots.h"

#include <QChart>
#include <QFontMetricsF>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QLegend>
#include <QLineSeries>
#include <QPainter>
#include <QPen>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/campaign/campaign.h"
#include "studio/document.h"
#include "widgets/common/plot_frame.h"

namespace mavrisk::widgets {

namespace {

// A contingency switch's marker: violet for a switch to a branch, teal dashed for a plan kept.
QPen switchPen(bool kept) {
    return kept ? QPen(QColor("#168a80"), 1.6, Qt::DashLine) : QPen(QColor("#7b2cbf"), 1.6, Qt::SolidLine);
}

// Distinct colours for axes and rotors (Tableau 10).
QColor paletteColor(int i) {
    static const char* const kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                          "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
    return QColor(kColors[i % 10]);
}

// The chart's key, drawn at the right of the plot area in as many columns as its entries need to fit
// the chart's height, every entry with its whole text. (Qt Charts' legend is one column or one row:
// what does not fit is scrolled out of sight, elided to "M..." or left a bare colour square.)
class ColourKey : public QGraphicsObject {
public:
    struct Entry {
        QString label;
        QPen pen;
    };

    ColourKey(QChart* chart, std::vector<Entry> entries, const QFont& font)
        : QGraphicsObject(chart), chart_(chart), entries_(std::move(entries)) {
        setObjectName(QStringLiteral("colourKey"));
        const QFontMetricsF fm(font);
        rowH_ = std::ceil(fm.height()) + 1;
        for (const Entry& e : entries_) {
            auto* text = new QGraphicsSimpleTextItem(e.label, this);
            text->setFont(font);
            text->setBrush(QColor(40, 40, 40));
            texts_.push_back(text);
        }
        connect(chart, &QChart::plotAreaChanged, this, &ColourKey::relayout);
        connect(chart, &QGraphicsWidget::geometryChanged, this, &ColourKey::relayout);
        relayout();
    }

    QRectF boundingRect() const override { return QRectF(0, 0, width_, height_); }

    void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override {
        for (std::size_t i = 0; i < entries_.size(); ++i) {
            QPen pen = entries_[i].pen;
            pen.setWidthF(std::min(2.0, pen.widthF()));
            pen.setCapStyle(Qt::FlatCap);
            p->setPen(pen);
            const QPointF o = cell(static_cast<int>(i));
            p->drawLine(o + QPointF(0, rowH_ / 2), o + QPointF(kSwatch, rowH_ / 2));
        }
    }

private:
    static constexpr double kSwatch = 14, kGap = 3, kColumnGap = 8;

    QPointF cell(int i) const { return QPointF(columnX_[static_cast<std::size_t>(i / rows_)], (i % rows_) * rowH_); }

    // Rows as the chart's height allows, then columns; the chart's right margin makes room for them.
    void relayout() {
        // Inside the chart's white card (the layout's contents margins around it), from its top: the
        // title is centred over the plot, left of the key.
        qreal cl = 0, ct = 0, cr = 0, cb = 0;
        if (chart_->layout()) chart_->layout()->getContentsMargins(&cl, &ct, &cr, &cb);
        const QRectF r = chart_->rect().adjusted(cl, ct, -cr, -cb);
        const double top = r.top() + 4;
        const int n = static_cast<int>(entries_.size());
        const int fit = std::max(1, static_cast<int>((r.bottom() - 4 - top) / rowH_));
        const int cols = (n + fit - 1) / fit;
        const int rows = std::max(1, (n + cols - 1) / cols);
        prepareGeometryChange();
        rows_ = rows;
        columnX_.assign(static_cast<std::size_t>(cols) + 1, 0.0);
        for (int c = 0; c < cols; ++c) {  // each column as wide as its widest entry
            double widest = 0;
            for (int i = c * rows; i < std::min(n, (c + 1) * rows); ++i)
                widest = std::max(widest, texts_[static_cast<std::size_t>(i)]->boundingRect().width());
            columnX_[static_cast<std::size_t>(c) + 1] =
                columnX_[static_cast<std::size_t>(c)] + kSwatch + kGap + std::ceil(widest) + kColumnGap;
        }
        width_ = columnX_.back() - kColumnGap;
        height_ = rows * rowH_;
        for (int i = 0; i < n; ++i) {
            QGraphicsSimpleTextItem* text = texts_[static_cast<std::size_t>(i)];
            text->setPos(cell(i) + QPointF(kSwatch + kGap, (rowH_ - text->boundingRect().height()) / 2));
        }
        setPos(std::round(r.right() - 6 - width_), std::round(top));
        const QMargins m = chart_->margins();
        const int right = static_cast<int>(std::ceil(width_)) + 10;
        if (m.right() != right) chart_->setMargins(QMargins(m.left(), m.top(), right, m.bottom()));
        update();
    }

    QChart* chart_;
    std::vector<Entry> entries_;
    std::vector<QGraphicsSimpleTextItem*> texts_;
    std::vector<double> columnX_{0.0};
    double rowH_ = 12, width_ = 0, height_ = 0;
    int rows_ = 1;
};

// Accumulates series into one chart with shared axes and finishes it with the event markers.
class ChartBuilder {
public:
    ChartBuilder(const studio::SimulationRun& run, const QString& title, const QString& yTitle)
        : run_(run), chart_(new QChart) {
        // Compact fonts: the four charts share a dock that is often only a few hundred pixels high.
        QFont titleFont = chart_->titleFont(), small = titleFont;
        titleFont.setPointSizeF(9);
        titleFont.setBold(true);
        small.setPointSizeF(7.5);
        small.setBold(false);
        chart_->setTitle(title);
        chart_->setTitleFont(titleFont);
        chart_->setAnimationOptions(QChart::NoAnimation);
        chart_->legend()->hide();  // the ColourKey instead
        chart_->setMargins(QMargins(2, 2, 2, 2));
        keyFont_ = small;
        x_ = new QValueAxis;
        x_->setTitleText(QStringLiteral("t [s]"));
        y_ = new QValueAxis;
        y_->setTitleText(yTitle);
        for (QValueAxis* axis : {x_, y_}) {
            axis->setTitleFont(small);
            axis->setLabelsFont(small);
        }
        chart_->addAxis(x_, Qt::AlignBottom);
        chart_->addAxis(y_, Qt::AlignLeft);
    }

    // A key entry that names no single series (e.g. "reference" for the dashed lines).
    void keyEntry(const QString& label, const QPen& pen) { key_.push_back({label, pen}); }

    // The series is found by `name` (tests, the report); the legend shows `label` when given.
    template <typename Value>
    QLineSeries* add(const QString& name, const QPen& pen, Value value, bool inLegend = true,
                     const QString& label = QString()) {
        auto* s = new QLineSeries;
        s->setName(name);
        s->setPen(pen);
        QList<QPointF> points;
        points.reserve(static_cast<qsizetype>(run_.result.samples.size()));
        for (const sim::SimulationSample& sample : run_.result.samples) {
            const double v = value(sample);
            points.append(QPointF(sample.t_s, v));
            if (std::isfinite(v)) {
                yMin_ = std::min(yMin_, v);
                yMax_ = std::max(yMax_, v);
            }
        }
        s->replace(points);
        attach(s);
        if (inLegend) keyEntry(label.isEmpty() ? name : label, pen);
        return s;
    }

    QLineSeries* addHorizontal(const QString& name, const QPen& pen, double y, const QString& label) {
        auto* s = new QLineSeries;
        s->setName(name);
        s->setPen(pen);
        s->append(0.0, y);
        s->append(duration(), y);
        yMin_ = std::min(yMin_, y);
        yMax_ = std::max(yMax_, y);
        attach(s);
        keyEntry(label, pen);
        return s;
    }

    // Includes `lo`..`hi` in the y range (e.g. the capacity's [0, 1]).
    // Non-negative quantities (speeds, error norms) start their axis at 0.
    void floorAtZero() { floorAtZero_ = true; }

    // Dotted green lines at the detector's declarations, with one key entry "detected".
    void showDetections() {
        if (run_.result.detections.empty()) return;
        showDetections_ = true;
        keyEntry(QStringLiteral("detected"), QPen(QColor("#1b7f3b"), 1.2, Qt::DotLine));
    }

    void includeY(double lo, double hi) {
        yMin_ = std::min(yMin_, lo);
        yMax_ = std::max(yMax_, hi);
    }

    // Vertical lines at the fault events and the crash, then the axis ranges.
    QChart* finish(bool markersInLegend) {
        // A flight that switched marks its detections and switches on every plot.
        if (!run_.result.switches.empty()) {
            if (!showDetections_) showDetections();
            const auto& sw = run_.result.switches;
            if (std::any_of(sw.begin(), sw.end(), [](const sim::ReferenceSwitchRecord& w) { return !w.kept; }))
                keyEntry(QStringLiteral("switch"), switchPen(false));
            if (std::any_of(sw.begin(), sw.end(), [](const sim::ReferenceSwitchRecord& w) { return w.kept; }))
                keyEntry(QStringLiteral("plan kept"), switchPen(true));
        }
        if (!(yMin_ <= yMax_)) yMin_ = 0, yMax_ = 1;
        double pad = 0.05 * (yMax_ - yMin_);
        if (pad <= 0) pad = std::max(0.05, 0.05 * std::abs(yMax_));
        // The one tick rule of the studio's plots (niceStep): about 4 labelled ticks, as many decimals
        // as the step needs; the range ends on whole steps.
        const double y0 = floorAtZero_ && yMin_ >= 0 ? 0.0 : yMin_ - pad, y1 = yMax_ + pad;
        const double ys = niceStep(y1 - y0, 4);
        const double lo = std::floor(y0 / ys + 1e-9) * ys, hi = std::ceil(y1 / ys - 1e-9) * ys;
        ticks(y_, lo, hi, ys);
        const sim::SimulationResult& r = run_.result;
        for (std::size_t i = 0; i < r.settings.faults.size(); ++i) {
            const sim::FaultEvent& ev = r.settings.faults[i];
            QPen pen(QColor("#444444"), 1.2, Qt::DashDotLine);
            const QString what =
                ev.capacity <= 0 ? QStringLiteral("M%1 fails").arg(ev.rotor + 1)
                                 : QStringLiteral("M%1 to %2 %").arg(ev.rotor + 1).arg(100 * ev.capacity, 0, 'g', 3);
            vertical(QStringLiteral("%1, %2 s").arg(what).arg(ev.time_s, 0, 'f', 2),
                     QStringLiteral("fault %1").arg(i + 1), pen, ev.time_s, lo, hi, markersInLegend);
        }
        for (std::size_t i = 0; showDetections_ && i < r.detections.size(); ++i) {
            const sim::Detection& d = r.detections[i];
            QPen pen(QColor("#1b7f3b"), 1.2, Qt::DotLine);
            vertical(QStringLiteral("M%1 detected, %2 s").arg(d.rotor + 1).arg(d.time_s, 0, 'f', 2),
                     QStringLiteral("detection %1").arg(i + 1), pen, d.time_s, lo, hi, false);
        }
        for (std::size_t i = 0; i < r.switches.size(); ++i) {
            const sim::ReferenceSwitchRecord& sw = r.switches[i];
            const QPen pen = switchPen(sw.kept);
            vertical((sw.kept ? QStringLiteral("plan kept, %1 s") : QStringLiteral("switch to branch, %1 s"))
                         .arg(sw.effectiveTime_s, 0, 'f', 2),
                     QStringLiteral("switch %1").arg(i + 1), pen, sw.effectiveTime_s, lo, hi, false);
        }
        if (r.crashed) {
            QPen pen(QColor("#d00000"), 1.5, Qt::DashLine);
            vertical(QStringLiteral("crash, %1 s").arg(r.crashTime_s, 0, 'f', 2), QStringLiteral("crash"), pen,
                     r.crashTime_s, lo, hi, markersInLegend);
        }
        ticks(x_, 0.0, duration(), niceStep(duration(), 5));
        if (!key_.empty()) new ColourKey(chart_, key_, keyFont_);  // a child of the chart
        // Fewer ticks where the plot is small (Qt Charts elides labels that run together to "..."):
        // x labels at least three digits and a gap apart, y labels 1.7 text lines apart; at most 5 and
        // 4 as above. (The y step depends on the height only, the x step on the width: no loop.)
        const QFontMetricsF fm(keyFont_);
        const double xRange = duration(), yRange = hi - lo;
        QValueAxis *xAxis = x_, *yAxis = y_;
        QObject::connect(chart_, &QChart::plotAreaChanged, chart_, [=](const QRectF& plot) {
            if (!(plot.width() > 0 && plot.height() > 0)) return;
            const double labelW = fm.horizontalAdvance(QStringLiteral("000")) + 16;
            const int nx = std::clamp(static_cast<int>(plot.width() / labelW), 1, 5);
            const int ny = std::clamp(static_cast<int>(plot.height() / (1.7 * fm.height())), 1, 4);
            const double xs = niceStep(xRange, nx), ys = niceStep(yRange, ny);
            if (xAxis->tickInterval() != xs) setStep(xAxis, xs);
            if (yAxis->tickInterval() != ys) setStep(yAxis, ys);
        });
        return chart_;
    }

private:
    // Ticks at whole multiples of `step` (anchored at 0) over [lo, hi], labels with the decimals
    // the step needs.
    static void ticks(QValueAxis* axis, double lo, double hi, double step) {
        axis->setRange(lo, hi);
        axis->setTickType(QValueAxis::TicksDynamic);
        axis->setTickAnchor(0.0);
        setStep(axis, step);
    }

    static void setStep(QValueAxis* axis, double step) {
        axis->setTickInterval(step);
        const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
        axis->setLabelFormat(QStringLiteral("%.%1f").arg(decimals));
    }

    double duration() const {
        const double d = run_.result.settings.duration_s;
        if (d > 0) return d;
        return run_.result.samples.empty() ? 1.0 : std::max(1e-3, run_.result.samples.back().t_s);
    }

    void attach(QLineSeries* s) {
        chart_->addSeries(s);
        s->attachAxis(x_);
        s->attachAxis(y_);
    }

    // The series is named `name` (tests look for "fault 1", "crash"); the legend shows `label`.
    void vertical(const QString& label, const QString& name, const QPen& pen, double t, double lo, double hi,
                  bool inLegend) {
        auto* s = new QLineSeries;
        s->setName(name);
        s->setPen(pen);
        s->append(t, lo);
        s->append(t, hi);
        attach(s);
        if (inLegend) keyEntry(label, pen);
    }

    const studio::SimulationRun& run_;
    QChart* chart_;
    QValueAxis* x_;
    QValueAxis* y_;
    double yMin_ = std::numeric_limits<double>::infinity();
    double yMax_ = -std::numeric_limits<double>::infinity();
    bool showDetections_ = false;
    bool floorAtZero_ = false;
    std::vector<ColourKey::Entry> key_;
    QFont keyFont_;
};

QString plannerLabel(const studio::SimulationRun& run) {
    return run.planner.isEmpty() ? QStringLiteral("reference") : run.planner;
}

int rotorCount(const studio::SimulationRun& run) {
    return run.result.samples.empty() ? static_cast<int>(run.result.omegaMax_radps.size())
                                      : static_cast<int>(run.result.samples.front().speed_radps.size());
}

}  // namespace

QChart* makePositionChart(const studio::SimulationRun& run) {
    ChartBuilder b(run, QStringLiteral("Position, %1").arg(plannerLabel(run)), QStringLiteral("x, y, z [m]"));
    const char* axes[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
        const QColor c = paletteColor(k);
        b.add(
            QStringLiteral("%1 ref").arg(axes[k]), QPen(c, 1.5, Qt::DashLine),
            [k](const sim::SimulationSample& s) { return s.refPosition_m[k]; }, false);
        b.add(QString::fromLatin1(axes[k]), QPen(c, 1.5),
              [k](const sim::SimulationSample& s) { return s.position_m[k]; });
    }
    b.keyEntry(QStringLiteral("reference"), QPen(QColor("#555555"), 1.5, Qt::DashLine));
    return b.finish(false);
}

QChart* makeTrackingErrorChart(const studio::SimulationRun& run) {
    ChartBuilder b(run, QStringLiteral("Tracking error"), QStringLiteral("|e| [m]"));
    b.add(QStringLiteral("|e|"), QPen(paletteColor(0), 1.5),
          [](const sim::SimulationSample& s) { return s.positionError_m.norm(); });
    b.floorAtZero();
    return b.finish(true);
}

QChart* makeRotorSpeedChart(const studio::SimulationRun& run) {
    ChartBuilder b(run, QStringLiteral("Rotor speeds"), QStringLiteral("ω [rad/s]"));
    const int m = rotorCount(run);
    for (int i = 0; i < m; ++i)
        b.add(
            QStringLiteral("rotor %1").arg(i + 1), QPen(paletteColor(i), 1.2),
            [i](const sim::SimulationSample& s) { return s.speed_radps[i]; }, true, QStringLiteral("M%1").arg(i + 1));
    std::vector<double> limits;
    for (Eigen::Index i = 0; i < run.result.omegaMax_radps.size(); ++i) {
        const double w = run.result.omegaMax_radps[i];
        if (std::none_of(limits.begin(), limits.end(), [w](double l) { return std::abs(l - w) < 1e-9; }))
            limits.push_back(w);
    }
    for (std::size_t k = 0; k < limits.size(); ++k) {
        b.addHorizontal(QStringLiteral("omega_max = %1 rad/s").arg(limits[k], 0, 'f', 0),
                        QPen(QColor("#d00000"), 2.0, Qt::DashLine), limits[k],
                        QStringLiteral("ω_max %1").arg(limits[k], 0, 'f', 0));
    }
    b.floorAtZero();
    return b.finish(false);
}

QChart* makeCapacityChart(const studio::SimulationRun& run) {
    const bool estimated = run.result.settings.estimation.enabled;
    ChartBuilder b(run,
                   estimated ? QStringLiteral("Capacity θ, estimated") : QStringLiteral("Capacity θ (estimation off)"),
                   QStringLiteral("θ [0..1]"));
    const int m = rotorCount(run);
    for (int i = 0; i < m; ++i) {
        const QColor c = paletteColor(i);
        b.add(
            QStringLiteral("theta %1").arg(i + 1), QPen(c, 1.2, Qt::DashLine),
            [i](const sim::SimulationSample& s) { return s.thetaTrue[i]; }, !estimated,
            QStringLiteral("M%1").arg(i + 1));
        if (estimated)
            b.add(
                QStringLiteral("theta_hat %1").arg(i + 1), QPen(c, 1.5),
                [i](const sim::SimulationSample& s) { return s.thetaHat[i]; }, true, QStringLiteral("M%1").arg(i + 1));
    }
    if (estimated) b.keyEntry(QStringLiteral("true"), QPen(QColor("#555555"), 1.2, Qt::DashLine));
    b.showDetections();
    b.includeY(0.0, 1.0);
    return b.finish(false);
}

QChart* makeBodyRateChart(const studio::SimulationRun& run) {
    ChartBuilder b(run, QStringLiteral("Body rates (a stopped rotor kicks R)"), QStringLiteral("rate [rad/s]"));
    const char* names[] = {"P", "Q", "R"};
    for (int k = 0; k < 3; ++k)
        b.add(QString::fromLatin1(names[k]), QPen(paletteColor(k), 1.2),
              [k](const sim::SimulationSample& s) { return s.rates_radps[k]; });
    return b.finish(false);
}

QChart* makeAirspeedChart(const studio::SimulationRun& run) {
    if (!run.result.settings.air.enabled) {
        auto* chart = new QChart;
        chart->setTitle(QStringLiteral("Airspeed [m/s]: aerodynamics off (the paper's vacuum)"));
        return chart;
    }
    ChartBuilder b(run, QStringLiteral("Airspeed and wind speed"), QStringLiteral("speed [m/s]"));
    b.add(QStringLiteral("airspeed"), QPen(paletteColor(0), 1.2),
          [](const sim::SimulationSample& s) { return s.airVelocity_mps.norm(); });
    b.add(QStringLiteral("wind"), QPen(paletteColor(2), 1.2),
          [](const sim::SimulationSample& s) { return s.wind_mps.norm(); });
    b.floorAtZero();
    return b.finish(false);
}

QChart* makeAerodynamicForceChart(const studio::SimulationRun& run) {
    if (!run.result.settings.air.enabled) {
        auto* chart = new QChart;
        chart->setTitle(QStringLiteral("Aerodynamic force [N]: aerodynamics off (the paper's vacuum)"));
        return chart;
    }
    ChartBuilder b(run, QStringLiteral("Aerodynamic force (body frame)"), QStringLiteral("force [N]"));
    const char* names[] = {"F_x", "F_y", "F_z"};
    for (int k = 0; k < 3; ++k)
        b.add(QString::fromLatin1(names[k]), QPen(paletteColor(k), 1.2),
              [k](const sim::SimulationSample& s) { return s.aeroForce_N[k]; });
    return b.finish(false);
}

QImage renderSimulationPlots(const studio::SimulationRun& run, const QSize& size) {
    QImage image(size, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QGraphicsScene scene(QRectF(QPointF(0, 0), QSizeF(size)));  // owns the charts
    QChart* charts[] = {makePositionChart(run), makeTrackingErrorChart(run), makeRotorSpeedChart(run),
                        makeCapacityChart(run)};
    const double w = size.width() / 2.0, h = size.height() / 2.0;
    for (int k = 0; k < 4; ++k) {
        scene.addItem(charts[k]);
        charts[k]->setGeometry(QRectF((k % 2) * w, (k / 2) * h, w, h));
    }
    // No view runs the posted layout requests before the render: lay out now (the key's margin and the
    // fitted ticks re-lay the chart once more).
    for (int pass = 0; pass < 3; ++pass)
        for (QChart* chart : charts)
            if (chart->layout()) chart->layout()->activate();
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    scene.render(&painter, QRectF(QPointF(0, 0), QSizeF(size)), scene.sceneRect());
    painter.end();
    return image;
}

const sim::FaultEvent* firstFault(const sim::SimulationResult& result) {
    const sim::FaultEvent* first = nullptr;
    for (const sim::FaultEvent& ev : result.settings.faults)
        if (!first || ev.time_s < first->time_s) first = &ev;
    return first;
}

QString crashText(const sim::SimulationResult& r) {
    QString text = QStringLiteral("CRASHED (%1) at t = %2 s")
                       .arg(QString::fromLatin1(sim::crashReasonName(r.crashReason)))
                       .arg(r.crashTime_s, 0, 'f', 3);
    const sim::FaultEvent* fault = firstFault(r);
    if (fault && r.crashTime_s < fault->time_s)
        text += QStringLiteral(
                    ", %1 s before the fault (M%2 at %3 s): the plan itself was not flyable there, "
                    "whatever the fault")
                    .arg(fault->time_s - r.crashTime_s, 0, 'f', 3)
                    .arg(fault->rotor + 1)
                    .arg(fault->time_s, 0, 'f', 3);
    return text;
}

QString contingencyOutcomeText(const sim::SimulationResult& r) {
    if (r.switches.empty()) return {};
    campaign::FlightOutcome o;
    if (const sim::FaultEvent* fault = firstFault(r)) o.faultTime_s = fault->time_s;
    campaign::judgeFlight(r, campaign::CampaignSettings{}.degradedThreshold_m, o);
    switch (o.outcome) {
        case campaign::Outcome::Stopped:
            return QStringLiteral("stopped (the stop branch's hold reached and held)");
        case campaign::Outcome::Survived:
            return r.switches.back().kept ? QStringLiteral("completed on the plan")
                                          : QStringLiteral("completed on the branch");
        case campaign::Outcome::Degraded:
            return r.switches.back().holdPoint_m ? QStringLiteral("degraded (the stop branch's hold not reached)")
                                                 : QStringLiteral("degraded");
        case campaign::Outcome::Crashed:
            break;
    }
    return QStringLiteral("crashed");
}

QString simulationMetricsText(const studio::SimulationRun& run) {
    const sim::SimulationResult& r = run.result;
    const sim::SimulationMetrics& m = r.metrics;
    QString text = QStringLiteral("%1: RMS error %2 m, max %3 m, e_R %4 m (%5 waypoints), max tilt %6 deg")
                       .arg(plannerLabel(run))
                       .arg(m.rmsPositionError_m, 0, 'f', 3)
                       .arg(m.maxPositionError_m, 0, 'f', 3)
                       .arg(m.eR_m, 0, 'f', 3)
                       .arg(m.errorSamples)
                       .arg(m.maxTilt_rad * 180.0 / std::numbers::pi, 0, 'f', 1);
    if (r.crashed)
        text += QStringLiteral("; ") + crashText(r);
    else
        text += QStringLiteral("; no crash");
    for (const sim::Detection& d : r.detections) {
        text += std::isnan(d.faultTime_s) ? QStringLiteral("; M%1 declared failed at %2 s (false alarm)")
                                                .arg(d.rotor + 1)
                                                .arg(d.time_s, 0, 'f', 3)
                                          : QStringLiteral("; M%1 detected %2 s after its fault%3")
                                                .arg(d.rotor + 1)
                                                .arg(d.time_s - d.faultTime_s, 0, 'f', 3)
                                                .arg(d.falseAlarm ? QStringLiteral(" (false alarm)") : QString());
        if (!std::isnan(d.withdrawnTime_s))
            text += QStringLiteral(", withdrawn at %1 s").arg(d.withdrawnTime_s, 0, 'f', 3);
    }
    for (const sim::ReferenceSwitchRecord& sw : r.switches)
        text += sw.kept ? QStringLiteral("; detected at %1 s, %2")
                              .arg(sw.detectionTime_s, 0, 'f', 3)
                              .arg(QString::fromStdString(sw.label))
                        : QStringLiteral("; detected at %1 s, switched at %2 s to the %3")
                              .arg(sw.detectionTime_s, 0, 'f', 3)
                              .arg(sw.effectiveTime_s, 0, 'f', 3)
                              .arg(QString::fromStdString(sw.label));
    if (!r.switches.empty()) text += QStringLiteral("; outcome: ") + contingencyOutcomeText(r);
    for (const sim::FaultSettling& f : m.settling) {
        text += QStringLiteral("; theta_hat after t = %1 s: ").arg(f.eventTime_s, 0, 'f', 2);
        text += f.faultedSettled ? QStringLiteral("settled in %1 s").arg(f.faultedSettlingTime_s, 0, 'f', 3)
                                 : QStringLiteral("not settled");
    }
    return text;
}

}  // namespace mavrisk::widgets
