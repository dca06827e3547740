#include "widgets/airframe/rotor_layout_view.h"

#include <QApplication>
#include <QContextMenuEvent>
#include <QGraphicsEllipseItem>
#include <QGraphicsLineItem>
#include <QGraphicsPathItem>
#include <QGraphicsSimpleTextItem>
#include <QInputDialog>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QScrollBar>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "studio/document.h"
#include "studio/messages.h"
#include "widgets/common/style.h"

namespace mavrisk::widgets {

namespace {

bool sharePlanPosition(const Rotor& a, const Rotor& b) {
    return (a.position_m.head<2>() - b.position_m.head<2>()).norm() < 1e-6;
}

// Per rotor, how many rotors at its x, y sit above it: 0 for the top rotor of a coaxial stack (and
// for every rotor that shares its x, y with none).
std::vector<int> coaxialLevels(const Airframe& a) {
    std::vector<int> level(a.rotorCount(), 0);
    for (int i = 0; i < a.rotorCount(); ++i)
        for (int j = 0; j < a.rotorCount(); ++j) {
            const Rotor &ri = a.rotors[i], &rj = a.rotors[j];
            if (j != i && sharePlanPosition(ri, rj) &&
                (rj.position_m.z() > ri.position_m.z() || (rj.position_m.z() == ri.position_m.z() && j < i)))
                ++level[i];
        }
    return level;
}

// A lower rotor of a stack is drawn as a ring around the one above it, so both discs show.
double ringScale(int level) { return 1 + 0.45 * level; }

}  // namespace

QPointF RotorLayoutView::sceneFromBody(const Eigen::Vector3d& p) {
    return {-p.y() * kPixelsPerMetre, -p.x() * kPixelsPerMetre};
}

Eigen::Vector2d RotorLayoutView::bodyFromScene(const QPointF& s) {
    return {-s.y() / kPixelsPerMetre, -s.x() / kPixelsPerMetre};
}

RotorLayoutView::RotorLayoutView(studio::Document* document, QWidget* parent)
    : QGraphicsView(parent), document_(document) {
    setScene(&scene_);
    setRenderHint(QPainter::Antialiasing);
    setDragMode(QGraphicsView::NoDrag);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setTransformationAnchor(QGraphicsView::AnchorViewCenter);
    setViewportUpdateMode(QGraphicsView::FullViewportUpdate);  // the scale bar lives in the foreground
    setMinimumSize(320, 320);
    setToolTip(
        tr("Top view (x forward = up, y left = left).\nDrag a rotor to move it; double-click flips its spin;\n"
           "right-click for fail/restore, capacity, add and remove."));
    connect(document_, &studio::Document::projectChanged, this, &RotorLayoutView::rebuild);
    connect(document_, &studio::Document::currentFaultChanged, this, [this] {
        rebuild();
        fitAirframe();  // the caption may take another line
    });
    connect(document_, &studio::Document::projectReplaced, this, [this] {
        selectedRotor_ = -1;
        rebuild();
        fitAirframe();
    });
    rebuild();
    fitAirframe();
}

double RotorLayoutView::displayRadius_m() const {
    const Airframe& a = document_->airframe();
    if (a.rotors.empty()) return 0.05;
    double meanRadius = 0;
    for (const Rotor& r : a.rotors) meanRadius += r.position_m.head<2>().norm();
    meanRadius = std::max(0.05, meanRadius / a.rotorCount());
    const std::vector<int> levels = coaxialLevels(a);
    const int stacks = static_cast<int>(std::count(levels.begin(), levels.end(), 0));  // a coaxial pair is one place
    const double chordHalf = meanRadius * std::sin(std::numbers::pi / std::max(2, stacks)) /
                             ringScale(*std::max_element(levels.begin(), levels.end()));
    return std::clamp(0.75 * chordHalf, 0.02, 0.12);
}

void RotorLayoutView::setSelectedRotor(int rotor) {
    if (rotor >= document_->airframe().rotorCount()) rotor = -1;
    if (rotor == selectedRotor_) return;
    selectedRotor_ = rotor;
    rebuild();
    emit selectedRotorChanged(rotor);
}

void RotorLayoutView::rebuild() {
    scene_.clear();
    const Airframe& a = document_->airframe();
    const double ppm = kPixelsPerMetre;
    const double r = displayRadius_m() * ppm;

    // Body and arms first so rotors paint over them.
    QPen armPen(QColor(90, 90, 90), r * 0.12, Qt::SolidLine, Qt::RoundCap);
    for (const QLineF& arm : arms()) scene_.addLine(arm, armPen);
    scene_.addEllipse(-r * 0.5, -r * 0.5, r, r, QPen(QColor(60, 60, 60), r * 0.05), QBrush(QColor(200, 200, 200)));

    QFont font = QApplication::font();
    font.setPixelSize(std::max(1, static_cast<int>(r * 0.42)));
    font.setBold(true);
    QFont small = font;
    small.setBold(false);
    small.setPixelSize(std::max(1, static_cast<int>(r * 0.3)));

    std::vector<QRectF> obstacles;  // rotor discs and labels, then the axes' arrows and labels
    const std::vector<int> levels = coaxialLevels(a);
    std::vector<int> order(a.rotorCount());
    for (int i = 0; i < a.rotorCount(); ++i) order[i] = i;
    // Lower rotors of a stack first, so the ones above paint over their centres.
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return levels[x] > levels[y]; });
    for (const int i : order) {
        const Rotor& rotor = a.rotors[i];
        const QPointF c = sceneFromBody(rotor.position_m);
        const double rr = r * ringScale(levels[i]);  // this rotor's disc
        const bool failedInFault = document_->isRotorFailedInCurrentFault(i);
        const bool failed = failedInFault || rotor.capacity == 0;
        const QColor spinColour = rotor.spin == Spin::CW ? style::cwColour() : style::ccwColour();
        const QColor fill = failed ? QColor(185, 185, 185) : spinColour.lighter(175);
        QPen outline(i == selectedRotor_ ? QColor(20, 20, 20) : spinColour.darker(130),
                     r * (i == selectedRotor_ ? 0.12 : 0.06));
        if (i == selectedRotor_) outline.setStyle(Qt::DashLine);
        auto* disc = scene_.addEllipse(c.x() - rr, c.y() - rr, 2 * rr, 2 * rr, outline, QBrush(fill));
        obstacles.push_back(disc->sceneBoundingRect());
        const double capacity = failedInFault ? 0.0 : rotor.capacity;
        disc->setToolTip(
            tr("M%1: %2 (%3)\nposition x = %4 m, y = %5 m, z = %6 m\nb = %7 N s²/rad², d = %8 N m s²/rad²\n"
               "ω_max = %9 rad/s, capacity %10 %%11%12")
                .arg(i + 1)
                .arg(QString::fromLatin1(spinName(rotor.spin)))
                .arg(rotor.spin == Spin::CW ? tr("clockwise seen from above, N") : tr("counter-clockwise, P"))
                .arg(rotor.position_m.x(), 0, 'f', 4)
                .arg(rotor.position_m.y(), 0, 'f', 4)
                .arg(rotor.position_m.z(), 0, 'f', 4)
                .arg(rotor.thrustCoefficient, 0, 'g', 5)
                .arg(rotor.dragCoefficient, 0, 'g', 5)
                .arg(rotor.omegaMax_radps, 0, 'g', 5)
                .arg(capacity * 100, 0, 'g', 4)
                .arg(failedInFault ? tr("\nfailed in the selected fault case %1")
                                         .arg(studio::faultCaseName(document_->currentFault(), document_->airframe()))
                                   : QString())
                .arg(levels[i] > 0 ? tr("\ncoaxial: below another rotor (the outer ring), thrust efficiency %1 %")
                                         .arg(rotor.coaxialEfficiency * 100, 0, 'g', 4)
                                   : QString()));

        // Spin arrow: a 270-degree arc with a head, drawn in the direction of rotation on screen.
        if (!failed) {
            const double ar = levels[i] > 0 ? (rr + r * ringScale(levels[i] - 1)) / 2 : r * 0.72;
            QRectF box(c.x() - ar, c.y() - ar, 2 * ar, 2 * ar);
            const double start = 135, sweep = rotor.spin == Spin::CCW ? 270 : -270;  // Qt: positive = CCW on screen
            QPainterPath arc;
            arc.arcMoveTo(box, start);
            arc.arcTo(box, start, sweep);
            const double endDeg = (start + sweep) * std::numbers::pi / 180;
            const QPointF tip(c.x() + ar * std::cos(endDeg), c.y() - ar * std::sin(endDeg));
            // Tangent at the end of the arc, in screen coordinates (y down).
            const double dir = sweep > 0 ? 1 : -1;
            const QPointF tangent(-std::sin(endDeg) * dir, -std::cos(endDeg) * dir);
            const QPointF normal(-tangent.y(), tangent.x());
            const double h = r * 0.28;
            QPainterPath head;
            head.moveTo(tip + tangent * h);
            head.lineTo(tip - tangent * h * 0.2 + normal * h * 0.7);
            head.lineTo(tip - tangent * h * 0.2 - normal * h * 0.7);
            head.closeSubpath();
            scene_.addPath(arc, QPen(spinColour.darker(140), r * 0.08, Qt::SolidLine, Qt::RoundCap))
                ->setToolTip(disc->toolTip());
            scene_.addPath(head, Qt::NoPen, QBrush(spinColour.darker(140)));
        } else {
            QPen cross(QColor(200, 30, 30), r * 0.1, Qt::SolidLine, Qt::RoundCap);
            const double k = r * 0.6;
            scene_.addLine(QLineF(c + QPointF(-k, -k), c + QPointF(k, k)), cross);
            scene_.addLine(QLineF(c + QPointF(-k, k), c + QPointF(k, -k)), cross);
        }

        auto* label = scene_.addSimpleText(QStringLiteral("M%1").arg(i + 1), font);
        label->setBrush(QColor(20, 20, 20));
        label->setData(kLabelRole, i);
        // A lower rotor's number sits on its ring, in the gap its spin arrow leaves.
        const double gapDeg = rotor.spin == Spin::CCW ? 90 : 180, mid = (rr + r * ringScale(levels[i] - 1)) / 2;
        const QPointF at = levels[i] > 0 ? c + QPointF(mid * std::cos(gapDeg * std::numbers::pi / 180),
                                                       -mid * std::sin(gapDeg * std::numbers::pi / 180))
                                         : c;
        label->setPos(at - label->boundingRect().center());
        QString sub = QString::fromLatin1(spinName(rotor.spin));
        if (failed)
            sub = tr("failed");
        else if (rotor.capacity < 1)
            sub += QStringLiteral(" %1 %").arg(rotor.capacity * 100, 0, 'g', 3);
        auto* subLabel = scene_.addSimpleText(sub, small);
        subLabel->setBrush(failed ? QColor(170, 20, 20) : QColor(40, 40, 40));
        subLabel->setData(kLabelRole, i);
        subLabel->setPos(c + QPointF(-subLabel->boundingRect().width() / 2, rr + r * 0.05));
        obstacles.push_back(label->sceneBoundingRect());
        obstacles.push_back(subLabel->sceneBoundingRect());
    }

    // Body axes: x forward (up), y left (left), from the hub inside the innermost rotor ring, each
    // arrow stopping short of the rotors' discs and texts and its label at the first place beside it
    // (at the tip, beyond it, then further back; right/left or above/below) that overlaps nothing, not
    // even an arm (the hexacopter's "x forward" sat on the front rotor's "failed", then on M3's arm). Where the ring
    // leaves no such room (a small quadrotor's tags nearly touch the hub), the pair goes to a free corner of the view.
    double innermost = 1e9;
    for (const Rotor& rotor : a.rotors) innermost = std::min(innermost, rotor.position_m.head<2>().norm());
    if (a.rotors.empty()) innermost = 0.2;
    const double h = r * 0.25;  // arrow head length
    const double extent = fitExtent_m() * ppm;
    const QRectF shown(-extent, -extent, 2 * extent, 2 * extent);  // always in view (fitAirframe)
    struct Axis {
        QPointF direction;
        QColor colour;
        QString text;
        double length = 0;
        QRectF shaft, label;
    };
    struct AxesLayout {
        QPointF origin;
        Axis axes[2];
        double overlap = 0;
    };
    const QFontMetricsF metrics(small);
    auto overlapOf = [&](const QRectF& box, const std::vector<QRectF>& taken) {
        const double m = r * 0.05;  // a little air between texts
        const QRectF padded = box.adjusted(-m, -m, m, m);
        double area = 0;
        for (const QRectF& o : taken)
            if (padded.intersects(o)) {
                const QRectF i = padded.intersected(o);
                area += std::max(1e-9, i.width() * i.height());
            }
        if (!shown.contains(box)) area += 1e9;  // out of view
        return area;
    };
    // How much of the arms (drawn r * 0.12 wide) runs through a box: the clipped length of each arm's
    // centre line in the box widened by half the pen (Liang-Barsky), times the pen's width.
    const std::vector<QLineF> armLines = arms();
    auto armsIn = [&](const QRectF& box) {
        const QRectF b = box.adjusted(-r * 0.06, -r * 0.06, r * 0.06, r * 0.06);
        double area = 0;
        for (const QLineF& arm : armLines) {
            const QPointF d = arm.p2() - arm.p1();
            double t0 = 0, t1 = 1;
            const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
            const double q[4] = {arm.p1().x() - b.left(), b.right() - arm.p1().x(), arm.p1().y() - b.top(),
                                 b.bottom() - arm.p1().y()};
            bool outside = false;
            for (int k = 0; k < 4 && !outside; ++k) {
                if (p[k] == 0) {
                    outside = q[k] < 0;
                } else if (p[k] < 0) {
                    t0 = std::max(t0, q[k] / p[k]);
                } else {
                    t1 = std::min(t1, q[k] / p[k]);
                }
            }
            if (!outside && t1 > t0) area += (t1 - t0) * std::hypot(d.x(), d.y()) * r * 0.12;
        }
        return area;
    };
    auto layoutAt = [&](QPointF origin, double start, double defaultLength, double minLength) {
        AxesLayout out;
        out.origin = origin;
        out.axes[0] = {QPointF(0, -1), QColor(200, 40, 40), tr("x forward")};
        out.axes[1] = {QPointF(-1, 0), QColor(30, 140, 30), tr("y left")};
        std::vector<QRectF> taken = obstacles;
        const QRectF hub(-r * 0.5, -r * 0.5, r, r);  // the arrows start at its edge; texts keep off it
        for (Axis& axis : out.axes) {
            const QPointF d = axis.direction, side(d.y() * h * 0.6, d.x() * h * 0.6);
            auto shaftBox = [&](double length) {
                return QRectF(origin + d * start + side, origin + d * (length + h * 0.6) - side).normalized();
            };
            double length = defaultLength;
            while (length > minLength && overlapOf(shaftBox(length), taken) > 0) length *= 0.95;
            axis.length = std::max(length, minLength);
            axis.shaft = shaftBox(axis.length);
            out.overlap += overlapOf(axis.shaft, taken);
            taken.push_back(axis.shaft);
            const QSizeF size(metrics.horizontalAdvance(axis.text) + 1, metrics.height());
            const bool vertical = std::abs(d.y()) > std::abs(d.x());
            std::vector<QPointF> candidates;  // top-left corners
            for (double f : {1.0, 0.85, 0.7, 0.55, 0.4}) {
                const QPointF at = origin + d * (axis.length * f);
                if (vertical) {
                    const double y = at.y() - size.height() * 0.5;
                    candidates.push_back({at.x() + r * 0.25, y});
                    candidates.push_back({at.x() - r * 0.25 - size.width(), y});
                } else {
                    const double x = at.x() - (f == 1.0 ? 0.0 : size.width() * 0.5);
                    candidates.push_back({x, at.y() - r * 0.25 - size.height()});
                    candidates.push_back({x, at.y() + r * 0.25});
                }
                if (f == 1.0) {  // beyond the tip, centred on the shaft (between two arms, they part there)
                    const QPointF beyond = at + d * (h * 0.6 + r * 0.12);
                    candidates.push_back(vertical ? QPointF(beyond.x() - size.width() / 2,
                                                            d.y() < 0 ? beyond.y() - size.height() : beyond.y())
                                                  : QPointF(d.x() < 0 ? beyond.x() - size.width() : beyond.x(),
                                                            beyond.y() - size.height() / 2));
                }
            }
            double best = -1;
            for (const QPointF& c : candidates) {
                const QRectF onHub = QRectF(c, size).intersected(hub);
                const double area = overlapOf(QRectF(c, size), taken) +
                                    (onHub.isEmpty() ? 0.0 : onHub.width() * onHub.height()) + armsIn(QRectF(c, size));
                if (best < 0 || area < best) {
                    best = area;
                    axis.label = QRectF(c, size);
                }
                if (area == 0) break;
            }
            out.overlap += best;
            taken.push_back(axis.label);
        }
        return out;
    };
    AxesLayout axes = layoutAt(QPointF(0, 0), r * 0.5, std::max(0.6 * r, 0.75 * (innermost * ppm - r)), 0.6 * r);
    if (axes.overlap > 0) {
        // The corners, bottom-right first (the scale bar is at the bottom-left, the title top-left).
        const double inset = r * 0.3;
        for (QPointF corner : {QPointF(extent - inset, extent - inset), QPointF(extent - inset, -extent + 2.2 * r),
                               QPointF(-extent + 2.2 * r, extent - 2.0 * inset)}) {
            // (the boxes of the two shafts start clear of their common origin)
            const AxesLayout candidate = layoutAt(corner, r * 0.3, 1.2 * r, 0.6 * r);
            if (candidate.overlap < axes.overlap) axes = candidate;
            if (axes.overlap == 0) break;
        }
    }
    for (const Axis& axis : axes.axes) {
        const QPointF d = axis.direction, n(-d.y(), d.x());
        const QPointF from = axes.origin;
        const QPointF to = axes.origin + d * axis.length;
        scene_.addLine(QLineF(from, to - d * h * 0.5), QPen(axis.colour, r * 0.07));
        QPainterPath head;
        head.moveTo(to + d * h * 0.6);
        head.lineTo(to - d * h * 0.6 + n * h * 0.6);
        head.lineTo(to - d * h * 0.6 - n * h * 0.6);
        head.closeSubpath();
        scene_.addPath(head, Qt::NoPen, QBrush(axis.colour));
        auto* t = scene_.addSimpleText(axis.text, small);
        t->setBrush(axis.colour.darker(120));
        t->setData(kLabelRole, -1);
        t->setPos(axis.label.topLeft());
    }
    viewport()->update();
}

