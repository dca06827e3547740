#pragma once
// Mission editor: waypoint table, generators, mission time and bounds.
#include <QWidget>

namespace mavrisk::widgets {

class Document;

class MissionEditor : public QWidget {
    Q_OBJECT
public:
    explicit MissionEditor(Document* document, QWidget* parent = nullptr);

private:
    Document* document_;
};

}  // namespace mavrisk::widgets
