// The dev corpus (../shared/corpus/dev, real meshes made by others): every file is read, then either
// rejected with a named reason or encoded by every engine and decoded back exactly, every level
// checked. Skipped when the corpus is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include "pmtok/error.hpp"
#include "pmtok/io.hpp"
#include "mesh_checks.hpp"
#include "test_support.hpp"
#include "pmtok/pipeline.hpp"

using namespace pmtok;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> corpus_files() {
    const fs::path dir = fs::path(PMTOK_CORPUS_DIR) / "dev";
    std::vector<std::string> files;
    if (!fs::exists(dir / "manifest.csv")) return files;
    for (const auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.is_regular_file() && format_from_path(entry.path().string()) != MeshFormat::unknown)
            files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    const size_t every = pmtok::testing::test_every();
    std::vector<std::string> kept;
    for (size_t i = 0; i < files.size(); i += every) kept.push_back(files[i]);
    return kept;
}

// The mesh of a corpus file, or nothing when it does not read (with its error's kind in `why`).
std::optional<Mesh> read_corpus_mesh(const std::string& path, std::string* why = nullptr) {
    try {
        return read_mesh(path);
    } catch (const Error& e) {
        if (why) *why = to_string(e.kind());
        return std::nullopt;
    }
}

PrepareOptions repair_by(RepairMethod method) {
    PrepareOptions options;
    options.repair = true;
    options.repair_method = method;
    return options;
}

// The dev meshes the default (fast) engine accepts, of those that read.
constexpr size_t kDevMeshesAccepted = 224;

struct EngineTotals {
    size_t accepted = 0, exact = 0, faces = 0, base_faces = 0, vsplits = 0, boundary = 0, tokens = 0;
    size_t spheres = 0, spheres_above_tetrahedron = 0;  // closed genus-0 components of M0
    size_t disks = 0, disks_above_triangle = 0;         // open components with one boundary loop
    double seconds = 0;
};

}  // namespace

TEST(Corpus, EveryMeshIsRejectedWithAReasonOrRoundTripsExactly) {
    const std::vector<std::string> files = corpus_files();
    if (files.empty()) GTEST_SKIP() << "no corpus at " << PMTOK_CORPUS_DIR << "/dev";
    std::map<std::string, size_t> reasons;
    std::map<Engine, EngineTotals> totals;
    size_t unreadable = 0;
    for (const std::string& path : files) {
        std::string why;
        const std::optional<Mesh> mesh = read_corpus_mesh(path, &why);
        if (!mesh) {
            ++unreadable;
            ++reasons["unreadable (" + why + ")"];
            continue;
        }
        for (Engine engine : {Engine::fast, Engine::cgal, Engine::reference}) {
            EncodeOptions options;
            options.engine = engine;
            const auto start = std::chrono::steady_clock::now();
            const EncodeResult r = encode_mesh(*mesh, options);
            if (!r.accepted()) {
                ASSERT_NE(r.prepared.rejection, Rejection::none);
                if (engine == Engine::fast) ++reasons[to_string(r.prepared.rejection)];
                continue;  // the reference engine prepares differently: it may accept what the others reject
            }
            const VerifyResult v = verify_roundtrip(r.tokens, Vocabulary{}, r.prepared.mesh);
            EngineTotals& t = totals[engine];
            t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            ++t.accepted;
            EXPECT_TRUE(v.exact) << path << " (" << to_string(engine) << "): " << v.problem;
            t.exact += v.exact;
            t.faces += r.stats.faces;
            t.base_faces += r.stats.base_faces;
            t.vsplits += r.stats.vsplits;
            t.boundary += r.stats.boundary_vsplits;
            t.tokens += r.stats.tokens;
            for (const checks::Component& c : checks::components(r.progressive.base)) {
                if (c.euler == 2 && c.boundary_loops == 0) ++t.spheres, t.spheres_above_tetrahedron += c.faces > 4;
                if (c.euler == 1 && c.boundary_loops == 1) ++t.disks, t.disks_above_triangle += c.faces > 1;
            }
        }
    }
    std::cout << "corpus: " << files.size() << " files, " << unreadable << " unreadable\n";
    for (const auto& [reason, n] : reasons) std::cout << "  rejected " << reason << ": " << n << "\n";
    for (const auto& [engine, t] : totals) {
        std::cout << "  engine " << to_string(engine) << ": accepted " << t.accepted << ", exact " << t.exact
                  << ", mean faces M " << double(t.faces) / t.accepted << ", mean faces M0 "
                  << double(t.base_faces) / t.accepted << ", boundary split share "
                  << double(t.boundary) / std::max<size_t>(1, t.vsplits) << ", tokens/MeshXL "
                  << double(t.tokens) / (9.0 * t.faces) << ", seconds " << t.seconds << "\n"
                  << "    geometry stopped early: " << t.spheres_above_tetrahedron << " of " << t.spheres
                  << " closed genus-0 components end above a tetrahedron, " << t.disks_above_triangle << " of "
                  << t.disks << " disks above one triangle\n";
        EXPECT_EQ(t.exact, t.accepted);
    }
    if (pmtok::testing::test_every() == 1) {
        EXPECT_EQ(totals[Engine::fast].accepted, kDevMeshesAccepted);
    }
    EXPECT_EQ(totals[Engine::cgal].accepted, totals[Engine::fast].accepted);  // the same preparation
}