double RotorLayoutView::fitExtent_m() const {
    const Airframe& a = document_->airframe();
    const std::vector<int> levels = coaxialLevels(a);
    const double r = displayRadius_m();
    double extent = 0.1 + 1.6 * r;
    for (int i = 0; i < a.rotorCount(); ++i)  // the disc (a lower rotor's ring) and its tag below
        extent = std::max(
            extent, a.rotors[i].position_m.head<2>().lpNorm<Eigen::Infinity>() + r * (ringScale(levels[i]) + 0.6));
    if (preview_)
        for (const Rotor& p : preview_->rotors)
            extent = std::max(extent, p.position_m.head<2>().lpNorm<Eigen::Infinity>() + 1.6 * r);
    return extent;
}

std::vector<RotorLayoutView::HeaderLine> RotorLayoutView::headerLines() const {
    const QFontMetrics fm(QApplication::font());
    const int x0 = 10, width = std::max(40, viewport()->width() - 2 * x0);
    std::vector<HeaderLine> out;
    auto add = [&](const QString& text, const QColor& colour) {
        const QString shown = fm.elidedText(text, Qt::ElideRight, width);
        const int top = 4 + static_cast<int>(out.size()) * (fm.height() + 2);
        out.push_back({shown, QRect(x0, top, fm.horizontalAdvance(shown), fm.height()), colour});
    };
    add(tr("Top view (x forward, y left) ·"), QColor(30, 30, 30));  // the spin legend follows on this line
    if (preview_) add(tr("Dashed: the optimised geometry (not applied)"), QColor(130, 40, 190));
    if (!document_->currentFault().faults.empty())
        add(tr("Fault case %1: crossed rotors failed")
                .arg(studio::faultCaseName(document_->currentFault(), document_->airframe())),
            QColor(170, 20, 20));
    return out;
}

