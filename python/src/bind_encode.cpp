// Reading and encoding meshes, and progressive meshes as Python objects.
#include <pybind11/stl.h>

#include <memory>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/error.hpp"
#include "pmtok/io.hpp"
#include "pmtok/pipeline.hpp"

namespace pmtok::python {
namespace {

// What encode(), encode_file() and encode_bytes() return: arrays made once, the rest on request.
struct PyEncodeResult {
    py::array_t<uint16_t> tokens;
    py::array_t<uint16_t> grid_vertices;
    py::array_t<int64_t> faces;
    py::dict stats, report, read_report, times;
    std::shared_ptr<const ProgressiveMesh> progressive;
    uint32_t bins = 128;
    std::string engine, scheme;
};

Augmentation to_augmentation(const py::object& a) {
    if (a.is_none()) return {};
    return a.cast<Augmentation>();
}

EncodeOptions encode_options(uint32_t bins, const std::string& engine, const py::object& max_tokens,
                             const py::object& repair, double repair_max, const py::object& augmentation,
                             const std::string& scheme) {
    EncodeOptions o;
    o.bins = bins;
    o.engine = engine_from_string(engine);
    o.scheme = scheme_from_string(scheme);
    o.max_tokens = max_tokens.is_none() ? 0 : max_tokens.cast<size_t>();
    set_repair(o.repair, o.repair_method, repair);
    o.repair_max = repair_max;
    o.augmentation = to_augmentation(augmentation);
    return o;
}

// Raises MeshRejected for a rejection; otherwise the result as Python objects.
PyEncodeResult finish(EncodeResult&& r, const EncodeOptions& o, const std::string& name) {
    if (!r.accepted())
        throw Rejected(name + ": rejected: " + to_string(r.prepared.rejection) +
                           (r.prepared.detail.empty() ? "" : " (" + r.prepared.detail + ")"),
                       to_string(r.prepared.rejection), r.prepared.detail);
    PyEncodeResult p;
    p.tokens = from_tokens(r.tokens);
    p.grid_vertices = from_grid_points(r.prepared.mesh.positions);
    p.faces = from_triangles(r.prepared.mesh.faces);
    p.stats = to_dict(fields(r.stats));
    p.report = to_dict(fields(r.prepared.report));
    p.read_report["format"] = to_string(r.read.format);
    p.read_report["polygons_triangulated"] = r.read.polygons_triangulated;
    p.read_report["skipped_primitives"] = r.read.skipped_primitives;
    p.read_report["skipped_elements"] = r.read.skipped_elements;
    p.times["read"] = r.times.read;
    p.times["prepare"] = r.times.prepare;
    p.times["simplify"] = r.times.simplify;
    p.times["serialize"] = r.times.serialize;
    p.progressive = std::make_shared<const ProgressiveMesh>(std::move(r.progressive));
    p.bins = o.bins;
    p.engine = to_string(o.engine);
    p.scheme = to_string(o.scheme);
    return p;
}

MeshFormat format_argument(const std::string& format) {
    const MeshFormat f = format_from_name(format);
    if (!is_readable(f))
        throw py::value_error("format: unknown mesh format '" + format + "' (expected one of " + readable_extensions() +
                              ")");
    return f;
}

std::string bytes_of(const py::bytes& data) { return std::string(data); }

// A number for all three axes, or three numbers.
Vec3 axis_values(const py::object& o, const char* what) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
    if (!a || (a.size() != 1 && a.size() != 3))
        throw py::value_error(std::string(what) + ": expected a number or 3 numbers");
    const double* p = a.data();
    return a.size() == 1 ? Vec3{p[0], p[0], p[0]} : Vec3{p[0], p[1], p[2]};
}

GridTransform grid_transform(int quarter_turns, const py::object& scale, const py::object& shift) {
    GridTransform t;
    t.quarter_turns = quarter_turns;
    t.scale = axis_values(scale, "scale");
    t.shift = axis_values(shift, "shift");
    return t;
}

py::dict transform_dict(const GridTransform& t) {
    py::dict d;
    d["quarter_turns"] = t.quarter_turns;
    d["scale"] = py::make_tuple(t.scale[0], t.scale[1], t.scale[2]);
    d["shift"] = py::make_tuple(t.shift[0], t.shift[1], t.shift[2]);
    return d;
}

// ProgressiveMesh's pickled state: (bins, M0 positions (n, 3) uint16, M0 faces (m, 3) int64,
// vsplit points (k, 4, 3) uint16 as s l r t, has_l and has_r (k, 2) bool).
py::tuple progressive_state(const ProgressiveMesh& pm) {
    const size_t k = pm.splits.size();
    py::array_t<uint16_t> points({py::ssize_t(k), py::ssize_t(4), py::ssize_t(3)});
    py::array_t<bool> sides({py::ssize_t(k), py::ssize_t(2)});
    uint16_t* p = points.mutable_data();
    bool* h = sides.mutable_data();
    for (const VSplit& v : pm.splits) {
        for (const GridPoint* g : {&v.s, &v.l, &v.r, &v.t})
            for (int c = 0; c < 3; ++c) *p++ = (*g)[c];
        *h++ = v.has_l;
        *h++ = v.has_r;
    }
    return py::make_tuple(pm.base.bins, from_grid_points(pm.base.positions), from_triangles(pm.base.faces), points,
                          sides);
}

ProgressiveMesh progressive_from_state(const py::tuple& t) {
    if (t.size() != 5) throw py::value_error("ProgressiveMesh: unexpected pickled state");
    ProgressiveMesh pm;
    pm.base = to_quantized_mesh(t[1], t[2], t[0].cast<uint32_t>());
    auto points = py::array_t<uint16_t, py::array::c_style | py::array::forcecast>::ensure(t[3]);
    auto sides = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(t[4]);
    if (!points || !sides || points.ndim() != 3 || points.shape(1) != 4 || points.shape(2) != 3 || sides.ndim() != 2 ||
        sides.shape(1) != 2 || sides.shape(0) != points.shape(0))
        throw py::value_error("ProgressiveMesh: unexpected pickled state");
    const uint16_t* p = points.data();
    const bool* h = sides.data();
    pm.splits.resize(size_t(points.shape(0)));
    for (VSplit& v : pm.splits) {
        for (GridPoint* g : {&v.s, &v.l, &v.r, &v.t})
            for (int c = 0; c < 3; ++c) {
                if (*p >= pm.base.bins) throw py::value_error("ProgressiveMesh: a pickled vsplit is off the grid");
                (*g)[c] = *p++;
            }
        v.has_l = *h++;
        v.has_r = *h++;
    }
    return pm;
}

bool same_array(const py::array& a, const py::array& b) {
    return a.dtype().equal(b.dtype()) && py::module_::import("numpy").attr("array_equal")(a, b).cast<bool>();
}

bool same_progressive(const ProgressiveMesh& a, const ProgressiveMesh& b) {
    return a.base.bins == b.base.bins && a.splits == b.splits && same_mesh(a.base, b.base);
}

bool operator==(const PyEncodeResult& a, const PyEncodeResult& b) {
    return same_array(a.tokens, b.tokens) && same_array(a.grid_vertices, b.grid_vertices) &&
           same_array(a.faces, b.faces) && a.stats.equal(b.stats) && a.report.equal(b.report) &&
           a.read_report.equal(b.read_report) && a.times.equal(b.times) && a.bins == b.bins && a.engine == b.engine &&
           a.scheme == b.scheme && same_progressive(*a.progressive, *b.progressive);
}

}  // namespace

