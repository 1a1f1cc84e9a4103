// What layout 3 of the compact scheme adds to layout 2 (compact-v2): the pairs numbered by evenness,
// a joint token for a short skip with a small pair, its own <bos>, and token files of version 3
// (1.0.0's layout 2 files still decode, as compact-v2). test_compact.cpp runs the layout-generic
// checks (every level, the mask, truncation, budgets) on every layout.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "generators.hpp"
#include "test_support.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/error.hpp"
#include "pmtok/io.hpp"
#include "pmtok/pipeline.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/token_file.hpp"
#include "pmtok/tokens.hpp"
#include "tokens/compact_layout.hpp"

using namespace pmtok;

namespace {

const Vocabulary kV3 = Vocabulary::compact(128), kV2 = Vocabulary::compact_v2(128);
const GridPoint A{0, 0, 0}, B{10, 0, 0}, C{0, 10, 0}, D{0, 0, 10};
// Layout 3 for 128 bins: <bos> 7, coordinate q at 8 + q, low digit d at 136 + d, offset cell i at
// 648 + i, joint (skip, pair) at 1403 + 32 * skip + pair.
constexpr Token bos = 7, eos = 2, sep = 3;
constexpr Token low(int d) { return Token(136 + d); }
constexpr Token joint(int skip, int pair) { return Token(1403 + 32 * skip + pair); }
constexpr Token delta(int dx, int dy, int dz) { return Token(648 + ((dx + 4) * 9 + dy + 4) * 9 + dz + 4); }

ProgressiveMesh two_splits() {
    const QuantizedMesh base{128, {A, B, C, D}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
    return {base, {VSplit{A, B, D, {3, 3, 3}, true, true}, VSplit{B, C, D, {7, 2, 2}, true, true}}};
}

size_t first_split(const std::vector<Token>& t) { return size_t(std::find(t.begin(), t.end(), sep) - t.begin()) + 1; }

// The ring places (degree, + 1 at a border) of every vertex of a mesh, from its faces alone: an
// oracle for the decoder's cache of them.
std::vector<uint64_t> places_from_faces(const QuantizedMesh& m) {
    std::vector<uint64_t> faces(m.positions.size(), 0);
    std::set<std::pair<uint32_t, uint32_t>> edges;
    for (const Triangle& f : m.faces)
        for (int i = 0; i < 3; ++i) ++faces[f[i]], edges.insert({f[i], f[(i + 1) % 3]});
    std::vector<bool> border(m.positions.size(), false);
    for (const auto& [a, b] : edges)
        if (!edges.count({b, a})) border[a] = border[b] = true;
    std::vector<uint64_t> places(m.positions.size());
    for (size_t v = 0; v < places.size(); ++v) places[v] = faces[v] + (border[v] ? 2 : 0);
    return places;
}

}  // namespace

TEST(CompactLayout3, VocabularyAddsTheJointTokensAfterLayout2s) {
    EXPECT_EQ(kV3.bos, 7);
    EXPECT_EQ(kV3.coord_offset, 8);
    EXPECT_EQ(kV3.joint_offset(), 1403);
    EXPECT_EQ(kV3.joint_count(), 1024u);
    EXPECT_EQ(kV3.size(), 2427u);
    EXPECT_EQ(kV2.bos, 6);
    EXPECT_EQ(kV2.size(), 1402u);
    EXPECT_EQ(kV2.joint_count(), 0u);
    // Every id of layout 2 but <pad> <eos> <sep> <nil> is one higher in layout 3.
    EXPECT_EQ(kV3.low_offset, kV2.low_offset + 1);
    EXPECT_EQ(kV3.coarse_offset, kV2.coarse_offset + 1);
    EXPECT_EQ(Vocabulary::from_json(kV3.to_json()), kV3);
    EXPECT_EQ(Vocabulary::from_json(kV2.to_json()), kV2);
    EXPECT_NE(kV3.to_json().find("\"layout\":3"), std::string::npos);
    EXPECT_NE(kV3.to_json().find("\"joint_offset\":1403"), std::string::npos);
    EXPECT_EQ(kV2.to_json().find("joint"), std::string::npos);  // as 1.0.0 wrote it
    EXPECT_EQ(scheme_from_string("compact-v2"), Scheme::compact_v2);
    EXPECT_EQ(std::string(to_string(Scheme::compact_v2)), "compact-v2");
    EXPECT_EQ(scheme_of({7}), Scheme::compact);
    EXPECT_EQ(scheme_of({6}), Scheme::compact_v2);
    EXPECT_EQ(scheme_of({5}), Scheme::compact_v1);
    pmtok::testing::expect_error(
        [] { Vocabulary::from_json(R"({"scheme":"compact","layout":4,"bins":128})"); }, ErrorKind::parse,
        "compact layout version 4");
}

// Pairs by evenness: a bijection onto [0, m (m - 1)) at every ring size, the gap nearest the middle
// first (the larger on a tie), each rank holding the m places of l.
TEST(CompactLayout3, PairsNumberedByEvennessAreABijectionMiddleGapFirst) {
    for (size_t ring = 1; ring <= 20; ++ring)
        for (bool boundary : {false, true}) {
            if (!boundary && ring < 3) continue;
            const size_t m = ring + (boundary ? 1 : 0);
            std::set<uint64_t> seen;
            for (size_t a = 0; a < m; ++a)
                for (size_t b = 0; b < m; ++b) {
                    if (a == b) continue;
                    const uint64_t k = compact::even_pair_number(ring, boundary, a, b);
                    ASSERT_LT(k, compact::pair_count(ring, boundary));
                    EXPECT_TRUE(seen.insert(k).second) << m << " " << a << " " << b;
                    size_t a2 = 0, b2 = 0;
                    compact::even_pair_places(ring, boundary, k, a2, b2);
                    EXPECT_EQ(a2, a);
                    EXPECT_EQ(b2, b);
                    EXPECT_EQ(k % m, a);  // l's place is the low part
                    // The rank grows with the gap's distance from the middle, larger gap first.
                    const int gap = int((b + m - a - 1) % m), twice = 2 * gap - int(m - 2);
                    const int rank = int(k / m);
                    EXPECT_EQ(rank, twice > 0 ? twice - 1 : -twice) << m << " gap " << gap;
                }
        }
    // Degree 6: gap 2 (across) first, then 3, then 1; degree 7: gaps 3, 2, 4, 1.
    EXPECT_EQ(compact::even_pair_number(6, false, 0, 3), 0u);
    EXPECT_EQ(compact::even_pair_number(6, false, 0, 4), 6u);
    EXPECT_EQ(compact::even_pair_number(6, false, 0, 2), 12u);
    EXPECT_EQ(compact::even_pair_number(7, false, 1, 5), 1u);
    EXPECT_EQ(compact::even_pair_number(7, false, 1, 4), 8u);
}

TEST(CompactLayout3, GoldenJointTokens) {
    // Split 0: s = A is vertex 0, skip 0. A's ring: D 0, B 1, C 2 (m = 3); l = B (1), r = D (0): gap
    // (0 - 1 - 1) mod 3 = 1, the middle of 0 .. 1 rounded up, rank 0: pair 0 * 3 + 1 = 1, joint (0, 1).
    // t: offset (-2, 3, -2) from the anchor (5, 0, 5). Split 1: s = B (vertex 3), skip 2, a joint token.
    const ProgressiveMesh pm = two_splits();
    const std::vector<Token> tokens = serialize(pm, kV3), v2 = serialize(pm, kV2);
    ASSERT_EQ(tokens.size(), v2.size() - 2);  // each split one token shorter
    EXPECT_EQ(tokens[0], bos);
    for (size_t i = 1; i < 37; ++i) EXPECT_EQ(tokens[i], v2[i] + 1) << i;  // M0: ids one higher
    EXPECT_EQ(tokens[37], sep);
    EXPECT_EQ(tokens[38], joint(0, 1));
    EXPECT_EQ(tokens[39], delta(-2, 3, -2));
    EXPECT_EQ((tokens[40] - kV3.joint_offset()) / 32, 2);
    EXPECT_EQ(tokens.back(), eos);
    EXPECT_EQ(decode(tokens, kV3).splits, pm.splits);
    EXPECT_EQ(serialize(decode(tokens, kV3), kV3), tokens);
    // The same split as two numbers is refused: it has a joint token.
    std::vector<Token> two(tokens.begin(), tokens.begin() + 38);
    two.push_back(low(0));
    pmtok::testing::expect_error([&] { decode(two, kV3); }, ErrorKind::invalid_sequence,
                                 "token 38 (id 136): joint_required");
    // A joint token whose pair the ring does not have (A has 3 * 2 pairs).
    std::vector<Token> bad(tokens.begin(), tokens.begin() + 38);
    bad.push_back(joint(0, 6));
    pmtok::testing::expect_error([&] { decode(bad, kV3); }, ErrorKind::invalid_sequence, "lr_not_pair");
    bad.back() = joint(4, 0);  // 4 vertices: skip 4 names none
    pmtok::testing::expect_error([&] { decode(bad, kV3); }, ErrorKind::invalid_sequence, "s_not_vertex");
}

// On real meshes: layout 3 writes layout 2's order and splits; a split takes a joint token exactly
// when its skip and even pair number are below 32; a short skip written apart has a pair of at
// least 32; and the mask's joint tokens follow each skipped vertex's ring, checked against the
// mesh's faces at every split boundary (the decoder caches ring sizes; this oracle does not).
TEST(CompactLayout3, JointTokensExactlyWhenShortAndTheMaskFollowsTheRings) {
    size_t splits = 0, joints = 0, apart_short = 0;
    // Generated meshes, and the bundled bunny: real meshes have vertices of high degree, whose short
    // skips come with pairs the joint tokens do not hold.
    for (const Mesh& m : {gen::icosphere(2), gen::grid(10), gen::open_fan(40),
                          read_mesh(std::string(PMTOK_DATA_DIR) + "/bunny.obj")}) {
        EncodeOptions o;
        o.scheme = Scheme::compact;
        const EncodeResult r3 = encode_mesh(m, o);
        o.scheme = Scheme::compact_v2;
        const EncodeResult r2 = encode_mesh(m, o);
        ASSERT_TRUE(r3.accepted() && r2.accepted());
        EXPECT_EQ(r3.progressive.splits, r2.progressive.splits);
        EXPECT_EQ(decode(r3.tokens, kV3).splits, r2.progressive.splits);
        EXPECT_LT(r3.tokens.size(), r2.tokens.size());
        Decoder d(kV3);
        size_t i = 0;
        for (; i < first_split(r3.tokens); ++i) ASSERT_TRUE(d.feed(r3.tokens[i]).ok());
        uint32_t previous = compact::kNoPrevious;
        uint64_t n = d.mesh().positions.size();  // each split adds a vertex
        const size_t every = pmtok::testing::test_every();
        const std::vector<Token>& tk = r3.tokens;
        for (size_t split = 0; tk[i] != eos; ++split, ++n) {
            // The oracle: joint token (k, p) is allowed iff k < n and p < the pairs of k's vertex.
            if (split % every == 0) {
                const std::vector<uint64_t> places = places_from_faces(d.mesh());
                const std::vector<uint64_t> mask = d.allowed();
                ASSERT_EQ(places.size(), n);
                for (uint64_t k = 0; k < 32 && k < n; ++k) {
                    const uint64_t v = compact::vertex_of_skip(previous, k, n), pairs = places[v] * (places[v] - 1);
                    for (uint64_t p = 0; p < 32; ++p) {
                        const Token t = joint(int(k), int(p));
                        ASSERT_EQ(bool(mask[t / 64] >> (t % 64) & 1), p < pairs) << k << " " << p;
                    }
                    ASSERT_EQ(bool(mask[low(int(k)) / 64] >> (low(int(k)) % 64) & 1), pairs > 32) << k;
                }
            }
            ++splits;
            // A number's digits, fed; its value.
            auto number = [&] {
                uint64_t x = 0;
                for (; kV3.is_high(tk[i]); ++i) {
                    x = x * 256 + (tk[i] - kV3.high_offset);
                    EXPECT_TRUE(d.feed(tk[i]).ok());
                }
                x = x * 256 + (tk[i] - kV3.low_offset);
                EXPECT_TRUE(d.feed(tk[i++]).ok());
                return x;
            };
            uint64_t skip = 0;
            if (kV3.is_joint(tk[i])) {
                ++joints;
                skip = (tk[i] - kV3.joint_offset()) / 32;
                ASSERT_TRUE(d.feed(tk[i++]).ok());
            } else {
                skip = number();
                const uint64_t pair = number();
                if (skip < 32) {
                    ++apart_short;
                    EXPECT_GE(pair, 32u) << "a short skip with a small pair";
                }
            }
            while (!d.at_split_boundary()) ASSERT_TRUE(d.feed(tk[i++]).ok());
            previous = compact::vertex_of_skip(previous, skip, n);
        }
    }
    EXPECT_GT(joints, splits * 6 / 10);  // most splits take a joint token
    EXPECT_GT(apart_short, 0u);          // written apart: a vertex of more than 32 pairs
}

TEST(CompactLayout3, TokenFilesRecordTheLayoutAndOnePointZeroFilesStillDecode) {
    const ProgressiveMesh pm = two_splits();
    for (const Vocabulary& v : {kV3, kV2}) {
        TokenFile f;
        f.vocab = v;
        f.tokens = serialize(pm, v);
        const std::string json = format_token_file(f, TokenFormat::json);
        const std::string layout = v.scheme == Scheme::compact ? "3" : "2";
        EXPECT_NE(json.find("\"version\": " + layout), std::string::npos);
        EXPECT_NE(json.find("\"layout\":" + layout), std::string::npos);
        for (TokenFormat format : {TokenFormat::json, TokenFormat::txt, TokenFormat::npy}) {
            const TokenFile back = parse_token_file(format_token_file(f, format), "x", 128);
            EXPECT_EQ(back.vocab, v) << to_string(format);
            EXPECT_EQ(decode(back.tokens, back.vocab).splits, pm.splits);
        }
    }
    // A file exactly as pmtok 1.0.0 wrote it (--scheme compact, layout 2) decodes, as compact-v2.
    const std::vector<Token> tokens = serialize(pm, kV2);
    std::string list;
    for (Token t : tokens) list += (list.empty() ? "" : ", ") + std::to_string(t);
    const std::string v100 =
        "{\n  \"format\": \"pmtok.tokens\",\n  \"version\": 2,\n  \"vocabulary\": "
        "{\"scheme\":\"compact\",\"layout\":2,\"bins\":128,\"pad\":0,\"bos\":6,\"eos\":2,\"sep\":3,\"nil\":4,"
        "\"coord_offset\":7,\"digit_base\":256,\"low_offset\":135,\"high_offset\":391,\"delta_radius\":4,"
        "\"delta_offset\":647,\"coarse_radius\":1,\"coarse_offset\":1376,\"size\":1402},\n"
        "  \"source\": \"t.obj\",\n  \"tokens\": [" + list + "]\n}\n";
    const TokenFile old = parse_token_file(v100, "old.json", 128);
    EXPECT_EQ(old.vocab, kV2);
    EXPECT_EQ(decode(old.tokens, old.vocab).splits, pm.splits);
    // Version and layout must agree.
    std::string mismatch = v100;
    mismatch.replace(mismatch.find("\"version\": 2"), 12, "\"version\": 3");
    pmtok::testing::expect_error([&] { parse_token_file(mismatch, "m.json", 128); }, ErrorKind::parse,
                                 "does not match its vocabulary");
}