TEST(Corpus, RepairKeepsMoreMeshesAndTheyRoundTrip) {
    const std::vector<std::string> files = corpus_files();
    if (files.empty()) GTEST_SKIP() << "no corpus at " << PMTOK_CORPUS_DIR << "/dev";
    size_t plain = 0, repaired = 0, read = 0;
    std::vector<double> removed_share;
    for (const std::string& path : files) {
        const std::optional<Mesh> mesh = read_corpus_mesh(path);
        if (!mesh) continue;
        ++read;
        if (prepare(*mesh).accepted()) {
            ++plain;
            continue;
        }
        const Prepared p = prepare(*mesh, repair_by(RepairMethod::remove));
        if (!p.accepted()) continue;
        ++repaired;
        removed_share.push_back(double(p.report.faces_removed_by_repair) /
                                double(p.report.faces_out + p.report.faces_removed_by_repair));
        const std::vector<Token> tokens = serialize(simplify(p.mesh), Vocabulary{});
        const VerifyResult v = verify_roundtrip(tokens, Vocabulary{}, p.mesh);
        EXPECT_TRUE(v.exact) << path << ": " << v.problem;
    }
    std::sort(removed_share.begin(), removed_share.end());
    std::cout << "corpus: " << read << " read, accepted without repair " << plain << ", with repair "
              << plain + repaired << " (+" << repaired << ")\n";
    if (!removed_share.empty())
        std::cout << "  faces removed by repair (share of faces): min " << removed_share.front() << ", median "
                  << removed_share[removed_share.size() / 2] << ", max " << removed_share.back() << "\n";
    EXPECT_GT(repaired, 0u);  // about 6% of the corpus is non-manifold and most of it is repairable
}

