// Names with quotes, brackets and control characters through every exporter, read back by the
// target's own parser: lua5.4 runs the ArduPilot script, sh parses the PX4 script, xmllint reads
// the XML text and comment helpers, and the imports read the files back.
#include <QtTest>
#include <fstream>

#include "core/exchange/ardupilot.h"
#include "core/exchange/px4.h"
#include "core/project/project.h"
#include "tests/requirements.h"
#include "tests/test_paths.h"

using namespace mavrisk;
using namespace mavrisk::exchange;

namespace {

// Everything a name can hold that a target's syntax cares about.
std::string awkwardName() {
    return std::string("quote\" apos' back\\slash ]] --[[ <tag a=\"1\"> &amp; \x01\x07\t\r\n\x1b[31m \xff\xfe -") +
           '\0' + "9 end-";
}

Airframe quadNamed(const std::string& name) {
    Airframe a = loadProject(test_paths::sourceTreePath("/projects/quad-pnpn.json")).airframe;
    a.name = name;
    return a;
}

struct Output {
    int exitCode = -1;
    QByteArray out, err;
};

Output run(const QString& program, const QStringList& args) {
    QProcess p;
    p.start(program, args);
    Output o;
    if (!p.waitForFinished(30000)) return o;
    o.exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    o.out = p.readAllStandardOutput();
    o.err = p.readAllStandardError();
    return o;
}

QString writeTemporary(QTemporaryDir& dir, const char* name, const std::string& text) {
    const QString path = dir.filePath(name);
    std::ofstream(path.toStdString(), std::ios::binary) << text;
    return path;
}

QByteArray hex(const std::string& s) { return QByteArray::fromStdString(s).toHex(); }

}  // namespace

class TestExchangeEscaping : public QObject {
    Q_OBJECT
private slots:
    void arduPilotScriptRunsInLuaAndKeepsTheName() {
        const QString lua = QStandardPaths::findExecutable("lua5.4");
        MAVRISK_SKIP_WITHOUT(!lua.isEmpty(), "needs lua5.4 (Debian package lua5.4)");
        QTemporaryDir dir;
        const std::string script = exportArdupilot(quadNamed(awkwardName()));
        const QString file = writeTemporary(dir, "frame.lua", script);
        // ArduPilot's scripting objects, as far as the script uses them; the frame string comes out in hex.
        const QString prelude =
            "local added = 0\n"
            "MotorsMatrix = {add_motor_raw = function(self, m, r, p, y, o) added = added + 1 end,\n"
            "                set_throttle_factor = function(self, m, t) end,\n"
            "                init = function(self, n) io.write('init ', n, ' added ', added, ';') return true end}\n"
            "motors = {set_frame_string = function(self, s)\n"
            "  io.write((s:gsub('.', function(c) return string.format('%02x', c:byte()) end))) end}\n";
        const Output o = run(lua, {"-e", prelude, file});
        QVERIFY2(o.exitCode == 0, o.err.constData());
        QCOMPARE(o.out, "init 4 added 4;" + hex(awkwardName()));
        // The import reads the same bytes back.
        QCOMPARE(importArdupilot(script, "frame.lua", ImportSettings{}).airframe.name, awkwardName());
    }

    void px4FilesKeepTheNameInOneCommentLine() {
        QTemporaryDir dir;
        const Airframe a = quadNamed(awkwardName());
        const std::string script = exportPx4(a, Px4Format::ParamScript);
        const Output o = run("/bin/sh", {"-n", writeTemporary(dir, "airframe.sh", script)});
        QVERIFY2(o.exitCode == 0, o.err.constData());
        const ImportResult fromScript = importPx4(script, "airframe.sh", ImportSettings{});
        QCOMPARE(fromScript.airframe.rotorCount(), 4);
        const std::string qgc = exportPx4(a, Px4Format::QgcParameterFile);
        // QGroundControl's reader: a line is a '#' comment or five tab-separated fields.
        std::istringstream lines(qgc);
        int parameters = 0;
        for (std::string line; std::getline(lines, line);) {
            QVERIFY2(line.find('\0') == std::string::npos && line.find('\r') == std::string::npos, line.c_str());
            if (line[0] == '#') continue;
            QCOMPARE(std::count(line.begin(), line.end(), '\t'), 4);
            ++parameters;
        }
        QCOMPARE(parameters, 2 + 4 * 8);  // CA_AIRFRAME, CA_ROTOR_COUNT and 8 per rotor
        QCOMPARE(importPx4(qgc, "airframe.params", ImportSettings{}).airframe.rotorCount(), 4);
        QVERIFY(qgc.find("# PX4 control-allocation geometry of '" + printableText(awkwardName()) + "'") !=
                std::string::npos);
    }

    void xmlTextAndCommentsAreReadByXmllint() {
        const QString xmllint = QStandardPaths::findExecutable("xmllint");
        MAVRISK_SKIP_WITHOUT(!xmllint.isEmpty(), "needs xmllint (Debian package libxml2-utils)");
        QTemporaryDir dir;
        const std::string doc = "<?xml version=\"1.0\"?>\n<!-- model of '" + xmlCommentText(awkwardName()) +
                                "'-->\n<model name=\"" + xmlText(awkwardName()) + "\"><n>" + xmlText(awkwardName()) +
                                "</n></model>\n";
        const QString file = writeTemporary(dir, "model.xml", doc);
        Output o = run(xmllint, {"--noout", file});
        QVERIFY2(o.exitCode == 0, o.err.constData());
        // The text comes back as the name with its control characters spelled \xNN.
        o = run(xmllint, {"--xpath", "string(/model/@name)", file});
        QCOMPARE(o.out.toStdString(), printableText(awkwardName()) + "\n");  // xmllint ends the value with a newline
        o = run(xmllint, {"--xpath", "string(/model/n)", file});
        QCOMPARE(o.out.toStdString(), printableText(awkwardName()) + "\n");  // xmllint ends the value with a newline
    }
};

QTEST_GUILESS_MAIN(TestExchangeEscaping)
#include "test_exchange_escaping.moc"
