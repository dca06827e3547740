#include "widgets/mission/readiness_map_view.h"

#include <QComboBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QHelpEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QScrollArea>
#include <QToolTip>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "studio/document.h"
#include "widgets/common/number_text.h"
#include "widgets/common/plot_frame.h"
#include "widgets/common/readiness_colours.h"
#include "widgets/mission/campaign_map.h"

namespace mavrisk::widgets {

namespace {

using planning::PlannerRun;
using planning::StoredDesign;

using readiness::kNegativeThreshold;
using readiness::marginColour;

struct Panel {
    const PlannerRun* run = nullptr;
    QRectF plot;   // the cells
    QRectF title;  // the planner's name above the cells
    int samples = 0, modes = 0;
    double duration_s = 0;
    double cellWidth() const { return samples > 0 ? plot.width() / samples : 0; }
    double rowHeight() const { return modes > 0 ? plot.height() / modes : 0; }
    // Sample times are uniform over [0, T] with both ends included: t_k sits at the centre of cell k.
    double xOfTime(double t) const {
        if (samples < 2 || duration_s <= 0) return plot.left() + plot.width() / 2;
        return plot.left() + (t / duration_s * (samples - 1) + 0.5) * cellWidth();
    }
};

struct Geometry {
    std::vector<Panel> panels;
    QRectF colourBar;
    double negativeScale = 0;  // |most negative margin| over every comparison run (0: none negative)
    double positiveScale = 1;  // largest margin
    QString message;           // non-empty: nothing to draw but this
};

struct Cell {
    int panel = -1, sample = -1, mode = -1;
};

std::vector<const PlannerRun*> runsToShow(const StoredDesign& design, const std::string& planner) {
    std::vector<const PlannerRun*> runs;
    if (planner.empty()) {
        for (const PlannerRun& r : design.result.atComparison) runs.push_back(&r);
    } else if (const PlannerRun* r = planning::findComparisonRun(design.result, planner)) {
        runs.push_back(r);
    }
    return runs;
}

QString modeName(const StoredDesign& design, int m) {
    if (m < static_cast<int>(design.result.modes.size()))
        return QString::fromStdString(design.result.modes[static_cast<std::size_t>(m)].name);
    if (m < static_cast<int>(design.modes.size()))
        return QString::fromStdString(design.modes[static_cast<std::size_t>(m)].name());
    return QStringLiteral("mode %1").arg(m + 1);
}

int modeCount(const StoredDesign& design) {
    return static_cast<int>(std::max(design.result.modes.size(), design.modes.size()));
}

Geometry layoutMap(const QRectF& area, const StoredDesign& design, const std::vector<const PlannerRun*>& runs,
                   const QFontMetrics& fm) {
    Geometry g;
    const int modes = modeCount(design);
    if (runs.empty()) {
        g.message = QObject::tr("No planner run to show.");
        return g;
    }
    if (modes == 0) {
        g.message = QObject::tr("The comparison has no fault modes of interest.");
        return g;
    }
    // One colour scale for every comparison planner, so panels and planners compare.
    double lo = 0, hi = 0;
    for (const PlannerRun& r : design.result.atComparison)
        for (const auto& row : r.readiness)
            for (double v : row)
                if (std::isfinite(v)) {
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                }
    g.negativeScale = lo < kNegativeThreshold ? -lo : 0;
    g.positiveScale = hi > 0 ? hi : 1;

    int labelWidth = fm.horizontalAdvance(QStringLiteral("M1"));
    for (int m = 0; m < modes; ++m) labelWidth = std::max(labelWidth, fm.horizontalAdvance(modeName(design, m)));
    const double left = area.left() + fm.height() + 8 + labelWidth;  // rotated "fault mode" + names
    const double barWidth = 16, barLabels = fm.horizontalAdvance(QStringLiteral("-00.00")) + 10;
    const double right = area.right() - (barWidth + barLabels + fm.height() + 22);
    const double top = area.top() + fm.height() + 8;               // map title
    const double bottom = area.bottom() - (2 * fm.height() + 12);  // tick labels and "t [s]"
    const int n = static_cast<int>(runs.size());
    const double titleHeight = fm.height() + 4, gap = 6;
    const double panelHeight = std::max(4.0, (bottom - top - n * (titleHeight + gap) + gap) / n);
    double y = top;
    for (const PlannerRun* r : runs) {
        Panel p;
        p.run = r;
        p.samples = static_cast<int>(r->readiness.size());
        p.modes = modes;
        p.duration_s = r->plan.duration_s;
        if (p.duration_s <= 0 && !r->plan.samples.empty()) p.duration_s = r->plan.samples.back().t;
        p.title = QRectF(left, y, right - left, titleHeight);
        p.plot = QRectF(left, y + titleHeight, std::max(10.0, right - left), panelHeight);
        y += titleHeight + panelHeight + gap;
        g.panels.push_back(p);
    }
    g.colourBar = QRectF(right + 14, top + titleHeight, barWidth, std::max(20.0, bottom - top - titleHeight));
    return g;
}

std::optional<Cell> hitTest(const Geometry& g, const QPointF& pos) {
    for (int i = 0; i < static_cast<int>(g.panels.size()); ++i) {
        const Panel& p = g.panels[static_cast<std::size_t>(i)];
        if (!p.plot.contains(pos) || p.samples == 0) continue;
        Cell c;
        c.panel = i;
        c.sample = std::clamp(static_cast<int>((pos.x() - p.plot.left()) / p.cellWidth()), 0, p.samples - 1);
        c.mode = std::clamp(static_cast<int>((pos.y() - p.plot.top()) / p.rowHeight()), 0, p.modes - 1);
        return c;
    }
    return std::nullopt;
}

struct Markers {
    double time_s = -1;            // < 0: none
    std::optional<int> faultMode;  // row of the current fault
    QString selectedPlanner;
};

void paintMap(QPainter& p, const QRectF& area, const StoredDesign& design, const std::vector<const PlannerRun*>& runs,
              const Geometry& g, const Markers& markers) {
    const QFontMetrics fm(p.font());
    p.fillRect(area, Qt::white);
    p.setPen(Qt::black);
    if (!g.message.isEmpty()) {
        p.drawText(area, Qt::AlignCenter | Qt::TextWordWrap, g.message);
        return;
    }
    const QString model = QLatin1String(mavrisk::planning::wrenchModelName(design.result.wrenchModel));
    const QString title =
        runs.size() == 1
            ? QObject::tr(
                  "Fault readiness of %1 at T = %2 s: signed margin of the %3 wrench to each fault's "
                  "admissible set")
                  .arg(QString::fromStdString(runs.front()->name))
                  .arg(runs.front()->plan.duration_s, 0, 'f', 2)
                  .arg(model)
            : QObject::tr(
                  "Fault readiness of every planner at T = %1 s: signed margin of the %2 wrench to each fault's "
                  "admissible set")
                  .arg(design.result.comparisonTime_s, 0, 'f', 2)
                  .arg(model);
    p.drawText(QRectF(area.left(), area.top() + 2, area.width(), fm.height() + 4), Qt::AlignHCenter | Qt::AlignTop,
               title);

    const int modes = modeCount(design);
    for (std::size_t i = 0; i < g.panels.size(); ++i) {
        const Panel& panel = g.panels[i];
        const PlannerRun& run = *panel.run;
        const bool selected = QString::fromStdString(run.name) == markers.selectedPlanner;
        QFont titleFont = p.font();
        titleFont.setBold(selected);
        p.setFont(titleFont);
        // How many cells are negative and the worst one: where to inject a fault to test the plan hardest.
        int negativeCells = 0, worstSample = -1, worstMode = -1;
        double worst = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < run.readiness.size(); ++k)
            for (std::size_t m = 0; m < run.readiness[k].size(); ++m) {
                const double v = run.readiness[k][m];
                negativeCells += v < kNegativeThreshold;
                if (v < worst) {
                    worst = v;
                    worstSample = static_cast<int>(k);
                    worstMode = static_cast<int>(m);
                }
            }
        QString panelTitle = QStringLiteral("%1%2 · %3 of %4 cells negative")
                                 .arg(QString::fromStdString(run.name))
                                 .arg(run.plan.feasible() ? QString() : QObject::tr(" (infeasible plan)"))
                                 .arg(negativeCells)
                                 .arg(panel.samples * panel.modes);
        if (worstSample >= 0 && worstSample < static_cast<int>(run.plan.samples.size()))
            panelTitle += QObject::tr(" · smallest margin %1 [N, N m]: %2 at t = %3 s")
                              .arg(fixedNumber(worst, 3))
                              .arg(modeName(design, worstMode))
                              .arg(run.plan.samples[static_cast<std::size_t>(worstSample)].t, 0, 'f', 2);
        p.setPen(selected ? QColor(20, 20, 120) : Qt::black);
        p.drawText(
            panel.title, Qt::AlignLeft | Qt::AlignBottom,
            QFontMetrics(titleFont).elidedText(panelTitle, Qt::ElideRight, static_cast<int>(panel.title.width())));
        QFont normal = p.font();
        normal.setBold(false);
        p.setFont(normal);

        if (panel.samples == 0) {
            p.fillRect(panel.plot, QColor(235, 235, 235));
            p.setPen(Qt::darkGray);
            p.drawText(panel.plot, Qt::AlignCenter, QObject::tr("no samples stored for this plan"));
            continue;
        }
        // Cells: one rectangle per (sample, mode); neighbours overlap by a fraction of a pixel so no seams show.
        const double cw = panel.cellWidth(), rh = panel.rowHeight();
        for (int k = 0; k < panel.samples; ++k) {
            const auto& row = run.readiness[static_cast<std::size_t>(k)];
            for (int m = 0; m < modes; ++m) {
                const double v = m < static_cast<int>(row.size()) ? row[static_cast<std::size_t>(m)] : NAN;
                p.fillRect(QRectF(panel.plot.left() + k * cw, panel.plot.top() + m * rh, cw + 0.6, rh + 0.6),
                           marginColour(v, g.negativeScale, g.positiveScale));
            }
        }
        p.setPen(QPen(QColor(90, 90, 90), 1));
        p.setBrush(Qt::NoBrush);
        p.drawRect(panel.plot);

        // Mode names on the left (every row when they fit).
        const int every = std::max(1, static_cast<int>(std::ceil(fm.height() / std::max(1.0, rh))));
        for (int m = 0; m < modes; m += every) {
            QFont f = p.font();
            f.setBold(markers.faultMode && *markers.faultMode == m);
            p.setFont(f);
            p.setPen(Qt::black);
            p.drawText(QRectF(area.left(), panel.plot.top() + m * rh, panel.plot.left() - area.left() - 4, rh),
                       Qt::AlignRight | Qt::AlignVCenter | Qt::TextDontClip, modeName(design, m));
        }
        p.setFont(normal);

        // Current fault: outline its row; current time: a vertical line.
        if (markers.faultMode) {
            p.setPen(QPen(Qt::black, 2));
            p.drawRect(QRectF(panel.plot.left(), panel.plot.top() + *markers.faultMode * rh, panel.plot.width(), rh));
        }
        if (markers.time_s >= 0 && markers.time_s <= panel.duration_s + 1e-9) {
            const double x = panel.xOfTime(markers.time_s);
            p.setPen(QPen(Qt::white, 4));
            p.drawLine(QPointF(x, panel.plot.top()), QPointF(x, panel.plot.bottom()));
            p.setPen(QPen(Qt::black, 2));
            p.drawLine(QPointF(x, panel.plot.top()), QPointF(x, panel.plot.bottom()));
        }

        // Time ticks under every panel; labels under the last one only (small multiples share the axis).
        const bool last = i + 1 == g.panels.size();
        const double step = niceStep(panel.duration_s, std::max(2, static_cast<int>(panel.plot.width() / 70)));
        p.setPen(Qt::black);
        for (double t = 0; t <= panel.duration_s + 1e-9; t += step) {
            const double x = panel.xOfTime(t);
            p.drawLine(QPointF(x, panel.plot.bottom()), QPointF(x, panel.plot.bottom() + 4));
            if (last)
                p.drawText(QRectF(x - 30, panel.plot.bottom() + 4, 60, fm.height()), Qt::AlignHCenter | Qt::AlignTop,
                           QString::number(t, 'g', 4));
        }
        if (last)
            p.drawText(
                QRectF(panel.plot.left(), panel.plot.bottom() + 4 + fm.height(), panel.plot.width(), fm.height() + 4),
                Qt::AlignHCenter | Qt::AlignTop, QObject::tr("time along the plan t [s]"));
    }
    // "fault mode" along the left edge.
    p.save();
    p.translate(area.left() + fm.height() * 0.5 + 2,
                g.panels.front().plot.top() + (g.panels.back().plot.bottom() - g.panels.front().plot.top()) / 2);
    p.rotate(-90);
    p.setPen(Qt::black);
    p.drawText(QRectF(-150, -fm.height() / 2.0, 300, fm.height()), Qt::AlignCenter, QObject::tr("fault mode"));
    p.restore();

