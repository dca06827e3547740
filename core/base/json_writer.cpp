#include "core/base/json_writer.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <ostream>

namespace mavrisk::jsonio {

namespace {

constexpr std::size_t kStreamChunk = 64 * 1024;

// dump()'s exponent: a sign and at least two digits.
char* appendExponent(char* p, int e) {
    *p++ = e < 0 ? '-' : '+';
    unsigned k = static_cast<unsigned>(e < 0 ? -e : e);
    if (k >= 100) {
        *p++ = static_cast<char>('0' + k / 100);
        k %= 100;
    }
    *p++ = static_cast<char>('0' + k / 10);
    *p++ = static_cast<char>('0' + k % 10);
    return p;
}

}  // namespace

char* formatJsonNumber(char* out, double v) {
    if (!std::isfinite(v)) {
        std::memcpy(out, "null", 4);
        return out + 4;
    }
    char* p = out;
    if (std::signbit(v)) {
        *p++ = '-';
        v = -v;
    }
    if (v == 0) {
        std::memcpy(p, "0.0", 3);
        return p + 3;
    }
    // The shortest digits: "d[.ddd]e[+-]XX".
    char sci[kMaxNumberChars];
    const std::to_chars_result r = std::to_chars(sci, sci + sizeof sci, v, std::chars_format::scientific);
    char digits[20];
    int k = 0;
    const char* s = sci;
    digits[k++] = *s++;
    if (*s == '.')
        for (++s; *s != 'e'; ++s) digits[k++] = *s;
    ++s;  // 'e'
    const bool negative = *s == '-';
    int e10 = 0;
    for (++s; s < r.ptr; ++s) e10 = e10 * 10 + (*s - '0');
    if (negative) e10 = -e10;
    // v = 0.digits * 10^n; dump() writes fixed for -4 < n <= 15 (digits10), as its grisu2 output.
    const int n = e10 + 1;
    constexpr int kMinExp = -4, kMaxExp = 15;
    if (k <= n && n <= kMaxExp) {  // digits[000].0
        std::memcpy(p, digits, static_cast<std::size_t>(k));
        std::memset(p + k, '0', static_cast<std::size_t>(n - k));
        p += n;
        *p++ = '.';
        *p++ = '0';
        return p;
    }
    if (0 < n && n <= kMaxExp) {  // dig.its
        std::memcpy(p, digits, static_cast<std::size_t>(n));
        p += n;
        *p++ = '.';
        std::memcpy(p, digits + n, static_cast<std::size_t>(k - n));
        return p + (k - n);
    }
    if (kMinExp < n && n <= 0) {  // 0.[000]digits
        *p++ = '0';
        *p++ = '.';
        std::memset(p, '0', static_cast<std::size_t>(-n));
        p += -n;
        std::memcpy(p, digits, static_cast<std::size_t>(k));
        return p + k;
    }
    *p++ = digits[0];  // d[.igits]e+XX
    if (k > 1) {
        *p++ = '.';
        std::memcpy(p, digits + 1, static_cast<std::size_t>(k - 1));
        p += k - 1;
    }
    *p++ = 'e';
    return appendExponent(p, n - 1);
}

JsonWriter::JsonWriter(std::string& out, int indent) : out_(&out), indent_(indent) {}

JsonWriter::JsonWriter(std::ostream& out, int indent) : out_(&buffer_), stream_(&out), indent_(indent) {
    buffer_.reserve(kStreamChunk + 4096);
}

void JsonWriter::separator() {
    Level& top = levels_.back();
    if (!top.empty) *out_ += ',';
    top.empty = false;
    if (indent_ >= 0) {
        *out_ += '\n';
        out_->append(levels_.size() * static_cast<std::size_t>(indent_), ' ');
    }
}

void JsonWriter::beforeValue() {
    if (levels_.empty()) {
        if (done_) throw JsonWriteError("JSON writer: a second value after the complete document");
        return;
    }
    if (levels_.back().object) {
        if (!keyPending_) throw JsonWriteError("JSON writer: a value in an object without its key");
        keyPending_ = false;
        return;
    }
    separator();
}

void JsonWriter::afterValue() {
    if (levels_.empty()) done_ = true;
    if (stream_) flushIfFull();
}

JsonWriter& JsonWriter::beginObject() {
    beforeValue();
    *out_ += '{';
    levels_.push_back({true, true});
    return *this;
}

JsonWriter& JsonWriter::beginArray() {
    beforeValue();
    *out_ += '[';
    levels_.push_back({false, true});
    return *this;
}

void JsonWriter::close(bool object) {
    const char* const what = object ? "endObject" : "endArray";
    if (levels_.empty()) throw JsonWriteError(std::string("JSON writer: ") + what + " with nothing open");
    if (levels_.back().object != object)
        throw JsonWriteError(std::string("JSON writer: ") + what + " inside " + (object ? "an array" : "an object"));
    if (keyPending_) throw JsonWriteError("JSON writer: the object ends after a key without its value");
    const bool empty = levels_.back().empty;
    levels_.pop_back();
    if (!empty && indent_ >= 0) {
        *out_ += '\n';
        out_->append(levels_.size() * static_cast<std::size_t>(indent_), ' ');
    }
    *out_ += object ? '}' : ']';
    afterValue();
}

JsonWriter& JsonWriter::endObject() {
    close(true);
    return *this;
}

JsonWriter& JsonWriter::endArray() {
    close(false);
    return *this;
}

JsonWriter& JsonWriter::key(std::string_view name) {
    if (levels_.empty() || !levels_.back().object) throw JsonWriteError("JSON writer: a key outside an object");
    if (keyPending_) throw JsonWriteError("JSON writer: a key where the previous key's value is due");
    separator();
    string(name);
    if (indent_ >= 0)
        out_->append(": ", 2);
    else
        *out_ += ':';
    keyPending_ = true;
    return *this;
}

// dump()'s escaping without ensure_ascii: the two-character escapes, \u00xx for the other control
// characters, every other character as it is.
void JsonWriter::string(std::string_view s) {
    static const char* const kHex = "0123456789abcdef";
    *out_ += '"';
    std::size_t run = 0;  // start of the bytes not yet copied
    for (std::size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c >= 0x80) {
            const std::size_t n = utf8SequenceLength(s, i);
            if (n == 0)
                throw JsonWriteError("JSON writer: a string that is not valid UTF-8 (byte " + std::to_string(i) + ")");
            i += n;
            continue;
        }
        if (c >= 0x20 && c != '"' && c != '\\') {
            ++i;
            continue;
        }
        out_->append(s.data() + run, i - run);
        char esc[6] = {'\\', 0, 0, 0, 0, 0};
        std::size_t len = 2;
        switch (c) {
            case '"':
                esc[1] = '"';
                break;
            case '\\':
                esc[1] = '\\';
                break;
            case '\b':
                esc[1] = 'b';
                break;
            case '\t':
                esc[1] = 't';
                break;
            case '\n':
                esc[1] = 'n';
                break;
            case '\f':
                esc[1] = 'f';
                break;
            case '\r':
                esc[1] = 'r';
                break;
            default:
                esc[1] = 'u';
                esc[2] = '0';
                esc[3] = '0';
                esc[4] = kHex[c >> 4];
                esc[5] = kHex[c & 15];
                len = 6;
        }
        out_->append(esc, len);
        run = ++i;
    }
    out_->append(s.data() + run, s.size() - run);
    *out_ += '"';
}

