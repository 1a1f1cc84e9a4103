// The compact token schemes (docs/format.md, "The compact scheme"): layout 2 (compact) and 0.3.0's
// (compact-v1, whose golden sequences worked out by hand are 0.3.0's bytes), exact round trips at
// every level, the mask against feed(), truncation, and bad sequences refused with their reason and
// position.
#include <gtest/gtest.h>

#include <random>

#include "generators.hpp"
#include "mask_checks.hpp"
#include "test_support.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/token_file.hpp"
#include "pmtok/tokens.hpp"

using namespace pmtok;
using pmtok::testing::bit;
using pmtok::testing::encode_generated;
using pmtok::testing::expect_mask_exact;
using pmtok::testing::expect_mask_exact_along;
using pmtok::testing::fed;

namespace {

// The goldens and the malformed cases are spelled in 0.3.0's ids (compact-v1); the layout-generic
// tests run on every layout, each against its own split order.
const Vocabulary kVocab = Vocabulary::compact_v1(128);
const Vocabulary kLayouts[] = {Vocabulary::compact(128), Vocabulary::compact_v2(128), Vocabulary::compact_v1(128)};
const GridPoint A{0, 0, 0}, B{10, 0, 0}, C{0, 10, 0}, D{0, 0, 10}, T{3, 3, 3};
// compact-v1 for 128 bins: <pad> 0, <eos> 2, <sep> 3, <nil> 4, <bos> 5, coordinate q at
// 6 + q, low digit d at 134 + d, high digit d at 390 + d, offset cell i at 646 + i (i < 729), block
// i at 1375 + i (i < 26).
constexpr Token bos = 5, eos = 2, sep = 3;
constexpr Token c(int q) { return Token(q + 6); }
constexpr Token low(int d) { return Token(134 + d); }
constexpr Token high(int d) { return Token(390 + d); }
// The offset (dx, dy, dz) in [-4, 4]^3: cell ((dx + 4) * 9 + dy + 4) * 9 + dz + 4.
constexpr Token delta(int dx, int dy, int dz) { return Token(646 + ((dx + 4) * 9 + dy + 4) * 9 + dz + 4); }
// The block (cx, cy, cz) in [-1, 1]^3 but 0 (t - anchor = 9 * c + an offset): cell (cx + 1) * 9 +
// (cy + 1) * 3 + cz + 1, less one past the centre (13).
constexpr Token block(int cx, int cy, int cz) {
    const int cell = (cx + 1) * 9 + (cy + 1) * 3 + cz + 1;
    return Token(1375 + (cell > 13 ? cell - 1 : cell));
}

size_t sep_index(const std::vector<Token>& tokens) {
    return size_t(std::find(tokens.begin(), tokens.end(), Token(sep)) - tokens.begin());
}

void fails_with(const std::vector<Token>& tokens, const std::string& reason) {
    pmtok::testing::expect_error([&] { decode(tokens, kVocab); }, ErrorKind::invalid_sequence, reason);
}

}  // namespace

