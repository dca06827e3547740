// The GUI entry point: a QApplication and the main window (everything else lives in widgets/).
#include "app/studio.h"

#include <QApplication>
#include <QDir>
#include <QIcon>
#include <QSurfaceFormat>
#include <QTimer>
#include <cstdio>

#include "core/errors.h"
#include "core/faults.h"
#include "widgets/document.h"
#include "widgets/main_window.h"

namespace mavrisk {

namespace {

// Screenshot mode (MAVRISK_SCREENSHOT_DIR=dir [MAVRISK_SCREENSHOT_FAULT=1,2]
// [MAVRISK_SCREENSHOT_PREFIX=name-]): once the analysis
// is up to date, select the fault, let the views redraw, write the PNGs and quit. Used to make the
// README's screenshots with the program itself under Xvfb.
void scheduleScreenshots(widgets::MainWindow& window, const QString& directory, const QString& faultSpec,
                         const QString& prefix) {
    auto* doc = window.document();
    auto* state = new int(0);  // 0 waiting for analysis, 1 fault chosen, 2 done
    auto step = [&window, doc, directory, faultSpec, prefix, state] {
        if (*state == 2 || !doc->analysisIsCurrent()) return;
        if (*state == 0 && !faultSpec.isEmpty()) {
            *state = 1;
            try {
                doc->setCurrentFault(parseFaultSpec(faultSpec.toStdString(), doc->airframe().rotorCount()));
            } catch (const Error& e) {
                std::fprintf(stderr, "mavrisk: %s\n", e.what());
            }
            return;  // wait for the fault's sections
        }
        *state = 2;
        QTimer::singleShot(500, &window, [&window, directory, prefix] {
            for (const QString& f : window.saveScreenshots(directory, prefix)) std::printf("wrote %s\n", qPrintable(f));
            QApplication::quit();
        });
    };
    QObject::connect(doc, &widgets::Document::sectionsUpdated, &window, step);
    QObject::connect(doc, &widgets::Document::faultTableUpdated, &window, step);
}

}  // namespace

int runStudio(int argc, char** argv, const char* projectsDir) {
    // VTK needs a core-profile context; set it before any GL widget exists.
    QSurfaceFormat format = QSurfaceFormat::defaultFormat();
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    format.setStencilBufferSize(8);
    QSurfaceFormat::setDefaultFormat(format);
    QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);

    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MAV Risk Studio"));
    QApplication::setApplicationName(QStringLiteral("mavrisk"));
    QApplication::setApplicationDisplayName(QStringLiteral("MAV Risk Studio"));
    QApplication::setApplicationVersion(QStringLiteral(MAVRISK_VERSION));
    QApplication::setWindowIcon(QIcon(QStringLiteral(":/icons/mavrisk.svg")));
    QApplication::setDesktopFileName(QStringLiteral("mavrisk"));

    widgets::MainWindow window(QString::fromLocal8Bit(projectsDir));
    // A bad FILE shows the loader's message (non-modal) and the studio opens the default project;
    // a missing bundled file (unusual install) falls back to the built-in preset.
    const bool opened = argc >= 2 && window.openProject(QString::fromLocal8Bit(argv[1]));
    if (!opened && !window.openProject(window.defaultProjectPath()))
        window.newFromPreset(QStringLiteral("octo-ppnnppnn"));
    const QString screenshotDir = qEnvironmentVariable("MAVRISK_SCREENSHOT_DIR");
    if (!screenshotDir.isEmpty())
        scheduleScreenshots(window, QDir(screenshotDir).absolutePath(),
                            qEnvironmentVariable("MAVRISK_SCREENSHOT_FAULT"),
                            qEnvironmentVariable("MAVRISK_SCREENSHOT_PREFIX"));
    window.show();
    if (!screenshotDir.isEmpty()) {
        window.resize(1600, 1000);  // same framing on every machine, whatever the saved layout
        QTimer::singleShot(0, &window, &widgets::MainWindow::resetLayout);
    }
    return app.exec();
}

}  // namespace mavrisk