void bind_encode(py::module_& m) {
    py::class_<Augmentation>(m, "Augmentation", R"doc(
A similarity transform applied after normalization and before quantization (so the mesh is
simplified again): rotate about the up axis (y) by ``quarter_turns`` x 90 degrees, scale uniformly
by ``scale``, then add ``shift`` (in the normalized [-1, 1] cube). See also
:meth:`ProgressiveMesh.augmented`, which moves a stored progressive mesh without simplifying again.)doc")
        .def(py::init([](int quarter_turns, double scale, std::array<double, 3> shift) {
                 Augmentation a;
                 a.quarter_turns = quarter_turns;
                 a.scale = scale;
                 a.shift = shift;
                 return a;
             }),
             py::arg("quarter_turns") = 0, py::arg("scale") = 1.0, py::arg("shift") = std::array<double, 3>{0, 0, 0})
        .def_readwrite("quarter_turns", &Augmentation::quarter_turns)
        .def_readwrite("scale", &Augmentation::scale)
        .def_readwrite("shift", &Augmentation::shift)
        .def("is_identity", &Augmentation::is_identity)
        .def("__eq__",
             [](const Augmentation& a, const Augmentation& b) {
                 return a.quarter_turns == b.quarter_turns && a.scale == b.scale && a.shift == b.shift;
             },
             py::is_operator())
        .def(py::pickle([](const Augmentation& a) { return py::make_tuple(a.quarter_turns, a.scale, a.shift); },
                        [](const py::tuple& t) {
                            if (t.size() != 3) throw py::value_error("Augmentation: unexpected pickled state");
                            Augmentation a;
                            a.quarter_turns = t[0].cast<int>();
                            a.scale = t[1].cast<double>();
                            a.shift = t[2].cast<Vec3>();
                            return a;
                        }))
        .def("__repr__", [](const Augmentation& a) {
            return "Augmentation(quarter_turns=" + std::to_string(a.quarter_turns) +
                   ", scale=" + std::string(py::repr(py::float_(a.scale))) + ", shift=(" +
                   std::string(py::repr(py::float_(a.shift[0]))) + ", " +
                   std::string(py::repr(py::float_(a.shift[1]))) + ", " +
                   std::string(py::repr(py::float_(a.shift[2]))) + "))";
        });

    m.def("random_augmentation", &random_augmentation, py::arg("seed"), py::arg("key"), py::arg("variant"),
          R"doc(Augmentation number ``variant`` of the input identified by ``key`` (pmtok dataset uses the file's
content hash). Variant 0 is the identity; others draw a quarter turn, a scale in [0.9, 1.1] and a
shift in [-0.1, 0.1] per axis from (seed, key, variant) alone, the same on every platform.)doc");

    m.def("content_hash", &content_hash, py::arg("path"), py::call_guard<py::gil_scoped_release>(),
          "FNV-1a 64 of a file's bytes: pmtok dataset's content hash and augmentation key.");

    m.def(
        "unigram_entropy_bits", [](const py::handle& tokens) { return unigram_entropy_bits(to_tokens(tokens)); },
        py::arg("tokens"),
        "-sum over distinct ids of c log2(c / n) for a sequence of n tokens: n times its empirical unigram "
        "entropy, the numerator of the stats' entropy_bits_per_face.");

    m.def(
        "read_mesh",
        [](const std::string& path) {
            Mesh mesh;
            {
                py::gil_scoped_release release;
                mesh = read_mesh(path);
            }
            return py::make_tuple(from_positions(mesh.positions), from_triangles(mesh.faces));
        },
        py::arg("path"), R"doc(Reads a triangle soup: ``(vertices float64 (N, 3), faces int64 (M, 3))``.

Formats by extension: .obj .ply .off .stl .gltf .glb. Polygons are fan-triangulated; positions are
as stored (nothing is merged). Raises ReadError (an OSError) when the file cannot be read,
ParseError or UnsupportedError (ValueErrors) when its content is malformed or unsupported.)doc");

    m.def(
        "read_mesh_bytes",
        [](const py::bytes& data, const std::string& format, const std::string& name) {
            const MeshFormat f = format_argument(format);
            const std::string bytes = bytes_of(data);
            Mesh mesh;
            {
                py::gil_scoped_release release;
                mesh = read_mesh_from_memory(bytes, f, name);
            }
            return py::make_tuple(from_positions(mesh.positions), from_triangles(mesh.faces));
        },
        py::arg("data"), py::arg("format"), py::arg("name") = "<memory>",
        R"doc(Reads a mesh from bytes (an archive member, an object-store blob) as read_mesh reads a file of
``format`` ("obj", "ply", "off", "stl", "gltf", "glb"). ``name`` stands for the path in messages. A
.gltf whose buffers are separate files raises UnsupportedError.)doc");

    m.def(
        "write_mesh",
        [](const std::string& path, const py::handle& vertices, const py::handle& faces) {
            const Mesh mesh{to_positions(vertices), to_triangles(faces)};
            py::gil_scoped_release release;
            write_mesh(path, mesh);
        },
        py::arg("path"), py::arg("vertices"), py::arg("faces"), R"doc(Writes a mesh; the format follows the extension
(.obj .ply .off .stl .glb). The file appears only when complete. Pass dequantize(grid_vertices) for
coordinates in [-1, 1], or the grid coordinates themselves.)doc");

    py::class_<PyEncodeResult>(m, "EncodeResult", "What encode() returns for an accepted mesh.")
        .def_readonly("tokens", &PyEncodeResult::tokens, "The sequence <bos> M0 <sep> vsplits <eos>: 1-D uint16.")
        .def_readonly("grid_vertices", &PyEncodeResult::grid_vertices,
                      "The quantized, cleaned mesh M's positions on the grid: (N, 3) uint16.")
        .def_readonly("faces", &PyEncodeResult::faces, "M's oriented faces: (M, 3) int64.")
        .def_readonly("stats", &PyEncodeResult::stats,
                      "Sequence statistics: faces, base_faces, vsplits, boundary_vsplits, dropped_vsplits, tokens, "
                      "meshxl_ratio, without_halfedge_tokens, and with the compact scheme escapes.")
        .def_readonly("report", &PyEncodeResult::report, "What cleaning did (the CleanReport fields).")
        .def_readonly("read_report", &PyEncodeResult::read_report,
                      "What reading noticed (format, triangulated polygons, ...).")
        .def_readonly("times", &PyEncodeResult::times, "Seconds per stage: read, prepare, simplify, serialize.")
        .def_readonly("bins", &PyEncodeResult::bins)
        .def_readonly("engine", &PyEncodeResult::engine)
        .def_readonly("scheme", &PyEncodeResult::scheme, "The token layout of ``tokens``: 'vertexregen', 'compact', 'compact-v2' or 'compact-v1'.")
        .def_property_readonly(
            "progressive", [](const PyEncodeResult& r) { return ProgressiveMesh(*r.progressive); },
            "The progressive mesh (M0 and every vsplit), for levels or augmentation without simplifying again.")
        .def(
            "__eq__", [](const PyEncodeResult& a, const PyEncodeResult& b) { return a == b; }, py::is_operator())
        .def(py::pickle(
            [](const PyEncodeResult& r) {
                return py::make_tuple(r.tokens, r.grid_vertices, r.faces, r.stats, r.report, r.read_report, r.times,
                                      progressive_state(*r.progressive), r.bins, r.engine, r.scheme);
            },
            [](const py::tuple& t) {
                if (t.size() != 11) throw py::value_error("EncodeResult: unexpected pickled state");
                PyEncodeResult r;
                r.tokens = t[0].cast<py::array_t<uint16_t>>();
                r.grid_vertices = t[1].cast<py::array_t<uint16_t>>();
                r.faces = t[2].cast<py::array_t<int64_t>>();
                r.stats = t[3].cast<py::dict>(), r.report = t[4].cast<py::dict>();
                r.read_report = t[5].cast<py::dict>(), r.times = t[6].cast<py::dict>();
                r.progressive = std::make_shared<const ProgressiveMesh>(progressive_from_state(t[7].cast<py::tuple>()));
                r.bins = t[8].cast<uint32_t>();
                r.engine = t[9].cast<std::string>(), r.scheme = t[10].cast<std::string>();
                return r;
            }))
        .def("__repr__", [](const PyEncodeResult& r) {
            return "<pmtok.EncodeResult " + std::to_string(r.tokens.size()) + " tokens, " +
                   std::to_string(r.faces.shape(0)) + " faces, bins " + std::to_string(r.bins) + ">";
        });

    const char* encode_doc = R"doc(
