#include "errors.hpp"

#include "pmtok/error.hpp"

namespace pmtok::python {
namespace {

namespace py = pybind11;

py::object error_class(const char* name) { return py::module_::import("pmtok.errors").attr(name); }

// Messages quote file content, which need not be UTF-8: undecodable bytes become U+FFFD.
py::str text(const std::string& s) {
    return py::reinterpret_steal<py::str>(PyUnicode_DecodeUTF8(s.data(), py::ssize_t(s.size()), "replace"));
}

void raise_rejected(const std::string& message, const std::string& reason, const std::string& detail) {
    py::object e = error_class("MeshRejected")(text(message), text(reason), text(detail));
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
            else PyErr_SetObject(error_class(class_for(e.kind())).ptr(), text(e.what()).ptr());
        }
    });
}

}  // namespace pmtok::python
