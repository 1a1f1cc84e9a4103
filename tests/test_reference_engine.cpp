// Engine::reference against the authors' own sequences (zx1239856/VertexRegen at 48a2692, run as
// quantized_edge_collapse(vertices, faces, 128) then tokenize_mesh): the dev corpus sequences in
// ../shared/reference (skipped when absent) and data/bunny.obj's, checked in as golden data.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pmtok/error.hpp"
#include "pmtok/pipeline.hpp"

using namespace pmtok;
namespace fs = std::filesystem;

namespace {

struct ReferenceCase {
    std::string path;
    bool accepted = false;
    std::vector<Token> tokens;
};

std::vector<ReferenceCase> read_cases(const fs::path& jsonl) {
    std::vector<ReferenceCase> cases;
    std::ifstream in(jsonl);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const nlohmann::json j = nlohmann::json::parse(line);
        ReferenceCase c;
        c.path = j.at("path").get<std::string>();
        c.accepted = j.at("status").get<std::string>() == "accepted";
        if (c.accepted) c.tokens = j.at("tokens").get<std::vector<Token>>();
        cases.push_back(std::move(c));
    }
    return cases;
}

EncodeResult encode_as_reference(const std::string& path) {
    EncodeOptions options;
    options.engine = Engine::reference;
    return encode_file(path, options);
}

// Where two sequences first differ (the shorter length when one is a prefix of the other).
size_t first_difference(const std::vector<Token>& a, const std::vector<Token>& b) {
    size_t i = 0;
    while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
    return i;
}

}  // namespace

TEST(ReferenceEngine, DevCorpusSequencesEqualTheReferences) {
    const fs::path jsonl = fs::path(PMTOK_REFERENCE_DIR) / "dev_reference_tokens.jsonl";
    const fs::path corpus = fs::path(PMTOK_CORPUS_DIR) / "dev";
    if (!fs::exists(jsonl) || !fs::exists(corpus)) GTEST_SKIP() << "no reference sequences at " << jsonl;
    const std::vector<ReferenceCase> cases = read_cases(jsonl);
    ASSERT_EQ(cases.size(), 216u);
    size_t accepted = 0, identical = 0, rejected = 0, both_rejected = 0;
    std::ostringstream differences;
    for (const ReferenceCase& c : cases) {
        const EncodeResult r = encode_as_reference((corpus / c.path).string());
        if (c.accepted) {
            ++accepted;
            if (r.tokens == c.tokens) {
                ++identical;
                continue;
            }
            differences << "  " << c.path << ": ";
            if (!r.accepted()) differences << "rejected (" << to_string(r.prepared.rejection) << ")\n";
            else
                differences << "first difference at token " << first_difference(r.tokens, c.tokens) << " of "
                            << c.tokens.size() << " (ours " << r.tokens.size() << ")\n";
        } else {
            ++rejected;
            if (!r.accepted()) ++both_rejected;
            else differences << "  " << c.path << ": the reference rejects it, we accept it\n";
        }
    }
    std::cout << "reference engine: " << identical << "/" << accepted << " identical, " << both_rejected << "/"
              << rejected << " rejected by both\n"
              << differences.str();
    EXPECT_EQ(accepted, 172u);
    EXPECT_EQ(identical, accepted) << differences.str();
    EXPECT_EQ(both_rejected, rejected) << differences.str();
}

namespace {

std::vector<Token> tokens_from_hex(const std::string& hex) {
    std::vector<Token> tokens;
    for (size_t i = 0; i + 1 < hex.size(); i += 2) tokens.push_back(Token(std::stoul(hex.substr(i, 2), nullptr, 16)));
    return tokens;
}

}  // namespace