    // Colour bar: negative part (red) below zero, positive (blue) above, each to its own scale.
    const QRectF bar = g.colourBar;
    const bool hasNegative = g.negativeScale > 0;
    const double zeroY = hasNegative ? bar.top() + bar.height() * 0.6 : bar.bottom();
    const int steps = 60;
    for (int s = 0; s < steps; ++s) {
        const double f0 = s / double(steps), f1 = (s + 1) / double(steps);
        const double yA = bar.top() + f0 * (zeroY - bar.top()), yB = bar.top() + f1 * (zeroY - bar.top());
        p.fillRect(QRectF(bar.left(), yA, bar.width(), yB - yA + 0.6),
                   marginColour(g.positiveScale * (1 - (f0 + f1) / 2), g.negativeScale, g.positiveScale));
        if (hasNegative) {
            const double yC = zeroY + f0 * (bar.bottom() - zeroY), yD = zeroY + f1 * (bar.bottom() - zeroY);
            p.fillRect(
                QRectF(bar.left(), yC, bar.width(), yD - yC + 0.6),
                marginColour(-g.negativeScale * std::max(1e-3, (f0 + f1) / 2), g.negativeScale, g.positiveScale));
        }
    }
    p.setPen(QPen(QColor(90, 90, 90), 1));
    p.drawRect(bar);
    auto barLabel = [&](double y, double v) {
        p.drawLine(QPointF(bar.right(), y), QPointF(bar.right() + 4, y));
        p.drawText(QRectF(bar.right() + 6, y - fm.height() / 2.0, 80, fm.height()), Qt::AlignLeft | Qt::AlignVCenter,
                   QString::number(v, 'f', std::abs(v) < 10 ? 2 : 1));
    };
    p.setPen(Qt::black);
    barLabel(bar.top(), g.positiveScale);
    barLabel(bar.top() + (zeroY - bar.top()) / 2, g.positiveScale / 2);
    barLabel(zeroY, 0);
    if (hasNegative) {
        barLabel((zeroY + bar.bottom()) / 2, -g.negativeScale / 2);
        barLabel(bar.bottom(), -g.negativeScale);
    }
    p.save();
    p.translate(area.right() - fm.height() * 0.5 - 2, bar.center().y());
    p.rotate(-90);
    p.drawText(QRectF(-200, -fm.height() / 2.0, 400, fm.height()), Qt::AlignCenter,
               hasNegative ? QObject::tr("margin [N, N m] (red < 0: fault fatal)")
                           : QObject::tr("margin [N, N m] (none negative)"));
    p.restore();
}

std::optional<int> modeOfFault(const StoredDesign& design, const FaultCase& fault) {
    for (std::size_t m = 0; m < design.modes.size(); ++m)
        if (design.modes[m] == fault) return static_cast<int>(m);
    return std::nullopt;
}

}  // namespace

