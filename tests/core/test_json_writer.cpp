// The streaming JSON writer against nlohmann::json::dump: layout at every indent, string escaping,
// numbers (shortest round trip; dump's own text wherever that is already the shortest), non-finite
// numbers, integers, the stream target, and calls out of order throwing JsonWriteError.
#include <QtTest>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "core/base/errors.h"
#include "core/base/json_writer.h"
#include "tests/sanitizers.h"

using mavrisk::jsonio::JsonWriteError;
using mavrisk::jsonio::JsonWriter;
using nlohmann::json;

namespace {

std::string streamed(const std::function<void(JsonWriter&)>& write, int indent = -1) {
    std::string out;
    JsonWriter w(out, indent);
    write(w);
    w.finish();
    return out;
}

std::string numberText(double v) {
    return streamed([v](JsonWriter& w) { w.value(v); });
}

std::string stringText(const std::string& s) {
    return streamed([&s](JsonWriter& w) { w.value(s); });
}

// A document with every kind of value, empty and nested containers, keys in dump()'s sorted order.
void writeSample(JsonWriter& w) {
    w.beginObject();
    w.key("a").beginArray().value(1).value(-2.5).value(true).null().endArray();
    w.key("b").beginObject().endObject();
    w.key("c").beginArray().endArray();
    w.key("d").beginObject();
    w.field("x", "text");
    w.key("y").beginArray().beginArray().value(0.1).endArray().beginObject().field("z", false).endObject().endArray();
    w.endObject();
    w.field("e", std::numeric_limits<double>::quiet_NaN());
    w.endObject();
}

json sampleTree() {
    return {{"a", {1, -2.5, true, nullptr}},
            {"b", json::object()},
            {"c", json::array()},
            {"d", {{"x", "text"}, {"y", {{0.1}, {{"z", false}}}}}},
            {"e", std::numeric_limits<double>::quiet_NaN()}};
}

template <class F>
void expectWriteError(F&& f, const char* what) {
    std::string out;
    JsonWriter w(out, 2);
    try {
        f(w);
        w.finish();
        QFAIL(qPrintable(QString("no JsonWriteError: ") + what));
    } catch (const JsonWriteError& e) {
        const mavrisk::Error& base = e;  // a typed engine error
        QVERIFY2(std::strlen(base.what()) > 0, what);
    }
}

}  // namespace

class TestJsonWriter : public QObject {
    Q_OBJECT
private slots:
    void layoutMatchesDumpAtEveryIndent_data() {
        QTest::addColumn<int>("indent");
        for (int indent : {-1, 0, 1, 2, 4}) QTest::newRow(qPrintable(QString::number(indent))) << indent;
    }
    void layoutMatchesDumpAtEveryIndent() {
        QFETCH(int, indent);
        QCOMPARE(streamed(writeSample, indent), sampleTree().dump(indent));
        // Empty containers and scalars at the top.
        QCOMPARE(streamed([](JsonWriter& w) { w.beginObject().endObject(); }, indent), json::object().dump(indent));
        QCOMPARE(streamed([](JsonWriter& w) { w.beginArray().endArray(); }, indent), json::array().dump(indent));
        QCOMPARE(streamed([](JsonWriter& w) { w.value(3); }, indent), json(3).dump(indent));
    }

    void stringsEscapedAsDump() {
        // Every control character, the quote, the backslash, the solidus (not escaped), DEL and
        // multi-byte characters (written as they are).
        std::string all;
        for (int c = 0; c < 0x20; ++c) all += static_cast<char>(c);
        all += "\"\\/\x7f plain é € 😀 end";
        QCOMPARE(stringText(all), json(all).dump());
        QCOMPARE(stringText(std::string("\x00", 1)), std::string("\"\\u0000\""));
        QCOMPARE(stringText("\x1f"), std::string("\"\\u001f\""));  // lowercase hex, as dump()
        QCOMPARE(stringText("a\"b\\c\n\t\r\b\f"), std::string("\"a\\\"b\\\\c\\n\\t\\r\\b\\f\""));
        QCOMPARE(stringText(""), std::string("\"\""));
        // Keys are escaped the same way.
        QCOMPARE(streamed([](JsonWriter& w) { w.beginObject().field("k\"\n", 1).endObject(); }),
                 json({{"k\"\n", 1}}).dump());
    }

