#pragma once
// The first-run welcome: what the studio does, three things to try on the bundled project and where
// the user guide is. Dismissed once, it stays away (the main window remembers it).
#include <QFrame>

namespace mavrisk::widgets {

class WelcomePanel : public QFrame {
    Q_OBJECT
public:
    explicit WelcomePanel(QWidget* parent = nullptr);

signals:
    void userGuideRequested();
    void dismissed();
};

}  // namespace mavrisk::widgets
