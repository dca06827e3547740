#include "widgets/airframe/hover_section_view.h"

#include <QPainter>
#include <QPainterPath>
#include <cmath>

#include "studio/document.h"
#include "studio/messages.h"
#include "widgets/common/plot_frame.h"
#include "widgets/common/style.h"

namespace mavrisk::widgets {

HoverSectionView::HoverSectionView(studio::Document* document, QWidget* parent) : QWidget(parent), document_(document) {
    baseToolTip_ =
        tr("Section of the admissible set at T = m g [N] and τz = 0 [N m]: reachable roll and pitch torques "
           "τx, τy [N m] while hovering.\nOutline: healthy airframe; filled: current fault case.\nA marginal "
           "case (hover on the set's boundary) shows its weak directions: the wrenches that cannot be added.");
    setToolTip(baseToolTip_);
    connect(document_, &studio::Document::sectionsUpdated, this, qOverload<>(&QWidget::update));
    setAutoFillBackground(true);
}

namespace {

QPolygonF polygonOf(const PolytopeMesh& mesh) {
    QPolygonF poly;
    if (mesh.faces.empty()) {
        for (const Eigen::Vector3d& v : mesh.vertices) poly << QPointF(v.x(), v.y());
        return poly;
    }
    for (int i : mesh.faces.front()) poly << QPointF(mesh.vertices[i].x(), mesh.vertices[i].y());
    return poly;
}

}  // namespace

void HoverSectionView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(rect(), Qt::white);
    const auto& s = document_->sections();
    const QFontMetrics fm(font());
    const QString title = s ? tr("Hover section T = m g = %1 N, τz = 0 · fault %2")
                                  .arg(s->hoverThrust_N, 0, 'f', 2)
                                  .arg(studio::faultCaseName(s->fault, document_->airframe()))
                            : tr("Hover section (computing…)");
    // A narrow view gets the short form (the section is in the tooltip), elided only if still too wide.
    const QString shortTitle =
        s ? tr("T = m g, τz = 0 · %1").arg(studio::faultCaseName(s->fault, document_->airframe())) : title;
    const QString shown =
        fm.horizontalAdvance(title) <= width() - 8 ? title : fm.elidedText(shortTitle, Qt::ElideRight, width() - 8);
    p.setPen(Qt::black);
    p.drawText(QRect(0, 4, width(), fm.height()), Qt::AlignHCenter, shown);
    plotRect_ = noteRect_ = QRectF();
    noteText_.clear();
    if (!s) return;

    const QPolygonF healthy = polygonOf(s->healthyHover), fault = polygonOf(s->faultHover);
    QRectF bounds = healthy.boundingRect().united(fault.boundingRect()).united(QRectF(-1e-3, -1e-3, 2e-3, 2e-3));
    const double half =
        std::max(std::abs(bounds.left()),
                 std::max(std::abs(bounds.right()), std::max(std::abs(bounds.top()), std::abs(bounds.bottom())))) *
        1.1;
    QFont small = font();
    small.setPointSizeF(font().pointSizeF() * 0.9);
    const QFontMetrics sm(small);

    // The legend's entries flow in rows across the view (on one line they ran past its right edge).
    struct LegendEntry {
        QColor colour;
        Qt::PenStyle line;  // Qt::NoPen: the hover mark
        QString text;
    };
    const QString base = studio::faultCaseName(FaultCase{}, document_->airframe());
    const QString faultName = studio::faultCaseName(s->fault, document_->airframe());
    std::vector<LegendEntry> entries{{style::healthySetColour().darker(140), Qt::DashLine, base}};
    if (s->fault.order() > 0)
        entries.push_back({style::faultSetColour(), Qt::SolidLine,
                           fault.isEmpty() ? tr("%1: T = m g not reachable").arg(faultName) : faultName});
    entries.push_back({Qt::black, Qt::NoPen, tr("hover (τx = τy = 0)")});
    legendRects_.clear();
    {
        double x = 8, y = fm.height() + 8;
        for (const LegendEntry& e : entries) {
            const double w = 30 + fm.horizontalAdvance(e.text);
            if (x > 8 && x + w > width() - 8) x = 8, y += fm.height() + 4;
            legendRects_.emplace_back(x, y, w, fm.height());
            x += w + 16;
        }
    }
    const int legendBottom = static_cast<int>(std::ceil(legendRects_.back().bottom()));

