#pragma once
// Simulation panel: closed-loop flight of the selected plan with fault events, in the background, with plots.
#include <QWidget>

namespace mavrisk::widgets {

class Document;

class SimulationPanel : public QWidget {
    Q_OBJECT
public:
    explicit SimulationPanel(Document* document, QWidget* parent = nullptr);

private:
    Document* document_;
};

}  // namespace mavrisk::widgets
