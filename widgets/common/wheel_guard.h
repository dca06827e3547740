#pragma once
// The mouse wheel scrolls what is under the pointer and never edits by accident: a spin box or combo
// box takes the wheel only once it has the keyboard focus (clicked or tabbed into), else the wheel
// scrolls the page around it; a scrollable list or table inside a scrolled page keeps the wheel at its
// ends instead of passing it on to the page (which moved the page's toolbar out of view).
#include <QObject>

namespace mavrisk::widgets {

class WheelGuard : public QObject {
public:
    using QObject::QObject;
    // One guard for the whole application, installed on first call (the main window calls it).
    static void install();

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;
};

}  // namespace mavrisk::widgets