    void invalidUtf8Throws_data() {
        QTest::addColumn<QByteArray>("bytes");
        QTest::newRow("stray continuation") << QByteArray("a\x80");
        QTest::newRow("0xff") << QByteArray("\xff");
        QTest::newRow("truncated") << QByteArray("\xe2\x82");
        QTest::newRow("overlong") << QByteArray("\xc0\xaf");
        QTest::newRow("surrogate") << QByteArray("\xed\xa0\x80");
        QTest::newRow("beyond U+10FFFF") << QByteArray("\xf4\x90\x80\x80");
    }
    void invalidUtf8Throws() {
        QFETCH(QByteArray, bytes);
        const std::string s = bytes.toStdString();
        QVERIFY_THROWS_EXCEPTION(json::type_error, (void)json(s).dump());  // dump() refuses it too
        expectWriteError([&s](JsonWriter& w) { w.value(s); }, "a value");
        expectWriteError([&s](JsonWriter& w) { w.beginObject().key(s); }, "a key");
    }

    void nonFiniteNumbersAreNull() {
        for (double v : {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
            QCOMPARE(numberText(v), std::string("null"));
            QCOMPARE(numberText(v), json(v).dump());
        }
    }

    void numbersAsDump_data() {
        QTest::addColumn<double>("v");
        QTest::addColumn<QString>("text");
        const auto row = [](const char* name, double v, const char* text) { QTest::newRow(name) << v << text; };
        row("zero", 0.0, "0.0");
        row("negative zero", -0.0, "-0.0");
        row("one", 1.0, "1.0");
        row("integral", 12345.0, "12345.0");
        row("1e14", 1e14, "100000000000000.0");
        row("1e15", 1e15, "1e+15");
        row("1.5e16", 1.5e16, "1.5e+16");
        row("largest fixed", 123456789012345.6, "123456789012345.6");
        row("0.0001", 1e-4, "0.0001");
        row("1e-5", 1e-5, "1e-05");
        row("-1.25e-7", -1.25e-7, "-1.25e-07");
        row("0.1", 0.1, "0.1");
        row("a third", 1.0 / 3.0, "0.3333333333333333");
        row("9.81", 9.81, "9.81");
        row("1e100", 1e100, "1e+100");
        row("largest", std::numeric_limits<double>::max(), "1.7976931348623157e+308");
        row("smallest normal", std::numeric_limits<double>::min(), "2.2250738585072014e-308");
        row("smallest subnormal", std::numeric_limits<double>::denorm_min(), "5e-324");
    }
    void numbersAsDump() {
        QFETCH(double, v);
        QFETCH(QString, text);
        QCOMPARE(numberText(v), text.toStdString());
        QCOMPARE(numberText(v), json(v).dump());
    }

    // dump()'s grisu2 gives the shortest round trip for nearly every double, not all: where its text
    // differs, the writer's is shorter, or as short and at least as close to the double (a tie between
    // two digit strings: std::to_chars takes the even one), and both read back as the same double.
    void numbersAreDumpOrShorter() {
        MAVRISK_RELEASE_RUN_ONLY("200 000 numbers");
        std::mt19937_64 rng(20261225);
        std::uniform_real_distribution<double> unit(-1, 1);
        std::uniform_int_distribution<int> exponent(-30, 30);
        int shorter = 0, tied = 0;
        for (int i = 0; i < 200000; ++i) {
            double v;
            if (i % 2) {
                const std::uint64_t bits = rng();
                std::memcpy(&v, &bits, sizeof v);
                if (!std::isfinite(v)) continue;
            } else {
                v = unit(rng) * std::pow(10.0, exponent(rng));
            }
            const std::string ours = numberText(v), theirs = json(v).dump();
            QCOMPARE(std::strtod(ours.c_str(), nullptr), v);
            if (ours == theirs) continue;
            QCOMPARE(std::strtod(theirs.c_str(), nullptr), v);
            const QString both = QString::fromStdString(ours + " against " + theirs);
            if (ours.size() < theirs.size()) {
                ++shorter;
                continue;
            }
            QVERIFY2(ours.size() == theirs.size(), qPrintable(both));
            const long double exact = v;
            QVERIFY2(std::fabs(std::strtold(ours.c_str(), nullptr) - exact) <=
                         std::fabs(std::strtold(theirs.c_str(), nullptr) - exact),
                     qPrintable(both));
            ++tied;
        }
        QVERIFY2(shorter + tied < 2000, qPrintable(QString::number(shorter + tied)));  // grisu2's misses are rare
        qInfo("of 200000 numbers %d shorter than dump()'s, %d as short with other digits", shorter, tied);
    }

    void integersAsDump() {
        const auto text = [](auto v) { return streamed([v](JsonWriter& w) { w.value(v); }); };
        QCOMPARE(text(0), json(0).dump());
        QCOMPARE(text(-7), json(-7).dump());
        QCOMPARE(text(std::numeric_limits<int>::min()), json(std::numeric_limits<int>::min()).dump());
        QCOMPARE(text(std::numeric_limits<std::int64_t>::min()), json(std::numeric_limits<std::int64_t>::min()).dump());
        QCOMPARE(text(std::numeric_limits<std::uint64_t>::max()),
                 json(std::numeric_limits<std::uint64_t>::max()).dump());
        QCOMPARE(text(std::size_t{92}), std::string("92"));
        QCOMPARE(text(true), std::string("true"));
        QCOMPARE(text(false), std::string("false"));
    }

    void streamTargetGetsTheSameText() {
        // Larger than the writer's stream buffer, so that it is handed over in pieces.
        const auto write = [](JsonWriter& w) {
            w.beginArray();
            for (int i = 0; i < 20000; ++i) w.beginObject().field("i", i).field("v", i * 0.1).endObject();
            w.endArray();
        };
        std::ostringstream stream;
        JsonWriter w(stream, 2);
        write(w);
        w.finish();
        QCOMPARE(stream.str(), streamed(write, 2));
        QVERIFY(stream.str().size() > 200 * 1024);

        std::ostream broken(nullptr);  // every write fails
        JsonWriter b(broken);
        b.value(1);
        QVERIFY_THROWS_EXCEPTION(mavrisk::FileError, b.finish());
    }

    void callsOutOfOrderThrow() {
        expectWriteError([](JsonWriter& w) { w.key("k"); }, "a key at the top");
        expectWriteError([](JsonWriter& w) { w.beginArray().key("k"); }, "a key in an array");
        expectWriteError([](JsonWriter& w) { w.beginObject().value(1); }, "a value without its key");
        expectWriteError([](JsonWriter& w) { w.beginObject().beginArray(); }, "an array without its key");
        expectWriteError([](JsonWriter& w) { w.beginObject().key("a").key("b"); }, "two keys");
        expectWriteError([](JsonWriter& w) { w.beginObject().key("a").endObject(); }, "a key without its value");
        expectWriteError([](JsonWriter& w) { w.beginArray().endObject(); }, "endObject in an array");
        expectWriteError([](JsonWriter& w) { w.beginObject().endArray(); }, "endArray in an object");
        expectWriteError([](JsonWriter& w) { w.endArray(); }, "endArray with nothing open");
        expectWriteError([](JsonWriter& w) { w.value(1).value(2); }, "a second top-level value");
        expectWriteError([](JsonWriter& w) { w.beginArray().endArray().beginObject(); }, "a second document");
        expectWriteError([](JsonWriter&) {}, "nothing written");
        expectWriteError([](JsonWriter& w) { w.beginObject().key("a").beginArray(); }, "unfinished");

        std::string out;
        JsonWriter w(out);
        QVERIFY(!w.complete());
        w.beginArray().value(1);
        QVERIFY(!w.complete());
        w.endArray();
        QVERIFY(w.complete());
        w.finish();
        QCOMPARE(out, std::string("[1]"));
    }
};

QTEST_GUILESS_MAIN(TestJsonWriter)
#include "test_json_writer.moc"
