// pmtok::Error and rejections as Python exceptions (the classes live in pmtok/errors.py).
#pragma once

#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>

namespace pmtok::python {

// A mesh that was read but cannot be used: raised as pmtok.MeshRejected(message, reason, detail).
struct Rejected : std::runtime_error {
    Rejected(const std::string& message, std::string reason_, std::string detail_)
        : std::runtime_error(message), reason(std::move(reason_)), detail(std::move(detail_)) {}
    std::string reason, detail;
};

// Installs the translator: pmtok::Error of kind io -> pmtok.ReadError (an OSError), parse ->
// ParseError, unsupported -> UnsupportedError, invalid_argument -> InvalidArgumentError,
// invalid_sequence -> InvalidSequenceError (all ValueErrors), too_long -> MeshRejected("too_long").
void register_errors(pybind11::module_& m);

}  // namespace pmtok::python
