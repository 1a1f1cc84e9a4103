// The meshes the benchmarks run on. Every case is a list of accepted, prepared meshes (one for a
// generated or sample mesh, many for the corpus aggregate), built lazily on first use so a filtered
// run only pays for what it measures.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pmtok/prepare.hpp"
#include "pmtok/tokens.hpp"

namespace bench {

struct CaseSummary {
    size_t inputs = 0;       // meshes offered (files read / generated)
    size_t unreadable = 0;   // files that could not be read
    size_t rejected = 0;     // meshes prepare() rejected
    size_t input_faces = 0;  // faces before prepare, over the accepted meshes
    size_t faces = 0;        // faces after prepare, over the accepted meshes
    size_t vertices = 0;
    size_t vertices_merged = 0;                // merged by quantization, over the accepted meshes
    size_t faces_dropped = 0;                  // degenerate + duplicate + opposite faces, over the accepted meshes
    std::map<std::string, size_t> rejections;  // reason -> meshes
};

class Case {
public:
    using Loader = std::function<std::vector<pmtok::Mesh>(CaseSummary&)>;

    // size_class: "1k", "10k", "100k", "1M" for generated meshes, "data" or "corpus" otherwise.
    Case(std::string name, std::string size_class, uint32_t bins, Loader load);

    const std::string& name() const { return name_; }
    const std::string& size_class() const { return size_class_; }
    uint32_t bins() const { return bins_; }
    pmtok::Vocabulary vocabulary(pmtok::Scheme scheme = pmtok::Scheme::vertexregen) const {
        return pmtok::Vocabulary::for_scheme(scheme, bins_);
    }
    bool is_aggregate() const { return size_class_ == "corpus"; }

    // The accepted meshes (prepared on first call).
    const std::vector<pmtok::QuantizedMesh>& meshes();
    const CaseSummary& summary();
    size_t faces() { return summary().faces; }

    static constexpr size_t kSchemes = 4;  // pmtok::all_schemes(), kept by the enum's value
    // Fast-engine token sequences of meshes(), one per mesh (encoded on first call), in a scheme.
    const std::vector<std::vector<pmtok::Token>>& tokens(pmtok::Scheme scheme = pmtok::Scheme::vertexregen);
    size_t vsplits();                                                       // over all sequences
    size_t token_count(pmtok::Scheme scheme = pmtok::Scheme::vertexregen);  // over all sequences

    void release();  // drops the cached meshes and sequences

private:
    std::string name_, size_class_;
    uint32_t bins_;
    Loader load_;
    bool loaded_ = false;
    CaseSummary summary_;
    std::vector<pmtok::QuantizedMesh> meshes_;
    bool encoded_ = false;
    std::vector<std::vector<pmtok::Token>> tokens_[kSchemes];
    size_t vsplits_ = 0, token_count_[kSchemes] = {};
};

struct CaseOptions {
    std::string data_dir;    // holds bunny.obj, teapot.obj
    std::string corpus_dir;  // holds manifest.csv
    size_t corpus_min_faces = 200, corpus_max_faces = 5000;
    uint32_t generated_bins = 4096;
    uint32_t sample_bins = 128;
};

// All cases in the order they are benchmarked: generated tori and icospheres (small to large), the
// data/ samples, the corpus aggregate (when the manifest exists).
std::vector<std::shared_ptr<Case>> make_cases(const CaseOptions& options);

// The corpus files of the manifest with a face count in [min_faces, max_faces], as full paths.
std::vector<std::string> corpus_files(const std::string& corpus_dir, size_t min_faces, size_t max_faces);

}  // namespace bench