JsonWriter& JsonWriter::value(std::string_view s) {
    beforeValue();
    string(s);
    afterValue();
    return *this;
}

JsonWriter& JsonWriter::value(bool b) {
    beforeValue();
    if (b)
        out_->append("true", 4);
    else
        out_->append("false", 5);
    afterValue();
    return *this;
}

JsonWriter& JsonWriter::value(double v) {
    beforeValue();
    char buf[kMaxNumberChars];
    out_->append(buf, formatJsonNumber(buf, v));
    afterValue();
    return *this;
}

JsonWriter& JsonWriter::integer(std::int64_t v) {
    beforeValue();
    char buf[24];
    out_->append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
    afterValue();
    return *this;
}

JsonWriter& JsonWriter::unsignedInteger(std::uint64_t v) {
    beforeValue();
    char buf[24];
    out_->append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
    afterValue();
    return *this;
}

JsonWriter& JsonWriter::null() {
    beforeValue();
    out_->append("null", 4);
    afterValue();
    return *this;
}

void JsonWriter::flushIfFull() {
    if (buffer_.size() < kStreamChunk) return;
    stream_->write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
    if (!*stream_) throw FileError("JSON writer: the stream could not be written");
}

void JsonWriter::finish() {
    if (!done_) {
        if (levels_.empty()) throw JsonWriteError("JSON writer: the document is empty");
        throw JsonWriteError("JSON writer: the document ends with " + std::to_string(levels_.size()) +
                             " array(s) or object(s) open");
    }
    if (stream_) {
        stream_->write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
        buffer_.clear();
        if (!*stream_) throw FileError("JSON writer: the stream could not be written");
    }
}

}  // namespace mavrisk::jsonio