TEST(CompactVocabulary, LayoutAndJson) {
    EXPECT_EQ(kVocab.scheme, Scheme::compact_v1);
    EXPECT_EQ(kVocab.size(), 1401u);
    EXPECT_EQ(kVocab.bos, bos);
    EXPECT_EQ(kVocab.coord(0), c(0));
    EXPECT_EQ(kVocab.low_offset, low(0));
    EXPECT_EQ(kVocab.high_offset, high(0));
    EXPECT_EQ(kVocab.delta_offset, delta(-4, -4, -4));
    EXPECT_EQ(size_t(delta(4, 4, 4)) + 1, size_t(block(-1, -1, -1)));
    EXPECT_EQ(size_t(block(1, 1, 1)) + 1, kVocab.size());
    EXPECT_EQ(Vocabulary::from_json(kVocab.to_json()), kVocab);
    // compact-v1 is written as 0.3.0 wrote it: "compact" without a layout.
    EXPECT_NE(kVocab.to_json().find("\"scheme\":\"compact\""), std::string::npos);
    EXPECT_EQ(kVocab.to_json().find("layout"), std::string::npos);
    // Layout 2: the same kinds one id later, <bos> 6 (5 is compact-v1's), and its layout in the JSON.
    const Vocabulary v2 = Vocabulary::compact_v2(128);
    EXPECT_EQ(v2.scheme, Scheme::compact_v2);
    EXPECT_EQ(v2.bos, 6);
    EXPECT_EQ(v2.size(), kVocab.size() + 1);
    EXPECT_EQ(v2.coord_offset, kVocab.coord_offset + 1);
    EXPECT_EQ(v2.coarse_offset, kVocab.coarse_offset + 1);
    EXPECT_EQ(Vocabulary::from_json(v2.to_json()), v2);
    EXPECT_NE(v2.to_json().find("\"scheme\":\"compact\",\"layout\":2"), std::string::npos) << v2.to_json();
    std::string next = v2.to_json();
    next.replace(next.find("\"layout\":2"), 10, "\"layout\":9");
    pmtok::testing::expect_error([&] { Vocabulary::from_json(next); }, ErrorKind::parse, "compact layout version 9");
    EXPECT_EQ(scheme_from_string("compact-v1"), Scheme::compact_v1);
    EXPECT_STREQ(to_string(Scheme::compact_v1), "compact-v1");
    // Files from before the scheme field are vertexregen; an unknown scheme is refused by name.
    const Vocabulary old = Vocabulary::from_json(
        "{\"bins\":128,\"pad\":0,\"bos\":1,\"eos\":2,\"sep\":3,\"nil\":4,\"coord_offset\":5,\"size\":133}");
    EXPECT_EQ(old, Vocabulary::reference(128));
    std::string future = kVocab.to_json();
    future.replace(future.find("compact"), 7, "sparse9");
    pmtok::testing::expect_error([&] { Vocabulary::from_json(future); }, ErrorKind::parse,
                                 "unknown token scheme 'sparse9'");
    EXPECT_EQ(scheme_from_string("compact"), Scheme::compact);
    EXPECT_THROW(scheme_from_string("Compact"), Error);
    EXPECT_THROW(Vocabulary::compact(65000), Error);  // the ids would not fit 16 bits
}

