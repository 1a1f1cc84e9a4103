// pmtok_bench: pmtok's encoder, decoder and sampling mask against CGAL edge_collapse, OpenMesh's
// decimater and meshoptimizer, all on the same accepted quantized meshes. See docs/performance.md.
//
// Own flags (everything else goes to Google Benchmark):
//   --smoke            one iteration of every benchmark, the 1M-face meshes left out (for CI)
//   --min-time=S       minimum time per benchmark for the meshes below 1M faces (default 0.5)
//   --list             print the cases (faces, bins, merges) and exit
//   --sample-bins=N    bins for the data/ samples and the corpus (default 128)
//   --generated-bins=N bins for the generated meshes (default 4096)
//   --data=DIR         data/ samples (default: the source tree's data/)
//   --corpus=DIR       corpus with manifest.csv (default: <repo>/../shared/corpus/dev)
//
// Counters: faces (of the prepared input, summed over a case's meshes), ns_per_face (time per
// iteration / faces), final_faces (what the tool left), vsplits_per_s (decode), ns_per_token (decode,
// feed, mask).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "cases.hpp"
#include "latency.hpp"
#include "peers.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"
#include "pmtok/tokens.hpp"

#ifndef PMTOK_DATA_DIR
#define PMTOK_DATA_DIR "data"
#endif
#ifndef PMTOK_CORPUS_DIR
#define PMTOK_CORPUS_DIR "../shared/corpus/dev"
#endif