void RotorLayoutView::fitAirframe() {
    const double extent = fitExtent_m() * kPixelsPerMetre;
    const QRectF box(-extent, -extent, 2 * extent, 2 * extent);
    scene_.setSceneRect(box.adjusted(-extent * 4, -extent * 4, extent * 4, extent * 4));
    // Below the texts at the top: drawn over the airframe, the fault caption ran across a rotor.
    const std::vector<HeaderLine> header = headerLines();
    const int top = header.back().box.bottom() + 4;
    const QRect vp = viewport()->rect();
    const double scale =
        std::max(1e-6, std::min((vp.width() - 4) / box.width(), (vp.height() - top - 4) / box.height()));
    setTransform(QTransform::fromScale(scale, scale));
    centerOn(box.center() - QPointF(0, top / 2.0 / scale));
}

void RotorLayoutView::resizeEvent(QResizeEvent* e) {
    QGraphicsView::resizeEvent(e);
    fitAirframe();
}

void RotorLayoutView::drawBackground(QPainter* painter, const QRectF& rect) {
    painter->fillRect(rect, QColor(250, 250, 247));
    // Light polar grid every 0.1 m and 30 degrees, matching the snapping grid's spirit.
    QPen grid(QColor(225, 225, 220), 0);
    painter->setPen(grid);
    const double maxR = std::hypot(std::max(std::abs(rect.left()), std::abs(rect.right())),
                                   std::max(std::abs(rect.top()), std::abs(rect.bottom())));
    for (double rr = 0.1 * kPixelsPerMetre; rr < maxR; rr += 0.1 * kPixelsPerMetre)
        painter->drawEllipse(QPointF(0, 0), rr, rr);
    for (int k = 0; k < 12; ++k) {
        const double ang = k * std::numbers::pi / 6;
        painter->drawLine(QPointF(0, 0), QPointF(maxR * std::sin(ang), -maxR * std::cos(ang)));
    }
}