QImage renderReadinessMap(const planning::StoredDesign& design, const std::string& planner, const QSize& size) {
    QImage image(size, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing, false);
    QFont font = p.font();
    font.setPixelSize(std::clamp(size.height() / 40, 11, 16));
    p.setFont(font);
    const auto runs = runsToShow(design, planner);
    const QRectF area(4, 4, size.width() - 8, size.height() - 8);
    Geometry g = layoutMap(area, design, runs, QFontMetrics(font));
    if (runs.empty() && !planner.empty())
        g.message = QObject::tr("No comparison run named \"%1\".").arg(QString::fromStdString(planner));
    paintMap(p, area, design, runs, g, Markers{});
    return image;
}

// The painted part of the dock: geometry from the view's state on each paint, hit tests against the same geometry.
class ReadinessMapCanvas : public QWidget {
public:
    explicit ReadinessMapCanvas(ReadinessMapView* view) : QWidget(view), view_(view) {
        setMouseTracking(true);
        setMinimumSize(320, 160);
        setAttribute(Qt::WA_OpaquePaintEvent);
    }

    const StoredDesign* design() const {
        const auto& d = view_->document_->project().design;
        return d ? d.get() : nullptr;
    }
    std::vector<const PlannerRun*> runs() const {
        const StoredDesign* d = design();
        return d ? runsToShow(*d, view_->shownPlanner().toStdString()) : std::vector<const PlannerRun*>{};
    }
    QRectF area() const { return QRectF(4, 4, width() - 8, height() - 8); }
    Geometry geometry_() const {
        const StoredDesign* d = design();
        if (!d) return {};
        return layoutMap(area(), *d, runs(), fontMetrics());
    }

protected:
    void paintEvent(QPaintEvent*) override {
        QPainter p(this);
        const StoredDesign* d = design();
        if (!d) {
            p.fillRect(rect(), Qt::white);
            p.setPen(QColor(80, 80, 80));
            p.drawText(rect().adjusted(20, 10, -20, -10), Qt::AlignCenter | Qt::TextWordWrap,
                       tr("Run the planner comparison (Planner dock) to see each plan's signed margin to every fault "
                          "mode along the mission: time along x, fault along y, red where that fault would be fatal."));
            return;
        }
        const auto shown = runs();
        const Geometry g = layoutMap(area(), *d, shown, fontMetrics());
        Markers markers;
        markers.time_s = view_->document_->currentTime();
        markers.faultMode = modeOfFault(*d, view_->document_->currentFault());
        markers.selectedPlanner = view_->document_->selectedPlanner();
        p.fillRect(rect(), Qt::white);
        paintMap(p, area(), *d, shown, g, markers);
    }

