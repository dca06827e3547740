#pragma once
// The 2D hover section of the admissible set (Figs. 7-9): T = m g, tau_z = 0, coordinates
// (tau_x, tau_y), healthy polygon outlined and the current fault's polygon filled, the hover point
// (0, 0) marked. Drawn with QPainter (no GL), equal scale on both axes.
#include <QWidget>

namespace mavrisk::widgets {

class Document;

class HoverSectionView : public QWidget {
    Q_OBJECT
public:
    explicit HoverSectionView(Document* document, QWidget* parent = nullptr);
    QSize sizeHint() const override { return {420, 420}; }
    QSize minimumSizeHint() const override { return {220, 220}; }

protected:
    void paintEvent(QPaintEvent* e) override;

private:
    Document* document_;
};

}  // namespace mavrisk::widgets
