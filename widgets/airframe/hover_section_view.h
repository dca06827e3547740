#pragma once
// The 2D hover section of the admissible set (Figs. 7-9): T = m g, tau_z = 0, coordinates
// (tau_x, tau_y), healthy polygon outlined and the current fault's polygon filled, the hover point
// (0, 0) marked. Drawn with QPainter (no GL), equal scale on both axes.
#include <QRectF>
#include <QString>
#include <QWidget>
#include <vector>

namespace mavrisk::studio {
class Document;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

class HoverSectionView : public QWidget {
    Q_OBJECT
public:
    explicit HoverSectionView(studio::Document* document, QWidget* parent = nullptr);
    QSize sizeHint() const override { return {420, 420}; }
    QSize minimumSizeHint() const override { return {220, 220}; }

    // Of the last paint, in widget pixels: the plot's square, and the box and text of the note in
    // words (weak directions or least authority; empty when there is none).
    QRectF plotRect() const { return plotRect_; }
    QRectF noteRect() const { return noteRect_; }
    QString noteText() const { return noteText_; }  // as drawn (cut to the lines that fit; all in the tooltip)
    std::vector<QRectF> legendRects() const { return legendRects_; }        // each entry, swatch and text
    std::vector<QRectF> tickLabelRects() const { return tickLabelRects_; }  // the axes' tick labels

protected:
    void paintEvent(QPaintEvent* e) override;

private:
    studio::Document* document_;
    QRectF plotRect_, noteRect_;
    QString noteText_;
    std::vector<QRectF> legendRects_, tickLabelRects_;
    QString baseToolTip_;
};

}  // namespace mavrisk::widgets
