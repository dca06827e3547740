#pragma once
// Undo commands. Every edit of a project stores the whole state before and after: projects are
// small (at most 24 rotors), and snapshots make undo restore the state bit for bit whatever the
// edit was. Commands with the same non-zero merge key (one drag gesture) merge into one.
#include <QUndoCommand>

#include "core/project/contingency_settings.h"
#include "core/project/project.h"

namespace mavrisk::studio {

class Document;

class ProjectEditCommand : public QUndoCommand {
public:
    static constexpr int kMergeableId = 0x4d52;  // "MR": drags of rotors

    ProjectEditCommand(Document* document, Project before, Project after, const QString& text, int mergeKey = 0);

    void undo() override;
    void redo() override;
    int id() const override { return mergeKey_ ? kMergeableId : -1; }
    bool mergeWith(const QUndoCommand* other) override;

    const Project& before() const { return before_; }
    const Project& after() const { return after_; }

private:
    Document* document_;
    Project before_, after_;
    int mergeKey_;
};

// The Simulation dock's contingency choice: document state outside the project file, undone with
// the project's edits in one history.
class ContingencyChoiceCommand : public QUndoCommand {
public:
    ContingencyChoiceCommand(Document* document, ContingencyMode before, ContingencyMode after, const QString& text);
    void undo() override;
    void redo() override;

private:
    Document* document_;
    ContingencyMode before_, after_;
};

}  // namespace mavrisk::studio
