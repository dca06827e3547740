#include "studio/commands.h"

#include "studio/document.h"

namespace mavrisk::studio {

ProjectEditCommand::ProjectEditCommand(Document* document, Project before, Project after, const QString& text,
                                       int mergeKey)
    : QUndoCommand(text),
      document_(document),
      before_(std::move(before)),
      after_(std::move(after)),
      mergeKey_(mergeKey) {}

void ProjectEditCommand::undo() { document_->applyProjectState(before_); }
void ProjectEditCommand::redo() { document_->applyProjectState(after_); }

bool ProjectEditCommand::mergeWith(const QUndoCommand* other) {
    const auto* next = dynamic_cast<const ProjectEditCommand*>(other);
    if (!next || next->mergeKey_ != mergeKey_ || mergeKey_ == 0) return false;
    after_ = next->after_;  // one drag = first "before", last "after"
    return true;
}

ContingencyChoiceCommand::ContingencyChoiceCommand(Document* document, ContingencyMode before, ContingencyMode after,
                                                   const QString& text)
    : QUndoCommand(text), document_(document), before_(before), after_(after) {}

void ContingencyChoiceCommand::undo() { document_->applySimulationContingency(before_); }
void ContingencyChoiceCommand::redo() { document_->applySimulationContingency(after_); }

}  // namespace mavrisk::studio
