// Decoding: whole sequences, levels, the guided-decoding state machine, one row or a batch.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/error.hpp"
#include "pmtok/pipeline.hpp"
#include "pmtok/prepare.hpp"

namespace pmtok::python {
namespace {

const char* phase_name(Decoder::Phase p) {
    switch (p) {
        case Decoder::Phase::start: return "start";
        case Decoder::Phase::base: return "base";
        case Decoder::Phase::splits: return "splits";
        case Decoder::Phase::done: return "done";
    }
    return "done";
}

DecoderOptions decoder_options(const py::object& max_tokens, bool canonical_base) {
    DecoderOptions o;
    o.max_tokens = max_tokens.is_none() ? 0 : max_tokens.cast<size_t>();
    o.canonical_base = canonical_base;
    return o;
}

// A bool array of the vocabulary's size from the decoder's bit mask.
py::array_t<bool> mask_array(const Decoder& d) {
    const size_t n = d.vocabulary().size();
    std::vector<uint64_t> words = d.allowed();
    py::array_t<bool> a(static_cast<py::ssize_t>(n));
    bool* p = a.mutable_data();
    for (size_t t = 0; t < n; ++t) p[t] = (words[t >> 6] >> (t & 63)) & 1;
    return a;
}

// A writeable C-contiguous bool array of shape (rows, vocab), or a new one.
py::array_t<bool> mask_out(const py::object& mask, size_t rows, size_t vocab) {
    if (mask.is_none()) return py::array_t<bool>({py::ssize_t(rows), py::ssize_t(vocab)});
    if (!py::isinstance<py::array>(mask) || mask.cast<py::array>().dtype().kind() != 'b')
        throw py::type_error("mask: expected a numpy bool array");
    auto a = py::reinterpret_borrow<py::array_t<bool>>(mask);
    if (a.ndim() != 2 || size_t(a.shape(0)) != rows || size_t(a.shape(1)) != vocab)
        throw py::value_error("mask: expected shape (" + std::to_string(rows) + ", " + std::to_string(vocab) + ")");
    if (!(a.flags() & py::array::c_style) || !a.writeable())
        throw py::value_error("mask: expected a writeable C-contiguous array");
    return a;
}

// Decoder(bins=128, scheme='vertexregen', max_tokens=300, canonical_base=True)
std::string options_repr(const Vocabulary& v, const DecoderOptions& o) {
    return "bins=" + std::to_string(v.bins) + ", scheme='" + to_string(v.scheme) + "'" +
           (o.max_tokens ? ", max_tokens=" + std::to_string(o.max_tokens) : std::string()) +
           (o.canonical_base ? ", canonical_base=True" : "");
}

std::string decoder_repr(const Decoder& d) {
    return "<pmtok.Decoder " + options_repr(d.vocabulary(), d.options()) + ": phase '" + phase_name(d.phase()) +
           "', position " + std::to_string(d.position()) + ", " + std::to_string(d.splits_applied()) + " vsplits>";
}

std::string batch_decoder_repr(const BatchDecoder& b) {
    size_t done = 0;
    for (size_t i = 0; i < b.size(); ++i) done += b.row(i).phase() == Decoder::Phase::done;
    return "<pmtok.BatchDecoder batch_size=" + std::to_string(b.size()) + ", " +
           options_repr(b.vocabulary(), b.options()) + ": " + std::to_string(done) + " rows done>";
}

}  // namespace

void bind_decode(py::module_& m) {
    m.def(
        "decode",
        [](const py::handle& tokens, uint32_t bins, const py::object& splits, const py::object& max_faces,
           const py::object& scheme, const py::object& max_tokens) {
            if (!splits.is_none() && !max_faces.is_none())
                throw py::value_error("decode: give splits or max_faces, not both");
            const std::vector<Token> t = to_tokens(tokens);
            const Vocabulary vocab = vocabulary_of_tokens(t, bins, scheme);
            const DecoderOptions options = decoder_options(max_tokens, false);
            QuantizedMesh q;
            {
                py::gil_scoped_release release;
                if (!splits.is_none()) q = decode_level(t, vocab, splits.cast<size_t>(), options);
                else if (!max_faces.is_none()) q = decode_max_faces(t, vocab, max_faces.cast<size_t>(), options);
                else q = reconstruct(decode(t, vocab, options));
            }
            return mesh_tuple(q);
        },
        py::arg("tokens"), py::kw_only(), py::arg("bins") = 128, py::arg("splits") = py::none(),
        py::arg("max_faces") = py::none(), py::arg("scheme") = py::none(), py::arg("max_tokens") = py::none(), R"doc(
Decodes tokens into ``(grid_vertices uint16 (N, 3), faces int64 (M, 3))``: the finest level, or the
mesh after ``splits`` vsplits, or the finest level with at most ``max_faces`` faces. A whole decode
checks the whole sequence; with splits or max_faces only the tokens up to that level are read.
Raises InvalidSequenceError naming the token position and reason. ``scheme`` ("vertexregen" or
"compact") says how the tokens are laid out; by default token 0 says (scheme_of), and a scheme
that disagrees with it raises InvalidArgumentError. With ``max_tokens`` the tokens must keep the
budget exactly as Decoder(max_tokens=...).feed() does. Use dequantize() for coordinates in [-1, 1].)doc");

    m.def(
        "dequantize",
        [](const py::handle& grid_vertices, uint32_t bins) {
            if (bins < kMinBins || bins > kMaxBins) throw py::value_error("bins: out of range");
            const std::vector<GridPoint> g = to_grid_points(grid_vertices, bins);
            std::vector<Vec3> out(g.size());
            for (size_t i = 0; i < g.size(); ++i)
                for (int c = 0; c < 3; ++c) out[i][c] = dequantize_coordinate(g[i][c], bins);
            return from_positions(out);
        },
        py::arg("grid_vertices"), py::arg("bins") = 128,
        "Grid coordinates to cell centres in [-1, 1]: (q + 0.5) / bins * 2 - 1 (float64).");

    m.def(
        "verify",
        [](const py::handle& tokens, const py::tuple& expected, const py::args& positional, const py::object& bins_arg,
           const py::object& scheme) {
            const uint32_t bins = bins_argument("verify", positional, bins_arg);
            if (expected.size() != 2) throw py::value_error("expected: a (grid_vertices, faces) pair");
            const std::vector<Token> t = to_tokens(tokens);
            const QuantizedMesh q = to_quantized_mesh(expected[0], expected[1], bins);
            const Vocabulary vocab = vocabulary_of_tokens(t, bins, scheme);
            VerifyResult v;
            {
                py::gil_scoped_release release;
                v = verify_roundtrip(t, vocab, q);
            }
            py::dict d;
            d["exact"] = v.exact;
            d["levels_checked"] = v.levels_checked;
            d["problem"] = v.problem;
            return d;
        },
        py::arg("tokens"), py::arg("expected"), py::arg("bins") = py::none(), py::arg("scheme") = py::none(),
        R"doc(
Decodes ``tokens`` through the decoder, proves every level an oriented manifold with unique
positions, and compares the finest level with ``expected`` = (grid_vertices, faces) as sets of
oriented faces. Returns {"exact": bool, "levels_checked": int, "problem": str}. ``bins`` (default
128) and ``scheme`` (default: the one token 0 names) are keywords; bins given positionally still
works, with a DeprecationWarning.)doc");

    py::class_<Decoder>(m, "Decoder", R"doc(
The token-by-token decoder with the exact valid-next-token mask, for guided sampling.

``feed(t)`` accepts or refuses one token (a refused token changes nothing); ``allowed()`` is a bool
array, one entry per vocabulary id, True exactly where feed would accept. Every accepted prefix can
be completed. With ``max_tokens``, tokens after which the sequence could not end with <eos> within
that many tokens are refused, and M0 must stay a manifold after every face (docs/format.md).
``scheme`` ("vertexregen", the default, or "compact") is the token layout it reads.)doc")
        .def(py::init([](uint32_t bins, const py::object& max_tokens, bool canonical_base, const std::string& scheme) {
                 return Decoder(vocabulary_for(bins, scheme), decoder_options(max_tokens, canonical_base));
             }),
             py::arg("bins") = 128, py::kw_only(), py::arg("max_tokens") = py::none(),
             py::arg("canonical_base") = false, py::arg("scheme") = "vertexregen")
        .def(
            "feed",
            [](Decoder& d, int64_t token) {
                if (token < 0 || token > 65535) return false;
                return d.feed(Token(token)).ok();
            },
            py::arg("token"), "Feeds one token; True when accepted. A refused token leaves the decoder unchanged.")
        .def(
            "feed_error",
            [](Decoder& d, int64_t token) -> py::object {
                if (token < 0 || token > 65535) return py::str("out_of_vocabulary");
                const FeedResult r = d.feed(Token(token));
                return r.ok() ? py::object(py::none()) : py::object(py::str(to_string(r.error)));
            },
            py::arg("token"),
            "Feeds one token; None when accepted, else the reason it was refused (e.g. 't_occupied').")
        .def(
            "accepts", [](const Decoder& d, int64_t t) { return t >= 0 && t <= 65535 && d.accepts(Token(t)); },
            py::arg("token"), "What feed() would say, without feeding.")
        .def("allowed", &mask_array, "A bool array of vocabulary size: True where feed() would accept the token.")
        .def_property_readonly(
            "phase", [](const Decoder& d) { return phase_name(d.phase()); },
            "'start', 'base' (M0), 'splits' or 'done'.")
        .def_property_readonly("position", &Decoder::position, "Tokens accepted so far.")
        .def_property_readonly("splits_applied", &Decoder::splits_applied)
        .def_property_readonly("at_split_boundary", &Decoder::at_split_boundary)
        .def_property_readonly("done", [](const Decoder& d) { return d.phase() == Decoder::Phase::done; })
        .def_property_readonly("vocab_size", [](const Decoder& d) { return d.vocabulary().size(); })
        .def_property_readonly("bins", [](const Decoder& d) { return d.vocabulary().bins; })
        .def_property_readonly(
            "scheme", [](const Decoder& d) { return std::string(to_string(d.vocabulary().scheme)); },
            "'vertexregen', 'compact', 'compact-v2' or 'compact-v1': how the tokens are read.")
        .def(
            "mesh", [](const Decoder& d) { return mesh_tuple(d.mesh()); },
            "The current mesh (grid_vertices, faces): M0's completed faces, or the mesh after the last vsplit.")
        .def("progressive", &Decoder::progressive, "M0 and the vsplits completed so far.")
        .def_property_readonly(
            "max_tokens",
            [](const Decoder& d) -> py::object {
                return d.options().max_tokens ? py::object(py::int_(d.options().max_tokens)) : py::object(py::none());
            },
            "The token budget, or None.")
        .def("reset", &Decoder::reset)
        .def("__repr__", &decoder_repr);

    py::class_<BatchDecoder>(m, "BatchDecoder", R"doc(
B decoders advanced together: ``step(tokens)`` feeds one token to each row and fills a (B, vocab)
bool mask of the next valid tokens in place, with the GIL released. Rows that finish (<eos>) or
refuse their token are reported in the returned status array, never raised: 0 accepted,
1 finished, 2 refused (the row is unchanged), 3 done already (token ignored). A done row's mask
allows only <pad>.)doc")
        .def(py::init([](size_t batch_size, uint32_t bins, const py::object& max_tokens, const std::string& scheme) {
                 return BatchDecoder(batch_size, vocabulary_for(bins, scheme), decoder_options(max_tokens, false));
             }),
             py::arg("batch_size"), py::arg("bins") = 128, py::kw_only(), py::arg("max_tokens") = py::none(),
             py::arg("scheme") = "vertexregen")
        .def_property_readonly("batch_size", &BatchDecoder::size)
        .def_property_readonly("vocab_size", [](const BatchDecoder& b) { return b.vocabulary().size(); })
        .def_property_readonly("bins", [](const BatchDecoder& b) { return b.vocabulary().bins; })
        .def_property_readonly("scheme",
                               [](const BatchDecoder& b) { return std::string(to_string(b.vocabulary().scheme)); })
        .def(
            "allowed",
            [](const BatchDecoder& b, const py::object& mask) {
                py::array_t<bool> out = mask_out(mask, b.size(), b.vocabulary().size());
                auto* p = reinterpret_cast<uint8_t*>(out.mutable_data());
                {
                    py::gil_scoped_release release;
                    b.allowed(p, b.vocabulary().size());
                }
                return out;
            },
            py::arg("mask") = py::none(),
            "Fills (or returns a new) (B, vocab) bool mask of every row's next valid tokens.")
        .def(
            "step",
            [](BatchDecoder& b, const py::handle& tokens, const py::object& mask) {
                auto t = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(tokens);
                if (!t || t.ndim() != 1 || size_t(t.shape(0)) != b.size())
                    throw py::value_error("tokens: expected " + std::to_string(b.size()) + " token ids, one per row");
                py::array_t<uint8_t> status(static_cast<py::ssize_t>(b.size()));
                py::object out = py::none();
                uint8_t* mask_data = nullptr;
                if (!mask.is_none()) {
                    py::array_t<bool> filled = mask_out(mask, b.size(), b.vocabulary().size());
                    mask_data = reinterpret_cast<uint8_t*>(filled.mutable_data());
                    out = filled;
                }
                {
                    py::gil_scoped_release release;
                    b.step(t.data(), reinterpret_cast<BatchDecoder::Step*>(status.mutable_data()));
                    if (mask_data) b.allowed(mask_data, b.vocabulary().size());
                }
                return status;
            },
            py::arg("tokens"), py::arg("mask") = py::none(),
            "Feeds tokens[i] to row i; fills `mask` (if given) with the next valid tokens; returns the status per row.")
        .def(
            "error", [](const BatchDecoder& b, size_t i) { return std::string(to_string(b.error(i))); }, py::arg("row"),
            "Why row i refused its last token ('none' if it did not).")
        .def(
            "decoder", [](BatchDecoder& b, size_t i) -> Decoder& { return b.row(i); }, py::arg("row"),
            py::return_value_policy::reference_internal, "Row i's Decoder (valid while the BatchDecoder lives).")
        .def_property_readonly("done",
                               [](const BatchDecoder& b) {
                                   py::array_t<bool> a(static_cast<py::ssize_t>(b.size()));
                                   for (size_t i = 0; i < b.size(); ++i)
                                       a.mutable_data()[i] = b.row(i).phase() == Decoder::Phase::done;
                                   return a;
                               })
        .def("reset", &BatchDecoder::reset)
        .def("__repr__", &batch_decoder_repr);
}

}  // namespace pmtok::python