namespace {

using bench::Case;
using Counter = benchmark::Counter;

struct Options {
    bool smoke = false, list = false;
    double min_time = 0.5;
    uint32_t sample_bins = 128, generated_bins = 4096;
    std::string data_dir = PMTOK_DATA_DIR, corpus_dir = PMTOK_CORPUS_DIR;
};

// ---- per-case caches: only the case being benchmarked keeps its peers' structures ----------------

struct Derived {
    std::vector<pmtok::ProgressiveMesh> progressive;  // fast engine, for the serialize stage
    std::vector<bench::CgalEdgeCollapse> cgal;
    std::vector<bench::OpenMeshDecimater> openmesh;
    std::vector<bench::MeshoptSimplify> meshopt;
};

Case* g_current = nullptr;
std::unique_ptr<Derived> g_derived;

Derived& use(Case& c) {
    if (g_current != &c) {
        if (g_current) g_current->release();
        g_derived = std::make_unique<Derived>();
        g_current = &c;
    }
    return *g_derived;
}

void set_face_counters(benchmark::State& state, Case& c, size_t final_faces) {
    const double n = double(state.iterations());
    state.counters["faces"] = Counter(double(c.faces()));
    state.counters["meshes"] = Counter(double(c.meshes().size()));
    state.counters["bins"] = Counter(double(c.bins()));
    state.counters["final_faces"] = Counter(double(final_faces));
    // rate of (faces * 1e-9) per second, inverted: nanoseconds per face.
    state.counters["ns_per_face"] = Counter(double(c.faces()) * n * 1e-9, Counter::kIsRate | Counter::kInvert);
}

// ---- pmtok --------------------------------------------------------------------------------------

void encode(benchmark::State& state, Case* c, pmtok::Engine engine) {
    use(*c);
    const auto& meshes = c->meshes();
    const pmtok::Vocabulary vocab = c->vocabulary();
    size_t final_faces = 0;
    bool first = true;
    double setup = 0, collapse = 0;  // seconds, over all iterations
    for (auto _ : state) {
        for (const pmtok::QuantizedMesh& m : meshes) {
            pmtok::SimplifyReport report;
            const pmtok::ProgressiveMesh pm = pmtok::simplify(m, engine, &report);
            const std::vector<pmtok::Token> tokens = pmtok::serialize(pm, vocab);
            benchmark::DoNotOptimize(tokens.data());
            if (first) final_faces += pm.base.faces.size();
            setup += report.setup_seconds, collapse += report.collapse_seconds;
        }
        first = false;
    }
    set_face_counters(state, *c, final_faces);
    // The phases of simplify() per face, so that the scaling table can show which one grows.
    const double face_iterations = double(c->faces()) * double(state.iterations());
    state.counters["setup_ns_per_face"] = Counter(setup * 1e9 / face_iterations);
    state.counters["collapse_ns_per_face"] = Counter(collapse * 1e9 / face_iterations);
}

// check_oriented_manifold alone: what validating a mesh costs on its own (the decoder runs it on M0; simplify()
// checks its preconditions while building its corner table instead).
void stage_validate(benchmark::State& state, Case* c) {
    use(*c);
    const auto& meshes = c->meshes();
    for (auto _ : state)
        for (const pmtok::QuantizedMesh& m : meshes) benchmark::DoNotOptimize(pmtok::check_oriented_manifold(m));
    set_face_counters(state, *c, 0);
}

// serialize alone (canonical M0 + the vsplits), from fast-engine progressive meshes.
void stage_serialize(benchmark::State& state, Case* c) {
    Derived& d = use(*c);
    const auto& meshes = c->meshes();
    if (d.progressive.empty())
        for (const pmtok::QuantizedMesh& m : meshes) d.progressive.push_back(pmtok::simplify(m, pmtok::Engine::fast));
    const pmtok::Vocabulary vocab = c->vocabulary();
    for (auto _ : state)
        for (const pmtok::ProgressiveMesh& pm : d.progressive) {
            const std::vector<pmtok::Token> tokens = pmtok::serialize(pm, vocab);
            benchmark::DoNotOptimize(tokens.data());
        }
    set_face_counters(state, *c, 0);
}

// ---- peers --------------------------------------------------------------------------------------

template <typename Peer>
std::vector<Peer>& peers(Derived& d);
template <>
std::vector<bench::CgalEdgeCollapse>& peers(Derived& d) {
    return d.cgal;
}
template <>
std::vector<bench::OpenMeshDecimater>& peers(Derived& d) {
    return d.openmesh;
}
template <>
std::vector<bench::MeshoptSimplify>& peers(Derived& d) {
    return d.meshopt;
}

template <typename Peer>
std::vector<Peer>& built(Case& c) {
    std::vector<Peer>& v = peers<Peer>(use(c));
    if (v.empty())
        for (const pmtok::QuantizedMesh& m : c.meshes()) v.emplace_back(m);
    return v;
}

// Building the peer's structure from the QuantizedMesh.
template <typename Peer>
void peer_build(benchmark::State& state, Case* c) {
    use(*c);
    const auto& meshes = c->meshes();
    for (auto _ : state)
        for (const pmtok::QuantizedMesh& m : meshes) {
            Peer p(m);
            benchmark::DoNotOptimize(&p);
        }
    set_face_counters(state, *c, 0);
}

// Simplification to exhaustion on a fresh copy made outside the timed region.
template <typename Peer>
void peer_collapse(benchmark::State& state, Case* c) {
    std::vector<Peer>& ps = built<Peer>(*c);
    size_t final_faces = 0;
    bool first = true;
    for (auto _ : state) {
        state.PauseTiming();
        for (Peer& p : ps) p.reset();
        state.ResumeTiming();
        for (Peer& p : ps) benchmark::DoNotOptimize(p.run());
        if (first) {
            state.PauseTiming();
            for (Peer& p : ps) final_faces += p.faces();
            state.ResumeTiming();
            first = false;
        }
    }
    set_face_counters(state, *c, final_faces);
}

void peer_meshopt(benchmark::State& state, Case* c) {
    std::vector<bench::MeshoptSimplify>& ps = built<bench::MeshoptSimplify>(*c);
    size_t final_faces = 0;
    bool first = true;
    for (auto _ : state) {
        size_t faces = 0;
        for (bench::MeshoptSimplify& p : ps) faces += p.run();
        if (first) final_faces = faces, first = false;
    }
    set_face_counters(state, *c, final_faces);
}

// ---- decoding -----------------------------------------------------------------------------------

void decode(benchmark::State& state, Case* c) {
    use(*c);
    const auto& sequences = c->tokens();
    const pmtok::Vocabulary vocab = c->vocabulary();
    for (auto _ : state)
        for (const auto& tokens : sequences) {
            const pmtok::ProgressiveMesh pm = pmtok::decode(tokens, vocab);
            benchmark::DoNotOptimize(pm.splits.data());
        }
    const double n = double(state.iterations());
    state.counters["faces"] = Counter(double(c->faces()));
    state.counters["bins"] = Counter(double(c->bins()));
    state.counters["vsplits"] = Counter(double(c->vsplits()));
    state.counters["tokens"] = Counter(double(c->token_count()));
    state.counters["vsplits_per_s"] = Counter(double(c->vsplits()) * n, Counter::kIsRate);
    state.counters["ns_per_token"] = Counter(double(c->token_count()) * n * 1e-9, Counter::kIsRate | Counter::kInvert);
}

// Token-by-token decoding without the mask: the base cost of guided decoding.
void feed(benchmark::State& state, Case* c) {
    use(*c);
    const auto& sequences = c->tokens();
    const pmtok::Vocabulary vocab = c->vocabulary();
    size_t rejected = 0;
    for (auto _ : state)
        for (const auto& tokens : sequences) {
            pmtok::Decoder d(vocab);
            for (pmtok::Token t : tokens) rejected += !d.feed(t).ok();
            benchmark::DoNotOptimize(d.splits_applied());
        }
    if (rejected) state.SkipWithError("the decoder refused a token of a real sequence");
    const double n = double(state.iterations());
    state.counters["bins"] = Counter(double(c->bins()));
    state.counters["tokens"] = Counter(double(c->token_count()));
    state.counters["ns_per_token"] = Counter(double(c->token_count()) * n * 1e-9, Counter::kIsRate | Counter::kInvert);
}

// Guided decoding: allowed(mask) before every token, then feed it. mask_compact runs the compact
// scheme's sequences of the same meshes (fewer tokens, each costing more), mask_compact_v2 1.0.0's
// compact layout, so one run compares the layouts.
void mask(benchmark::State& state, Case* c, pmtok::Scheme scheme = pmtok::Scheme::vertexregen) {
    use(*c);
    const auto& sequences = c->tokens(scheme);
    const pmtok::Vocabulary vocab = c->vocabulary(scheme);
    std::vector<uint64_t> bits((vocab.size() + 63) / 64);
    size_t rejected = 0;
    for (auto _ : state)
        for (const auto& tokens : sequences) {
            pmtok::Decoder d(vocab);
            for (pmtok::Token t : tokens) {
                d.allowed(bits.data());
                rejected += !((bits[t >> 6] >> (t & 63)) & 1);
                rejected += !d.feed(t).ok();
            }
            benchmark::DoNotOptimize(d.splits_applied());
        }
    if (rejected) state.SkipWithError("the mask or the decoder refused a token of a real sequence");
    const double n = double(state.iterations());
    state.counters["bins"] = Counter(double(c->bins()));
    state.counters["tokens"] = Counter(double(c->token_count(scheme)));
    state.counters["vsplits"] = Counter(double(c->vsplits()));
    state.counters["ns_per_token"] =
        Counter(double(c->token_count(scheme)) * n * 1e-9, Counter::kIsRate | Counter::kInvert);
    state.counters["ns_per_vsplit"] = Counter(double(c->vsplits()) * n * 1e-9, Counter::kIsRate | Counter::kInvert);
}

// Where the mask's time goes: allowed() timed per call (steady_clock) and summed by what the next
// token is. Diagnostic only (the clock reads add some ns per call); ns_per_token above is the figure.
enum Slot { kBase, kS0, kS12, kLR, kT0, kT1, kT2, kEnd, kSlots };
const char* const kSlotNames[kSlots] = {"ns_M0",  "ns_s.x", "ns_s.yz", "ns_l_r",
                                        "ns_t.x", "ns_t.y", "ns_t.z",  "ns_bos_sep_eos"};

std::vector<uint8_t> slots_of(const std::vector<pmtok::Token>& tokens, const pmtok::Vocabulary& v) {
    std::vector<uint8_t> out(tokens.size(), kEnd);
    size_t i = 1;
    while (i < tokens.size() && tokens[i] != v.sep) out[i++] = kBase;
    ++i;  // <sep>
    while (i < tokens.size() && tokens[i] != v.eos) {
        out[i++] = kS0, out[i++] = kS12, out[i++] = kS12;
        for (int side = 0; side < 2; ++side) {
            if (tokens[i] == v.nil) out[i++] = kLR;
            else out[i++] = kLR, out[i++] = kLR, out[i++] = kLR;
        }
        out[i++] = kT0, out[i++] = kT1, out[i++] = kT2;
    }
    return out;
}

void mask_breakdown(benchmark::State& state, Case* c) {
    use(*c);
    const auto& sequences = c->tokens();
    const pmtok::Vocabulary vocab = c->vocabulary();
    std::vector<std::vector<uint8_t>> slots;
    for (const auto& tokens : sequences) slots.push_back(slots_of(tokens, vocab));
    std::vector<uint64_t> bits((vocab.size() + 63) / 64);
    double ns[kSlots] = {};
    size_t count[kSlots] = {};
    for (auto _ : state)
        for (size_t k = 0; k < sequences.size(); ++k) {
            pmtok::Decoder d(vocab);
            const auto& tokens = sequences[k];
            for (size_t i = 0; i < tokens.size(); ++i) {
                const auto t0 = std::chrono::steady_clock::now();
                d.allowed(bits.data());
                const auto t1 = std::chrono::steady_clock::now();
                ns[slots[k][i]] += std::chrono::duration<double, std::nano>(t1 - t0).count();
                ++count[slots[k][i]];
                d.feed(tokens[i]);
            }
        }
    state.counters["bins"] = Counter(double(c->bins()));
    for (int i = 0; i < kSlots; ++i)
        if (count[i]) state.counters[kSlotNames[i]] = Counter(ns[i] / double(count[i]));
}

// ---- registration -------------------------------------------------------------------------------

void register_all(const std::vector<std::shared_ptr<Case>>& cases, const Options& o) {
    for (const auto& sp : cases) {
        Case* c = sp.get();
        const bool huge = c->size_class() == "1M";
        if (huge && o.smoke) continue;
        // A sample or corpus whose meshes prepare() all rejects has nothing to measure (loading
        // them here is cheap; generated meshes are always accepted and load lazily).
        if ((c->size_class() == "data" || c->is_aggregate()) && c->meshes().empty()) {
            std::fprintf(stderr, "[case %s] no accepted mesh, not benchmarked\n", c->name().c_str());
            continue;
        }
        // Iterations for the 1M meshes: 2 for the quick tools, 1 for the slow ones.
        auto add = [&](const std::string& what, int huge_iterations, auto&& fn) {
            benchmark::internal::Benchmark* b = benchmark::RegisterBenchmark((what + "/" + c->name()).c_str(), fn);
            b->Unit(benchmark::kMillisecond);
            if (o.smoke) b->Iterations(1);
            else if (huge) b->Iterations(huge_iterations);
            else b->MinTime(o.min_time);
        };
        add("encode_fast", 2, [c](benchmark::State& s) { encode(s, c, pmtok::Engine::fast); });
        add("encode_cgal", 1, [c](benchmark::State& s) { encode(s, c, pmtok::Engine::cgal); });
        add("encode_reference", 1, [c](benchmark::State& s) { encode(s, c, pmtok::Engine::reference); });
        add("cgal_edge_collapse", 1, [c](benchmark::State& s) { peer_collapse<bench::CgalEdgeCollapse>(s, c); });
        add("openmesh_decimater", 1, [c](benchmark::State& s) { peer_collapse<bench::OpenMeshDecimater>(s, c); });
        add("meshopt_simplify", 2, [c](benchmark::State& s) { peer_meshopt(s, c); });
        add("build_cgal_mesh", 2, [c](benchmark::State& s) { peer_build<bench::CgalEdgeCollapse>(s, c); });
        add("build_openmesh", 2, [c](benchmark::State& s) { peer_build<bench::OpenMeshDecimater>(s, c); });
        add("stage_validate", 2, [c](benchmark::State& s) { stage_validate(s, c); });
        add("stage_serialize", 2, [c](benchmark::State& s) { stage_serialize(s, c); });
        add("decode", 2, [c](benchmark::State& s) { decode(s, c); });
        add("feed", 1, [c](benchmark::State& s) { feed(s, c); });
        add("mask", 1, [c](benchmark::State& s) { mask(s, c); });
        add("mask_compact", 1, [c](benchmark::State& s) { mask(s, c, pmtok::Scheme::compact); });
        add("mask_compact_v2", 1, [c](benchmark::State& s) { mask(s, c, pmtok::Scheme::compact_v2); });
        if (c->size_class() == "1k" || c->size_class() == "data")
            add("mask_breakdown", 1, [c](benchmark::State& s) { mask_breakdown(s, c); });
    }
}

bool take_flag(const char* arg, const char* name, std::string* value) {
    const size_t n = std::strlen(name);
    if (std::strncmp(arg, name, n) != 0) return false;
    if (arg[n] == 0 && !value) return true;
    if (arg[n] == '=' && value) return *value = arg + n + 1, true;
    return false;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    std::vector<char*> rest{argv[0]};
    for (int i = 1; i < argc; ++i) {
        std::string v;
        if (take_flag(argv[i], "--smoke", nullptr)) o.smoke = true;
        else if (take_flag(argv[i], "--list", nullptr)) o.list = true;
        else if (take_flag(argv[i], "--min-time", &v)) o.min_time = std::stod(v);
        else if (take_flag(argv[i], "--sample-bins", &v)) o.sample_bins = uint32_t(std::stoul(v));
        else if (take_flag(argv[i], "--generated-bins", &v)) o.generated_bins = uint32_t(std::stoul(v));
        else if (take_flag(argv[i], "--data", &v)) o.data_dir = v;
        else if (take_flag(argv[i], "--corpus", &v)) o.corpus_dir = v;
        else rest.push_back(argv[i]);
    }
    int rest_argc = int(rest.size());
    rest.push_back(nullptr);

    bench::CaseOptions co;
    co.data_dir = o.data_dir;
    co.corpus_dir = o.corpus_dir;
    co.sample_bins = o.sample_bins;
    co.generated_bins = o.generated_bins;
    const std::vector<std::shared_ptr<Case>> cases = bench::make_cases(co);
    if (o.list) {
        std::printf("%-12s %-7s %6s %7s %10s %10s %9s %8s %8s\n", "case", "class", "bins", "meshes", "in_faces",
                    "faces", "vertices", "merged", "dropped");
        for (const auto& c : cases) {
            if (o.smoke && c->size_class() == "1M") continue;
            const bench::CaseSummary& s = c->summary();
            std::printf("%-12s %-7s %6u %7zu %10zu %10zu %9zu %8zu %8zu\n", c->name().c_str(), c->size_class().c_str(),
                        c->bins(), c->meshes().size(), s.input_faces, s.faces, s.vertices, s.vertices_merged,
                        s.faces_dropped);
            c->release();
        }
        return 0;
    }

    benchmark::Initialize(&rest_argc, rest.data());
    if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 1;
    register_all(cases, o);
    bench::register_memory_latency(o.smoke);
    benchmark::AddCustomContext("pmtok.generated_bins", std::to_string(co.generated_bins));
    benchmark::AddCustomContext("pmtok.sample_bins", std::to_string(co.sample_bins));
    benchmark::AddCustomContext("pmtok.smoke", o.smoke ? "true" : "false");
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