// tests/golden/reference_data_tokens.json: the reference's sequence of data/bunny.obj and its
// rejection of data/teapot.obj (provenance in the file).
TEST(ReferenceEngine, BundledMeshesEqualTheReferenceGolden) {
    std::ifstream in(std::string(PMTOK_TESTS_DIR) + "/golden/reference_data_tokens.json");
    ASSERT_TRUE(in) << "missing tests/golden/reference_data_tokens.json";
    const nlohmann::json golden = nlohmann::json::parse(in);
    ASSERT_EQ(golden.at("meshes").size(), 2u);
    for (const nlohmann::json& m : golden.at("meshes")) {
        const std::string name = fs::path(m.at("path").get<std::string>()).filename().string();
        const EncodeResult r = encode_as_reference(std::string(PMTOK_DATA_DIR) + "/" + name);
        if (m.at("status") == "rejected") {
            EXPECT_FALSE(r.accepted()) << name;
            continue;
        }
        const std::vector<Token> expected = tokens_from_hex(m.at("tokens_hex").get<std::string>());
        ASSERT_EQ(expected.size(), m.at("count").get<size_t>()) << name;
        ASSERT_TRUE(r.accepted()) << name << ": " << r.prepared.detail;
        EXPECT_EQ(r.tokens.size(), expected.size()) << name;
        EXPECT_EQ(first_difference(r.tokens, expected), expected.size()) << name;
        EXPECT_TRUE(r.tokens == expected) << name;
        // The cgal engine, on pmtok's preparation, does not give the reference's sequence here.
        EncodeOptions cgal;
        cgal.engine = Engine::cgal;
        EXPECT_NE(encode_file(std::string(PMTOK_DATA_DIR) + "/" + name, cgal).tokens, expected) << name;
    }
}

TEST(ReferenceEngine, DecodesExactlyAtEveryLevel) {
    const EncodeResult r = encode_as_reference(std::string(PMTOK_DATA_DIR) + "/bunny.obj");
    ASSERT_TRUE(r.accepted());
    const VerifyResult v = verify_roundtrip(r.tokens, Vocabulary::reference(128), r.prepared.mesh);
    EXPECT_TRUE(v.exact) << v.problem;
    EXPECT_EQ(v.levels_checked, r.progressive.splits.size() + 1);  // M0 and every split
}

TEST(ReferenceEngine, NamesItself) {
    EXPECT_STREQ(to_string(Engine::reference), "reference");
    EXPECT_EQ(engine_from_string("reference"), Engine::reference);
    EXPECT_EQ(encoder_description(Engine::reference), std::string("pmtok ") + PMTOK_VERSION + ", engine reference");
}

// The reference's cleaning is CGAL's soup repair, so pmtok's repair does not combine with it.
TEST(ReferenceEngine, RefusesRepair) {
    EncodeOptions options;
    options.engine = Engine::reference;
    options.repair = true;
    try {
        encode_file(std::string(PMTOK_DATA_DIR) + "/bunny.obj", options);
        FAIL() << "repair with the reference preparation was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::invalid_argument);
        EXPECT_NE(std::string(e.what()).find("reference"), std::string::npos) << e.what();
    }
}

// Where the reference's preparation differs from §1: it normalizes over every vertex, so a stray
// vertex moves the grid (and is then dropped).
TEST(ReferenceEngine, PreparationNormalizesOverEveryVertex) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {3, 0, 0}};  // vertex 4 is unreferenced
    m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    PrepareOptions options(128);
    options.preparation = Preparation::reference;
    const Prepared ref = prepare(m, options);
    const Prepared own = prepare(m);
    ASSERT_TRUE(ref.accepted()) << ref.detail;
    ASSERT_TRUE(own.accepted()) << own.detail;
    EXPECT_EQ(ref.mesh.positions.size(), 4u);  // the stray vertex is dropped, after it set the bounds
    uint16_t ref_max_x = 0, own_max_x = 0;
    for (const GridPoint& p : ref.mesh.positions) ref_max_x = std::max(ref_max_x, p[0]);
    for (const GridPoint& p : own.mesh.positions) own_max_x = std::max(own_max_x, p[0]);
    EXPECT_EQ(own_max_x, 127);
    EXPECT_EQ(ref_max_x, 42);  // x = 1 of a box 3 wide: floor(((1 - 1.5) * 2 / 3 + 1) / 2 * 128)
    EXPECT_EQ(check_oriented_manifold(ref.mesh), Rejection::none);
}