Encodes a triangle mesh as a progressive-mesh token sequence.

``vertices`` is (N, 3) float, ``faces`` (M, 3) integer indices. The mesh is normalized to [-1, 1],
optionally augmented, quantized to ``bins`` cells per axis, cleaned (merged, degenerate and repeated
faces dropped) and checked to be an oriented manifold, then collapsed by ``engine`` ("fast",
"cgal", or "reference": the reference tokenizer's own preparation and collapse, byte for byte) to M0
and serialized. ``max_tokens`` keeps M0 and the longest prefix of whole vsplits that
fits. ``repair`` makes a non-manifold mesh usable: True or "cut" cuts it apart at its non-manifold
edges and vertices and moves each copy of a position to a free cell nearby (no face is lost, when it
works); "remove" removes the fewest faces; either removes at most ``repair_max`` of the faces
(docs/format.md 2.1; ``report`` says what was done). ``scheme`` is the token layout: "vertexregen"
(the default, the paper's) or "compact" (about a third as long; docs/format.md). The GIL is released
while encoding.

Returns an EncodeResult. Raises MeshRejected (with ``reason`` and ``detail``) for a mesh that cannot
be used, ValueError/TypeError for arrays of the wrong shape or dtype, InvalidArgumentError for bad
options or face indices out of range.)doc";

    m.def(
        "encode",
        [](const py::handle& vertices, const py::handle& faces, uint32_t bins, const std::string& engine,
           const py::object& max_tokens, const py::object& repair, double repair_max, const py::object& augmentation,
           const std::string& scheme) {
            const EncodeOptions o = encode_options(bins, engine, max_tokens, repair, repair_max, augmentation, scheme);
            Mesh mesh{to_positions(vertices), to_triangles(faces)};
            EncodeResult r;
            {
                py::gil_scoped_release release;
                r = encode_mesh(mesh, o);
            }
            return finish(std::move(r), o, "<mesh>");
        },
        py::arg("vertices"), py::arg("faces"), py::kw_only(), py::arg("bins") = 128, py::arg("engine") = "fast",
        py::arg("max_tokens") = py::none(), py::arg("repair") = false, py::arg("repair_max") = 0.05,
        py::arg("augmentation") = py::none(), py::arg("scheme") = "vertexregen", encode_doc);

    m.def(
        "encode_file",
        [](const std::string& path, uint32_t bins, const std::string& engine, const py::object& max_tokens,
           const py::object& repair, double repair_max, const py::object& augmentation, const std::string& scheme) {
            const EncodeOptions o = encode_options(bins, engine, max_tokens, repair, repair_max, augmentation, scheme);
            EncodeResult r;
            {
                py::gil_scoped_release release;
                r = encode_file(path, o);
            }
            return finish(std::move(r), o, path);
        },
        py::arg("path"), py::kw_only(), py::arg("bins") = 128, py::arg("engine") = "fast",
        py::arg("max_tokens") = py::none(), py::arg("repair") = false, py::arg("repair_max") = 0.05,
        py::arg("augmentation") = py::none(), py::arg("scheme") = "vertexregen",
        "Reads a mesh file (see read_mesh) and encodes it as encode() does; the same tokens as `pmtok encode`.");

    m.def(
        "encode_bytes",
        [](const py::bytes& data, const std::string& format, uint32_t bins, const std::string& engine,
           const py::object& max_tokens, const py::object& repair, double repair_max, const py::object& augmentation,
           const std::string& name, const std::string& scheme) {
            const MeshFormat f = format_argument(format);
            const EncodeOptions o = encode_options(bins, engine, max_tokens, repair, repair_max, augmentation, scheme);
            const std::string bytes = bytes_of(data);
            EncodeResult r;
            {
                py::gil_scoped_release release;
                r = encode_mesh(read_mesh_from_memory(bytes, f, name), o);
            }
            return finish(std::move(r), o, name);
        },
        py::arg("data"), py::arg("format"), py::kw_only(), py::arg("bins") = 128, py::arg("engine") = "fast",
        py::arg("max_tokens") = py::none(), py::arg("repair") = false, py::arg("repair_max") = 0.05,
        py::arg("augmentation") = py::none(), py::arg("name") = "<memory>", py::arg("scheme") = "vertexregen",
        "Reads a mesh from bytes (see read_mesh_bytes) and encodes it as encode() does.");

    py::class_<ProgressiveMesh>(m, "ProgressiveMesh", R"doc(
A base mesh M0 and the vertex splits that refine it back to the full mesh M, level by level.

Get one from EncodeResult.progressive or ProgressiveMesh.from_tokens(). ``augmented()`` and
``transformed()`` move every position and keep the split order, so a stored progressive mesh gives a
new valid sequence in O(n), without simplifying again (this is how the VertexRegen authors augment
during training; ``augmentation=`` of encode() instead transforms before simplifying).)doc")
        .def_static(
            "from_tokens",
            [](const py::handle& tokens, const py::args& positional, const py::object& bins, const py::object& scheme) {
                const std::vector<Token> t = to_tokens(tokens);
                const Vocabulary vocab = vocabulary_of_tokens(t, bins_argument("from_tokens", positional, bins), scheme);
                py::gil_scoped_release release;
                return decode(t, vocab);
            },
            py::arg("tokens"), py::arg("bins") = py::none(), py::arg("scheme") = py::none(),
            "Decodes a whole sequence (ending with <eos>); raises InvalidSequenceError with the position and reason. "
            "``bins`` (default 128) and ``scheme`` (default: the one token 0 names) are keywords; bins given "
            "positionally still works, with a DeprecationWarning.")
        .def_property_readonly("bins", [](const ProgressiveMesh& pm) { return pm.base.bins; })
        .def_property_readonly("num_splits", [](const ProgressiveMesh& pm) { return pm.splits.size(); })
        .def_property_readonly(
            "base", [](const ProgressiveMesh& pm) { return mesh_tuple(pm.base); }, "M0 as (grid_vertices, faces).")
        .def(
            "split_arrays",
            [](const ProgressiveMesh& pm) {
                const size_t n = pm.splits.size();
                std::vector<GridPoint> s(n), l(n), r(n), t(n);
                py::array_t<bool> has_l(static_cast<py::ssize_t>(n)), has_r(static_cast<py::ssize_t>(n));
                for (size_t i = 0; i < n; ++i) {
                    const VSplit& v = pm.splits[i];
                    s[i] = v.s, l[i] = v.l, r[i] = v.r, t[i] = v.t;
                    has_l.mutable_data()[i] = v.has_l;
                    has_r.mutable_data()[i] = v.has_r;
                }
                py::dict d;
                d["s"] = from_grid_points(s);
                d["l"] = from_grid_points(l);
                d["r"] = from_grid_points(r);
                d["t"] = from_grid_points(t);
                d["has_l"] = has_l;
                d["has_r"] = has_r;
                return d;
            },
            "The vsplits as arrays: s, l, r, t (n, 3) uint16 and has_l, has_r (n,) bool (l or r is <nil> when false).")
        .def(
            "tokens",
            [](const ProgressiveMesh& pm, const py::object& max_tokens, const std::string& scheme) {
                const size_t limit = max_tokens.is_none() ? 0 : max_tokens.cast<size_t>();
                const Vocabulary vocab = vocabulary_for(pm.base.bins, scheme);
                std::vector<Token> t;
                {
                    py::gil_scoped_release release;
                    t = serialize(pm, vocab, limit);
                }
                return from_tokens(t);
            },
            py::arg("max_tokens") = py::none(), py::kw_only(), py::arg("scheme") = "vertexregen",
            "Serializes (M0 in canonical order); with max_tokens, M0 and the longest prefix of whole vsplits that "
            "fits.")
        .def(
            "stats",
            [](const ProgressiveMesh& pm, const py::object& max_tokens, const std::string& scheme) {
                return to_dict(fields(sequence_stats(pm, scheme_from_string(scheme),
                                                     max_tokens.is_none() ? 0 : max_tokens.cast<size_t>())));
            },
            py::arg("max_tokens") = py::none(), py::kw_only(), py::arg("scheme") = "vertexregen",
            "The statistics tokens() would have, without building the sequence.")
        .def(
            "level",
            [](const ProgressiveMesh& pm, const py::object& k) {
                const size_t level = k.is_none() ? size_t(-1) : k.cast<size_t>();
                QuantizedMesh q;
                {
                    py::gil_scoped_release release;
                    q = reconstruct(pm, level);
                }
                return mesh_tuple(q);
            },
            py::arg("k") = py::none(), "The mesh after k vsplits (default: all) as (grid_vertices, faces).")
        .def(
            "level_face_counts",
            [](const ProgressiveMesh& pm) {
                const std::vector<size_t> f = level_face_counts(pm);
                py::array_t<int64_t> a(static_cast<py::ssize_t>(f.size()));
                std::copy(f.begin(), f.end(), a.mutable_data());
                return a;
            },
            "Face count of every level M0 .. M.")
        .def(
            "evenly_spaced_levels",
            [](const ProgressiveMesh& pm, size_t count) { return evenly_spaced_levels(pm.splits.size(), count); },
            py::arg("count"),
            "The levels pmtok lod --levels count picks: round(i * n / (count - 1)) for i < count, ascending, "
            "each once (count 1: the finest alone).")
        .def(
            "transformed",
            [](const ProgressiveMesh& pm, int quarter_turns, const py::object& scale, const py::object& shift) {
                const GridTransform t = grid_transform(quarter_turns, scale, shift);
                py::gil_scoped_release release;
                return transform_positions(pm, t);
            },
            py::arg("quarter_turns") = 0, py::arg("scale") = 1.0, py::arg("shift") = 0.0,
            R"doc(The same splits over moved positions: per axis, after ``quarter_turns`` about y,
q' = floor((q + 0.5 - bins/2) * scale + bins/2 + shift). ``scale`` and ``shift`` (in cells) are a
number or 3 numbers. Raises InvalidArgumentError when a position would leave the grid or two would
share a cell.)doc")
        .def(
            "random_transform",
            [](const ProgressiveMesh& pm, uint64_t seed, uint64_t key, uint32_t variant, double max_scale) {
                return transform_dict(random_grid_transform(pm, seed, key, variant, max_scale));
            },
            py::arg("seed"), py::arg("key"), py::arg("variant"), py::arg("max_scale") = 1.25,
            "The transform augmented() applies, as a dict (quarter_turns, scale, shift).")
        .def(
            "augmented",
            [](const ProgressiveMesh& pm, uint64_t seed, uint64_t key, uint32_t variant, double max_scale) {
                py::gil_scoped_release release;
                return transform_positions(pm, random_grid_transform(pm, seed, key, variant, max_scale));
            },
            py::arg("seed"), py::arg("key"), py::arg("variant"), py::arg("max_scale") = 1.25,
            R"doc(Augmentation without simplifying again: a random quarter turn about y, a per-axis scale in
[1, max_scale] reduced where the mesh would not fit, and a shift that keeps it inside the grid, drawn
from (seed, key, variant) alone (variant 0 is the identity). Scales of at least 1 never merge cells.)doc")
        .def("__eq__", &same_progressive, py::is_operator())
        .def(py::pickle(&progressive_state, &progressive_from_state))
        .def("__repr__", [](const ProgressiveMesh& pm) {
            return "<pmtok.ProgressiveMesh M0 " + std::to_string(pm.base.faces.size()) + " faces, " +
                   std::to_string(pm.splits.size()) + " vsplits, bins " + std::to_string(pm.base.bins) + ">";
        });
}

}  // namespace pmtok::python