    bool event(QEvent* e) override {
        if (e->type() == QEvent::ToolTip) {
            auto* help = static_cast<QHelpEvent*>(e);
            const StoredDesign* d = design();
            const Geometry g = geometry_();
            const auto cell = d ? hitTest(g, help->pos()) : std::nullopt;
            if (!cell) {
                QToolTip::hideText();
                e->ignore();
                return true;
            }
            const Panel& panel = g.panels[static_cast<std::size_t>(cell->panel)];
            const PlannerRun& run = *panel.run;
            const double t = cell->sample < static_cast<int>(run.plan.samples.size())
                                 ? run.plan.samples[static_cast<std::size_t>(cell->sample)].t
                                 : cell->sample * panel.duration_s / std::max(1, panel.samples - 1);
            const auto& row = run.readiness[static_cast<std::size_t>(cell->sample)];
            const double v =
                cell->mode < static_cast<int>(row.size()) ? row[static_cast<std::size_t>(cell->mode)] : NAN;
            QToolTip::showText(
                help->globalPos(),
                tr("%1 · fault %2 · t = %3 s (sample %4)\nmargin %5 [N, N m]%6\nClick: select this "
                   "planner, time and fault everywhere")
                    .arg(QString::fromStdString(run.name), modeName(*d, cell->mode))
                    .arg(t, 0, 'f', 2)
                    .arg(cell->sample + 1)
                    .arg(fixedNumber(v, 3))
                    .arg(v < kNegativeThreshold ? tr(": outside, this fault would be fatal here") : tr(": inside")),
                this);
            return true;
        }
        return QWidget::event(e);
    }