void RotorLayoutView::setPreview(const std::optional<Airframe>& preview) {
    preview_ = preview;
    fitAirframe();
    viewport()->update();
}

void RotorLayoutView::drawForeground(QPainter* painter, const QRectF&) {
    if (preview_) {
        // In scene coordinates: dashed discs and arms; the axis lean, half a disc radius per 15 deg.
        const double r = displayRadius_m() * kPixelsPerMetre;
        QPen dashed(QColor(130, 40, 190), 2, Qt::DashLine);
        dashed.setCosmetic(true);
        QPen lean(QColor(130, 40, 190), 3);
        lean.setCosmetic(true);
        painter->save();
        painter->setBrush(Qt::NoBrush);
        for (const Rotor& rotor : preview_->rotors) {
            const QPointF c = sceneFromBody(rotor.position_m);
            painter->setPen(dashed);
            painter->drawLine(QPointF(0, 0), c);
            painter->drawEllipse(c, r, r);
            const Eigen::Vector3d u = rotor.axis.normalized();
            if (u.head<2>().norm() > 1e-9) {
                const double lean_deg = std::acos(std::clamp(u.z(), -1.0, 1.0)) * 180 / std::numbers::pi;
                const Eigen::Vector2d h = u.head<2>().normalized();
                const double length_m = 0.5 * displayRadius_m() * lean_deg / 15;
                painter->setPen(lean);
                painter->drawLine(c, sceneFromBody(rotor.position_m + length_m * Eigen::Vector3d(h.x(), h.y(), 0)));
            }
        }
        painter->restore();
    }
    // Metre scale in viewport coordinates: the longest 1-2-5 length under 30 % of the width.
    painter->save();
    painter->resetTransform();
    const double pxPerMetre = kPixelsPerMetre * transform().m11();
    double length = 1;
    for (double candidate : {1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01})
        if (candidate * pxPerMetre <= viewport()->width() * 0.3) {
            length = candidate;
            break;
        }
    const double px = length * pxPerMetre;
    const QPointF origin(16, viewport()->height() - 18);
    painter->setPen(QPen(QColor(30, 30, 30), 2));
    painter->drawLine(origin, origin + QPointF(px, 0));
    painter->drawLine(origin + QPointF(0, -5), origin + QPointF(0, 5));
    painter->drawLine(origin + QPointF(px, -5), origin + QPointF(px, 5));
    QFont f = QApplication::font();
    painter->setFont(f);
    painter->drawText(origin + QPointF(0, -8), QStringLiteral("%1 m").arg(length));
    const QFontMetrics fm(f);
    const std::vector<HeaderLine> header = headerLines();
    for (const HeaderLine& line : header) {
        painter->setPen(line.colour);
        painter->drawText(line.box.left(), line.box.top() + fm.ascent(), line.text);
    }
    const int y0 = header.front().box.top() + fm.ascent();
    int x = header.front().box.right() + 7;
    painter->setPen(style::cwColour());
    painter->drawText(x, y0, tr("● CW (N)"));
    x += fm.horizontalAdvance(tr("● CW (N)")) + 10;
    painter->setPen(style::ccwColour());
    painter->drawText(x, y0, tr("● CCW (P)"));
    painter->restore();
}