// The cut repair (the default method) on the dev corpus: every mesh is accepted and round-trips
// exactly, or is rejected with a reason; every accepted mesh is an oriented manifold with unique
// positions. Prints what each method accepts and what the cut costs (docs/dataset.md quotes it).
TEST(Corpus, CutRepairKeepsMeshesWholeAndTheyRoundTrip) {
    const std::vector<std::string> files = corpus_files();
    if (files.empty()) GTEST_SKIP() << "no corpus at " << PMTOK_CORPUS_DIR << "/dev";
    size_t read = 0, plain = 0, by_remove = 0, by_cut = 0, cut_lossless = 0, both = 0;
    size_t removed_remove = 0, removed_cut = 0, copies = 0, moved = 0, far = 0, largest = 0;
    size_t m0_remove = 0, m0_cut = 0, tokens_remove = 0, tokens_cut = 0, faces_remove = 0, faces_cut = 0;
    std::map<std::string, size_t> still_rejected;
    for (const std::string& path : files) {
        const std::optional<Mesh> mesh = read_corpus_mesh(path);
        if (!mesh) continue;
        ++read;
        if (prepare(*mesh).accepted()) {
            ++plain;
            continue;
        }
        const Prepared removed = prepare(*mesh, repair_by(RepairMethod::remove));
        const Prepared cut = prepare(*mesh, repair_by(RepairMethod::cut));
        if (!cut.accepted()) {
            EXPECT_FALSE(cut.detail.empty()) << path;
            ++still_rejected[to_string(cut.rejection)];
            continue;
        }
        ASSERT_EQ(check_oriented_manifold(cut.mesh), Rejection::none) << path;
        EXPECT_LE(cut.report.max_displacement, size_t(kMaxNudge)) << path;
        ++by_cut;
        const CleanReport& r = cut.report;
        cut_lossless += r.faces_removed_by_repair == 0;
        removed_cut += r.faces_removed_by_repair;
        copies += r.vertices_cut;
        moved += r.copies_moved;
        far += r.copies_moved_far;
        largest = std::max(largest, r.max_displacement);
        SequenceStats sc;
        const std::vector<Token> tokens = serialize(simplify(cut.mesh), Vocabulary{}, 0, &sc);
        const VerifyResult v = verify_roundtrip(tokens, Vocabulary{}, cut.mesh);
        EXPECT_TRUE(v.exact) << path << ": " << v.problem;
        if (removed.accepted()) {
            ++by_remove;
            removed_remove += removed.report.faces_removed_by_repair;
            SequenceStats sr;
            serialize(simplify(removed.mesh), Vocabulary{}, 0, &sr);
            ++both;
            m0_remove += sr.base_faces, m0_cut += sc.base_faces;
            tokens_remove += sr.tokens, tokens_cut += sc.tokens;
            faces_remove += sr.faces, faces_cut += sc.faces;
        }
    }
    std::cout << "corpus: " << read << " read; accepted without repair " << plain << ", with --repair=remove "
              << plain + by_remove << " (faces removed " << removed_remove << "), with --repair=cut " << plain + by_cut
              << " (" << cut_lossless << " of " << by_cut << " repaired lose no face; faces removed " << removed_cut
              << ")\n";
    std::cout << "  cut: " << copies << " vertex copies, " << moved << " moved, " << far
              << " farther than 1 cell, largest displacement " << largest << "\n";
    for (const auto& [reason, n] : still_rejected) std::cout << "  still rejected: " << reason << " " << n << "\n";
    if (both)
        std::cout << "  meshes both methods repair (" << both << "): M0 faces " << m0_remove << " -> " << m0_cut
                  << ", tokens per face " << double(tokens_remove) / double(faces_remove) << " -> "
                  << double(tokens_cut) / double(faces_cut) << "\n";
    EXPECT_GT(by_cut, 0u);
    EXPECT_GE(by_cut, by_remove);
    EXPECT_GE(cut_lossless * 10, by_cut * 9);  // >= 90% of repaired meshes lose no face
}

