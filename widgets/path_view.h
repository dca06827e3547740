#pragma once
// 3D path view (VTK): waypoints, reference, each planner's trajectory, the vehicle at the chosen time, margin colouring, the simulated flight.
#include <QWidget>

namespace mavrisk::widgets {

class Document;

class PathView : public QWidget {
    Q_OBJECT
public:
    explicit PathView(Document* document, QWidget* parent = nullptr);

private:
    Document* document_;
};

}  // namespace mavrisk::widgets