std::vector<RotorLayoutView::PaintedLabel> RotorLayoutView::paintedLabels() const {
    std::vector<PaintedLabel> out;
    for (QGraphicsItem* item : scene_.items(Qt::AscendingOrder)) {
        const QVariant rotor = item->data(kLabelRole);
        if (!rotor.isValid()) continue;
        const auto* text = static_cast<const QGraphicsSimpleTextItem*>(item);
        out.push_back({text->text(), text->sceneBoundingRect(), rotor.toInt()});
    }
    return out;
}

std::vector<QLineF> RotorLayoutView::arms() const {
    std::vector<QLineF> out;
    for (const Rotor& rotor : document_->airframe().rotors)
        out.emplace_back(QPointF(0, 0), sceneFromBody(rotor.position_m));
    return out;
}

std::vector<QRectF> RotorLayoutView::rotorDiscs() const {
    std::vector<QRectF> out;
    const Airframe& a = document_->airframe();
    const std::vector<int> levels = coaxialLevels(a);
    for (int i = 0; i < a.rotorCount(); ++i) {
        const double r = displayRadius_m() * kPixelsPerMetre * ringScale(levels[i]);
        const QPointF c = sceneFromBody(a.rotors[i].position_m);
        out.emplace_back(c.x() - r, c.y() - r, 2 * r, 2 * r);
    }
    return out;
}

