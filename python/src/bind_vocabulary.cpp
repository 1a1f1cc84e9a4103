// pmtok.Vocabulary: the library's Vocabulary, the one place token ids live, and the scheme a
// sequence names by its first token.
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "pmtok/tokens.hpp"

namespace pmtok::python {
namespace {

py::dict vocabulary_dict(const Vocabulary& v) {
    py::dict d;
    d["scheme"] = to_string(v.scheme);
    d["bins"] = v.bins;
    d["pad"] = v.pad;
    d["bos"] = v.bos;
    d["eos"] = v.eos;
    d["sep"] = v.sep;
    d["nil"] = v.nil;
    d["coord_offset"] = v.coord_offset;
    if (is_compact(v.scheme)) {
        d["digit_base"] = v.digit_base, d["low_offset"] = v.low_offset, d["high_offset"] = v.high_offset;
        d["delta_radius"] = v.delta_radius, d["delta_offset"] = v.delta_offset;
        d["coarse_radius"] = v.coarse_radius, d["coarse_offset"] = v.coarse_offset;
    }
    if (v.joint_count())
        d["joint_skips"] = v.joint_skips(), d["joint_pairs"] = v.joint_pairs(), d["joint_offset"] = v.joint_offset();
    d["size"] = v.size();
    return d;
}

std::string vocabulary_repr(const Vocabulary& v) {
    return "Vocabulary(bins=" + std::to_string(v.bins) + ", scheme='" + to_string(v.scheme) +
           "', size=" + std::to_string(v.size()) + ")";
}

// A compact-only field: None for vertexregen, which has no such range.
template <typename T>
py::object compact_field(const Vocabulary& v, T value) {
    return is_compact(v.scheme) ? py::object(py::int_(value)) : py::object(py::none());
}
template <typename T>
py::object joint_field(const Vocabulary& v, T value) {
    return v.joint_count() ? py::object(py::int_(value)) : py::object(py::none());
}

}  // namespace

void bind_vocabulary(py::module_& m) {
    py::class_<Vocabulary>(m, "Vocabulary", R"doc(
The token ids of one scheme for ``bins`` grid cells per axis: the special tokens, where coordinates
start, the vocabulary size, and for the compact scheme its digit, offset and block ranges
(docs/format.md §4). ``Vocabulary(bins, scheme)`` is the library's own table; every id pmtok writes
or reads comes from it. Equal when every id is; picklable; hashable.)doc")
        .def(py::init([](uint32_t bins, const std::string& scheme) { return vocabulary_for(bins, scheme); }),
             py::arg("bins") = 128, py::arg("scheme") = "vertexregen")
        .def_static(
            "of",
            [](const py::handle& tokens, uint32_t bins) { return vocabulary_of(to_tokens(tokens), bins); },
            py::arg("tokens"), py::kw_only(), py::arg("bins") = 128,
            "The vocabulary a finished sequence names by its first token (vertexregen when it names none).")
        .def_property_readonly("scheme", [](const Vocabulary& v) { return std::string(to_string(v.scheme)); })
        .def_readonly("bins", &Vocabulary::bins)
        .def_readonly("pad", &Vocabulary::pad)
        .def_readonly("bos", &Vocabulary::bos)
        .def_readonly("eos", &Vocabulary::eos)
        .def_readonly("sep", &Vocabulary::sep)
        .def_readonly("nil", &Vocabulary::nil)
        .def_readonly("coord_offset", &Vocabulary::coord_offset, "Grid value q is token coord_offset + q.")
        .def_property_readonly("size", &Vocabulary::size, "Highest id + 1: the model's vocabulary size.")
        .def_property_readonly("digit_base", [](const Vocabulary& v) { return compact_field(v, v.digit_base); })
        .def_property_readonly("low_offset", [](const Vocabulary& v) { return compact_field(v, v.low_offset); })
        .def_property_readonly("high_offset", [](const Vocabulary& v) { return compact_field(v, v.high_offset); })
        .def_property_readonly("delta_radius", [](const Vocabulary& v) { return compact_field(v, v.delta_radius); })
        .def_property_readonly("delta_offset", [](const Vocabulary& v) { return compact_field(v, v.delta_offset); })
        .def_property_readonly("coarse_radius", [](const Vocabulary& v) { return compact_field(v, v.coarse_radius); })
        .def_property_readonly("coarse_offset", [](const Vocabulary& v) { return compact_field(v, v.coarse_offset); })
        // Layout 3's joint (skip, pair) tokens: None in the other layouts, which have none.
        .def_property_readonly("joint_skips", [](const Vocabulary& v) { return joint_field(v, v.joint_skips()); })
        .def_property_readonly("joint_pairs", [](const Vocabulary& v) { return joint_field(v, v.joint_pairs()); })
        .def_property_readonly("joint_offset", [](const Vocabulary& v) { return joint_field(v, v.joint_offset()); })
        .def(
            "coord", [](const Vocabulary& v, uint16_t q) {
                if (q >= v.bins) throw py::value_error("q: grid value " + std::to_string(q) + " is not below bins");
                return v.coord(q);
            },
            py::arg("q"), "The token of grid value q.")
        .def(
            "is_coord", [](const Vocabulary& v, int64_t t) { return t >= 0 && t <= 65535 && v.is_coord(Token(t)); },
            py::arg("token"))
        .def("to_dict", &vocabulary_dict, "The ids as a dict (what vocabulary() returns).")
        .def("to_json", &Vocabulary::to_json, "The JSON token files and vocab.json carry.")
        .def(py::self == py::self)
        .def("__hash__", [](const Vocabulary& v) { return py::hash(py::str(v.to_json())); })
        .def("__repr__", &vocabulary_repr)
        .def(py::pickle([](const Vocabulary& v) { return py::make_tuple(v.bins, std::string(to_string(v.scheme))); },
                        [](const py::tuple& t) {
                            if (t.size() != 2) throw py::value_error("Vocabulary: unexpected pickled state");
                            return vocabulary_for(t[0].cast<uint32_t>(), t[1].cast<std::string>());
                        }));

    m.def(
        "vocabulary",
        [](uint32_t bins, const std::string& scheme) { return vocabulary_dict(vocabulary_for(bins, scheme)); },
        py::arg("bins") = 128, py::kw_only(), py::arg("scheme") = "vertexregen",
        "Vocabulary(bins, scheme).to_dict(): vertexregen: <pad> 0, <bos> 1, <eos> 2, <sep> 3, <nil> 4, grid value q "
        "is q + 5. compact: <bos> 7, coordinates from 8, then low digits, high digits, offsets, blocks and "
        "joint (skip, pair) tokens; compact-v2 <bos> 6 and compact-v1 <bos> 5, without joint tokens "
        "(docs/format.md).");

    m.def(
        "scheme_of",
        [](const py::handle& tokens) -> py::object {
            const std::optional<Scheme> s = scheme_of(to_tokens(tokens));
            return s ? py::object(py::str(to_string(*s))) : py::object(py::none());
        },
        py::arg("tokens"),
        "The scheme a sequence names by its first token (each scheme's <bos> is its own id): 'vertexregen', "
        "'compact', or None when token 0 is no scheme's <bos>. Every call that reads a finished sequence "
        "without scheme= uses it.");
}

}  // namespace pmtok::python
