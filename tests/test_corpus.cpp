// The dev corpus (../shared/corpus/dev, real meshes made by others): every file is read, then either
// rejected with a named reason or encoded by both engines and decoded back exactly, every level
// checked. Skipped when the corpus is absent.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>

#include "pmtok/error.hpp"
#include "pmtok/io.hpp"
#include "mesh_checks.hpp"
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
    return files;
}

struct EngineTotals {
    size_t accepted = 0, exact = 0, faces = 0, base_faces = 0, vsplits = 0, boundary = 0, tokens = 0;
    size_t spheres = 0, spheres_above_tetrahedron = 0;  // closed genus-0 components of M0
    size_t disks = 0, disks_above_triangle = 0;           // open components with one boundary loop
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
        Mesh mesh;
        try {
            mesh = read_mesh(path);
        } catch (const Error& e) {
            ++unreadable;
            ++reasons[std::string("unreadable (") + to_string(e.kind()) + ")"];
            continue;
        }
        for (Engine engine : {Engine::fast, Engine::cgal}) {
            EncodeOptions options;
            options.engine = engine;
            const auto start = std::chrono::steady_clock::now();
            const EncodeResult r = encode_mesh(mesh, options);
            if (!r.accepted()) {
                ASSERT_NE(r.prepared.rejection, Rejection::none);
                if (engine == Engine::fast) ++reasons[to_string(r.prepared.rejection)];
                break;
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
}

TEST(Corpus, RepairKeepsMoreMeshesAndTheyRoundTrip) {
    const std::vector<std::string> files = corpus_files();
    if (files.empty()) GTEST_SKIP() << "no corpus at " << PMTOK_CORPUS_DIR << "/dev";
    size_t plain = 0, repaired = 0, read = 0;
    std::vector<double> removed_share;
    for (const std::string& path : files) {
        Mesh mesh;
        try {
            mesh = read_mesh(path);
        } catch (const Error&) {
            continue;
        }
        ++read;
        if (prepare(mesh).accepted()) {
            ++plain;
            continue;
        }
        PrepareOptions options;
        options.repair = true;
        const Prepared p = prepare(mesh, options);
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