    const int marginLeft = fm.horizontalAdvance(QStringLiteral("-0.00")) + fm.height() + 12;
    const int marginBottom = 2 * fm.height() + 14, marginTop = legendBottom + 10, marginRight = 12;

    // The weak directions of a marginal hover, or the least authority of another case, in words: beside
    // or below the plot, whichever leaves it larger (drawn on the plot, the text covered the sets).
    const HoverAnalysis& h = s->hover;
    const bool marginal = h.hoverClass == HoverClass::Marginal;
    QStringList lines;
    if (!h.weakDirections.empty()) {
        lines << (marginal ? tr("%1 marginal: hover is on the set's boundary (margin %2). Weak direction(s):")
                                 .arg(studio::faultCaseName(h.fault, document_->airframe()))
                                 .arg(std::abs(h.margin) < 1e-9 ? 0.0 : h.margin, 0, 'g', 2)  // 7.3e-17: 0
                           : tr("%1 %2, margin %3. Least authority (nearest facet):")
                                 .arg(studio::faultCaseName(h.fault, document_->airframe()),
                                      QString::fromLatin1(hoverClassName(h.hoverClass)))
                                 .arg(h.margin, 0, 'f', 4));
        for (const WeakDirection& w : h.weakDirections)
            lines << QStringLiteral("· ") + QString::fromStdString(describeWeakDirection(w));
        if (marginal) lines << tr("(arrows: the weak directions' τx, τy part)");
    }
    const QString fullNote = lines.join(QLatin1Char('\n'));
    const QString tip = baseToolTip_ + (fullNote.isEmpty() ? QString() : QStringLiteral("\n\n") + fullNote);
    if (toolTip() != tip) setToolTip(tip);
    const int availW = width() - marginLeft - marginRight, availH = height() - marginTop - marginBottom;
    auto heightOf = [&](const QString& text, int w) {
        return text.isEmpty() ? 0
                              : sm.boundingRect(QRect(0, 0, std::max(1, w), 100000), Qt::TextWordWrap, text).height();
    };
    // The plot keeps most of the room: the note is cut to the lines that fit beside or below it (the
    // rest is in the tooltip); with all of it, four weak directions left the plot a few pixels.
    const int minSide = std::max(60, static_cast<int>(0.6 * std::min(availW, availH)));
    auto fitted = [&](int w, int h) -> QString {
        if (heightOf(fullNote, w) <= h) return fullNote;
        for (qsizetype k = lines.size() - 1; k >= 1; --k) {
            const QString text = (lines.mid(0, k) << tr("(more in the tooltip)")).join(QLatin1Char('\n'));
            if (heightOf(text, w) <= h) return text;
        }
        return {};
    };
    constexpr int kNoteMinWidth = 200, kNoteGap = 14;
    const int belowW = width() - 16;
    const int sideBelowFull = std::min(availW, availH - (heightOf(fullNote, belowW) + 8));
    const QString noteBelow = fitted(belowW, availH - std::min(availW, std::max(minSide, sideBelowFull)) - 8);
    // The plot takes what the note, as cut, leaves.
    const int sideBelow =
        std::min(availW, std::max(minSide, availH - (noteBelow.isEmpty() ? 0 : heightOf(noteBelow, belowW) + 8)));
    const int sideBeside = std::min(availH, availW - kNoteMinWidth - kNoteGap);
    const QString noteBeside =
        sideBeside >= minSide ? fitted(availW - sideBeside - kNoteGap, height() - marginTop - 8) : QString();
    // Beside when the plot is larger there, or as large and more of the note fits.
    const bool beside = !lines.isEmpty() && !noteBeside.isEmpty() &&
                        (sideBeside > sideBelow || (sideBeside == sideBelow && noteBeside.size() > noteBelow.size()));
    const QString noteText = lines.isEmpty() ? QString() : beside ? noteBeside : noteBelow;
    const double side = std::max(10, beside ? sideBeside : sideBelow);
    const QRectF plot(beside ? marginLeft : marginLeft + (availW - side) / 2, marginTop, side, side);
    QRectF note;
    if (!noteText.isEmpty()) {
        note = beside ? QRectF(plot.right() + kNoteGap, plot.top(), width() - plot.right() - kNoteGap - 8,
                               heightOf(noteText, int(width() - plot.right() - kNoteGap - 8)))
                      : QRectF(8, plot.bottom() + marginBottom, belowW, heightOf(noteText, belowW));
    }
    plotRect_ = plot;
    noteRect_ = note;
    noteText_ = noteText;
    const double scale = side / (2 * half);
    auto toScreen = [&](QPointF v) {
        return QPointF(plot.center().x() + v.x() * scale, plot.center().y() - v.y() * scale);
    };

