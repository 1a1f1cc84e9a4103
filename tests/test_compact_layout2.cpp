// What layout 2 (compact-v2: 1.0.0's --scheme compact) adds to 0.3.0's (compact-v1): s as a skip from the previous s,
// the batched split order the pipeline writes, its own <bos>, and token files that record the layout
// (0.3.0's files still decode, as compact-v1). test_compact.cpp runs the layout-generic checks
// (every level, the mask, truncation, budgets) on both layouts.
#include <gtest/gtest.h>

#include <algorithm>

#include "generators.hpp"
#include "mask_checks.hpp"
#include "test_support.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/error.hpp"
#include "pmtok/pipeline.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/token_file.hpp"
#include "pmtok/tokens.hpp"

using namespace pmtok;

namespace {

const Vocabulary kV2 = Vocabulary::compact_v2(128), kV1 = Vocabulary::compact_v1(128);
const GridPoint A{0, 0, 0}, B{10, 0, 0}, C{0, 10, 0}, D{0, 0, 10};
// Layout 2 for 128 bins: <bos> 6, coordinate q at 7 + q, low digit d at 135 + d, offset cell i at 647 + i.
constexpr Token bos = 6, eos = 2, sep = 3;
constexpr Token c(int q) { return Token(q + 7); }
constexpr Token low(int d) { return Token(135 + d); }
constexpr Token delta(int dx, int dy, int dz) { return Token(647 + ((dx + 4) * 9 + dy + 4) * 9 + dz + 4); }

// The tetrahedron of the goldens (A 0, D 1, C 2, B 3 as the decoder numbers them), split at A, then at B.
ProgressiveMesh two_splits() {
    const QuantizedMesh base{128, {A, B, C, D}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
    return {base, {VSplit{A, B, D, {3, 3, 3}, true, true}, VSplit{B, C, D, {7, 2, 2}, true, true}}};
}

}  // namespace

TEST(CompactLayout2, GoldenSkipsFromThePreviousS) {
    // Split 0: s = A is vertex 0, the first s: skip 0. (l, r) and t as in compact-v1's golden:
    // (l, r) number 3, t offset (-2, 3, -2) from the anchor (5, 0, 5). t becomes vertex 4.
    // Split 1: s = B is vertex 3; from the previous s (0) up: 1, 2 are passed over, so skip 2. Its t
    // is (7, -3, -3) from the anchor (0, 5, 5): a block and an offset.
    const ProgressiveMesh pm = two_splits();
    const std::vector<Token> tokens = serialize(pm, kV2);
    // clang-format off
    const std::vector<Token> m0 = {
        bos,
        c(0), c(0), c(0),   c(0), c(0), c(10),  c(0), c(10), c(0),   // A D C
        c(0), c(0), c(0),   c(10), c(0), c(0),  c(0), c(0), c(10),   // A B D
        c(0), c(0), c(0),   c(0), c(10), c(0),  c(10), c(0), c(0),   // A C B
        c(0), c(0), c(10),  c(10), c(0), c(0),  c(0), c(10), c(0),   // D B C
        sep};
    // clang-format on
    ASSERT_EQ(std::vector<Token>(tokens.begin(), tokens.begin() + 38), m0);
    ASSERT_EQ(tokens.size(), 38u + 8);
    EXPECT_EQ(tokens[38], low(0));
    EXPECT_EQ(tokens[39], low(3));
    EXPECT_EQ(tokens[40], delta(-2, 3, -2));
    EXPECT_EQ(tokens[41], low(2));  // the skip
    EXPECT_EQ(tokens.back(), eos);
    // compact-v1 writes the same splits with s as its vertex number (3), every id one lower.
    const std::vector<Token> v1 = serialize(pm, kV1);
    ASSERT_EQ(v1.size(), tokens.size());
    EXPECT_EQ(v1[41], Token(kV1.low_offset + 3));
    for (size_t i = 0; i + 1 < tokens.size(); ++i) {
        if (i != 41 && tokens[i] != sep) {  // <sep> is 3 in both
            EXPECT_EQ(tokens[i], v1[i] + 1) << i;
        }
    }
    EXPECT_EQ(decode(tokens, kV2).splits, pm.splits);
    EXPECT_EQ(decode(v1, kV1).splits, pm.splits);
    // Every skip below the vertex count names a vertex: 5 vertices before split 1, so 5 is refused.
    std::vector<Token> bad(tokens.begin(), tokens.begin() + 41);
    bad.push_back(low(5));
    pmtok::testing::expect_error([&] { decode(bad, kV2); }, ErrorKind::invalid_sequence, "token 41 (id 140): s_not_vertex");
}

// On real meshes: the batched order keeps every split's meaning (the same splits, a valid mesh at
// every level, the engine's last mesh), and its skips are what the tokens hold.
TEST(CompactLayout2, BatchedOrderIsAPermutationWithValidLevelsAndShortSkips) {
    size_t skips = 0, one_token = 0;
    for (const Mesh& m : {gen::icosphere(4), gen::torus(40, 24), gen::grid(20), gen::open_fan(60)}) {
        const Prepared p = prepare(m, {128});
        ASSERT_TRUE(p.accepted());
        const ProgressiveMesh pm = simplify(p.mesh), order = in_sequence_order(pm, Scheme::compact_v2);
        ASSERT_EQ(order.splits.size(), pm.splits.size());
        std::vector<VSplit> a = pm.splits, b = order.splits;
        auto less = [](const VSplit& x, const VSplit& y) { return x.t < y.t; };  // t is unique
        std::sort(a.begin(), a.end(), less), std::sort(b.begin(), b.end(), less);
        EXPECT_EQ(a, b);
        EXPECT_TRUE(same_mesh(reconstruct(order), p.mesh));
        EXPECT_EQ(in_sequence_order(pm, Scheme::compact_v1).splits, pm.splits);  // other schemes: the engine's
        // The same splits in compact-v1 spell s as a vertex number: rebuild the numbers from the skips.
        const std::vector<Token> v2 = serialize(order, kV2), v1 = serialize(order, kV1);
        auto number = [](const std::vector<Token>& t, size_t& k, const Vocabulary& v) {
            uint64_t x = 0;
            while (v.is_high(t[k])) x = x * v.digit_base + (t[k++] - v.high_offset);
            return x * v.digit_base + (t[k++] - v.low_offset);
        };
        auto past_t = [](const std::vector<Token>& t, size_t& k, const Vocabulary& v) {
            k += v.is_coarse(t[k]) ? 2 : v.is_delta(t[k]) ? 1 : 3;
        };
        const uint64_t n0 = decode_level(v2, kV2, 0).positions.size();
        size_t i = size_t(std::find(v2.begin(), v2.end(), sep) - v2.begin()) + 1, j = i;
        uint64_t previous = uint64_t(-1);
        for (uint64_t k = 0; v2[i] != eos; ++k) {
            const size_t at = i;
            const uint64_t skip = number(v2, i, kV2), s = number(v1, j, kV1);
            EXPECT_EQ(s, previous == uint64_t(-1) ? skip : (previous + 1 + skip) % (n0 + k)) << k;
            ++skips, one_token += i - at == 1;
            previous = s;
            number(v2, i, kV2), number(v1, j, kV1);  // (l, r)
            past_t(v2, i, kV2), past_t(v1, j, kV1);
            ASSERT_LT(i, v2.size());
            ASSERT_LT(j, v1.size());
        }
        EXPECT_EQ(v2.size() - i, v1.size() - j);
    }
    EXPECT_GT(one_token, skips * 9 / 10);  // a skip takes one token almost always
}

TEST(CompactLayout2, PipelineWritesTheBatchedOrderAndRoundTrips) {
    EncodeOptions o;
    o.scheme = Scheme::compact_v2;
    const EncodeResult r = encode_mesh(gen::torus(64, 40), o);  // past 256 vertices: v1's s takes 2 digits
    ASSERT_TRUE(r.accepted());
    EXPECT_EQ(r.tokens, serialize(r.progressive, kV2));
    EXPECT_EQ(r.progressive.splits, in_sequence_order(simplify(r.prepared.mesh), Scheme::compact_v2).splits);
    EXPECT_TRUE(verify_roundtrip(r.tokens, kV2, r.prepared.mesh).exact);
    EXPECT_EQ(serialize(decode(r.tokens, kV2), kV2), r.tokens);  // decode then serialize: the same bytes
    o.scheme = Scheme::compact_v1;
    const EncodeResult old = encode_mesh(gen::torus(64, 40), o);
    EXPECT_EQ(old.tokens, serialize(simplify(old.prepared.mesh), kV1));  // 0.3.0's sequence
    EXPECT_LT(r.tokens.size(), old.tokens.size());
}

TEST(CompactLayout2, TokenFilesRecordTheLayout) {
    const ProgressiveMesh pm = two_splits();
    TokenFile f;
    f.vocab = kV2;
    f.tokens = serialize(pm, kV2);
    const std::string json = format_token_file(f, TokenFormat::json);
    EXPECT_NE(json.find("\"version\": 2"), std::string::npos);
    EXPECT_NE(json.find("\"layout\":2"), std::string::npos);
    for (TokenFormat format : {TokenFormat::json, TokenFormat::txt, TokenFormat::npy}) {
        const TokenFile back = parse_token_file(format_token_file(f, format), "x", 128);
        EXPECT_EQ(back.vocab, kV2) << to_string(format);
        EXPECT_EQ(decode(back.tokens, back.vocab).splits, pm.splits);
    }
    // compact-v1 files are 0.3.0's: version 1, "compact" without a layout, <bos> 5.
    f.vocab = kV1;
    f.tokens = serialize(pm, kV1);
    for (TokenFormat format : {TokenFormat::json, TokenFormat::txt, TokenFormat::npy})
        EXPECT_EQ(parse_token_file(format_token_file(f, format), "x", 128).vocab, kV1) << to_string(format);
    EXPECT_NE(format_token_file(f, TokenFormat::json).find("\"version\": 1"), std::string::npos);
    // A file as pmtok 0.3.0 wrote it decodes, as compact-v1.
    std::string tokens;
    for (Token t : f.tokens) tokens += (tokens.empty() ? "" : ", ") + std::to_string(t);
    const std::string v030 =
        "{\"format\": \"pmtok.tokens\", \"version\": 1, \"vocabulary\": {\"scheme\":\"compact\",\"bins\":128,"
        "\"pad\":0,\"bos\":5,\"eos\":2,\"sep\":3,\"nil\":4,\"coord_offset\":6,\"digit_base\":256,\"low_offset\":134,"
        "\"high_offset\":390,\"delta_radius\":4,\"delta_offset\":646,\"coarse_radius\":1,\"coarse_offset\":1375,"
        "\"size\":1401}, \"source\": \"t.obj\", \"encoder\": \"pmtok 0.3.0, engine fast\", \"tokens\": [" +
        tokens + "]}";
    const TokenFile old = parse_token_file(v030, "old.json", 128);
    EXPECT_EQ(old.vocab, kV1);
    EXPECT_EQ(decode(old.tokens, old.vocab).splits, pm.splits);
    // Versions that do not match their vocabulary, or that this pmtok does not know, are refused by number.
    std::string wrong = v030;
    wrong.replace(wrong.find("\"version\": 1"), 12, "\"version\": 2");
    pmtok::testing::expect_error([&] { parse_token_file(wrong, "w.json", 128); }, ErrorKind::parse,
                                 "w.json: token file version 2 does not match its vocabulary (compact-v1)");
    std::string next = json;
    next.replace(next.find("\"version\": 2"), 12, "\"version\": 4");
    pmtok::testing::expect_error([&] { parse_token_file(next, "n.json", 128); }, ErrorKind::parse,
                                 "n.json: unsupported token file version 4");
    std::string layout9 = json;
    layout9.replace(layout9.find("\"layout\":2"), 10, "\"layout\":9");
    pmtok::testing::expect_error([&] { parse_token_file(layout9, "l.json", 128); }, ErrorKind::parse,
                                 "l.json: vocabulary: compact layout version 9");
}
