#pragma once
// Typed errors of the engine. Every message names what was wrong so a caller can show it as is.
#include <stdexcept>
#include <string>

namespace mavrisk {

// Base of every error the engine throws.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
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