    void mousePressEvent(QMouseEvent* e) override {
        if (e->button() == Qt::LeftButton) view_->onCellClicked(e->position().toPoint());
    }

private:
    ReadinessMapView* view_;
};

ReadinessMapView::ReadinessMapView(studio::Document* document, QWidget* parent) : QWidget(parent), document_(document) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    auto* bar = new QHBoxLayout;
    bar->addWidget(new QLabel(tr("Planner:")));
    combo_ = new QComboBox;
    combo_->setToolTip(tr("The planner run whose readiness is shown, or every planner as small multiples"));
    combo_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    bar->addWidget(combo_);
    status_ = new QLabel;
    status_->setWordWrap(true);
    bar->addWidget(status_, 1);
    layout->addLayout(bar);
    explanation_ = new QLabel;
    explanation_->setObjectName("predictionExplanation");
    explanation_->setWordWrap(true);
    explanation_->setTextFormat(Qt::RichText);
    explanation_->setStyleSheet("QLabel { background: #eef4fb; border: 1px solid #a8c4e0; padding: 3px; }");
    explanation_->hide();
    connect(explanation_, &QLabel::linkActivated, this, [this] { emit userGuideRequested(tr("Campaign")); });
    layout->addWidget(explanation_);
    canvas_ = new ReadinessMapCanvas(this);
    // Small multiples of a dozen planners need more height than a dock has: scroll rather than squash the rows.
    scroll_ = new QScrollArea;
    scroll_->setWidget(canvas_);
    scroll_->setWidgetResizable(true);
    scroll_->setFrameShape(QFrame::NoFrame);
    scroll_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    layout->addWidget(scroll_, 1);

    connect(combo_, &QComboBox::currentIndexChanged, this, [this](int) {
        updateCanvasHeight();  // also when the selection follows the document: one panel or many
        if (updatingCombo_) return;
        const QString planner = shownPlanner();
        followSelection_ = !planner.isEmpty();
        if (!planner.isEmpty()) document_->setSelectedPlanner(planner);
        updateCanvasHeight();
        refreshExplanation();
        canvas_->update();
    });
    auto refresh = [this] {
        rebuildCombo();
        refreshExplanation();
        canvas_->update();
    };
    connect(document_, &studio::Document::campaignChanged, this, &ReadinessMapView::refreshExplanation);
    connect(document_, &studio::Document::designChanged, this, refresh);
    connect(document_, &studio::Document::projectReplaced, this, refresh);
    connect(document_, &studio::Document::projectChanged, this, refresh);
    connect(document_, &studio::Document::missionChanged, this, refresh);
    connect(document_, &studio::Document::plannerSettingsChanged, this, refresh);
    connect(document_, &studio::Document::currentTimeChanged, canvas_, qOverload<>(&QWidget::update));
    connect(document_, &studio::Document::currentFaultChanged, canvas_, qOverload<>(&QWidget::update));
    connect(document_, &studio::Document::selectedPlannerChanged, this, [this](const QString& name) {
        if (followSelection_ && !name.isEmpty()) {
            const int i = combo_->findData(name);
            if (i >= 0) {
                updatingCombo_ = true;
                combo_->setCurrentIndex(i);
                updatingCombo_ = false;
            }
        }
        canvas_->update();
    });
    rebuildCombo();
}