    // Grid and ticks, as many as have room: a label's width apart (in a small plot they overprinted).
    double step = niceStep(2 * half);
    auto labelOf = [](double t) { return QString::number(std::abs(t) < 1e-12 ? 0.0 : t, 'g', 3); };
    for (int guard = 0; guard < 8; ++guard) {
        double widest = 0;
        for (double t = -std::floor(half / step) * step; t <= half + 1e-12; t += step)
            widest = std::max<double>(widest, sm.horizontalAdvance(labelOf(t)));
        if (step * scale >= std::max(widest + 8, 2.0 * sm.height())) break;
        step = niceStep(1.01 * step, 1);  // the next 1-2-5 step
    }
    p.setPen(QPen(QColor(230, 230, 230), 1));
    p.setFont(small);
    tickLabelRects_.clear();
    for (double t = -std::floor(half / step) * step; t <= half + 1e-12; t += step) {
        const QPointF vx = toScreen({t, 0}), vy = toScreen({0, t});
        p.setPen(QPen(QColor(232, 232, 232), 1));
        p.drawLine(QPointF(vx.x(), plot.top()), QPointF(vx.x(), plot.bottom()));
        p.drawLine(QPointF(plot.left(), vy.y()), QPointF(plot.right(), vy.y()));
        p.setPen(QColor(70, 70, 70));
        const QString label = labelOf(t);
        const double w = sm.horizontalAdvance(label);
        p.drawText(QRectF(vx.x() - 30, plot.bottom() + 2, 60, sm.height()), Qt::AlignHCenter, label);
        p.drawText(QRectF(plot.left() - 64, vy.y() - sm.height() / 2.0, 60, sm.height()), Qt::AlignRight, label);
        tickLabelRects_.emplace_back(vx.x() - w / 2, plot.bottom() + 2, w, sm.height());
        tickLabelRects_.emplace_back(plot.left() - 4 - w, vy.y() - sm.height() / 2.0, w, sm.height());
    }
    p.setPen(QPen(QColor(150, 150, 150), 1));
    p.drawRect(plot);
    p.drawLine(toScreen({-half, 0}), toScreen({half, 0}));
    p.drawLine(toScreen({0, -half}), toScreen({0, half}));
    p.setFont(font());
    p.setPen(Qt::black);
    p.drawText(QRectF(plot.left(), plot.bottom() + sm.height() + 4, plot.width(), fm.height()), Qt::AlignHCenter,
               tr("τx [N m]"));
    p.save();
    p.translate(fm.height() * 0.5 + 4, plot.center().y());
    p.rotate(-90);
    p.drawText(QRectF(-plot.height() / 2, -fm.height() / 2.0, plot.height(), fm.height() * 1.5), Qt::AlignHCenter,
               tr("τy [N m]"));
    p.restore();