QPoint RotorLayoutView::viewPositionOfRotor(int rotor) const {
    return mapFromScene(sceneFromBody(document_->airframe().rotors.at(rotor).position_m));
}

int RotorLayoutView::rotorAt(const QPoint& viewPos) const {
    const QPointF s = mapToScene(viewPos);
    const double r = displayRadius_m() * kPixelsPerMetre;
    int best = -1;
    double bestDistance = 0, bestRadius = 0;
    const Airframe& a = document_->airframe();
    const std::vector<int> levels = coaxialLevels(a);
    for (int i = 0; i < a.rotorCount(); ++i) {
        const QPointF c = sceneFromBody(a.rotors[i].position_m);
        const double dist = std::hypot(c.x() - s.x(), c.y() - s.y()), radius = r * ringScale(levels[i]);
        // The nearest disc; within a stack, the innermost disc under the point (the upper rotor).
        if (dist <= radius && (best < 0 || dist < bestDistance - 1e-9 ||
                               (std::abs(dist - bestDistance) <= 1e-9 && radius < bestRadius))) {
            bestDistance = dist;
            bestRadius = radius;
            best = i;
        }
    }
    return best;
}

Eigen::Vector2d RotorLayoutView::snapped(const Eigen::Vector2d& p) const {
    if (!snapping_) return p;
    double radius = p.norm();
    double angle = std::atan2(p.x(), p.y());  // the paper's angle: from +y towards +x
    radius = std::round(radius / radiusStep_m) * radiusStep_m;
    const double step = angleStep_deg * std::numbers::pi / 180;
    angle = std::round(angle / step) * step;
    return {radius * std::sin(angle), radius * std::cos(angle)};
}

