#include "pmtok/error.hpp"

namespace pmtok {

const char* to_string(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::io: return "io";
        case ErrorKind::parse: return "parse";
        case ErrorKind::unsupported: return "unsupported";
        case ErrorKind::invalid_argument: return "invalid_argument";
        case ErrorKind::invalid_sequence: return "invalid_sequence";
        case ErrorKind::too_long: return "too_long";
    }
    return "unknown";
}

}  // namespace pmtok
