// The headless CLI: JSON/CSV fields, round trips through preset files, exit codes and messages.
#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include "tests/cli_runner.h"
#include "tests/test_paths.h"

using namespace test_paths;

using namespace Qt::StringLiterals;

namespace {

using test_cli::Run;
Run mavrisk(const QStringList& args) { return test_cli::runCli(args, {.timeout_ms = 120000}); }

QByteArray readFile(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray("<unreadable>");
}

QString project(const char* id) { return sourceTreeFile("/projects/") + id + ".json"; }

// Runs the CLI with `args` while reading what it writes into the FIFO (or, with `socket`, the
// Unix-domain socket) at `path`, and returns it.
QByteArray readThroughStream(const QByteArray& path, const QStringList& args, bool socket) {
    int listener = -1, fd = -1;
    if (socket) {
        listener = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
        sockaddr_un address{};
        address.sun_family = AF_UNIX;
        std::strncpy(address.sun_path, path.constData(), sizeof address.sun_path - 1);
        if (::bind(listener, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 ||
            ::listen(listener, 1) != 0)
            return "<no socket>";
        ::fcntl(listener, F_SETFL, O_NONBLOCK);
    } else {
        fd = ::open(path.constData(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
        if (fd < 0) return "<no fifo>";
    }
    QProcess p;
    p.start(cliExecutable(), args);
    QByteArray got;
    char buf[65536];
    for (bool finished = false;;) {
        if (socket && fd < 0) {
            fd = ::accept4(listener, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
            if (fd < 0 && finished) break;
        }
        const ssize_t n = fd >= 0 ? ::read(fd, buf, sizeof buf) : -1;
        if (n > 0) {
            got.append(buf, n);
            continue;
        }
        if (finished) break;
        finished = p.waitForFinished(20);
    }
    if (fd >= 0) ::close(fd);
    if (listener >= 0) ::close(listener);
    return p.exitCode() == 0 ? got : "<exit " + QByteArray::number(p.exitCode()) + ">" + p.readAllStandardError();
}

}  // namespace

class TestCli : public QObject {
    Q_OBJECT
private slots:
    void analyzeJsonHasTheDocumentedFields() {
        const Run r = mavrisk({"analyze", project("octo-ppnnppnn"), "--max-order", "3", "--json", "-"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject j = QJsonDocument::fromJson(r.out).object();
        QCOMPARE(j["airframe"].toObject()["rotors"].toInt(), 8);
        QCOMPARE(j["hover"].toObject()["u_ref"].toArray()[0].toDouble(), 1.8 * 9.81);
        QCOMPARE(j["actuation_matrix"].toArray().size(), 4);
        const QJsonArray cases = j["cases"].toArray();
        QCOMPARE(cases.size(), 93);
        QJsonObject m12;
        for (const auto& c : cases)
            if (c.toObject()["fault"].toString() == "M12") m12 = c.toObject();
        QCOMPARE(m12["failed"].toArray(), QJsonArray({1, 2}));
        QCOMPARE(m12["class"].toString(), u"stabilizable"_s);
        QCOMPARE(m12["paper_class"].toString(), u"stabilizable"_s);
        QVERIFY(m12["weak_directions"].isArray() && m12["weak_directions"].toArray().isEmpty());
        QCOMPARE(m12["e_p"].toArray().size(), 4);
        QCOMPARE(m12["e_p_yaw_free"].toArray().size(), 3);
        // eq. (31) sign: u_ref - A Omega*; the paper prints +0.13 (exact 0.1155) as A Omega - u.
        QVERIFY(std::abs(m12["e_p"].toArray()[3].toDouble() + 0.115469) < 1e-5);
        QCOMPARE(m12["capacity"].toArray()[0].toDouble(), 0.0);
        QVERIFY(m12["margin"].toDouble() < 0);
        QCOMPARE(m12["facets"].toInt(), 22);
        const QJsonArray summary = j["summary"].toArray();
        QCOMPARE(summary.size(), 4);
        QCOMPARE(summary[2].toObject()["stabilizable"].toInt(), 4);
        QCOMPARE(summary[2].toObject()["controllable"].toInt(), 24);
        QCOMPARE(summary[2].toObject()["marginal"].toInt(), 0);
        QCOMPARE(summary[2].toObject()["paper_controllable"].toInt(), 24);
        QCOMPARE(j["margin_tolerance"].toDouble(), 1e-9 * 1.8 * 9.81);
        QCOMPARE(j["weak_direction_axes"].toArray().size(), 4);
        QCOMPARE(summary[3].toObject()["cases"].toInt(), 56);
    }

    void analyzeSelectedFaultsAndCsv() {
        QTemporaryDir dir;
        const QString csv = dir.filePath("t.csv");
        const Run r =
            mavrisk({"analyze", project("octo-pnpnpnpn"), "--fault", "1,3", "--fault", "3:0.4", "--csv", csv});
        QCOMPARE(r.exitCode, 0);
        QFile f(csv);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
        QCOMPARE(lines.size(), 3);
        QVERIFY(lines[0].contains("e_tau_z [N m]"));
        QVERIFY(lines[0].startsWith("fault,order,failed,class,paper_class,"));
        QVERIFY(lines[0].endsWith(",weak_directions"));
        QVERIFY(lines[1].startsWith("M13,2,1 3,controllable,controllable,"));
        // The nearest facet of a controllable case, in words, last and quoted: rotors 1 (+y) and 3 (+x), both
        // CCW, are lost, so clockwise yaw, roll right side down and nose-up pitch are what is short.
        QVERIFY2(lines[1].endsWith("\"can add at most 0.0127 (N, N m mixed) along a combination of yaw torque "
                                   "clockwise (seen from above) (0.98), roll torque right side down (0.15), pitch "
                                   "torque nose up (0.15) and more thrust (0.02)\""),
                 qPrintable(lines[1]));
        QVERIFY(lines[2].startsWith("M3:40%,1,3,controllable,controllable,"));
    }

    void readableTableByDefault() {
        const Run r = mavrisk({"analyze", project("hexa-pnpnpn")});
        QCOMPARE(r.exitCode, 0);
        // The paper's 80 % / 40 % stay; its 3 controllable doubles (M14, M25, M36) are marginal.
        QVERIFY2(r.out.contains("order 2: 15 cases, 0 controllable (0.0 %), 3 marginal (20.0 %), 6 stabilizable "
                                "(40.0 %), 6 unstable (40.0 %); controllability lost in 80.0 %"),
                 r.out.constData());
        QVERIFY(r.out.contains("order 1: 6 cases, 0 controllable (0.0 %), 6 marginal (100.0 %)"));
        QVERIFY(r.out.contains("no interior"));
        QVERIFY(
            r.out.contains("weak: cannot add a combination of yaw torque clockwise (seen from above) (0.99) and "
                           "roll torque right side down (0.15)"));
    }

    void analyzeJsonMarginalCases() {
        // Hexa PNPNPN: every single fault is marginal (Du, Quan, Cai, arXiv 1307.0276), controllable for the paper.
        const Run r = mavrisk({"analyze", project("hexa-pnpnpn"), "--max-order", "1", "--json", "-"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject j = QJsonDocument::fromJson(r.out).object();
        const QJsonArray cases = j["cases"].toArray();
        QCOMPARE(cases.size(), 7);
        QCOMPARE(cases[0].toObject()["class"].toString(), u"controllable"_s);
        for (int i = 1; i <= 6; ++i) {
            const QJsonObject c = cases[i].toObject();
            QCOMPARE(c["class"].toString(), u"marginal"_s);
            QCOMPARE(c["paper_class"].toString(), u"controllable"_s);
            QVERIFY(std::abs(c["margin"].toDouble()) < 1e-12);
            const QJsonArray weak = c["weak_directions"].toArray();
            QCOMPARE(weak.size(), 1);
            const QJsonObject w = weak[0].toObject();
            QCOMPARE(w["kind"].toString(), u"facet"_s);
            QVERIFY(w["blocked"].toBool());
            QVERIFY(w["description"].toString().startsWith(u"cannot add a combination of yaw torque"_s));
            const QJsonArray n = w["normal"].toArray();
            QCOMPARE(n.size(), 4);
            QVERIFY(std::abs(n[0].toDouble()) < 1e-12);                      // no thrust part
            QVERIFY(std::abs(std::abs(n[3].toDouble()) - 0.988694) < 1e-6);  // mostly yaw
        }
        // M1: rotor 1 (+y, CCW) lost, so clockwise yaw with roll right side down cannot be added.
        const QJsonArray n1 = cases[1].toObject()["weak_directions"].toArray()[0].toObject()["normal"].toArray();
        QVERIFY(std::abs(n1[1].toDouble() - 0.149948) < 1e-6);
        QVERIFY(std::abs(n1[3].toDouble() + 0.988694) < 1e-6);
        const QJsonObject singles = j["summary"].toArray()[1].toObject();
        QCOMPARE(singles["controllable"].toInt(), 0);
        QCOMPARE(singles["marginal"].toInt(), 6);
        QCOMPARE(singles["paper_controllable"].toInt(), 6);
        QCOMPARE(singles["marginal_percent"].toDouble(), 100.0);
        QCOMPARE(singles["lost_controllability_percent"].toDouble(), 0.0);
    }

    void presetRoundTrip() {
        QTemporaryDir dir;
        const QString file = dir.filePath("q.json");
        QCOMPARE(mavrisk({"preset", "quad-pnpn", "-o", file}).exitCode, 0);
        const Run r = mavrisk({"analyze", file, "--max-order", "1", "--json", "-"});
        QCOMPARE(r.exitCode, 0);
        const QJsonArray cases = QJsonDocument::fromJson(r.out).object()["cases"].toArray();
        QCOMPARE(cases.size(), 5);
        for (int i = 1; i < 5; ++i) QCOMPARE(cases[i].toObject()["class"].toString(), u"stabilizable"_s);
        // Hover speed of the healthy quadcopter (Sec. 3.3.1).
        QVERIFY(std::abs(cases[0].toObject()["omega"].toArray()[0].toDouble() - 569.357) < 1e-3);
        const Run list = mavrisk({"preset", "--list"});
        QCOMPARE(list.exitCode, 0);
        QCOMPARE(list.out.count('\n'), 5);
    }

    void hullWritesMeshesAndAgreesWithCgal() {
        QTemporaryDir dir;
        const Run r = mavrisk({"hull", project("octo-ppnnppnn"), "--fault", "1", "--json", "-", "--obj",
                               dir.filePath("s.obj"), "--vtp", dir.filePath("s.vtp")});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject j = QJsonDocument::fromJson(r.out).object();
        QCOMPARE(j["set"].toObject()["facet_count"].toInt(), 40);
        QCOMPARE(j["cgal_check"].toObject()["distinct_facets"].toInt(), 40);
        QVERIFY(j["cgal_check"].toObject()["agrees"].toBool());
        QVERIFY(std::abs(j["hover"].toObject()["margin"].toDouble() - 0.1773) < 1e-4);
        QVERIFY(QFileInfo(dir.filePath("s.obj")).size() > 100);
        QVERIFY(QFileInfo(dir.filePath("s.vtp")).size() > 100);
        const Run hover = mavrisk({"hull", project("octo-pnpnpnpn"), "--section", "hover", "--json", "-"});
        const QJsonObject mesh = QJsonDocument::fromJson(hover.out).object()["section"].toObject()["mesh"].toObject();
        QCOMPARE(mesh["dimension"].toInt(), 2);
        QCOMPARE(mesh["axes"].toArray()[0].toString(), u"tau_x [N m]"_s);
    }

    void paperCheckReportsEveryTable() {
        const Run r = mavrisk({"paper-check"});
        QCOMPARE(r.exitCode, 0);
        for (int t = 1; t <= 7; ++t) QVERIFY(r.out.contains(QByteArray("Table ") + QByteArray::number(t) + ":"));
        QVERIFY(r.out.contains("M37=M38"));
        QVERIFY(r.out.contains("0.2025"));
        const Run j = mavrisk({"paper-check", "--json", "-"});
        QCOMPARE(QJsonDocument::fromJson(j.out).object()["tables"].toArray().size(), 7);
    }

    void badInputGivesOneClearLine_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<int>("exitCode");
        QTest::addColumn<QString>("message");
        QTest::newRow("missing file") << QStringList{"analyze", "/nonexistent/p.json"} << 1
                                      << "/nonexistent/p.json: cannot be opened";
        QTest::newRow("rotor out of range")
            << QStringList{"analyze", project("quad-pnpn"), "--fault", "5"} << 1 << "rotor 5 does not exist";
        QTest::newRow("order too high") << QStringList{"analyze", project("quad-pnpn"), "--max-order", "5"} << 1
                                        << "exceeds the rotor count 4";
        QTest::newRow("order not a number") << QStringList{"analyze", project("quad-pnpn"), "--max-order", "two"} << 2
                                            << "--max-order needs a whole number";
        QTest::newRow("unknown option") << QStringList{"analyze", project("quad-pnpn"), "--frobnicate"} << 2
                                        << "unknown option '--frobnicate'";
        QTest::newRow("no project") << QStringList{"analyze"} << 2 << "no project file given";
        QTest::newRow("unknown preset") << QStringList{"preset", "dodecacopter"} << 1
                                        << "'dodecacopter' is not a bundled airframe";
        QTest::newRow("bad section") << QStringList{"hull", project("quad-pnpn"), "--section", "tau_x=0"} << 2
                                     << "--section must be";
        QTest::newRow("unknown command") << QStringList{"analyse"} << 2 << "unknown command 'analyse'";
    }
    void badInputGivesOneClearLine() {
        QFETCH(QStringList, args);
        QFETCH(int, exitCode);
        QFETCH(QString, message);
        const Run r = mavrisk(args);
        QCOMPARE(r.exitCode, exitCode);
        QVERIFY2(QString::fromUtf8(r.err).contains(message), r.err.constData());
        QCOMPARE(r.err.count('\n'), 1);
        QVERIFY(r.out.isEmpty());
    }

    void badProjectFileNamesFileAndField() {
        QTemporaryDir dir;
        QFile f(dir.filePath("bad.json"));
        QVERIFY(f.open(QIODevice::WriteOnly));
        QFile src(project("octo-ppnnppnn"));
        QVERIFY(src.open(QIODevice::ReadOnly));
        QByteArray text = src.readAll().replace("\"mass\": 1.8", "\"mass\": -2");
        f.write(text);
        f.close();
        const Run r = mavrisk({"analyze", dir.filePath("bad.json")});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("bad.json: airframe.mass: must be positive, got -2"), r.err.constData());
        // A failed run never leaves a half-written output file.
        const Run r2 = mavrisk({"analyze", dir.filePath("bad.json"), "--json", dir.filePath("out.json")});
        QCOMPARE(r2.exitCode, 1);
        QVERIFY(!QFileInfo::exists(dir.filePath("out.json")));
    }

    // Output files (docs/cli.md): an output equal to an input is refused, the outputs of one command
    // are committed together or not at all, links and devices are refused.
    void outputEqualToTheInputIsRefused() {
        QTemporaryDir dir;
        const QString p = dir.filePath("p.json");
        QVERIFY(QFile::copy(project("quad-pnpn"), p));
        const QByteArray before = readFile(p);
        const Run r = mavrisk({"analyze", p, "--max-order", "1", "--json", p});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("--json: '" + p.toUtf8() + "' is an input of this command"), r.err.constData());
        QCOMPARE(readFile(p), before);
        // The same file under another name, and two outputs naming one file.
        const Run r2 = mavrisk({"analyze", p, "--max-order", "1", "--csv", dir.path() + "/./p.json"});
        QCOMPARE(r2.exitCode, 1);
        QCOMPARE(readFile(p), before);
        const Run r3 = mavrisk({"hull", p, "--json", dir.filePath("a"), "--obj", dir.filePath("a")});
        QCOMPARE(r3.exitCode, 1);
        QVERIFY2(r3.err.contains("--obj: '" + dir.filePath("a").toUtf8() + "' is also the file of --json"),
                 r3.err.constData());
        QVERIFY(!QFileInfo::exists(dir.filePath("a")));
    }

    void allOutputsOrNone() {
        QTemporaryDir dir;
        const QString json = dir.filePath("ok.json");
        const Run r = mavrisk({"analyze", project("quad-pnpn"), "--max-order", "1", "--json", json, "--csv",
                               "/nonexistent-folder/x.csv"});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("/nonexistent-folder/x.csv: the folder /nonexistent-folder does not exist"),
                 r.err.constData());
        QVERIFY(!QFileInfo::exists(json));
        QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot).size(), 0);
    }

    void linksAndFoldersAreRefused() {
        QTemporaryDir dir;
        const QString target = dir.filePath("target.json"), link = dir.filePath("link.json");
        {
            QFile f(target);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("keep\n");
        }
        QVERIFY(QFile::link(target, link));
        const Run r = mavrisk({"analyze", project("quad-pnpn"), "--max-order", "1", "--json", link});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("link.json: is a symbolic link"), r.err.constData());
        QVERIFY(QFileInfo(link).isSymLink());
        QCOMPARE(readFile(target), QByteArray("keep\n"));
        const Run folder = mavrisk({"analyze", project("quad-pnpn"), "--json", dir.path()});
        QCOMPARE(folder.exitCode, 1);
        QVERIFY2(folder.err.contains("is a folder"), folder.err.constData());
    }

    // Streams are written through: devices, descriptors the shell opened, FIFOs and sockets get
    // exactly what "-" prints; a run that fails writes nothing to them.
    void streamsAreWrittenThrough() {
        const QStringList analyze{"analyze", project("quad-pnpn"), "--max-order", "1"};
        const Run reference = mavrisk(analyze + QStringList{"--json", "-"});
        QCOMPARE(reference.exitCode, 0);
        QVERIFY(reference.out.startsWith("{"));

        if (!QFileInfo(QStringLiteral("/dev/null")).isFile()) {  // where /dev/null is still the device
            const Run null = mavrisk(analyze + QStringList{"--json", "/dev/null", "--csv", "/dev/null"});
            QCOMPARE(null.exitCode, 0);
            QCOMPARE(null.out, QByteArray());
        }
        const Run stdoutPath = mavrisk(analyze + QStringList{"--json", "/dev/stdout"});
        QCOMPARE(stdoutPath.exitCode, 0);
        QCOMPARE(stdoutPath.out, reference.out);

        QTemporaryDir dir;
        // A descriptor opened by the shell (as a redirection or process substitution hands over).
        const QString redirected = dir.filePath("fd3.json");
        const Run fd = test_cli::runProgram(
            QStringLiteral("/bin/sh"),
            QStringList{"-c", "exec 3>\"$1\"; shift; exec \"$@\" --json /dev/fd/3", "sh", redirected, cliExecutable()} +
                analyze);
        QCOMPARE(fd.exitCode, 0);
        QCOMPARE(readFile(redirected), reference.out);

        // A FIFO: the reader is open before the run, as a shell pipeline's would be.
        const QByteArray fifo = QFile::encodeName(dir.filePath("out.fifo"));
        QCOMPARE(::mkfifo(fifo.constData(), 0600), 0);
        QCOMPARE(readThroughStream(fifo, analyze + QStringList{"--json", QFile::decodeName(fifo)}, false),
                 reference.out);
        // A Unix-domain socket listening at the path.
        const QByteArray socketPath = QFile::encodeName(dir.filePath("out.sock"));
        QCOMPARE(readThroughStream(socketPath, analyze + QStringList{"--json", QFile::decodeName(socketPath)}, true),
                 reference.out);

        // A failing second output: nothing reaches the stream.
        const Run failed =
            mavrisk(analyze + QStringList{"--json", "/dev/stdout", "--csv", "/nonexistent-folder/x.csv"});
        QCOMPARE(failed.exitCode, 1);
        QCOMPARE(failed.out, QByteArray());
        // A symbolic link to a regular file is still refused (give the file it points to).
        const QString target = dir.filePath("t.json"), link = dir.filePath("l.json");
        QVERIFY(QFile(target).open(QIODevice::WriteOnly));
        QVERIFY(QFile::link(target, link));
        const Run linked = mavrisk(analyze + QStringList{"--json", link});
        QCOMPARE(linked.exitCode, 1);
        QVERIFY2(linked.err.contains("is a symbolic link"), linked.err.constData());
    }

    void planGoesToStandardOutput() {
        QTemporaryDir dir;
        const Run saved = mavrisk({"plan", project("quad-pnpn"), "--planner", "rip", "--save-results", "-"});
        QCOMPARE(saved.exitCode, 0);
        const QJsonDocument doc = QJsonDocument::fromJson(saved.out);
        QVERIFY2(doc.isObject(), saved.err.constData());
        QVERIFY(doc.object().contains("results"));
        const Run twice = mavrisk({"plan", project("quad-pnpn"), "--json", "-", "--save-results", "-"});
        QCOMPARE(twice.exitCode, 2);
        QVERIFY2(twice.err.contains("only one of --json, --csv and --save-results"), twice.err.constData());
    }

    // SIGTERM / SIGINT with every file staged (the test hook stops there): the old target stays,
    // no temporary file is left. A temporary file of a process that died is removed by the next write.
    void signalLeavesNoTemporaryFile_data() {
        QTest::addColumn<int>("sig");
        QTest::newRow("SIGTERM") << int(SIGTERM);
        QTest::newRow("SIGINT") << int(SIGINT);
    }
    void signalLeavesNoTemporaryFile() {
        QFETCH(int, sig);
        QTemporaryDir dir;
        const QString json = dir.filePath("out.json"), csv = dir.filePath("out.csv");
        {
            QFile f(json);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("old\n");
        }
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("MAVRISK_TEST_HOLD_BEFORE_COMMIT", "1");
        p.setProcessEnvironment(env);
        p.start(cliExecutable(), {"analyze", project("quad-pnpn"), "--max-order", "1", "--json", json, "--csv", csv});
        QVERIFY(p.waitForStarted());
        QByteArray err;
        QTRY_VERIFY_WITH_TIMEOUT((err += p.readAllStandardError()).contains("outputs staged"), 60000);
        const QStringList staged = QDir(dir.path()).entryList({".out.*.tmp-*"}, QDir::Files | QDir::Hidden);
        QCOMPARE(staged.size(), 2);
        ::kill(static_cast<pid_t>(p.processId()), sig);
        QVERIFY(p.waitForFinished(30000));
        QCOMPARE(p.exitStatus(), QProcess::CrashExit);  // ended by the signal, as the signal asks
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden), QStringList{"out.json"});
        QCOMPARE(readFile(json), QByteArray("old\n"));
    }

    // A signal or a kill between the first and the second rename of a commit (the test hook stops
    // there): the outputs end all new, never one new and one old. SIGTERM: the signal handler renames
    // the rest. SIGKILL: the commit journal left beside them lets the next run that writes into the
    // folder finish the renames.
    void killBetweenRenamesLeavesAllOldOrAllNew_data() {
        QTest::addColumn<int>("sig");
        QTest::newRow("SIGTERM") << int(SIGTERM);
        QTest::newRow("SIGKILL") << int(SIGKILL);
    }
    void killBetweenRenamesLeavesAllOldOrAllNew() {
        QFETCH(int, sig);
        QTemporaryDir dir, reference;
        const QStringList args = {"analyze", project("quad-pnpn"), "--max-order", "1"};
        const QString json = dir.filePath("out.json"), csv = dir.filePath("out.csv");
        const Run whole = mavrisk(
            args + QStringList{"--json", reference.filePath("out.json"), "--csv", reference.filePath("out.csv")});
        QCOMPARE(whole.exitCode, 0);
        for (const QString& f : {json, csv}) {
            QFile file(f);
            QVERIFY(file.open(QIODevice::WriteOnly));
            file.write("old\n");
        }
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("MAVRISK_TEST_HOLD_BETWEEN_RENAMES", "1");
        p.setProcessEnvironment(env);
        p.start(cliExecutable(), args + QStringList{"--json", json, "--csv", csv});
        QVERIFY(p.waitForStarted());
        QByteArray err;
        QTRY_VERIFY_WITH_TIMEOUT((err += p.readAllStandardError()).contains("one output renamed"), 60000);
        ::kill(static_cast<pid_t>(p.processId()), sig);
        QVERIFY(p.waitForFinished(30000));
        QCOMPARE(p.exitStatus(), QProcess::CrashExit);
        if (sig == SIGKILL) {
            // Half committed, with the journal that says so; any later write into the folder finishes it.
            QCOMPARE(QDir(dir.path()).entryList({".mavrisk-commit-*"}, QDir::Files | QDir::Hidden).size(), 1);
            QCOMPARE(mavrisk({"preset", "quad-pnpn", "-o", dir.filePath("other.json")}).exitCode, 0);
            QVERIFY(QFile::remove(dir.filePath("other.json")));
        }
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden), (QStringList{"out.csv", "out.json"}));
        QCOMPARE(readFile(json), readFile(reference.filePath("out.json")));
        QCOMPARE(readFile(csv), readFile(reference.filePath("out.csv")));
    }

    void staleTemporaryFileOfADeadProcessIsRemoved() {
        QTemporaryDir dir;
        QProcess ended;  // its PID names no live process once it has ended (unless reused at once)
        ended.start("/bin/true");
        QVERIFY(ended.waitForStarted());
        const qint64 deadPid = ended.processId();
        QVERIFY(ended.waitForFinished());
        const QString stale = dir.filePath(QStringLiteral(".out.json.tmp-%1-0").arg(deadPid));
        {
            QFile f(stale);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("{\"torn");
        }
        const Run r =
            mavrisk({"analyze", project("quad-pnpn"), "--max-order", "1", "--json", dir.filePath("out.json")});
        QCOMPARE(r.exitCode, 0);
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden), QStringList{"out.json"});
    }

    void helpAndVersion() {
        QCOMPARE(mavrisk({"--version"}).exitCode, 0);
        QVERIFY(mavrisk({"--help"}).out.contains("paper-check"));
        for (const char* c : {"analyze", "hull", "preset", "paper-check"}) {
            const Run r = mavrisk({c, "--help"});
            QCOMPARE(r.exitCode, 0);
            QVERIFY(r.out.startsWith("Usage: mavrisk"));
        }
    }
};

QTEST_GUILESS_MAIN(TestCli)
#include "test_cli.moc"