void RotorLayoutView::mousePressEvent(QMouseEvent* e) {
    if (e->button() != Qt::LeftButton) {
        QGraphicsView::mousePressEvent(e);
        return;
    }
    const int rotor = rotorAt(e->position().toPoint());
    setSelectedRotor(rotor);
    dragRotor_ = rotor;
    dragMoved_ = false;
    pressPos_ = e->position().toPoint();
    if (rotor >= 0) dragId_ = document_->newDragId();
    e->accept();
}

void RotorLayoutView::mouseMoveEvent(QMouseEvent* e) {
    if (dragRotor_ < 0 || !(e->buttons() & Qt::LeftButton)) {
        QGraphicsView::mouseMoveEvent(e);
        return;
    }
    if (!dragMoved_ && (e->position().toPoint() - pressPos_).manhattanLength() < QApplication::startDragDistance())
        return;
    dragMoved_ = true;
    const Eigen::Vector2d p = snapped(bodyFromScene(mapToScene(e->position().toPoint())));
    Eigen::Vector3d position = document_->airframe().rotors.at(dragRotor_).position_m;
    position.x() = p.x();
    position.y() = p.y();
    document_->moveRotor(dragRotor_, position, dragId_);
    e->accept();
}

void RotorLayoutView::mouseReleaseEvent(QMouseEvent* e) {
    if (e->button() == Qt::LeftButton && dragRotor_ >= 0) {
        dragRotor_ = -1;
        if (dragMoved_) fitAirframe();
        e->accept();
        return;
    }
    QGraphicsView::mouseReleaseEvent(e);
}

