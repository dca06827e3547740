#include "widgets/planner_panel.h"

#include "widgets/document.h"

namespace mavrisk::widgets {

PlannerPanel::PlannerPanel(Document* document, QWidget* parent) : QWidget(parent), document_(document) {}

}  // namespace mavrisk::widgets
