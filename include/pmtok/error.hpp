// The one exception type pmtok throws. Rejections of valid-but-unusable meshes are results, not errors
// (see prepare.hpp); an Error means the input could not be read or the call's preconditions failed.
#pragma once

#include <stdexcept>
#include <string>

namespace pmtok {

enum class ErrorKind {
    io,           // the file cannot be opened, read or written
    parse,        // the file's content is malformed (truncated, counts that lie, bad indices, ...)
    unsupported,  // a valid file that uses a feature pmtok does not read (e.g. Draco compression)
    invalid_argument,
    invalid_sequence,  // a token sequence that does not decode
    too_long,          // the base mesh alone does not fit the token budget
};

const char* to_string(ErrorKind kind);

class Error : public std::runtime_error {
public:
    Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
    ErrorKind kind() const { return kind_; }

private:
    ErrorKind kind_;
};

}  // namespace pmtok
