// The GUI entry point: a QApplication and the main window (everything else lives in widgets/).
#include "app/studio.h"

#include "app/process_memory.h"

#include <QApplication>
#include <QIcon>
#include <QMessageBox>
#include <QSurfaceFormat>
#include <QTimer>
#include <cstdio>
#include <exception>

#include "app/main_window.h"

namespace mavrisk {

namespace {

// The last line of defence: an exception escaping an event handler or a slot (a load, a job's
// result) is shown as a message instead of terminating the studio with unsaved work.
class StudioApplication : public QApplication {
public:
    using QApplication::QApplication;
    bool notify(QObject* receiver, QEvent* event) override {
        try {
            return QApplication::notify(receiver, event);
        } catch (const std::exception& e) {
            report(QString::fromStdString(e.what()));
        } catch (...) {
            report(QStringLiteral("unknown error"));
        }
        return false;
    }

private:
    void report(const QString& what) {
        std::fprintf(stderr, "mavrisk: %s\n", qPrintable(what));
        QTimer::singleShot(0, this, [what] {
            auto* box = new QMessageBox(QMessageBox::Critical, QStringLiteral("MAV Risk Studio"),
                                        QStringLiteral("An operation failed and was abandoned; the project is "
                                                       "unchanged and can be saved.\n\n%1")
                                            .arg(what),
                                        QMessageBox::Ok, QApplication::activeWindow());
            box->setAttribute(Qt::WA_DeleteOnClose);
            box->open();
        });
    }
};

}  // namespace

int runStudio(int argc, char** argv, const char* projectsDir, const StudioHooks& hooks) {
    app::keepFreedMemoryForReuse();  // also for drivers other than mavrisk-studio
    // VTK needs a core-profile context; set it before any GL widget exists.
    QSurfaceFormat format = QSurfaceFormat::defaultFormat();
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    format.setStencilBufferSize(8);
    QSurfaceFormat::setDefaultFormat(format);
    QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);

    StudioApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MAV Risk Studio"));
    QApplication::setApplicationName(QStringLiteral("mavrisk"));
    QApplication::setApplicationDisplayName(QStringLiteral("MAV Risk Studio"));
    QApplication::setApplicationVersion(QStringLiteral(MAVRISK_VERSION));
    QApplication::setWindowIcon(QIcon(QStringLiteral(":/icons/mavrisk.svg")));
    QApplication::setDesktopFileName(QStringLiteral("mavrisk"));

    app::MainWindow window(QString::fromLocal8Bit(projectsDir));
    // A bad FILE shows the loader's message (non-modal) and the studio opens an untitled project
    // from the bundled template (never the sample file itself: Save asks where to write).
    const bool opened = argc >= 2 && window.openProject(QString::fromLocal8Bit(argv[1]));
    if (!opened) window.newFromTemplate();
    if (hooks.offerRecovery) {
        if (hooks.beforeRecovery) hooks.beforeRecovery(window);
        window.offerRecovery();
    }
    if (hooks.beforeShow)
        if (const std::optional<int> code = hooks.beforeShow(window)) return *code;
    window.show();
    if (hooks.afterShow) hooks.afterShow(window);
    return app.exec();
}

}  // namespace mavrisk