// Both schemes on the dev corpus: every compact sequence decodes back exactly (every level checked),
// the vertexregen sequences are the very bytes pmtok wrote before the compact scheme existed, and
// the compact-v2 sequences the bytes pmtok 1.0.0 wrote for --scheme compact (checksums over all of
// them, each taken with the build before the change). Prints the compact
// ratio per corpus source, the share of escaped t and of M0 (docs/performance.md quotes them).
TEST(Corpus, CompactRoundTripsAndVertexRegenBytesAreUnchanged) {
    const std::vector<std::string> files = corpus_files();
    if (files.empty()) GTEST_SKIP() << "no corpus at " << PMTOK_CORPUS_DIR << "/dev";
    uint64_t hash = 1469598103934665603ull, hash_v2 = hash;  // FNV-1a over (length as 8 bytes, tokens as u16 LE) per mesh
    auto mix_into = [](uint64_t& h, const std::vector<Token>& tokens) {
        auto mix = [&](uint8_t b) { h = (h ^ b) * 1099511628211ull; };
        for (int i = 0; i < 8; ++i) mix(uint8_t(uint64_t(tokens.size()) >> (8 * i)));
        for (Token t : tokens) mix(uint8_t(t)), mix(uint8_t(t >> 8));
    };
    struct Totals {
        size_t faces = 0, tokens = 0, base_tokens = 0, vsplits = 0, escapes = 0, joints = 0, vertexregen = 0, v1 = 0,
               v2 = 0;
    };
    std::map<std::string, Totals> by_source;
    size_t meshes = 0;
    const fs::path dev = fs::path(PMTOK_CORPUS_DIR) / "dev";
    for (const std::string& path : files) {
        const std::optional<Mesh> mesh = read_corpus_mesh(path);
        if (!mesh) continue;
        const EncodeResult r = encode_mesh(*mesh);
        if (!r.accepted()) continue;
        ++meshes;
        mix_into(hash, r.tokens);

        // Layout 3 in the order the pipeline writes it, and 0.3.0's layout (compact-v1) in the engine's.
        const Vocabulary compact = Vocabulary::compact(r.prepared.mesh.bins),
                         v1 = Vocabulary::compact_v1(r.prepared.mesh.bins);
        SequenceStats st, st1;
        const std::vector<Token> tokens = serialize(in_sequence_order(r.progressive, Scheme::compact), compact, 0, &st);
        const VerifyResult v = verify_roundtrip(tokens, compact, r.prepared.mesh);
        EXPECT_TRUE(v.exact) << path << ": " << v.problem;
        const std::vector<Token> old = serialize(r.progressive, v1, 0, &st1);
        const VerifyResult vo = verify_roundtrip(old, v1, r.prepared.mesh);
        const Vocabulary v2 = Vocabulary::compact_v2(r.prepared.mesh.bins);
        const std::vector<Token> layout2 = serialize(in_sequence_order(r.progressive, Scheme::compact_v2), v2);
        mix_into(hash_v2, layout2);
        const size_t joints = size_t(std::count_if(tokens.begin(), tokens.end(), [&](Token t) { return compact.is_joint(t); }));
        EXPECT_TRUE(vo.exact) << path << ": compact-v1: " << vo.problem;
        for (const std::string& source : {fs::relative(path, dev).begin()->string(), std::string("all")}) {
            Totals& t = by_source[source];
            t.faces += st.faces, t.tokens += st.tokens, t.base_tokens += st.base_tokens();
            t.vsplits += st.vsplits, t.escapes += st.escapes, t.vertexregen += r.stats.tokens, t.v1 += st1.tokens;
            t.v2 += layout2.size(), t.joints += joints;
        }
    }
    std::cout << "compact scheme on the dev corpus (" << meshes << " meshes), tokens / (9 * faces):\n";
    for (const auto& [source, t] : by_source)
        std::cout << "  " << source << ": compact " << double(t.tokens) / (9.0 * t.faces) << " (bits per face "
                  << double(t.tokens) / t.faces * std::log2(double(Vocabulary::compact(128).size())) << "), compact-v1 "
                  << double(t.v1) / (9.0 * t.faces) << ", compact-v2 " << double(t.v2) / (9.0 * t.faces)
                  << ", joint tokens per vsplit " << double(t.joints) / std::max<size_t>(1, t.vsplits) << ", vertexregen "
                  << double(t.vertexregen) / (9.0 * t.faces) << ", escaped t " << double(t.escapes) / t.vsplits
                  << ", M0 share " << double(t.base_tokens) / t.tokens
                  << ", tokens per vsplit (with <bos> <sep> <eos>) " << double(t.tokens - t.base_tokens) / t.vsplits
                  << "\n";
    if (pmtok::testing::test_every() == 1) {
        EXPECT_EQ(meshes, kDevMeshesAccepted);
    }
    if (pmtok::testing::test_every() == 1) {
        EXPECT_EQ(hash, 0xe6f3458f2ef6cec3ull) << "the vertexregen sequences of the dev corpus changed";
        EXPECT_EQ(hash_v2, 0x67a18799ccb3479full) << "the compact-v2 sequences are not 1.0.0's --scheme compact";
    }
    EXPECT_LE(double(by_source["all"].tokens) / (9.0 * by_source["all"].faces), 0.35);
}