QString ReadinessMapView::shownPlanner() const { return combo_->currentData().toString(); }

QString ReadinessMapView::explanationText() const {
    return explanation_->isHidden() ? QString() : explanation_->text();
}

void ReadinessMapView::refreshExplanation() {
    const QString text = predictionDisagreementText(document_->project(), shownPlanner());
    explanation_->setText(text);
    explanation_->setVisible(!text.isEmpty());
}

void ReadinessMapView::setShownPlanner(const QString& planner) {
    const int i = combo_->findData(planner);
    if (i >= 0) combo_->setCurrentIndex(i);
}

void ReadinessMapView::rebuildCombo() {
    const auto& design = document_->project().design;
    const QString previous = combo_->count() ? shownPlanner() : document_->selectedPlanner();
    updatingCombo_ = true;
    combo_->clear();
    if (design) {
        combo_->addItem(tr("all planners"), QString());
        for (const PlannerRun& r : design->result.atComparison)
            combo_->addItem(QString::fromStdString(r.name), QString::fromStdString(r.name));
        QString want = followSelection_ ? document_->selectedPlanner() : previous;
        if (want.isEmpty() && followSelection_) want = previous;
        int i = combo_->findData(want);
        if (i < 0 && followSelection_ && !design->result.atComparison.empty()) i = 1;
        combo_->setCurrentIndex(std::max(0, i));
    }
    combo_->setEnabled(design != nullptr);
    updatingCombo_ = false;
    updateCanvasHeight();
    if (!design) {
        status_->clear();
    } else {
        status_->setText(document_->designIsCurrent()
                             ? tr("comparison time %1 s · %2 wrench · click a cell to fly there")
                                   .arg(design->result.comparisonTime_s, 0, 'f', 2)
                                   .arg(QLatin1String(planning::wrenchModelName(design->result.wrenchModel)))
                             : tr("<span style='color:#a03000'>computed from other inputs than the current airframe, "
                                  "mission or planner: re-run the comparison</span>"));
    }
}