TEST(CompactGolden, TetrahedronWithOneInteriorSplit) {
    // M0 as in the vertexregen golden (faces A D C, A B D, A C B, D B C), so the decoder numbers the
    // vertices by first appearance: A 0, D 1, C 2, B 3.
    // s = A: number 0, one low digit. A's ring walks C -> D -> B; interior, so it starts at the
    // lowest number, D: places D 0, B 1, C 2 (m = 3 places, 6 pairs). l = B (place 1), r = D
    // (place 0): 1 * (m - 1) + (0 - 1 mod 3) - 1 = 3. The anchor is the midpoint of l and r,
    // rounded up: (5, 0, 5); t = (3, 3, 3) is offset (-2, 3, -2), within reach.
    const QuantizedMesh base{128, {A, B, C, D}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
    const ProgressiveMesh pm{base, {VSplit{A, B, D, T, true, true}}};
    // clang-format off
    const std::vector<Token> expected = {
        bos,
        c(0), c(0), c(0),   c(0), c(0), c(10),  c(0), c(10), c(0),   // A D C
        c(0), c(0), c(0),   c(10), c(0), c(0),  c(0), c(0), c(10),   // A B D
        c(0), c(0), c(0),   c(0), c(10), c(0),  c(10), c(0), c(0),   // A C B
        c(0), c(0), c(10),  c(10), c(0), c(0),  c(0), c(10), c(0),   // D B C
        sep,
        low(0), low(3), delta(-2, 3, -2),  // s, (l, r), t
        eos};
    // clang-format on
    SequenceStats st;
    EXPECT_EQ(serialize(pm, kVocab, 0, &st), expected);
    EXPECT_EQ(st.scheme, Scheme::compact_v1);
    EXPECT_EQ(st.tokens, expected.size());
    EXPECT_EQ(st.vsplits, 1u);
    EXPECT_EQ(st.escapes, 0u);
    const ProgressiveMesh back = decode(expected, kVocab);
    ASSERT_EQ(back.splits.size(), 1u);
    EXPECT_EQ(back.splits[0], pm.splits[0]);
    EXPECT_TRUE(same_mesh(decode_level(expected, kVocab, 1), reconstruct(pm)));
}

TEST(CompactGolden, TriangleWithABoundarySplitAndAnEscape) {
    // One face A B C (A 0, B 1, C 2). A's ring runs from its first border neighbour: C, B; at a
    // border the gap (<nil>) is the place after the ring: places C 0, B 1, nil 2 (m = 3).
    // l = nil (2), r = B (1): 2 * 2 + (1 - 2 mod 3) - 1 = 5. A border split is anchored at s = A,
    // and t = (60, 60, 60) is beyond reach: 3 coordinates.
    const GridPoint far{60, 60, 60};
    const QuantizedMesh base{128, {A, B, C}, {{0, 1, 2}}};
    const ProgressiveMesh pm{base, {VSplit{A, {}, B, far, false, true}}};
    const std::vector<Token> expected = {bos,  c(0), c(0),   c(0),   c(10), c(0),  c(0),  c(0), c(10),
                                         c(0), sep,  low(0), low(5), c(60), c(60), c(60), eos};
    SequenceStats st;
    EXPECT_EQ(serialize(pm, kVocab, 0, &st), expected);
    EXPECT_EQ(st.boundary_vsplits, 1u);
    EXPECT_EQ(st.escapes, 1u);
    EXPECT_TRUE(
        same_mesh(decode_level(expected, kVocab, 1), QuantizedMesh{128, {A, B, C, far}, {{0, 1, 2}, {0, 3, 1}}}));
}

TEST(CompactGolden, ABlockThenAnOffsetWithinIt) {
    // The tetrahedron again, t = (17, 3, 0): from the anchor (5, 0, 5) that is (12, 3, -5), beyond the
    // offsets (4 cells) but within the blocks' reach (9 * 1 + 4 = 13 cells per axis):
    // (12, 3, -5) = 9 * (1, 0, -1) + (3, 3, 4).
    const QuantizedMesh base{128, {A, B, C, D}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
    const GridPoint t{17, 3, 0};
    const ProgressiveMesh pm{base, {VSplit{A, B, D, t, true, true}}};
    const std::vector<Token> tokens = serialize(pm, kVocab);
    ASSERT_EQ(tokens.size(), 38u + 5);  // <bos> M0 <sep>, then 4 tokens and <eos>
    EXPECT_EQ(std::vector<Token>(tokens.begin() + 38, tokens.end()),
              (std::vector<Token>{low(0), low(3), block(1, 0, -1), delta(3, 3, 4), eos}));
    EXPECT_EQ(decode(tokens, kVocab).splits[0], pm.splits[0]);
    // (20, 3, 0) is 15 cells from the anchor in x: beyond the blocks, 3 coordinates.
    const std::vector<Token> far = serialize(ProgressiveMesh{base, {VSplit{A, B, D, {20, 3, 0}, true, true}}}, kVocab);
    EXPECT_EQ(std::vector<Token>(far.begin() + 40, far.end()), (std::vector<Token>{c(20), c(3), c(0), eos}));
}

TEST(CompactRoundtrip, EveryLevelMatchesTheReplay) {
    // A number past 255 (s of a large mesh, (l, r) in a large ring) takes two digits, a high digit
    // token first: some mesh here needs them. Open meshes have border splits.
    size_t with_two_digits = 0;
    for (const Vocabulary& v : kLayouts)
        for (const Mesh& m : {gen::icosphere(3), gen::torus(24, 16), gen::grid(12), gen::open_fan(40)}) {
            const Prepared p = prepare(m, {128});
            ASSERT_TRUE(p.accepted()) << p.detail;
            const ProgressiveMesh pm = simplify(p.mesh), order = in_sequence_order(pm, v.scheme);
            const std::vector<Token> tokens = serialize(order, v);
            const bool two_digits = std::any_of(tokens.begin() + long(sep_index(tokens)), tokens.end(), [&](Token t) {
                return v.is_high(t);
            });
            with_two_digits += two_digits;
            const ProgressiveMesh back = decode(tokens, v);
            ASSERT_EQ(back.splits.size(), pm.splits.size());
            for (size_t i = 0; i < pm.splits.size(); ++i) ASSERT_EQ(back.splits[i], order.splits[i]) << i;
            for (size_t level = 0; level <= order.splits.size(); ++level) {  // every level, against its replay
                const QuantizedMesh got = decode_level(tokens, v, level);
                ASSERT_TRUE(same_mesh(got, reconstruct(order, level))) << to_string(v.scheme) << " level " << level;
                ASSERT_EQ(check_oriented_manifold(got), Rejection::none) << level;
            }
            EXPECT_TRUE(same_mesh(reconstruct(back), p.mesh));
            EXPECT_LT(tokens.size(), serialize(pm, Vocabulary::reference(128)).size() / 2);
        }
    EXPECT_GT(with_two_digits, 0u);
}

// t is escaped only out of the blocks' reach (13 cells from the anchor on some axis): never on a grid
// of 14 bins or fewer, and on a fine grid long edges do.
TEST(CompactRoundtrip, CoarseAndFineGridsRoundTripEscapingOnlyOutOfReach) {
    for (uint32_t bins : {8u, 16u, 1024u}) {
        const Prepared p = prepare(gen::torus(10, 6), {bins});
        ASSERT_TRUE(p.accepted()) << bins << ": " << p.detail;
        const ProgressiveMesh pm = simplify(p.mesh);
        for (Scheme scheme : {Scheme::compact, Scheme::compact_v2, Scheme::compact_v1}) {
        const Vocabulary v = Vocabulary::for_scheme(scheme, bins);
        SequenceStats st;
        const std::vector<Token> tokens = serialize(pm, v, 0, &st);
        EXPECT_TRUE(same_mesh(reconstruct(decode(tokens, v)), p.mesh)) << bins;
        if (bins <= 14) {
            EXPECT_EQ(st.escapes, 0u) << bins;
        }
        if (bins == 1024) {
            EXPECT_GT(st.escapes, 0u);
        }
        }
    }
}

TEST(CompactMask, ExactOnPrefixesOfRealSequences) {
    for (const Vocabulary& v : kLayouts)
        for (const Mesh& m : {gen::icosphere(1), gen::grid(4), gen::open_fan(5), gen::torus(8, 5)}) {
            expect_mask_exact_along(serialize(in_sequence_order(encode_generated(m), v.scheme), v), v,
                                    5 * pmtok::testing::test_every());
        }
}

// From a real M0, sample uniformly among the allowed tokens: the mask equals accepts() (and feed())
// for every id, the walk never stalls, and every level is a valid oriented manifold. Tiny grids
// make offsets leave the grid and planes fill up; 512 bins take the mask's path for grids too large
// for a bit per cell.
TEST(CompactMask, RandomWalksMatchFeedAndStayValid) {
    std::mt19937 rng(4242);
    const Mesh meshes[] = {gen::icosphere(1), gen::grid(5), gen::torus(8, 5), gen::open_fan(6)};
    size_t decoded = 0;
    // compact at 128, 8, 4, 512; compact-v2 at 128 and 8; compact-v1 at 128 and 9; and compact at
    // 128 with wider offsets and blocks than its own, whose rows span more words and chunks.
    Vocabulary wide = Vocabulary::compact(128);
    wide.delta_radius = 5, wide.coarse_radius = 2;
    wide.coarse_offset = Token(wide.delta_offset + wide.delta_count());
    wide.validate();
    const Vocabulary runs[] = {Vocabulary::compact(128),    Vocabulary::compact(8),     Vocabulary::compact(4),
                               Vocabulary::compact(512),    Vocabulary::compact_v2(128), Vocabulary::compact_v2(8),
                               Vocabulary::compact_v1(128), Vocabulary::compact_v1(9),  wide};
    for (const Vocabulary& v : runs) {
        const uint32_t bins = v.bins;
        size_t walks = 0;
        for (const Mesh& m : meshes) {
            const Prepared p = prepare(m, {bins});
            if (!p.accepted()) {  // quantizing to a tiny grid may merge vertices
                ASSERT_LE(bins, 8u) << to_string(p.rejection) << ": " << p.detail;
                continue;
            }
            ++walks;
            const std::vector<Token> tokens = serialize(in_sequence_order(simplify(p.mesh), v.scheme), v);
            std::vector<Token> prefix(tokens.begin(), tokens.begin() + long(sep_index(tokens)) + 1);
            Decoder d = fed(prefix, v);
            const size_t steps = 1000 / pmtok::testing::test_every();
            for (size_t step = 0; step < steps && d.phase() != Decoder::Phase::done; ++step) {
                const std::vector<uint64_t> mask = d.allowed();
                std::vector<Token> choices;
                for (Token t = 0; t < v.size(); ++t) {
                    ASSERT_EQ(bit(mask, t), d.accepts(t)) << "token " << t << " after " << prefix.size();
                    if (bit(mask, t)) choices.push_back(t);
                }
                ASSERT_FALSE(choices.empty()) << "stalled after " << prefix.size() << " tokens";
                Token t = choices[rng() % choices.size()];
                if (t == eos && choices.size() > 1 && rng() % 50) continue;
                if (step % 211 == 0) expect_mask_exact(d, prefix, true);
                ASSERT_TRUE(d.feed(t).ok());
                prefix.push_back(t);
                if (d.at_split_boundary()) {
                    ASSERT_TRUE(d.last_split_is_manifold()) << "after " << prefix.size();
                }
            }
            ASSERT_EQ(check_oriented_manifold(d.mesh()), Rejection::none);
            if (d.at_split_boundary()) {  // the walk, ended with <eos>, decodes and serializes back
                prefix.push_back(eos);
                const ProgressiveMesh walked = decode(prefix, v);
                EXPECT_EQ(serialize(walked, v), prefix);
                ++decoded;
            }
        }
        EXPECT_GT(walks, 0u) << bins << " bins";
    }
    EXPECT_GT(decoded, 0u);
}

TEST(CompactMask, TokenBudgetLeavesRoomToFinish) {
    for (const Vocabulary& kv : kLayouts) {
    const std::vector<Token> tokens = serialize(in_sequence_order(encode_generated(gen::icosphere(2)), kv.scheme), kv);
    const size_t budget = sep_index(tokens) + 40;
    DecoderOptions o;
    o.max_tokens = budget;
    Decoder d(kv, o);
    std::mt19937 rng(5);
    while (d.phase() != Decoder::Phase::done) {
        const std::vector<uint64_t> mask = d.allowed();
        std::vector<Token> choices;
        for (Token t = 0; t < kv.size(); ++t)
            if (bit(mask, t)) choices.push_back(t);
        ASSERT_FALSE(choices.empty());
        // Follow the real M0, then walk at random.
        const Token t = d.phase() != Decoder::Phase::splits ? tokens[d.position()] : choices[rng() % choices.size()];
        ASSERT_TRUE(d.feed(t).ok()) << d.position();
    }
    EXPECT_LE(d.position(), budget);
    }
}

TEST(CompactTruncation, EqualsSerializingWithTheBudgetAndDecodesToALevel) {
    for (const Vocabulary& layout : kLayouts) {
    const ProgressiveMesh pm = encode_generated(gen::torus(12, 8)), order = in_sequence_order(pm, layout.scheme);
    const std::vector<Token> whole = serialize(order, layout);
    for (size_t budget : {sep_index(whole) + 2, sep_index(whole) + 30, whole.size() - 3, whole.size()}) {
        SequenceStats st;
        const std::vector<Token> cut = truncate_tokens(whole, layout, budget);
        EXPECT_EQ(cut, serialize(order, layout, budget, &st)) << budget;
        EXPECT_LE(cut.size(), budget);
        const QuantizedMesh m = decode_level(cut, layout, size_t(-1));
        EXPECT_EQ(check_oriented_manifold(m), Rejection::none);
        EXPECT_TRUE(same_mesh(m, reconstruct(order, st.vsplits))) << budget;
        EXPECT_EQ(sequence_stats(order, layout.scheme, budget).tokens, cut.size());
    }
    pmtok::testing::expect_error([&] { truncate_tokens(whole, layout, 10); }, ErrorKind::too_long, "M0 needs");
    std::vector<Token> broken(whole.begin(), whole.begin() + long(sep_index(whole)) + 2);  // s, then <eos>
    broken.push_back(eos);
    pmtok::testing::expect_error([&] { truncate_tokens(broken, layout, 1000); }, ErrorKind::invalid_sequence,
                                 "expected a compact vsplit");
    }
}

TEST(CompactDecode, FaceBudgetStopsAtTheLastLevelWithin) {
    for (const Vocabulary& layout : kLayouts) {
    const ProgressiveMesh pm = in_sequence_order(encode_generated(gen::grid(6)), layout.scheme);
    const std::vector<Token> tokens = serialize(pm, layout);
    ASSERT_EQ(decode(tokens, layout).splits, pm.splits);
    const std::vector<size_t> counts = level_face_counts(pm);
    // Every budget from below M0 to above M: the finest level (stepped by a cursor) within it.
    LodCursor cursor(pm);
    for (size_t max_faces = 0; max_faces <= counts.back() + 1; ++max_faces) {
        while (cursor.level() < cursor.levels() && counts[cursor.level() + 1] <= max_faces) cursor.refine();
        ASSERT_TRUE(same_mesh(decode_max_faces(tokens, layout, max_faces), cursor.mesh())) << max_faces;
    }
    }
}

TEST(CompactMalformed, RejectedWithReasonAndPosition) {
    // A small tetrahedron numbered as the golden one (A 0, D 1, C 2, B 3): <sep> is token 37, s
    // token 38, (l, r) token 39, t token 40. s = A, l = B, r = D anchor t at (1, 0, 1).
    const GridPoint a{0, 0, 0}, b{2, 0, 0}, c2{0, 2, 0}, d{0, 0, 2};
    const QuantizedMesh base{128, {a, b, c2, d}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
    const std::vector<Token> good = serialize(ProgressiveMesh{base, {VSplit{a, b, d, {1, 1, 1}, true, true}}}, kVocab);
    ASSERT_EQ(good[37], sep);
    ASSERT_EQ(std::vector<Token>(good.begin() + 38, good.end()),
              (std::vector<Token>{low(0), low(3), delta(0, 1, 0), eos}));
    auto with = [&](size_t at, std::vector<Token> replacement) {
        std::vector<Token> t(good.begin(), good.begin() + long(at));
        t.insert(t.end(), replacement.begin(), replacement.end());
        return t;
    };
    fails_with(with(38, {low(4)}), "token 38 (id 138): s_not_vertex");      // 4 vertices: 0..3
    fails_with(with(38, {high(0)}), "token 38 (id 390): s_not_vertex");     // a leading zero
    fails_with(with(38, {high(1)}), "token 38 (id 391): s_not_vertex");     // 256 and up
    fails_with(with(39, {low(6)}), "token 39 (id 140): lr_not_pair");       // a wrong ring index: 3 places, 6 pairs
    fails_with(with(39, {Token(4)}), "token 39 (id 4): unexpected_token");  // <nil> is a place, not a token
    fails_with(with(39, {eos}), "token 39 (id 2): eos_mid_split");
    fails_with(with(40, {delta(-1, 0, -1)}),
               "token 40 (id " + std::to_string(delta(-1, 0, -1)) + "): t_occupied");  // A
    fails_with(with(40, {delta(-1, 2, -1)}),
               "token 40 (id " + std::to_string(delta(-1, 2, -1)) + "): t_occupied");  // C
    fails_with(with(40, {delta(-2, 0, 0)}), "token 40 (id " + std::to_string(delta(-2, 0, 0)) + "): t_off_grid");
    fails_with(with(40, {c(1), c(1), c(1)}), "token 42 (id 7): escape_in_reach");  // an offset token reaches it
    fails_with(with(40, {low(0)}), "token 40 (id 134): unexpected_token");
    fails_with(with(40, {block(-1, 0, 0)}),
               "token 40 (id " + std::to_string(block(-1, 0, 0)) + "): t_off_grid");    // x -12..-4
    fails_with(with(40, {block(1, 0, 0), c(0)}), "token 41 (id 6): unexpected_token");  // a block wants an offset
    fails_with(with(40, {block(1, 0, 0), block(1, 0, 0)}), "token 41");
    std::vector<Token> after = good;
    after.push_back(low(0));
    fails_with(after, "after_eos");
    fails_with({Token(1)}, "token 0 (id 1): expected_bos");  // vertexregen's <bos>
    // A refused token leaves the decoder as it was.
    Decoder state = fed(with(40, {}), kVocab);
    EXPECT_EQ(state.feed(delta(-1, 0, -1)).error, DecodeError::t_occupied);
    EXPECT_TRUE(state.feed(delta(0, 1, 0)).ok());
}

TEST(CompactTokenFile, TxtAndNpyNameTheirSchemeByTheFirstToken) {
    const std::vector<Token> tokens = serialize(encode_generated(gen::icosphere(1)), kVocab);
    TokenFile f;
    f.vocab = kVocab;
    f.tokens = tokens;
    for (TokenFormat format : {TokenFormat::json, TokenFormat::txt, TokenFormat::npy}) {
        const TokenFile back = parse_token_file(format_token_file(f, format), "x", 128);
        EXPECT_EQ(back.vocab, kVocab) << to_string(format);
        EXPECT_EQ(back.tokens, tokens);
    }
    f.vocab = Vocabulary::reference(128);
    f.tokens = serialize(encode_generated(gen::icosphere(1)), f.vocab);
    for (TokenFormat format : {TokenFormat::json, TokenFormat::txt, TokenFormat::npy})
        EXPECT_EQ(parse_token_file(format_token_file(f, format), "x", 128).vocab, Vocabulary::reference(128));
    std::string json = format_token_file(f, TokenFormat::json);
    json.replace(json.find("\"vertexregen\""), 13, "\"sparse\"");
    pmtok::testing::expect_error([&] { parse_token_file(json, "tokens.json", 128); }, ErrorKind::parse,
                                 "tokens.json: vocabulary: unknown token scheme 'sparse'");
}
