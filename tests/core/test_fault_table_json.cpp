// The streamed fault table (faultTableToJsonText, written by `analyze --json`) against the tree's
// dump (faultTableToJson): every sample project and the tilted fixtures, orders 1 to 3, both wrench
// models, at the CLI's indent and others. The bytes are the same except a number whose dump() text
// is not the shortest round trip (grisu2 misses a few): there the streamed one is shorter, or as short
// and at least as close, and both read back as the same double.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/analysis/controllability.h"
#include "core/analysis/exports.h"
#include "core/analysis/faults.h"
#include "core/project/project.h"
#include "tests/cli_runner.h"
#include "tests/test_paths.h"

using namespace mavrisk;

namespace {

bool numberChar(char c) { return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e'; }

// Empty when `streamed` is `reference` up to numbers as above; else where they part. `numbers`
// counts the numbers written differently.
std::string compareTexts(const std::string& streamed, const std::string& reference, int& numbers) {
    std::size_t i = 0, j = 0;
    while (i < streamed.size() && j < reference.size()) {
        if (streamed[i] == reference[j]) {
            ++i, ++j;
            continue;
        }
        // Back to the start of the number both are in (the same bytes so far).
        std::size_t start = 0;
        while (i - start > 0 && numberChar(streamed[i - start - 1])) ++start;
        const std::size_t a = i - start, b = j - start;
        std::size_t aEnd = a, bEnd = b;
        while (aEnd < streamed.size() && numberChar(streamed[aEnd])) ++aEnd;
        while (bEnd < reference.size() && numberChar(reference[bEnd])) ++bEnd;
        const std::string ours = streamed.substr(a, aEnd - a), theirs = reference.substr(b, bEnd - b);
        const std::string where = "at byte " + std::to_string(a) + ": '" + ours + "' against '" + theirs + "'";
        if (ours == theirs || ours.find_first_of("0123456789") == std::string::npos ||
            theirs.find_first_of("0123456789") == std::string::npos)
            return "not a number " + where;
        char* endA = nullptr;
        char* endB = nullptr;
        const double x = std::strtod(ours.c_str(), &endA), y = std::strtod(theirs.c_str(), &endB);
        if (*endA || *endB || x != y) return "different numbers " + where;
        const long double exact = x;
        const bool closer = std::fabs(std::strtold(ours.c_str(), nullptr) - exact) <=
                            std::fabs(std::strtold(theirs.c_str(), nullptr) - exact);
        if (ours.size() > theirs.size() || (ours.size() == theirs.size() && !closer))
            return "not the shorter or closer number " + where;
        ++numbers;
        i = aEnd;
        j = bEnd;
    }
    if (i != streamed.size() || j != reference.size()) return "different lengths";
    return {};
}

std::vector<std::string> inputFiles() {
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(test_paths::sourceTreePath("/projects")))
        if (entry.path().extension() == ".json") files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    for (const char* fixture : {"hexa-cant30.json", "quad-tilt10.json"})
        files.push_back(test_paths::sourceTreePath("/tests/core/data/wrench6d/") + fixture);
    return files;
}

}  // namespace

class TestFaultTableJson : public QObject {
    Q_OBJECT
private slots:
    void streamedTableIsTheTreesDump_data() {
        QTest::addColumn<QString>("file");
        QTest::addColumn<int>("maxOrder");
        QTest::addColumn<bool>("sixD");
        const std::vector<std::string> files = inputFiles();
        QVERIFY(files.size() >= 9);  // the seven sample projects and the two tilted frames
        for (const std::string& f : files)
            for (int order = 1; order <= 3; ++order)
                for (bool sixD : {false, true}) {
                    const QString name = QString::fromStdString(std::filesystem::path(f).stem().string()) +
                                         QString(" order %1 %2").arg(order).arg(sixD ? "6d" : "4d");
                    QTest::newRow(qPrintable(name)) << QString::fromStdString(f) << order << sixD;
                }
    }
    void streamedTableIsTheTreesDump() {
        QFETCH(QString, file);
        QFETCH(int, maxOrder);
        QFETCH(bool, sixD);
        const Project project = loadProject(file.toStdString());
        ControllabilitySettings settings;
        settings.wrench = sixD ? WrenchModel::Full6D : WrenchModel::Planar4D;
        const FaultTable table =
            analyzeFaultTable(project.airframe, enumerateFaultCases(project.airframe.rotorCount(), maxOrder), settings);
        const nlohmann::json tree = faultTableToJson(project.airframe, table, settings);
        if (sixD) QVERIFY(tree.contains("wrench_space"));
        for (int indent : {2, 1, -1}) {  // the CLI's, the report's, compact
            const std::string streamed = faultTableToJsonText(project.airframe, table, settings, indent);
            int numbers = 0;
            const std::string difference = compareTexts(streamed, tree.dump(indent) + "\n", numbers);
            QVERIFY2(difference.empty(),
                     qPrintable(QString("indent %1: ").arg(indent) + QString::fromStdString(difference)));
            QVERIFY(numbers <= 4);  // grisu2's misses are rare
            if (numbers) qInfo("indent %d: %d number(s) shorter or closer than dump()'s", indent, numbers);
        }
    }

    // The comparison itself lets only the shorter or closer spelling of the same double through.
    void comparisonRefusesOtherDifferences() {
        int numbers = 0;
        QCOMPARE(compareTexts("[5.329070518200751e-15]", "[5.3290705182007514e-15]", numbers), std::string());
        QCOMPARE(numbers, 1);
        QVERIFY(!compareTexts("[5.3290705182007514e-15]", "[5.329070518200751e-15]", numbers).empty());
        QVERIFY(!compareTexts("[1.5]", "[1.25]", numbers).empty());
        QVERIFY(!compareTexts("{\"a\": 1}", "{\"b\": 1}", numbers).empty());
        QVERIFY(!compareTexts("[1, 2]", "[1, 2, 3]", numbers).empty());
        QVERIFY(!compareTexts("[10]", "[1]", numbers).empty());
    }

    // The tilted frames carry the fields the planar ones lack.
    void tiltedFramesWriteTheirLateralForces() {
        const Project project = loadProject(test_paths::sourceTreePath("/tests/core/data/wrench6d/quad-tilt10.json"));
        const FaultTable table = analyzeFaultTable(project.airframe, enumerateFaultCases(4, 1));
        const std::string text = faultTableToJsonText(project.airframe, table, {});
        QVERIFY(text.find("\"neglected_lateral_force\": {") != std::string::npos);
        QVERIFY(text.find("\"tilted_axes\": true") != std::string::npos);
    }

    // What `analyze --json -` prints is the streamed table.
    void cliWritesTheStreamedTable() {
        const QString file = test_paths::sourceTreeFile("/projects/octo-ppnnppnn.json");
        const test_cli::Run r = test_cli::runCli({"analyze", file, "--max-order", "3", "--json", "-"});
        QCOMPARE(r.exitCode, 0);
        const Project project = loadProject(file.toStdString());
        const FaultTable table = analyzeFaultTable(project.airframe, enumerateFaultCases(8, 3));
        QCOMPARE(r.out.toStdString(), faultTableToJsonText(project.airframe, table, {}, 2));
        int numbers = 0;
        QCOMPARE(
            compareTexts(r.out.toStdString(), faultTableToJson(project.airframe, table, {}).dump(2) + "\n", numbers),
            std::string());
    }
};

QTEST_GUILESS_MAIN(TestFaultTableJson)
#include "test_fault_table_json.moc"
