// Installable: `cmake --install` into a temporary prefix, then the installed binary runs
// `paper-check`, `report` and the studio (a start that draws its views and quits) from a working
// folder outside both trees, and the installed binary names neither the source nor the build tree
// (so it reads nothing from them: the paper's tables are compiled in, the sample projects and
// docs are installed under the prefix).
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QProcessEnvironment>
#include <QTemporaryDir>
#include <QTest>
#include "tests/requirements.h"
#include "tests/test_paths.h"

using namespace test_paths;

namespace {

struct Run {
    int code = -1;
    QString out, err;
};

Run run(const QString& program, const QStringList& args, const QString& workDir,
        const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment(), int timeout_ms = 300000) {
    QProcess p;
    p.setWorkingDirectory(workDir);
    p.setProcessEnvironment(env);
    p.start(program, args);
    Run r;
    if (!p.waitForFinished(timeout_ms)) {
        p.kill();
        p.waitForFinished();
        r.err = QStringLiteral("timed out");
        return r;
    }
    r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    r.out = QString::fromUtf8(p.readAllStandardOutput());
    r.err = QString::fromUtf8(p.readAllStandardError());
    return r;
}

}  // namespace

class TestInstall : public QObject {
    Q_OBJECT
    QTemporaryDir prefix_, work_;
    QString mavrisk_;

private slots:
    void installsIntoATemporaryPrefix() {
        QVERIFY(prefix_.isValid() && work_.isValid());
        const Run r = run(QStringLiteral(MAVRISK_CMAKE_COMMAND),
                          {QStringLiteral("--install"), buildTreeDir(), QStringLiteral("--prefix"), prefix_.path()},
                          work_.path());
        QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
        mavrisk_ = QDir(prefix_.path()).filePath(QStringLiteral("bin/mavrisk"));
        QVERIFY(QFile::exists(mavrisk_));
        for (const char* f : {"share/mavrisk/projects/octo-ppnnppnn.json", "share/doc/mavrisk/paper-errata.md",
                              "share/doc/mavrisk/DESIGN.md", "share/applications/mavrisk.desktop"})
            QVERIFY2(QFile::exists(QDir(prefix_.path()).filePath(QLatin1String(f))), f);
    }

    void installedBinaryNamesNoTree() {
        QFile bin(mavrisk_);
        QVERIFY(bin.open(QIODevice::ReadOnly));
        const QByteArray bytes = bin.readAll();
        QVERIFY(bytes.size() > 100000);
        QVERIFY2(!bytes.contains(sourceTreeFile("/").toUtf8()), "the binary names the source tree");
        QVERIFY2(!bytes.contains((buildTreeDir() + "/").toUtf8()), "the binary names the build tree");
    }

    void paperCheckRuns() {
        const Run r =
            run(mavrisk_, {QStringLiteral("paper-check"), QStringLiteral("--json"), QStringLiteral("-")}, work_.path());
        QVERIFY2(r.code == 0, qPrintable(r.err));
        // The built-in copy of the paper's Tables 1-7, every cell compared: 621 of 730 match.
        const QJsonArray tables = QJsonDocument::fromJson(r.out.toUtf8()).object()[QStringLiteral("tables")].toArray();
        QCOMPARE(tables.size(), 7);
        int cells = 0, matching = 0;
        for (const QJsonValue& t : tables) {
            cells += t.toObject()[QStringLiteral("cells")].toInt();
            matching += t.toObject()[QStringLiteral("matching")].toInt();
        }
        QCOMPARE(cells, 730);
        QCOMPARE(matching, 621);
    }

    void reportRuns() {
        const QString html = QDir(work_.path()).filePath(QStringLiteral("octo.html"));
        const Run r = run(mavrisk_,
                          {QStringLiteral("report"),
                           QDir(prefix_.path()).filePath(QStringLiteral("share/mavrisk/projects/octo-ppnnppnn.json")),
                           QStringLiteral("-o"), html, QStringLiteral("--no-plan")},
                          work_.path());
        QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
        QFile f(html);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QString text = QString::fromUtf8(f.readAll());
        // The paper comparison reads the built-in tables.
        QVERIFY2(text.contains(QStringLiteral("printed cells for this airframe match")), qPrintable(text.left(400)));
    }

    void studioStartsDrawsAndQuits() {
        MAVRISK_SKIP_WITHOUT(!qEnvironmentVariableIsEmpty("DISPLAY"),
                             "the studio's VTK views need X (run the suite under xvfb-run)");
        const QString shots = QDir(work_.path()).filePath(QStringLiteral("shots"));
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("MAVRISK_SCREENSHOT_DIR"), shots);
        env.insert(QStringLiteral("HOME"), work_.path());  // no saved layout of the user's
        env.remove(QStringLiteral("QT_QPA_PLATFORM"));
        const Run r = run(mavrisk_, {}, work_.path(), env);
        QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
        // It opened the installed default project and drew its views.
        const QStringList pngs = QDir(shots).entryList({QStringLiteral("*.png")});
        QVERIFY2(pngs.size() >= 3, qPrintable(pngs.join(' ') + r.err));
    }
};

QTEST_GUILESS_MAIN(TestInstall)
#include "test_install.moc"
