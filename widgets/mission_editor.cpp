#include "widgets/mission_editor.h"

#include "widgets/document.h"

namespace mavrisk::widgets {

MissionEditor::MissionEditor(Document* document, QWidget* parent) : QWidget(parent), document_(document) {}

}  // namespace mavrisk::widgets
