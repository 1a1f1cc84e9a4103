#include "cases.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pmtok/error.hpp"
#include "pmtok/io.hpp"
#include "pmtok/progressive.hpp"
#include "tests/generators.hpp"

namespace bench {

Case::Case(std::string name, std::string size_class, uint32_t bins, Loader load)
    : name_(std::move(name)), size_class_(std::move(size_class)), bins_(bins), load_(std::move(load)) {}

const std::vector<pmtok::QuantizedMesh>& Case::meshes() {
    if (loaded_) return meshes_;
    loaded_ = true;
    summary_ = CaseSummary{};
    std::vector<pmtok::Mesh> inputs = load_(summary_);
    summary_.inputs += inputs.size();
    for (pmtok::Mesh& in : inputs) {
        const size_t input_faces = in.faces.size();
        pmtok::Prepared p = pmtok::prepare(in, {bins_});
        in = pmtok::Mesh{};  // the soup is no longer needed
        if (!p.accepted()) {
            ++summary_.rejected;
            ++summary_.rejections[pmtok::to_string(p.rejection)];
            if (inputs.size() == 1)
                std::fprintf(stderr, "[case %s] rejected: %s: %s\n", name_.c_str(), pmtok::to_string(p.rejection),
                             p.detail.c_str());
            continue;
        }
        summary_.input_faces += input_faces;
        summary_.faces += p.mesh.faces.size();
        summary_.vertices += p.mesh.positions.size();
        summary_.vertices_merged += p.report.vertices_merged;
        summary_.faces_dropped += p.report.degenerate_faces + p.report.duplicate_faces + p.report.opposite_faces;
        meshes_.push_back(std::move(p.mesh));
    }
    std::fprintf(stderr,
                 "[case %s] bins %u: %zu inputs, %zu unreadable, %zu rejected, %zu accepted; faces %zu -> %zu, "
                 "%zu vertices, %zu merged, %zu faces dropped\n",
                 name_.c_str(), bins_, summary_.inputs, summary_.unreadable, summary_.rejected, meshes_.size(),
                 summary_.input_faces, summary_.faces, summary_.vertices, summary_.vertices_merged,
                 summary_.faces_dropped);
    for (const auto& [why, n] : summary_.rejections)
        std::fprintf(stderr, "[case %s]   rejected %s: %zu\n", name_.c_str(), why.c_str(), n);
    return meshes_;
}

const CaseSummary& Case::summary() {
    meshes();
    return summary_;
}

static_assert(size_t(pmtok::Scheme::compact_v2) + 1 == Case::kSchemes, "a slot per scheme");

const std::vector<std::vector<pmtok::Token>>& Case::tokens(pmtok::Scheme scheme) {
    const size_t k = size_t(scheme);
    if (encoded_) return tokens_[k];
    encoded_ = true;
    for (const pmtok::QuantizedMesh& m : meshes()) {
        const pmtok::ProgressiveMesh pm = pmtok::simplify(m, pmtok::Engine::fast);
        for (pmtok::Scheme s : pmtok::all_schemes()) {
            pmtok::SequenceStats stats;
            tokens_[size_t(s)].push_back(pmtok::serialize(pmtok::in_sequence_order(pm, s), vocabulary(s), 0, &stats));
            token_count_[size_t(s)] += stats.tokens;
            if (s == pmtok::Scheme::vertexregen) vsplits_ += stats.vsplits;
        }
    }
    return tokens_[k];
}

size_t Case::vsplits() {
    tokens();
    return vsplits_;
}

size_t Case::token_count(pmtok::Scheme scheme) {
    tokens();
    return token_count_[size_t(scheme)];
}

void Case::release() {
    meshes_ = {};
    for (auto& t : tokens_) t = {};
    for (size_t& n : token_count_) n = 0;
    // The summary stays valid; a later call to meshes() reloads.
    loaded_ = encoded_ = false;
    vsplits_ = 0;
}

namespace {

// One CSV record (RFC 4180 quoting: fields may be quoted, "" is a quote inside quotes).
std::vector<std::string> split_csv(const std::string& line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
            else if (c == '"') quoted = false;
            else fields.back() += c;
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            fields.emplace_back();
        } else if (c != '\r') {
            fields.back() += c;
        }
    }
    return fields;
}

