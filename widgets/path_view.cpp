#include "widgets/path_view.h"

#include "widgets/document.h"

namespace mavrisk::widgets {

PathView::PathView(Document* document, QWidget* parent) : QWidget(parent), document_(document) {}

}  // namespace mavrisk::widgets
