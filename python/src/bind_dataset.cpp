// Many inputs at once, token files, and pmtok dataset's training shards.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "pmtok/dataset.hpp"
#include "pmtok/io.hpp"
#include "pmtok/pipeline.hpp"
#include "pmtok/token_file.hpp"

namespace pmtok::python {
namespace {

py::dict summary_dict(const DatasetSummary& s) {
    py::dict d;
    d["units"] = s.units;
    d["status"] = s.status;
    d["reasons"] = s.reasons;
    d["shards"] = s.shards;
    d["shards_reused"] = s.shards_reused;
    d["sequences"] = s.sequences;
    d["tokens"] = s.tokens;
    d["faces"] = s.faces;
    d["truncated"] = s.truncated;
    d["seconds"] = s.seconds;
    d["interrupted"] = s.interrupted;
    return d;
}

}  // namespace

void bind_dataset(py::module_& m) {
    m.def(
        "expand_inputs",
        [](const std::vector<std::string>& args) {
            std::vector<std::string> paths;
            for (const InputPath& in : expand_inputs(args)) paths.push_back(in.path);
            return paths;
        },
        py::arg("args"), R"doc(
Expands mesh arguments exactly as the pmtok commands do: a directory becomes its mesh files
(recursively, sorted), "@FILE" the paths listed in FILE (one per line, '#' comments), anything else
is taken as a mesh path. An unreadable list or directory stays in the list, so that encoding it
reports the error.)doc");

    m.def(
        "build_dataset",
        [](const std::vector<std::string>& inputs, const std::string& out, uint32_t bins, const std::string& engine,
           size_t max_faces, size_t max_tokens, size_t shard_size, uint32_t variants, uint64_t seed, bool repair,
           double repair_max, bool verify, unsigned jobs,
           const std::function<void(size_t, size_t)>& progress) {
            DatasetOptions o;
            o.bins = bins;
            o.engine = engine_from_string(engine);
            o.max_faces = max_faces;
            o.max_tokens = max_tokens;
            o.shard_size = shard_size;
            o.variants = variants;
            o.seed = seed;
            o.repair = repair;
            o.repair_max = repair_max;
            o.verify = verify;
            o.jobs = jobs;
            std::function<void(const DatasetProgress&)> report;
            if (progress)
                report = [&](const DatasetProgress& p) {
                    py::gil_scoped_acquire acquire;
                    progress(p.done, p.total);
                };
            DatasetSummary s;
            {
                py::gil_scoped_release release;
                s = build_dataset(inputs, out, o, report);
            }
            return summary_dict(s);
        },
        py::arg("inputs"), py::arg("out"), py::kw_only(), py::arg("bins") = 128, py::arg("engine") = "fast",
        py::arg("max_faces") = 0, py::arg("max_tokens") = 0, py::arg("shard_size") = 1000, py::arg("variants") = 1,
        py::arg("seed") = 0, py::arg("repair") = false, py::arg("repair_max") = 0.05, py::arg("verify") = false,
        py::arg("jobs") = 1, py::arg("progress") = nullptr, R"doc(
What `pmtok dataset` does (docs/dataset.md): tokenizes every (input, variant) into NumPy shards with a
manifest in ``out``; the same bytes whatever ``jobs`` is, and a rerun resumes. ``inputs`` are mesh
paths (see expand_inputs). ``progress(done, total)`` is called as units finish. Returns the summary.)doc");

    m.def(
        "read_token_file",
        [](const std::string& path, uint32_t bins) {
            TokenFile f;
            {
                py::gil_scoped_release release;
                f = read_token_file(path, bins);
            }
            py::dict info;
            info["bins"] = f.vocab.bins;
            info["source"] = f.source;
            info["encoder"] = f.encoder;
            if (f.has_stats) info["stats"] = to_dict(fields(f.stats));
            return py::make_tuple(from_tokens(f.tokens), info);
        },
        py::arg("path"), py::arg("bins") = 128, R"doc(
Reads a token file (json, txt or npy, detected by content) as (tokens uint16, info). JSON files carry
their vocabulary; txt and npy files are read with ``bins``. Raises ReadError or ParseError.)doc");

    m.def(
        "write_token_file",
        [](const std::string& path, const py::handle& tokens, uint32_t bins, const std::string& format,
           const std::string& source, const std::string& engine) {
            TokenFile f;
            f.vocab = Vocabulary::reference(bins);
            f.vocab.validate();
            f.tokens = to_tokens(tokens);
            f.source = source;
            f.encoder = encoder_description(engine_from_string(engine));
            const TokenFormat fmt = format.empty() ? token_format_from_path(path) : token_format_from_string(format);
            py::gil_scoped_release release;
            write_token_file(path, f, fmt);
        },
        py::arg("path"), py::arg("tokens"), py::kw_only(), py::arg("bins") = 128, py::arg("format") = "",
        py::arg("source") = "", py::arg("engine") = "fast", R"doc(
Writes tokens as `pmtok encode` does (json, txt or npy; by default from the extension), under a
temporary name renamed when complete.)doc");

    m.def(
        "truncate_tokens",
        [](const py::handle& tokens, size_t max_tokens, uint32_t bins) {
            const std::vector<Token> t = to_tokens(tokens);
            std::vector<Token> out;
            {
                py::gil_scoped_release release;
                out = truncate_tokens(t, Vocabulary::reference(bins), max_tokens);
            }
            return from_tokens(out);
        },
        py::arg("tokens"), py::arg("max_tokens"), py::arg("bins") = 128, R"doc(
The longest prefix of a whole sequence that ends at a vsplit boundary and, with <eos> appended,
has at most max_tokens tokens: again a valid sequence, a coarser level. Raises MeshRejected
("too_long") when M0 alone does not fit.)doc");
}

}  // namespace pmtok::python
