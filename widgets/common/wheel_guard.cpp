#include "widgets/common/wheel_guard.h"

#include <QAbstractScrollArea>
#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QEvent>
#include <QScrollBar>
#include <QWheelEvent>

namespace mavrisk::widgets {

namespace {
bool isValueWidget(const QObject* o) {
    return qobject_cast<const QAbstractSpinBox*>(o) || qobject_cast<const QComboBox*>(o);
}
bool canScroll(const QAbstractScrollArea* area) {
    const QScrollBar* v = area->verticalScrollBar();
    return v && v->isEnabled() && v->maximum() > v->minimum();
}
bool insideScrollArea(const QWidget* w) {
    for (const QWidget* p = w->parentWidget(); p; p = p->parentWidget())
        if (qobject_cast<const QAbstractScrollArea*>(p)) return true;
    return false;
}
}  // namespace

void WheelGuard::install() {
    static WheelGuard* guard = nullptr;
    if (guard || !qApp) return;
    guard = new WheelGuard(qApp);
    qApp->installEventFilter(guard);
}

bool WheelGuard::eventFilter(QObject* watched, QEvent* event) {
    if (event->type() == QEvent::Polish && isValueWidget(watched)) {
        // The default (wheel focus) would take the focus on the first wheel step and edit on the next.
        auto* w = static_cast<QWidget*>(watched);
        if (w->focusPolicy() == Qt::WheelFocus) w->setFocusPolicy(Qt::StrongFocus);
        return false;
    }
    if (event->type() != QEvent::Wheel) return false;
    if (isValueWidget(watched) && !static_cast<QWidget*>(watched)->hasFocus()) {
        // Ignored and filtered: QApplication passes the wheel on to the parents (the scrolled page).
        event->ignore();
        return true;
    }
    // A view's viewport ignores the wheel at the end of its range and QApplication hands it to the
    // view itself (which does nothing with it) on its way to the page around: stop it there.
    if (auto* area = qobject_cast<QAbstractScrollArea*>(watched); area && canScroll(area) && insideScrollArea(area)) {
        event->accept();
        return true;
    }
    return false;
}

}  // namespace mavrisk::widgets