Case::Loader generated(std::function<pmtok::Mesh()> make) {
    return [make](CaseSummary&) { return std::vector<pmtok::Mesh>{make()}; };
}

Case::Loader files(std::vector<std::string> paths) {
    return [paths](CaseSummary& summary) {
        std::vector<pmtok::Mesh> meshes;
        for (const std::string& path : paths) {
            try {
                meshes.push_back(pmtok::read_mesh(path));
            } catch (const pmtok::Error& e) {
                ++summary.unreadable;
                std::fprintf(stderr, "[case] cannot read %s: %s\n", path.c_str(), e.what());
            }
        }
        return meshes;
    };
}

}  // namespace

std::vector<std::string> corpus_files(const std::string& corpus_dir, size_t min_faces, size_t max_faces) {
    std::vector<std::string> out;
    std::ifstream in(corpus_dir + "/manifest.csv");
    if (!in) return out;
    std::string line;
    if (!std::getline(in, line)) return out;
    const std::vector<std::string> header = split_csv(line);
    const auto path_col = std::find(header.begin(), header.end(), "path") - header.begin();
    const auto faces_col = std::find(header.begin(), header.end(), "faces") - header.begin();
    if (size_t(path_col) == header.size() || size_t(faces_col) == header.size()) return out;
    while (std::getline(in, line)) {
        const std::vector<std::string> f = split_csv(line);
        if (f.size() <= size_t(std::max(path_col, faces_col))) continue;
        size_t faces = 0;
        try {
            faces = std::stoul(f[faces_col]);
        } catch (...) {
            continue;
        }
        if (faces >= min_faces && faces <= max_faces) out.push_back(corpus_dir + "/" + f[path_col]);
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::shared_ptr<Case>> make_cases(const CaseOptions& o) {
    namespace gen = pmtok::gen;
    std::vector<std::shared_ptr<Case>> cases;
    auto add = [&](std::string name, std::string size_class, uint32_t bins, Case::Loader load) {
        cases.push_back(std::make_shared<Case>(std::move(name), std::move(size_class), bins, std::move(load)));
    };
    const uint32_t gb = o.generated_bins;
    // Tori with exactly 1k, 10k, 100k, 1M faces (2 nu nv); quads within 2:1 of square.
    add("torus_1k", "1k", gb, generated([] { return gen::torus(25, 20); }));
    add("torus_10k", "10k", gb, generated([] { return gen::torus(100, 50); }));
    add("torus_100k", "100k", gb, generated([] { return gen::torus(250, 200); }));
    add("torus_1M", "1M", gb, generated([] { return gen::torus(1000, 500); }));
    // Icospheres: 20 * 4^level faces.
    add("ico3_1280", "1k", gb, generated([] { return gen::icosphere(3); }));
    add("ico5_20k", "10k", gb, generated([] { return gen::icosphere(5); }));
    add("ico6_82k", "100k", gb, generated([] { return gen::icosphere(6); }));
    add("ico8_1.3M", "1M", gb, generated([] { return gen::icosphere(8); }));
    for (const char* sample : {"bunny", "teapot"}) {
        const std::string path = o.data_dir + "/" + sample + ".obj";
        if (std::filesystem::exists(path)) add(sample, "data", o.sample_bins, files({path}));
    }
    std::vector<std::string> corpus = corpus_files(o.corpus_dir, o.corpus_min_faces, o.corpus_max_faces);
    if (!corpus.empty()) add("corpus_dev", "corpus", o.sample_bins, files(corpus));
    return cases;
}

}  // namespace bench
