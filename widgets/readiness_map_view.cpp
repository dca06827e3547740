#include "widgets/readiness_map_view.h"

#include "widgets/document.h"

namespace mavrisk::widgets {

ReadinessMapView::ReadinessMapView(Document* document, QWidget* parent) : QWidget(parent), document_(document) {}

}  // namespace mavrisk::widgets
