// Engine::reference against the authors' own sequences (zx1239856/VertexRegen at 48a2692, run as
// quantized_edge_collapse(vertices, faces, 128) then tokenize_mesh): the dev corpus sequences in
// ../shared/reference (skipped when absent) and data/bunny.obj's, checked in as golden data.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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
