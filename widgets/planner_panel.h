#pragma once
// Planner comparison: fault modes of interest, design procedure (b)-(f) in the background, Tables 8-13.
#include <QWidget>

namespace mavrisk::widgets {

class Document;

class PlannerPanel : public QWidget {
    Q_OBJECT
public:
    explicit PlannerPanel(Document* document, QWidget* parent = nullptr);

private:
    Document* document_;
};

}  // namespace mavrisk::widgets
