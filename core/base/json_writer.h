#pragma once
// JSON text written as it is produced, without building a tree first: the layout, escaping and
// number format of nlohmann::json::dump, so that a streamed document has the bytes of the tree's
// dump (keys are written in the order given: dump sorts them, a caller that matches it does too).
#include <concepts>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/base/errors.h"

namespace mavrisk::jsonio {

// A call out of order (a key outside an object or twice, a value where a key is due, an end that
// closes nothing or the wrong container, a second top-level value, finish() before the document is
// complete) or a string that is not valid UTF-8.
class JsonWriteError : public Error {
public:
    using Error::Error;
};

// The shortest text that reads back as `v` (std::to_chars), laid out as dump() lays out a double:
// fixed from 1e-4 to below 1e15 with at least one digit after the point ("1.0", "0.0001", "-0.0"),
// else d.ddde+XX with at least two exponent digits ("1e-05", "1e+15"). Non-finite: "null". dump()'s
// grisu2 gives the same text for nearly every double; for the rest see tests/core/test_json_writer.cpp.
// Writes at most kMaxNumberChars characters at `out` and returns the end.
constexpr int kMaxNumberChars = 32;
char* formatJsonNumber(char* out, double v);

class JsonWriter {
public:
    // indent < 0: compact, as dump(); else one member or item a line with `indent` spaces a level,
    // as dump(indent).
    explicit JsonWriter(std::string& out, int indent = -1);
    // Buffered: the text reaches `out` in pieces of about 64 kB and the rest at finish(); a stream
    // that fails throws FileError.
    explicit JsonWriter(std::ostream& out, int indent = -1);
    JsonWriter(const JsonWriter&) = delete;
    JsonWriter& operator=(const JsonWriter&) = delete;

    JsonWriter& beginObject();
    JsonWriter& endObject();
    JsonWriter& beginArray();
    JsonWriter& endArray();
    JsonWriter& key(std::string_view name);

    JsonWriter& value(std::string_view s);
    JsonWriter& value(const char* s) { return value(std::string_view(s)); }
    JsonWriter& value(const std::string& s) { return value(std::string_view(s)); }
    JsonWriter& value(bool b);
    JsonWriter& value(double v);  // non-finite: null, as dump() writes it
    template <std::integral T>
    requires(!std::same_as<T, bool> && !std::same_as<T, char>) JsonWriter& value(T v) {
        if constexpr (std::is_signed_v<T>)
            return integer(static_cast<std::int64_t>(v));
        else
            return unsignedInteger(static_cast<std::uint64_t>(v));
    }
    JsonWriter& null();

    // key(name) then value(v).
    template <class T>
    JsonWriter& field(std::string_view name, const T& v) {
        key(name);
        return value(v);
    }
    // An array of the elements of a vector-like `v` (v.size(), v[i]).
    template <class Vec>
    JsonWriter& numberArray(const Vec& v) {
        beginArray();
        for (decltype(v.size()) i = 0; i < v.size(); ++i) value(static_cast<double>(v[i]));
        return endArray();
    }

    // One whole value has been written.
    bool complete() const { return done_; }
    // Throws JsonWriteError unless complete(); hands a stream what is left in the buffer.
    void finish();

private:
    struct Level {
        bool object;
        bool empty;
    };
    void beforeValue();
    void afterValue();
    void separator();
    void close(bool object);
    void string(std::string_view s);
    JsonWriter& integer(std::int64_t v);
    JsonWriter& unsignedInteger(std::uint64_t v);
    void flushIfFull();

    std::string* out_;
    std::ostream* stream_ = nullptr;
    std::string buffer_;  // the stream's
    int indent_;
    std::vector<Level> levels_;
    bool keyPending_ = false;  // in an object: a key was written, its value is due
    bool done_ = false;
};

}  // namespace mavrisk::jsonio
