#pragma once
// Top view of the airframe (QGraphicsView): rotors with number, spin arrow and colour, arms, body
// axes and a metre scale. Drag a rotor to move it (one undo step per drag, optional snapping to a
// radius/angle grid); double-click flips its spin; the context menu fails/restores it, sets a
// partial capacity, removes it or adds a rotor. Rotors failed in the current fault case are drawn
// failed (grey, crossed).
#include <Eigen/Core>
#include <QColor>
#include <QGraphicsView>
#include <QLineF>
#include <QRect>
#include <QString>
#include <optional>
#include <vector>

#include "core/analysis/airframe.h"

namespace mavrisk::studio {
class Document;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

class RotorLayoutView : public QGraphicsView {
    Q_OBJECT
public:
    explicit RotorLayoutView(studio::Document* document, QWidget* parent = nullptr);

    // Scene units are pixels at zoom 1; body (x forward, y left) maps to screen up / left.
    static constexpr double kPixelsPerMetre = 1000.0;
    static QPointF sceneFromBody(const Eigen::Vector3d& p);
    static Eigen::Vector2d bodyFromScene(const QPointF& s);  // (x, y) in metres

    void setSnapping(bool on) { snapping_ = on; }
    bool snapping() const { return snapping_; }
    double radiusStep_m = 0.01;  // snap grid
    double angleStep_deg = 15.0;

    int selectedRotor() const { return selectedRotor_; }
    void setSelectedRotor(int rotor);
    // Widget coordinates of rotor `i` (for tests and tooltips).
    QPoint viewPositionOfRotor(int rotor) const;
    int rotorAt(const QPoint& viewPos) const;
    // Every text painted in the scene (rotor numbers, their "N"/"P"/"failed" tags, the body axes'
    // labels) with its box in scene coordinates; `rotor` is the rotor's index, -1 for an axis label.
    struct PaintedLabel {
        QString text;
        QRectF rect;
        int rotor = -1;
    };
    std::vector<PaintedLabel> paintedLabels() const;
    std::vector<QRectF> rotorDiscs() const;  // scene boxes of the rotors' discs
    std::vector<QLineF> arms() const;        // scene lines from the hub to each rotor's centre

    // Another layout drawn over the airframe for comparison (the geometry optimiser's optimum):
    // dashed discs and arms, each thrust axis' lean as a line; not editable. nullopt: none.
    void setPreview(const std::optional<Airframe>& preview);
    const std::optional<Airframe>& preview() const { return preview_; }

    // The texts drawn above the airframe (the title and legend, the preview's note, the fault
    // caption), with their boxes in viewport coordinates; the airframe is fitted in below them.
    struct HeaderLine {
        QString text;
        QRect box;
        QColor colour;
    };
    std::vector<HeaderLine> headerLines() const;

signals:
    void selectedRotorChanged(int rotor);  // -1: none

protected:
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void mouseDoubleClickEvent(QMouseEvent* e) override;
    void contextMenuEvent(QContextMenuEvent* e) override;
    void resizeEvent(QResizeEvent* e) override;
    void drawBackground(QPainter* painter, const QRectF& rect) override;
    void drawForeground(QPainter* painter, const QRectF& rect) override;

private:
    static constexpr int kLabelRole = 0;  // QGraphicsItem::data key of the texts: the rotor index, -1 axis
    void rebuild();
    void fitAirframe();
    Eigen::Vector2d snapped(const Eigen::Vector2d& p) const;
    double displayRadius_m() const;
    double fitExtent_m() const;  // half the side of the square always in view
    void askCapacity(int rotor);

    studio::Document* document_;
    QGraphicsScene scene_;
    int selectedRotor_ = -1;
    int dragRotor_ = -1, dragId_ = 0;
    QPoint pressPos_;
    bool dragMoved_ = false;
    bool snapping_ = false;
    QString lastRejection_;
    std::optional<Airframe> preview_;
};

}  // namespace mavrisk::widgets
