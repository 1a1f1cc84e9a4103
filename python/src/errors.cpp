#include "errors.hpp"

#include "pmtok/error.hpp"

namespace pmtok::python {
namespace {

namespace py = pybind11;

py::object error_class(const char* name) { return py::module_::import("pmtok.errors").attr(name); }

void raise_rejected(const std::string& message, const std::string& reason, const std::string& detail) {
    py::object e = error_class("MeshRejected")(message, reason, detail);
    PyErr_SetObject(error_class("MeshRejected").ptr(), e.ptr());
}

const char* class_for(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::io: return "ReadError";
        case ErrorKind::parse: return "ParseError";
        case ErrorKind::unsupported: return "UnsupportedError";
        case ErrorKind::invalid_argument: return "InvalidArgumentError";
        case ErrorKind::invalid_sequence: return "InvalidSequenceError";
        case ErrorKind::too_long: return "MeshRejected";
    }
    return "PmtokError";
}

}  // namespace

void register_errors(py::module_&) {
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const Rejected& r) {
            raise_rejected(r.what(), r.reason, r.detail);
        } catch (const Error& e) {
            if (e.kind() == ErrorKind::too_long) raise_rejected(e.what(), "too_long", e.what());
            else PyErr_SetString(error_class(class_for(e.kind())).ptr(), e.what());
        }
    });
}

}  // namespace pmtok::python
