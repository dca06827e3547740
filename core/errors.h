#pragma once
// Typed errors of the engine. Every message names what was wrong so a caller can show it as is.
#include <stdexcept>
#include <string>

namespace mavrisk {

// At most this many bytes of a message (cut at a UTF-8 character boundary): a 4 MB value in a file
// gives a one-line message, not a 4 MB one.
constexpr std::size_t kMaxMessageBytes = 1000;
inline std::string boundedMessage(const std::string& m) {
    if (m.size() <= kMaxMessageBytes) return m;
    std::size_t n = kMaxMessageBytes - 3;
    while (n > 0 && (static_cast<unsigned char>(m[n]) & 0xC0) == 0x80) --n;
    return m.substr(0, n) + "...";
}

// Base of every error the engine throws.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(boundedMessage(message)) {}
    explicit Error(const char* message) : Error(std::string(message)) {}
};

// A value in a project, setting or argument is invalid. `field` is a JSON-pointer-like path
// ("airframe.rotors[2].thrust_coefficient"); what() is the full one-line message.
class ValidationError : public Error {
public:
    ValidationError(std::string field, const std::string& problem)
        : Error(field.empty() ? problem : field + ": " + problem), field_(std::move(field)) {}
    const std::string& field() const noexcept { return field_; }
    // The same error with the file (or other source) named in front: "x.json: airframe.mass: ...".
    ValidationError inSource(const std::string& source) const {
        return ValidationError(field_, source + ": " + what(), 0);
    }

private:
    ValidationError(std::string field, const std::string& message, int) : Error(message), field_(std::move(field)) {}
    std::string field_;
};

// A file could not be read, parsed or written.
class FileError : public Error {
public:
    using Error::Error;
};

// A numerical method failed to reach its result (iteration limit, singular system).
class SolverError : public Error {
public:
    using Error::Error;
};

// A job was cancelled through its ProgressSink.
class CancelledError : public Error {
public:
    CancelledError() : Error("cancelled") {}
};

}  // namespace mavrisk
