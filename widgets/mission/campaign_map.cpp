#include "widgets/mission/campaign_map.h"

#include <QAreaSeries>
#include <QChart>
#include <QFontMetrics>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QLegendMarker>
#include <QLineSeries>
#include <QObject>
#include <QPainter>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/planning/design_store.h"
#include "widgets/common/plot_frame.h"
#include "widgets/common/readiness_colours.h"

namespace mavrisk::widgets {

using campaign::Outcome;

QColor campaignOutcomeColour(Outcome o) {
    switch (o) {
        case Outcome::Survived:
            return QColor(44, 160, 44);
        case Outcome::Degraded:
            return QColor(255, 176, 0);
        case Outcome::Crashed:
            return QColor(120, 0, 20);
        case Outcome::Stopped:  // a recovery branch's safe hold: survived, mission given up
            return QColor(31, 119, 180);
    }
    return QColor(150, 150, 150);
}

CampaignMapData campaignMapData(const Project& project, ProgressSink* progress) {
    CampaignMapData d;
    d.campaign = project.campaign;
    if (!d.campaign) return d;
    d.current = campaign::campaignIsCurrent(project);
    const campaign::CampaignResult& r = d.campaign->result;
    for (const campaign::PlanSummary& p : r.plans) {
        throwIfCancelled(progress);
        const planning::PlannerRun* run =
            project.design ? planning::findComparisonRun(project.design->result, p.planner) : nullptr;
        std::vector<double> times;
        std::vector<std::vector<double>> margins;
        if (run && !run->plan.samples.empty()) {
            for (const planning::PlanSample& s : run->plan.samples) times.push_back(s.t);
            margins = campaign::planMargins(project.airframe, run->plan, r.settings.modes);
        }
        d.sampleTimes.push_back(std::move(times));
        d.margins.push_back(std::move(margins));
    }
    return d;
}

namespace {

int labelWidth(const CampaignMapData& d, int fontPx) {
    const QFontMetrics fm(pixelFont(fontPx * 85 / 100));
    int w = fm.horizontalAdvance(QStringLiteral("M00"));
    if (d.campaign)
        for (const std::string& m : d.campaign->result.modes)
            w = std::max(w, fm.horizontalAdvance(QString::fromStdString(m)));
    return w + 8;
}

int rowHeightFor(int modes, int fontPx) { return modes > 12 ? std::max(10, fontPx * 7 / 10) : fontPx + 6; }

QString percent(double f) { return QString::number(100 * f, 'f', 0); }

// Time axis under a plot: ticks, numbers and the label (with its unit).
void drawTimeAxis(QPainter& p, const QRectF& plot, double T, const QString& label, int fontPx) {
    const QFont small = pixelFont(fontPx * 85 / 100), normal = pixelFont(fontPx);
    const QFontMetrics sm(small);
    const double step = niceStep(T, 6);
    p.setFont(small);
    for (double t = 0; t <= T + 1e-9 * step; t += step) {
        const double x = plot.left() + t / T * plot.width();
        p.setPen(QPen(Qt::black, 1.5));
        p.drawLine(QPointF(x, plot.bottom()), QPointF(x, plot.bottom() + 6));
        p.drawText(QRectF(x - 60, plot.bottom() + 8, 120, sm.height()), Qt::AlignHCenter | Qt::AlignTop,
                   tickText(t, step));
    }
    // The label smaller where the plot is narrower than it (down to 60 %), never cut.
    QFont font = normal;
    for (int px = fontPx - 1; QFontMetricsF(font).horizontalAdvance(label) + 2 > plot.width() && px >= fontPx * 6 / 10;
         --px)
        font = pixelFont(px);
    p.setFont(font);
    p.drawText(QRectF(plot.left(), plot.bottom() + 10 + sm.height(), plot.width(), QFontMetrics(normal).height() + 2),
               Qt::AlignHCenter | Qt::AlignTop, label);
}

// Mode names left of a plot and the frame around it.
void drawModeAxis(QPainter& p, const QRectF& plot, const std::vector<std::string>& modes, int fontPx) {
    const QFont small = pixelFont(fontPx * 85 / 100);
    const QFontMetrics sm(small);
    p.setFont(small);
    p.setPen(Qt::black);
    const double h = plot.height() / std::max<std::size_t>(1, modes.size());
    const int every = std::max(1, static_cast<int>(std::ceil(sm.height() / std::max(1.0, h))));
    for (std::size_t m = 0; m < modes.size(); m += static_cast<std::size_t>(every))
        p.drawText(QRectF(plot.left() - 206, plot.top() + m * h, 200, h),
                   Qt::AlignRight | Qt::AlignVCenter | Qt::TextDontClip, QString::fromStdString(modes[m]));
    p.setPen(QPen(Qt::black, 1.5));
    p.setBrush(Qt::NoBrush);
    p.drawRect(plot);
}

}  // namespace

int campaignPlanHeight(int modes, int fontPx) {
    const int title = fontPx * 2 + 12, sub = fontPx + 10, axis = fontPx * 3 + 12, legend = fontPx * 2 + 14;
    return title + sub + std::max(1, modes) * rowHeightFor(modes, fontPx) + axis + legend;
}

CampaignPlanLayout campaignPlanLayout(const CampaignMapData& d, int plan, const QRectF& area, int fontPx) {
    CampaignPlanLayout l;
    if (!d.campaign || plan < 0 || plan >= static_cast<int>(d.campaign->result.plans.size())) return l;
    const campaign::CampaignResult& r = d.campaign->result;
    l.modes = static_cast<int>(r.modes.size());
    l.duration_s = r.plans[static_cast<std::size_t>(plan)].duration_s;
    const double label = labelWidth(d, fontPx) + fontPx + 6;  // mode names + the rotated "fault mode"
    const double top = area.top() + fontPx * 2 + 12 + fontPx + 10;
    const double h = l.modes * rowHeightFor(l.modes, fontPx);
    const double gap = 24;
    const double w = (area.width() - 2 * label - gap - 12) / 2;
    l.survival = QRectF(area.left() + label, top, std::max(40.0, w), h);
    l.readiness = QRectF(l.survival.right() + gap + label, top, std::max(40.0, w), h);
    return l;
}

QString predictionDisagreementText(const Project& project, const QString& planner) {
    const auto& stored = project.campaign;
    int wronglySafe = 0, wronglyFatal = 0;
    if (stored)
        for (const campaign::PlanSummary& p : stored->result.plans)
            if (planner.isEmpty() || QString::fromStdString(p.planner) == planner) {
                wronglySafe += p.confusion.falsePositive;
                wronglyFatal += p.confusion.falseNegative;
            }
    if (wronglySafe + wronglyFatal == 0) return {};
    const int wrong = wronglySafe + wronglyFatal;
    const QString flights = wrong == 1 ? QObject::tr("1 flight") : QObject::tr("%1 flights").arg(wrong);
    QString text = planner.isEmpty()
                       ? QObject::tr("<b>Predicted and flown disagree</b> in %1: ").arg(flights)
                       : QObject::tr("<b>Predicted and flown disagree</b> for %1 in %2 of the stored campaign: ")
                             .arg(planner.toHtmlEscaped())
                             .arg(flights);
    text += QObject::tr("%1 predicted survivable (readiness margin &gt;= 0) were lost, %2 predicted fatal survived.")
                .arg(wronglySafe)
                .arg(wronglyFatal);
    const auto& design = project.design;
    if (wronglySafe > 0 && design && design->result.wrenchModel == planning::WrenchModel::Linearised)
        text += QObject::tr(
            " The plans are fault-ready for the paper's linearised wrench model, but the simulated rotors "
            "give the exact one: a fault early in the mission can crash a plan the readiness map calls "
            "safe. Plan on the exact wrench model (the Planners dock) for flight-ready plans.");
    return text + QObject::tr(" <a href=\"guide\">User guide: Campaign</a>");
}

std::vector<CampaignHeaderLine> campaignPlanHeader(const CampaignMapData& d, int plan, double width, int fontPx) {
    if (!d.campaign || plan < 0 || plan >= static_cast<int>(d.campaign->result.plans.size())) return {};
    const campaign::PlanSummary& ps = d.campaign->result.plans[static_cast<std::size_t>(plan)];
    const campaign::Proportion& s = ps.overall.survival;
    // With contingency survival counts the stop branches' safe holds too.
    const bool contingency = d.campaign->result.settings.contingency.mode != ContingencyMode::Off;
    const QString title =
        QObject::tr("%1 (T = %2 s): survived %3 of %4 = %5 % (95 %: %6-%7 %)%8")
            .arg(QString::fromStdString(ps.planner), QString::number(ps.duration_s, 'f', 2))
            .arg(contingency ? QObject::tr("%1 + stopped %2").arg(ps.overall.survived).arg(ps.overall.stopped)
                             : QString::number(ps.overall.survived))
            .arg(ps.overall.flights)
            .arg(percent(s.fraction), percent(s.low), percent(s.high))
            .arg(d.current ? QString() : QObject::tr("; stale: the inputs changed"));
    const QString counts =
        QObject::tr("degraded %1, crashed %2; readiness margin >= 0 vs survived: TP %3, FP %4, FN %5, TN %6")
            .arg(ps.overall.degraded)
            .arg(ps.overall.crashed)
            .arg(ps.confusion.truePositive)
            .arg(ps.confusion.falsePositive)
            .arg(ps.confusion.falseNegative)
            .arg(ps.confusion.trueNegative);
    // The largest size up to fontPx that fits (down to 70 % of it, then elided).
    auto fitted = [&](const QString& text, bool boldFont) {
        for (int px = fontPx; px >= std::max(8, fontPx * 7 / 10); --px) {
            const QFont f = pixelFont(px, boldFont);
            if (QFontMetricsF(f).horizontalAdvance(text) <= width) return CampaignHeaderLine{text, f};
        }
        const QFont f = pixelFont(std::max(8, fontPx * 7 / 10), boldFont);
        return CampaignHeaderLine{QFontMetrics(f).elidedText(text, Qt::ElideRight, static_cast<int>(width)), f};
    };
    return {fitted(title, true), fitted(counts, false)};
}

void paintCampaignPlan(QPainter& p, const CampaignMapData& d, int plan, const QRectF& area, int fontPx) {
    const CampaignPlanLayout l = campaignPlanLayout(d, plan, area, fontPx);
    if (l.modes == 0) return;
    const campaign::CampaignResult& r = d.campaign->result;
    const campaign::PlanSummary& ps = r.plans[static_cast<std::size_t>(plan)];
    const double T = l.duration_s > 0 ? l.duration_s : 1;
    p.save();
    p.setRenderHint(QPainter::Antialiasing, false);

    // Title: the plan and its survival with the Wilson 95 % interval.
    const QFont bold = pixelFont(fontPx, true), normal = pixelFont(fontPx), small = pixelFont(fontPx * 85 / 100);
    p.setPen(Qt::black);
    const std::vector<CampaignHeaderLine> header = campaignPlanHeader(d, plan, area.width(), fontPx);
    for (std::size_t i = 0; i < header.size(); ++i) {
        p.setFont(header[i].font);
        p.drawText(QRectF(area.left(), area.top() + i * (fontPx + 6), area.width(), fontPx + 6),
                   Qt::AlignLeft | Qt::AlignVCenter, header[i].text);
    }
    p.setFont(bold);
    // Each map's title centred over it, shifted (not cut) where it is wider than the map: within its column.
    const auto mapTitle = [&](const QRectF& map, double columnLeft, double columnRight, const QString& text) {
        QFont font = bold;  // smaller where the column is narrower than the title, down to 60 %
        double w = QFontMetricsF(font).horizontalAdvance(text) + 2;
        for (int px = fontPx - 1; w > columnRight - columnLeft && px >= fontPx * 6 / 10; --px) {
            font = pixelFont(px, true);
            w = QFontMetricsF(font).horizontalAdvance(text) + 2;
        }
        p.setFont(font);
        const double left = std::clamp(map.center().x() - w / 2, columnLeft, std::max(columnLeft, columnRight - w));
        p.drawText(QRectF(left, map.top() - fontPx - 8, w, fontPx + 4), Qt::AlignLeft | Qt::AlignBottom, text);
    };
    // (Right of each map's rotated "fault mode", which a map of few rows does not cover in height.)
    const double between = (l.survival.right() + l.readiness.left()) / 2, rotated = fontPx + 6;
    mapTitle(l.survival, area.left() + rotated, between - 4, QObject::tr("flown: outcome after the fault"));
    mapTitle(l.readiness, std::max(between + 4, l.survival.right() + 24 + rotated), area.right(),
             QObject::tr("predicted: readiness margin"));
    p.setFont(bold);

    // Survival cells (grid) or dots (Monte Carlo).
    const double rowH = l.rowHeight();
    const bool grid = r.settings.sampling == campaign::Sampling::Grid;
    const int K = std::max(1, r.settings.times);
    p.fillRect(l.survival, QColor(235, 235, 235));
    for (const campaign::FlightOutcome& f : r.flights) {
        if (f.plan != plan) continue;
        const QColor c = campaignOutcomeColour(f.outcome);
        if (grid) {
            const int j = std::clamp(static_cast<int>(std::floor(f.faultTime_s / T * K)), 0, K - 1);
            const double x0 = l.survival.left() + l.survival.width() * j / K;
            const double x1 = l.survival.left() + l.survival.width() * (j + 1) / K;
            p.fillRect(QRectF(x0, l.survival.top() + f.mode * rowH, x1 - x0 + 0.5, rowH + 0.5), c);
        } else {
            p.setRenderHint(QPainter::Antialiasing, true);
            p.setPen(Qt::NoPen);
            p.setBrush(c);
            const double radius = std::max(2.5, std::min(rowH * 0.35, 6.0));
            p.drawEllipse(QPointF(l.survival.left() + f.faultTime_s / T * l.survival.width(),
                                  l.survival.top() + (f.mode + 0.5) * rowH),
                          radius, radius);
            p.setRenderHint(QPainter::Antialiasing, false);
        }
    }
    if (grid && rowH >= 6) {  // thin separators between rows
        p.setPen(QPen(QColor(255, 255, 255, 160), 1));
        for (int m = 1; m < l.modes; ++m)
            p.drawLine(QPointF(l.survival.left(), l.survival.top() + m * rowH),
                       QPointF(l.survival.right(), l.survival.top() + m * rowH));
    }

    // Readiness cells: sample k spans half-way to its neighbours.
    const auto& times = d.sampleTimes.at(static_cast<std::size_t>(plan));
    const auto& margins = d.margins.at(static_cast<std::size_t>(plan));
    double negScale = 0, posScale = 0;
    for (const auto& row : margins)
        for (double v : row) {
            if (v < readiness::kNegativeThreshold) negScale = std::max(negScale, -v);
            if (v > 0) posScale = std::max(posScale, v);
        }
    if (times.empty()) {
        p.fillRect(l.readiness, QColor(235, 235, 235));
        p.setFont(normal);
        p.setPen(Qt::black);
        p.drawText(l.readiness, Qt::AlignCenter | Qt::TextWordWrap,
                   QObject::tr("the stored design has no plan %1").arg(QString::fromStdString(ps.planner)));
    } else {
        const double xScale = l.readiness.width() / T;
        for (std::size_t k = 0; k < times.size(); ++k) {
            const double a = k == 0 ? 0 : (times[k - 1] + times[k]) / 2;
            const double b = k + 1 == times.size() ? T : (times[k] + times[k + 1]) / 2;
            for (int m = 0; m < l.modes && m < static_cast<int>(margins[k].size()); ++m)
                p.fillRect(QRectF(l.readiness.left() + a * xScale, l.readiness.top() + m * rowH, (b - a) * xScale + 0.5,
                                  rowH + 0.5),
                           readiness::marginColour(margins[k][static_cast<std::size_t>(m)], negScale, posScale));
        }
    }

    // Axes: the same time axis [0, T] and the same mode rows on both maps.
    for (const QRectF& plot : {l.survival, l.readiness}) {
        drawModeAxis(p, plot, r.modes, fontPx);
        p.save();
        p.setFont(normal);
        p.translate(plot.left() - labelWidth(d, fontPx) - fontPx - 2, plot.center().y());
        p.rotate(-90);
        p.drawText(QRectF(-plot.height() / 2 - 40, 0, plot.height() + 80, fontPx + 4), Qt::AlignCenter,
                   QObject::tr("fault mode"));
        p.restore();
    }
    drawTimeAxis(p, l.survival, T, QObject::tr("fault time t [s]"), fontPx);
    drawTimeAxis(p, l.readiness, T, QObject::tr("time along the plan t [s]"), fontPx);

    // Legend: the three outcomes, then the margin colours.
    double ly = l.survival.bottom() + fontPx * 3 + 16;
    p.setFont(small);
    const QFontMetrics sm(small);
    double x = l.survival.left();
    const auto swatch = [&](const QColor& c, const QString& text) {
        p.fillRect(QRectF(x, ly, fontPx, fontPx), c);
        p.setPen(QPen(Qt::black, 1));
        p.setBrush(Qt::NoBrush);
        p.drawRect(QRectF(x, ly, fontPx, fontPx));
        p.drawText(QRectF(x + fontPx + 4, ly - 2, sm.horizontalAdvance(text) + 4, fontPx + 4),
                   Qt::AlignLeft | Qt::AlignVCenter, text);
        x += fontPx + 4 + sm.horizontalAdvance(text) + 14;
    };
    swatch(campaignOutcomeColour(Outcome::Survived), QObject::tr("survived"));
    swatch(campaignOutcomeColour(Outcome::Degraded),
           QObject::tr("degraded (error > %1 m)").arg(r.settings.degradedThreshold_m, 0, 'g', 3));
    swatch(campaignOutcomeColour(Outcome::Crashed), QObject::tr("crashed"));
    if (r.settings.contingency.mode != ContingencyMode::Off)
        swatch(campaignOutcomeColour(Outcome::Stopped), QObject::tr("stopped (hold reached)"));
    // The margin colours under the readiness map, on a second line when they do not fit beside the outcomes.
    const QString marginLabel = QObject::tr("margin [N, N m]:");
    const QString fatalText = QObject::tr("%1 (fatal)").arg(-negScale, 0, 'g', 3);
    const QString positiveText = QString::number(posScale, 'g', 3);
    const auto swatchWidth = [&](const QString& text) { return fontPx + 4 + sm.horizontalAdvance(text) + 14.0; };
    const double marginWidth = sm.horizontalAdvance(marginLabel) + 8 + (negScale > 0 ? swatchWidth(fatalText) : 0) +
                               swatchWidth(QObject::tr("0")) + (posScale > 0 ? swatchWidth(positiveText) : 0) - 14;
    x = std::max(x, l.readiness.left());
    if (x + marginWidth > area.right()) {
        ly += fontPx + 6;
        x = std::max(area.left(), std::min(l.readiness.left(), area.right() - marginWidth));
    }
    p.setPen(Qt::black);
    p.drawText(QRectF(x, ly - 2, sm.horizontalAdvance(marginLabel) + 4, fontPx + 4), Qt::AlignLeft | Qt::AlignVCenter,
               marginLabel);
    x += sm.horizontalAdvance(marginLabel) + 8;
    if (negScale > 0) swatch(readiness::marginColour(-negScale, negScale, posScale), fatalText);
    swatch(readiness::marginColour(0, negScale, posScale), QObject::tr("0"));
    if (posScale > 0) swatch(readiness::marginColour(posScale, negScale, posScale), positiveText);
    p.restore();
}

QImage renderCampaignPlan(const CampaignMapData& d, int plan, int width, int fontPx) {
    const int modes = d.campaign ? static_cast<int>(d.campaign->result.modes.size()) : 0;
    QImage image(width, campaignPlanHeight(modes, fontPx), QImage::Format_ARGB32);
    image.fill(Qt::white);
    QPainter p(&image);
    paintCampaignPlan(p, d, plan, QRectF(8, 4, width - 16, image.height() - 8), fontPx);
    return image;
}

std::optional<std::size_t> campaignFlightAt(const CampaignMapData& d, int plan, const QRectF& area, int fontPx,
                                            const QPointF& pos) {
    const CampaignPlanLayout l = campaignPlanLayout(d, plan, area, fontPx);
    if (l.modes == 0 || !l.survival.contains(pos)) return std::nullopt;
    const campaign::CampaignResult& r = d.campaign->result;
    const int mode = std::clamp(static_cast<int>((pos.y() - l.survival.top()) / l.rowHeight()), 0, l.modes - 1);
    const double T = l.duration_s > 0 ? l.duration_s : 1;
    std::optional<std::size_t> best;
    double bestDistance = 0;
    for (std::size_t k = 0; k < r.flights.size(); ++k) {
        const campaign::FlightOutcome& f = r.flights[k];
        if (f.plan != plan || f.mode != mode) continue;
        if (r.settings.sampling == campaign::Sampling::Grid) {
            const int K = std::max(1, r.settings.times);
            const int j =
                std::clamp(static_cast<int>((pos.x() - l.survival.left()) / l.survival.width() * K), 0, K - 1);
            if (std::clamp(static_cast<int>(std::floor(f.faultTime_s / T * K)), 0, K - 1) == j) return k;
        } else {
            const double dx = std::abs(l.survival.left() + f.faultTime_s / T * l.survival.width() - pos.x());
            if (dx <= 8 && (!best || dx < bestDistance)) {
                best = k;
                bestDistance = dx;
            }
        }
    }
    return best;
}

QPointF campaignFlightCentre(const CampaignMapData& d, int plan, const QRectF& area, int fontPx, std::size_t index) {
    const CampaignPlanLayout l = campaignPlanLayout(d, plan, area, fontPx);
    if (l.modes == 0 || index >= d.campaign->result.flights.size()) return {-1, -1};
    const campaign::CampaignResult& r = d.campaign->result;
    const campaign::FlightOutcome& f = r.flights[index];
    const double T = l.duration_s > 0 ? l.duration_s : 1;
    double x = l.survival.left() + f.faultTime_s / T * l.survival.width();
    if (r.settings.sampling == campaign::Sampling::Grid) {
        const int K = std::max(1, r.settings.times);
        const int j = std::clamp(static_cast<int>(std::floor(f.faultTime_s / T * K)), 0, K - 1);
        x = l.survival.left() + l.survival.width() * (j + 0.5) / K;
    }
    return {x, l.survival.top() + (f.mode + 0.5) * l.rowHeight()};
}

QChart* makeWindSurvivalChart(const campaign::CampaignResult& r) {
    if (!r.settings.wind || r.winds.empty()) return nullptr;
    const campaign::WindSweep& sweep = *r.settings.wind;
    static const QColor kColours[] = {QColor("#1f77b4"), QColor("#d62728"), QColor("#2ca02c"), QColor("#9467bd"),
                                      QColor("#ff7f0e"), QColor("#8c564b"), QColor("#e377c2"), QColor("#17becf")};
    static const Qt::PenStyle kStyles[] = {Qt::SolidLine, Qt::DashLine, Qt::DotLine, Qt::DashDotLine};
    auto* chart = new QChart;
    chart->setAnimationOptions(QChart::NoAnimation);
    chart->setTitle(QObject::tr("Survival against wind speed (Wilson 95 % bands, directions pooled)"));
    auto* x = new QValueAxis;
    x->setTitleText(QObject::tr("wind speed [m/s]"));
    auto* y = new QValueAxis;
    y->setTitleText(QObject::tr("survival [%]"));
    y->setRange(0, 100);
    y->setTickCount(6);
    y->setLabelFormat(QStringLiteral("%.0f"));
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const std::size_t levels = sweep.turbulence.size();
    for (std::size_t p = 0; p < r.plans.size(); ++p)
        for (std::size_t l = 0; l < levels; ++l) {
            QString name = QString::fromStdString(r.plans[p].planner);
            if (levels > 1)
                name +=
                    QStringLiteral(", %1").arg(QString::fromLatin1(campaign::turbulenceLevelName(sweep.turbulence[l])));
            const QColor colour = kColours[p % std::size(kColours)];
            auto* line = new QLineSeries;
            auto* upper = new QLineSeries;
            auto* lower = new QLineSeries;
            line->setName(name);
            line->setPen(QPen(colour, 2, kStyles[l % std::size(kStyles)]));
            line->setPointsVisible(true);
            for (std::size_t w = l; w < r.winds.size(); w += levels) {
                const campaign::OutcomeCounts& c = r.plans[p].perWind[w];
                if (c.flights == 0) continue;
                const double v = 0.5 * (r.winds[w].speedLow_mps + r.winds[w].speedHigh_mps);
                line->append(v, 100 * c.survival.fraction);
                upper->append(v, 100 * c.survival.high);
                lower->append(v, 100 * c.survival.low);
                lo = std::min(lo, r.winds[w].speedLow_mps);
                hi = std::max(hi, r.winds[w].speedHigh_mps);
            }
            auto* band = new QAreaSeries(upper, lower);
            band->setName(name + QObject::tr(" 95 %"));
            QColor fill = colour;
            fill.setAlpha(levels > 1 ? 35 : 55);
            band->setBrush(fill);
            band->setPen(Qt::NoPen);
            for (QAbstractSeries* s : {static_cast<QAbstractSeries*>(band), static_cast<QAbstractSeries*>(line)}) {
                chart->addSeries(s);
                s->attachAxis(x);
                s->attachAxis(y);
            }
            for (QLegendMarker* m : chart->legend()->markers(band)) m->setVisible(false);
        }
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1) hi = lo + 1;
    const double step = niceStep(hi - lo, 5);
    x->setRange(std::floor(lo / step) * step, std::ceil(hi / step) * step);
    x->setTickType(QValueAxis::TicksDynamic);
    x->setTickAnchor(0.0);
    x->setTickInterval(step);
    x->setLabelFormat(step >= 1 ? QStringLiteral("%.0f") : QStringLiteral("%.1f"));
    chart->legend()->setAlignment(Qt::AlignBottom);
    return chart;
}

QImage renderWindSurvivalChart(const campaign::CampaignResult& result, const QSize& size) {
    QImage image(size, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QChart* chart = makeWindSurvivalChart(result);
    if (!chart) return image;
    QGraphicsScene scene(QRectF(QPointF(0, 0), QSizeF(size)));  // owns the chart
    scene.addItem(chart);
    chart->setGeometry(QRectF(QPointF(0, 0), QSizeF(size)));
    for (int pass = 0; pass < 3; ++pass)
        if (chart->layout()) chart->layout()->activate();
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    scene.render(&painter, QRectF(QPointF(0, 0), QSizeF(size)), scene.sceneRect());
    painter.end();
    return image;
}

}  // namespace mavrisk::widgets