void RotorLayoutView::mouseDoubleClickEvent(QMouseEvent* e) {
    const int rotor = rotorAt(e->position().toPoint());
    if (rotor >= 0 && e->button() == Qt::LeftButton) {
        document_->flipSpin(rotor);
        e->accept();
        return;
    }
    QGraphicsView::mouseDoubleClickEvent(e);
}

void RotorLayoutView::askCapacity(int rotor) {
    bool ok = false;
    const double percent = QInputDialog::getDouble(
        this, tr("Rotor capacity"), tr("Remaining capacity θ of M%1 [%] (0 = failed, 100 = healthy):").arg(rotor + 1),
        document_->airframe().rotors.at(rotor).capacity * 100, 0, 100, 1, &ok);
    if (ok) document_->setRotorCapacity(rotor, percent / 100);
}

void RotorLayoutView::contextMenuEvent(QContextMenuEvent* e) {
    const int rotor = rotorAt(e->pos());
    const Eigen::Vector2d at = bodyFromScene(mapToScene(e->pos()));
    QMenu menu(this);
    if (rotor >= 0) {
        setSelectedRotor(rotor);
        const Rotor& r = document_->airframe().rotors.at(rotor);
        menu.addSection(tr("Rotor M%1").arg(rotor + 1));
        menu.addAction(tr("Flip spin to %1").arg(r.spin == Spin::CW ? tr("CCW (P)") : tr("CW (N)")), this,
                       [this, rotor] { document_->flipSpin(rotor); });
        if (r.capacity > 0)
            menu.addAction(tr("Fail rotor (capacity 0 %)"), this,
                           [this, rotor] { document_->setRotorCapacity(rotor, 0); });
        if (r.capacity < 1)
            menu.addAction(tr("Restore rotor (capacity 100 %)"), this,
                           [this, rotor] { document_->setRotorCapacity(rotor, 1); });
        menu.addAction(tr("Set partial capacity…"), this, [this, rotor] { askCapacity(rotor); });
        menu.addSeparator();
        menu.addAction(tr("Remove rotor"), this, [this, rotor] { document_->removeRotor(rotor); });
    }
    menu.addAction(tr("Add rotor here (x = %1 m, y = %2 m)").arg(at.x(), 0, 'f', 3).arg(at.y(), 0, 'f', 3), this,
                   [this, at] {
                       const Airframe& a = document_->airframe();
                       Rotor r = a.rotors.empty() ? Rotor{} : a.rotors.back();
                       const Eigen::Vector2d p = snapped(at);
                       r.position_m = {p.x(), p.y(), r.position_m.z()};
                       r.capacity = 1;
                       r.coaxialEfficiency = 1;  // a new rotor runs in free air
                       if (!a.rotors.empty()) r.spin = a.rotors.back().spin == Spin::CW ? Spin::CCW : Spin::CW;
                       document_->addRotor(r);
                   });
    QAction* snap = menu.addAction(tr("Snap to grid (%1 m, %2°)").arg(radiusStep_m).arg(angleStep_deg));
    snap->setCheckable(true);
    snap->setChecked(snapping_);
    connect(snap, &QAction::toggled, this, [this](bool on) { snapping_ = on; });
    menu.exec(e->globalPos());
}

}  // namespace mavrisk::widgets
