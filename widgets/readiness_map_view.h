#pragma once
// Fault-readiness map: time along x, fault along y, each planner's signed margin to each fault's admissible set.
#include <QWidget>

namespace mavrisk::widgets {

class Document;

class ReadinessMapView : public QWidget {
    Q_OBJECT
public:
    explicit ReadinessMapView(Document* document, QWidget* parent = nullptr);

private:
    Document* document_;
};

}  // namespace mavrisk::widgets