void ReadinessMapView::updateCanvasHeight() {
    // Each panel keeps rows of at least 7 px (40 px per panel), plus the title and axis lines.
    const auto& design = document_->project().design;
    const int panels =
        design ? (shownPlanner().isEmpty() ? static_cast<int>(design->result.atComparison.size()) : 1) : 0;
    const int modes = design ? modeCount(*design) : 0;
    const int lineHeight = canvas_->fontMetrics().height();
    canvas_->setMinimumHeight(
        std::max(160, panels * (lineHeight + 10 + std::max(40, 7 * modes)) + 4 * lineHeight + 30));
}

QPoint ReadinessMapView::cellCentre(const QString& planner, int sample, int mode) const {
    auto* canvas = static_cast<ReadinessMapCanvas*>(canvas_);
    const Geometry g = canvas->geometry_();
    for (const Panel& p : g.panels) {
        if (QString::fromStdString(p.run->name) != planner) continue;
        if (sample < 0 || sample >= p.samples || mode < 0 || mode >= p.modes) break;
        return QPointF(p.plot.left() + (sample + 0.5) * p.cellWidth(), p.plot.top() + (mode + 0.5) * p.rowHeight())
            .toPoint();
    }
    return {-1, -1};
}

void ReadinessMapView::onCellClicked(const QPoint& pos) {
    auto* canvas = static_cast<ReadinessMapCanvas*>(canvas_);
    const StoredDesign* d = canvas->design();
    if (!d) return;
    const Geometry g = canvas->geometry_();
    const auto cell = hitTest(g, pos);
    if (!cell) return;
    const PlannerRun& run = *g.panels[static_cast<std::size_t>(cell->panel)].run;
    const QString name = QString::fromStdString(run.name);
    // Select first: views that follow the selection then see the new time and fault on the right plan.
    document_->setSelectedPlanner(name);
    if (cell->mode < static_cast<int>(d->modes.size()))
        document_->setCurrentFault(d->modes[static_cast<std::size_t>(cell->mode)]);
    if (cell->sample < static_cast<int>(run.plan.samples.size()))
        document_->setCurrentTime(run.plan.samples[static_cast<std::size_t>(cell->sample)].t);
    canvas_->update();
}

}  // namespace mavrisk::widgets
