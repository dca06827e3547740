#include "widgets/common/welcome_panel.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace mavrisk::widgets {

WelcomePanel::WelcomePanel(QWidget* parent) : QFrame(parent) {
    setObjectName("welcomePanel");
    setStyleSheet("#welcomePanel { background: #eef4fb; border: 1px solid #a8c4e0; }");
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(8, 4, 8, 4);
    auto* text = new QLabel(
        tr("<b>Welcome to MAV Risk Studio.</b> It shows which rotor faults a multirotor survives, plans missions "
           "that stay flyable after a fault, and flies them in simulation. On this project, try: "
           "<b>1</b> click a row of the fault matrix (every view shows that fault); "
           "<b>2</b> press F7, then <i>Run comparison</i> in the Planners dock (the paper's planners "
           "and their fault-readiness maps); "
           "<b>3</b> in the Simulation dock, fly a plan with a rotor failing mid-mission. "
           "The user guide (F1) explains every view."));
    text->setObjectName("welcomeText");
    text->setWordWrap(true);
    text->setTextFormat(Qt::RichText);
    layout->addWidget(text, 1);
    auto* buttons = new QVBoxLayout;
    auto* guide = new QPushButton(tr("User guide"));
    guide->setObjectName("welcomeGuide");
    auto* dismiss = new QPushButton(tr("Dismiss"));
    dismiss->setObjectName("welcomeDismiss");
    dismiss->setToolTip(tr("Hide this welcome; it does not come back"));
    buttons->addWidget(guide);
    buttons->addWidget(dismiss);
    layout->addLayout(buttons);
    connect(guide, &QPushButton::clicked, this, &WelcomePanel::userGuideRequested);
    connect(dismiss, &QPushButton::clicked, this, [this] {
        hide();
        emit dismissed();
    });
}

}  // namespace mavrisk::widgets
