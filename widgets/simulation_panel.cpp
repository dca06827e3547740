#include "widgets/simulation_panel.h"

#include "widgets/document.h"

namespace mavrisk::widgets {

SimulationPanel::SimulationPanel(Document* document, QWidget* parent) : QWidget(parent), document_(document) {}

}  // namespace mavrisk::widgets
