// A campaign through a real Slurm cluster: a single-node cluster started on this machine
// (tests/campaign/local_slurm_cluster.sh: munged, slurmctld and slurmd with everything in a
// temporary folder), scripts/campaign-submit.sh with 4 shards through the real sbatch, the dependent
// merge job, and the result byte for byte the one-process run's. The daemons are stopped in any case.
#include <QtTest>

#include "tests/cli_runner.h"
#include "tests/requirements.h"
#include "tests/test_paths.h"

using namespace test_paths;
using test_cli::Run;

namespace {

const QString kScripts = sourceTreeFile("/scripts");
const QString kCluster = sourceTreeFile("/tests/campaign/local_slurm_cluster.sh");
const QString kModerate = sourceTreeFile("/projects/octo-moderate.json");

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray("<unreadable " + path.toUtf8() + ">");
}

bool installed(const char* program) {
    return !QStandardPaths::findExecutable(QString::fromLatin1(program)).isEmpty() ||
           !QStandardPaths::findExecutable(QString::fromLatin1(program), {QStringLiteral("/usr/sbin")}).isEmpty();
}

}  // namespace

class TestCampaignSlurm : public QObject {
    Q_OBJECT
    QTemporaryDir dir_;
    QString cluster_;  // the cluster's folder, set once it was started
    QProcessEnvironment env_;

    Run run(const QString& program, const QStringList& args, const QString& workingDirectory = {}) const {
        return test_cli::runProgram(program, args,
                                    {.environment = env_, .workingDirectory = workingDirectory, .timeout_ms = 240000});
    }
    // The state of job `id` in scontrol's words (PENDING, RUNNING, COMPLETED, FAILED, ...).
    QString jobState(const QString& id) const {
        const Run r = run(QStringLiteral("scontrol"), {"show", "job", id});
        const QRegularExpressionMatch m = QRegularExpression(QStringLiteral("JobState=(\\w+)")).match(r.outText());
        return m.hasMatch() ? m.captured(1) : QStringLiteral("unknown");
    }
    void stopCluster() {
        if (cluster_.isEmpty()) return;
        test_cli::runProgram(QStringLiteral("bash"), {kCluster, "stop", cluster_}, {.timeout_ms = 60000});
        cluster_.clear();
    }

public:
    ~TestCampaignSlurm() override { stopCluster(); }

private slots:
    void initTestCase() {
        MAVRISK_SKIP_WITHOUT(
            installed("sbatch") && installed("slurmctld") && installed("slurmd") && installed("munged"),
            "Slurm is not installed (Debian packages slurm-wlm and munge)");
        QVERIFY(dir_.isValid());
        env_ = QProcessEnvironment::systemEnvironment();
        env_.insert(QStringLiteral("PATH"), env_.value(QStringLiteral("PATH")) + QStringLiteral(":/usr/sbin"));
        const QString folder = dir_.filePath(QStringLiteral("cluster"));
        const Run started = run(QStringLiteral("bash"), {kCluster, "start", folder, "2"});
        cluster_ = folder;  // stopped in cleanup whatever the start did
        QVERIFY2(started.exitCode == 0,
                 qPrintable(started.errText() + readAll(folder + "/logs/slurmctld.log").right(2000) +
                            readAll(folder + "/logs/slurmd.log").right(2000)));
        env_.insert(QStringLiteral("SLURM_CONF"), folder + QStringLiteral("/slurm.conf"));
        env_.insert(QStringLiteral("MAVRISK"), cliExecutable());
    }

    void cleanupTestCase() { stopCluster(); }

    void submittedCampaignEqualsTheOneProcessRun() {
        const QString work = dir_.filePath(QStringLiteral("work"));
        QVERIFY(QDir().mkpath(work));
        const QString project = work + QStringLiteral("/moderate.json");
        const Run planned =
            run(cliExecutable(), {"plan", kModerate, "--modes", "M1,M3", "--time", "10", "--save-results", project});
        QVERIFY2(planned.exitCode == 0, planned.err.constData());
        const QStringList campaign = {"--planners", "RIP,RCP M3", "--times", "2"};
        const Run one = run(cliExecutable(), QStringList{"campaign", project} + campaign +
                                                 QStringList{"--json", work + "/one.json", "--csv", work + "/one.csv"});
        QVERIFY2(one.exitCode == 0, one.err.constData());

        const Run submitted =
            run(QStringLiteral("bash"),
                QStringList{kScripts + "/campaign-submit.sh", "4", project, work + "/parts"} + campaign, work);
        QVERIFY2(submitted.exitCode == 0, submitted.err.constData());
        // The script prints the job id of the merge, which depends on the array.
        const QString merge = submitted.outText().trimmed().section(';', 0, 0);
        QVERIFY2(!merge.isEmpty() && merge.toInt() > 0, submitted.out.constData());
        QString state;
        QTRY_VERIFY2_WITH_TIMEOUT(
            (state = jobState(merge)) == "COMPLETED" || state == "FAILED" || state == "CANCELLED" || state == "TIMEOUT",
            qPrintable("merge job " + merge + ": " + state), 180000);
        QVERIFY2(state == "COMPLETED", qPrintable("merge job " + merge + " ended " + state + "\n" +
                                                  readAll(cluster_ + "/logs/slurmd.log").right(3000)));
        // Every array task ran its shard (one part each) under sbatch, then the merge.
        for (int i = 0; i < 4; ++i) QVERIFY(QFile::exists(work + QString("/parts/part-%1.jsonl").arg(i)));
        QCOMPARE(readAll(work + "/parts/campaign.json"), readAll(work + "/one.json"));
        QCOMPARE(readAll(work + "/parts/campaign.csv"), readAll(work + "/one.csv"));
        // The array's tasks logged as the shard script's #SBATCH --output says (JOB_TASK).
        QCOMPARE(QDir(work).entryList({"mavrisk-campaign-*_*.log"}, QDir::Files).size(), 4);
        QCOMPARE(QDir(work).entryList({"mavrisk-campaign-merge-" + merge + ".log"}, QDir::Files).size(), 1);
    }

    void submitRefusesWhatTheClusterCannotRun() {
        // More shards than the cluster's array size admits (Slurm's default MaxArraySize is 1001).
        const Run tooMany =
            run(QStringLiteral("bash"), {kScripts + "/campaign-submit.sh", "5000", kModerate, dir_.filePath("never")});
        QCOMPARE(tooMany.exitCode, 1);
        QVERIFY2(tooMany.errText().contains("more than this cluster's MaxArraySize 1001 allows"),
                 tooMany.err.constData());
        QVERIFY(!QFile::exists(dir_.filePath("never")));
        // Without sbatch on PATH.
        QProcessEnvironment bare = env_;
        bare.insert(QStringLiteral("PATH"), QStringLiteral("/nonexistent"));
        const Run noSbatch = test_cli::runProgram(
            QStringLiteral("/bin/bash"), {kScripts + "/campaign-submit.sh", "2", kModerate, dir_.filePath("x")},
            {.environment = bare});
        QCOMPARE(noSbatch.exitCode, 1);
        QVERIFY2(noSbatch.errText().contains("sbatch is not on PATH"), noSbatch.err.constData());
    }
};

QTEST_GUILESS_MAIN(TestCampaignSlurm)
#include "test_campaign_slurm.moc"
