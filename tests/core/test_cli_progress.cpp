// Progress of long command-line runs: the renderer's lines (log and terminal bar), the options that
// choose it, and that it never reaches standard output.
#include <QtTest>

#include <sstream>

#include "app/cli_progress.h"
#include "tests/cli_runner.h"
#include "tests/test_paths.h"

using namespace mavrisk;
using namespace mavrisk::cli;

class TestCliProgress : public QObject {
    Q_OBJECT
private slots:
    void logLinesCountRateAndTimeLeft() {
        std::ostringstream err;
        {
            StderrProgress p("mavrisk campaign", err, false, std::chrono::milliseconds(0));
            QTest::qWait(30);
            p.report(0.25, "RIP: flight 20 of 80");
            p.report(0.5, "flight 40 of 80");
        }
        const QStringList lines = QString::fromStdString(err.str()).split('\n', Qt::SkipEmptyParts);
        QCOMPARE(lines.size(), 2);
        QVERIFY2(lines[0].startsWith("mavrisk campaign  25 %  20/80 flights, "), qPrintable(lines[0]));
        QVERIFY2(lines[0].contains("/s  0:00 elapsed, about 0:00 left  RIP"), qPrintable(lines[0]));
        QVERIFY2(!lines[0].contains("of 80"), qPrintable(lines[0]));  // the count is said once
        QVERIFY2(lines[1].startsWith("mavrisk campaign  50 %  40/80 flights"), qPrintable(lines[1]));
        // The rate is items over elapsed time: 20 flights in at least 30 ms is at most ~667/s.
        const double rate = lines[0].section(", ", 1, 1).section("/s", 0, 0).toDouble();
        QVERIFY2(rate > 0 && rate <= 20 / 0.030, qPrintable(lines[0]));
    }

    void logLinesAreSpacedAndShortRunsSayNothing() {
        std::ostringstream err;
        {
            StderrProgress p("mavrisk plan", err, false, std::chrono::milliseconds(60000));
            for (int i = 0; i <= 100; ++i) p.report(i / 100.0, "(b) RIP");
        }
        QCOMPARE(err.str(), std::string());
    }

    void terminalBarRedrawsOneLineAndClearsIt() {
        std::ostringstream err;
        {
            StderrProgress p("mavrisk search", err, true, std::chrono::milliseconds(0));
            p.report(0.5, "layout 6 of 12");
        }
        const std::string s = err.str();
        QVERIFY2(s.rfind("\r\033[Kmavrisk search  50 % [############............]  6/12 layouts", 0) == 0, s.c_str());
        QVERIFY(s.find('\n') == std::string::npos);
        QVERIFY(s.size() > 8 && s.substr(s.size() - 4) == "\r\033[K");  // the bar is gone at the end
    }

    void optionsAreTakenOutOfTheArguments() {
        Args a{"P.json", "--progress", "--json", "-"};
        QCOMPARE(takeProgressMode(a), ProgressMode::Log);
        QCOMPARE(a, (Args{"P.json", "--json", "-"}));
        Args q{"--quiet", "P.json"};
        QCOMPARE(takeProgressMode(q), ProgressMode::Quiet);
        Args n{"P.json"};
        QCOMPARE(takeProgressMode(n), ProgressMode::Automatic);
        Args both{"--quiet", "--progress"};
        bool refused = false;
        try {
            takeProgressMode(both);
        } catch (const UsageError& e) {
            refused = e.message == "--progress and --quiet exclude each other";
        }
        QVERIFY(refused);
    }

    // The command: stdout is the same bytes with and without --progress; progress and its
    // refusal go to stderr.
    void progressNeverReachesStandardOutput() {
        const QString project = test_paths::sourceTreeFile("/projects/quad-pnpn.json");
        const auto run = [&](const QStringList& extra) {
            return test_cli::runCli(QStringList{"search", "--rotors", "6", "--json", "-"} + extra);
        };
        const test_cli::Run plain = run({}), logged = run({"--progress"}), quiet = run({"--quiet"});
        QCOMPARE(plain.exitCode, 0);
        QCOMPARE(logged.exitCode, 0);
        QCOMPARE(quiet.exitCode, 0);
        QCOMPARE(logged.out, plain.out);
        QCOMPARE(quiet.out, plain.out);
        QCOMPARE(quiet.err, QByteArray());
        const test_cli::Run both = test_cli::runCli({"analyze", project, "--quiet", "--progress"});
        QCOMPARE(both.exitCode, 2);
        QVERIFY2(both.err.contains("--progress and --quiet exclude each other"), both.err.constData());
    }
};

QTEST_GUILESS_MAIN(TestCliProgress)
#include "test_cli_progress.moc"