    auto drawPolygon = [&](const QPolygonF& poly, const QPen& pen, const QBrush& brush) {
        QPolygonF screen;
        for (const QPointF& v : poly) screen << toScreen(v);
        p.setPen(pen);
        p.setBrush(brush);
        if (screen.size() >= 3)
            p.drawPolygon(screen);
        else if (screen.size() == 2)
            p.drawLine(screen[0], screen[1]);
        else if (screen.size() == 1)
            p.drawEllipse(screen[0], 3, 3);
    };
    QColor faultFill = style::faultSetColour();
    faultFill.setAlpha(150);
    if (s->fault.order() > 0) drawPolygon(fault, QPen(style::faultSetColour().darker(130), 2), faultFill);
    drawPolygon(healthy, QPen(style::healthySetColour().darker(140), 2, Qt::DashLine), Qt::NoBrush);
    if (s->fault.order() == 0) {
        QColor healthyFill = style::healthySetColour();
        healthyFill.setAlpha(90);
        drawPolygon(healthy, QPen(style::healthySetColour().darker(140), 2), healthyFill);
    }

    // Hover point.
    const QPointF o = toScreen({0, 0});
    p.setPen(QPen(Qt::black, 2));
    p.drawLine(o + QPointF(-6, 0), o + QPointF(6, 0));
    p.drawLine(o + QPointF(0, -6), o + QPointF(0, 6));

    // Weak directions of a marginal hover: an arrow along each facet normal's (tau_x, tau_y) part (a wrench
    // that cannot be added), and every direction in words at the foot of the plot.
    const QColor weakColour = style::classColour(HoverClass::Marginal).darker(130);
    if (marginal)
        for (const WeakDirection& w : h.weakDirections) {
            const QPointF d(w.normal[1], -w.normal[2]);  // screen y grows downwards
            const double len = std::hypot(d.x(), d.y());
            if (len < 1e-3) continue;  // (almost) pure thrust or yaw: nothing to draw in this plane
            const QPointF u = d / len, tip = o + 42 * u, side(-u.y(), u.x());
            p.setPen(QPen(weakColour, 2.5));
            p.drawLine(o, tip);
            p.setBrush(weakColour);
            p.drawPolygon(QPolygonF({tip, tip - 10 * u + 5 * side, tip - 10 * u - 5 * side}));
            if (w.equality) {  // neither way
                const QPointF back = o - 42 * u;
                p.drawLine(o, back);
                p.drawPolygon(QPolygonF({back, back + 10 * u + 5 * side, back + 10 * u - 5 * side}));
            }
            p.setBrush(Qt::NoBrush);
        }
    if (!noteText.isEmpty()) {
        p.setFont(small);
        p.setPen(marginal ? weakColour.darker(120) : QColor(70, 70, 70));
        p.drawText(note, Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap, noteText);
        p.setFont(font());
    }

    // Legend.
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const LegendEntry& e = entries[i];
        const QRectF& r = legendRects_[i];
        const double mid = r.top() + fm.height() / 2.0;
        if (e.line == Qt::NoPen) {
            p.setPen(QPen(Qt::black, 2));
            const QPointF mark(r.left() + 10, mid);
            p.drawLine(mark + QPointF(-6, 0), mark + QPointF(6, 0));
            p.drawLine(mark + QPointF(0, -6), mark + QPointF(0, 6));
        } else {
            p.setPen(QPen(e.colour, 2, e.line));
            p.drawLine(QPointF(r.left(), mid), QPointF(r.left() + 20, mid));
        }
        p.setPen(Qt::black);
        p.drawText(QPointF(r.left() + 24, r.top() + fm.ascent()), e.text);
    }
    p.resetTransform();
}

}  // namespace mavrisk::widgets
