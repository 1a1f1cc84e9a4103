#include <gtest/gtest.h>

#include <random>

#include "generators.hpp"
#include "mask_checks.hpp"
#include "test_support.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/error.hpp"
#include "pmtok/pipeline.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/tokens.hpp"

using namespace pmtok;
using pmtok::testing::bit;
using pmtok::testing::encode_generated;
using pmtok::testing::expect_mask_exact;
using pmtok::testing::expect_mask_exact_along;
using pmtok::testing::fed;

namespace {

const GridPoint A{0, 0, 0}, B{10, 0, 0}, C{0, 10, 0}, D{0, 0, 10}, T{3, 3, 3};
constexpr Token bos = 1, eos = 2, sep = 3, nil = 4;
constexpr Token c(int q) { return Token(q + 5); }

}  // namespace

TEST(Vocabulary, ReferenceLayoutAndJson) {
    const Vocabulary v = Vocabulary::reference(128);
    EXPECT_EQ(v.size(), 133u);
    EXPECT_EQ(v.coord(0), 5);
    EXPECT_EQ(v.coord(127), 132);
    EXPECT_TRUE(v.is_coord(132));
    EXPECT_FALSE(v.is_coord(133));
    EXPECT_FALSE(v.is_coord(4));
    EXPECT_EQ(Vocabulary::from_json(v.to_json()), v);
    const Vocabulary m = Vocabulary::coordinates_first(256);
    EXPECT_EQ(m.coord(0), 0);
    EXPECT_EQ(m.bos, 257);
    EXPECT_EQ(Vocabulary::from_json(m.to_json()), m);
    EXPECT_THROW(Vocabulary::from_json("{\"bins\": 128}"), Error);
    EXPECT_THROW(Vocabulary::from_json("not json"), Error);
    std::string wide = v.to_json();  // bins 2^32 + 128 must not wrap around to 128
    wide.replace(wide.find("\"bins\":128"), 11, "\"bins\":4294967424");
    EXPECT_THROW(Vocabulary::from_json(wide), Error);
    Vocabulary clash = v;
    clash.nil = 7;  // inside the coordinate range
    EXPECT_THROW(clash.validate(), Error);
    EXPECT_NO_THROW(Vocabulary::reference(65531));
    EXPECT_THROW(Vocabulary::reference(65532), Error);
}

TEST(Golden, TetrahedronWithOneInteriorSplit) {
    // Canonical order sorts by (y, x, z): A(0,0,0)=0, D(0,0,10)=1, B(10,0,0)=2, C(0,10,0)=3.
    const QuantizedMesh base{128, {A, B, C, D}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
    const ProgressiveMesh pm{base, {VSplit{A, B, D, T, true, true}}};
    // clang-format off
    const std::vector<Token> expected = {
        bos,
        c(0), c(0), c(0),   c(0), c(0), c(10),  c(0), c(10), c(0),   // (0,1,3) = A D C
        c(0), c(0), c(0),   c(10), c(0), c(0),  c(0), c(0), c(10),   // (0,2,1) = A B D
        c(0), c(0), c(0),   c(0), c(10), c(0),  c(10), c(0), c(0),   // (0,3,2) = A C B
        c(0), c(0), c(10),  c(10), c(0), c(0),  c(0), c(10), c(0),   // (1,2,3) = D B C
        sep,
        c(0), c(0), c(0),  c(10), c(0), c(0),  c(0), c(0), c(10),  c(3), c(3), c(3),  // s l r t
        eos};
    // clang-format on
    SequenceStats st;
    EXPECT_EQ(serialize(pm, Vocabulary{}, 0, &st), expected);
    EXPECT_EQ(st.tokens, expected.size());
    EXPECT_EQ(st.faces, 6u);
    EXPECT_EQ(st.base_faces, 4u);
    EXPECT_EQ(st.vsplits, 1u);
    EXPECT_EQ(st.without_halfedge_tokens(), 3u + 36 + 15);
    const ProgressiveMesh back = decode(expected);
    EXPECT_TRUE(same_mesh(back.base, base));
    ASSERT_EQ(back.splits.size(), 1u);
    EXPECT_EQ(back.splits[0], pm.splits[0]);
    EXPECT_TRUE(same_mesh(decode_level(expected, Vocabulary{}, 1), reconstruct(pm)));
}

TEST(Golden, TriangleWithABoundarySplit) {
    // (y, x, z) order: A=0, B=1, C=2. s = A, l = <nil>, r = B: t becomes an ear on edge A-B.
    const QuantizedMesh base{128, {A, B, C}, {{0, 1, 2}}};
    const ProgressiveMesh pm{base, {VSplit{A, {}, B, T, false, true}}};
    const std::vector<Token> expected = {bos,  c(0), c(0), c(0), c(10), c(0), c(0), c(0), c(10), c(0), sep,
                                         c(0), c(0), c(0), nil,  c(10), c(0), c(0), c(3), c(3),  c(3), eos};
    SequenceStats st;
    EXPECT_EQ(serialize(pm, Vocabulary{}, 0, &st), expected);
    EXPECT_EQ(st.boundary_vsplits, 1u);
    EXPECT_EQ(st.without_halfedge_tokens(), 3u + 9 + 13);
    const QuantizedMesh m = decode_level(expected, Vocabulary{}, 1);
    EXPECT_TRUE(same_mesh(m, QuantizedMesh{128, {A, B, C, T}, {{0, 1, 2}, {0, 3, 1}}}));
}

TEST(Golden, EarWhereSKeepsOneFace) {
    // s = A, l = B, r = <nil>: the walk from B to the gap meets nothing, so face ABC moves to t and
    // s keeps only the new face (t, s, l) = (T, A, B).
    const QuantizedMesh base{128, {A, B, C}, {{0, 1, 2}}};
    const std::vector<Token> tokens = {bos,  c(0), c(0), c(0),  c(10), c(0), c(0), c(0), c(10), c(0), sep,
                                       c(0), c(0), c(0), c(10), c(0),  c(0), nil,  c(3), c(3),  c(3), eos};
    EXPECT_EQ(serialize(ProgressiveMesh{base, {VSplit{A, B, {}, T, true, false}}}, Vocabulary{}), tokens);
    const QuantizedMesh m = decode_level(tokens, Vocabulary{}, 1);
    EXPECT_TRUE(same_mesh(m, QuantizedMesh{128, {A, B, C, T}, {{3, 1, 2}, {3, 0, 1}}}));
}

TEST(Serialize, CanonicalBaseOrder) {
    const ProgressiveMesh pm = encode_generated(gen::torus(10, 6));
    const QuantizedMesh c = canonical_base(pm.base);
    EXPECT_TRUE(same_mesh(c, pm.base));
    for (size_t i = 1; i < c.positions.size(); ++i) {
        const GridPoint &p = c.positions[i - 1], &q = c.positions[i];
        EXPECT_LT(std::make_tuple(p[1], p[0], p[2]), std::make_tuple(q[1], q[0], q[2]));
    }
    for (size_t f = 0; f < c.faces.size(); ++f) {
        EXPECT_LT(c.faces[f][0], c.faces[f][1]);
        EXPECT_LT(c.faces[f][0], c.faces[f][2]);
        if (f) {
            EXPECT_LT(c.faces[f - 1], c.faces[f]);
        }
    }
    // A sequence whose M0 is in another order is rejected when canonical order is enforced.
    std::vector<Token> tokens = serialize(pm, Vocabulary{});
    EXPECT_NO_THROW(decode(tokens, Vocabulary{}, {true}));
    std::swap_ranges(tokens.begin() + 1, tokens.begin() + 10, tokens.begin() + 10);  // swap two faces
    EXPECT_NO_THROW(decode(tokens));
    try {
        decode(tokens, Vocabulary{}, {true});
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("not_canonical"), std::string::npos) << e.what();
    }
}

TEST(Roundtrip, EveryLevelMatchesTheReplay) {
    for (const Mesh& m : {gen::icosphere(2), gen::torus(12, 7), gen::grid(7), gen::open_fan(8),
                          gen::combine(gen::octahedron(), gen::grid(3), {3, 1, 0})}) {
        const ProgressiveMesh pm = encode_generated(m);
        const std::vector<Token> tokens = serialize(pm, Vocabulary{});
        LodCursor cursor(pm);
        Decoder d;
        size_t checked = 0;
        for (Token t : tokens) {
            ASSERT_TRUE(d.feed(t).ok());
            if (!d.at_split_boundary()) continue;
            cursor.seek(d.splits_applied());
            ASSERT_TRUE(same_mesh(d.mesh(), cursor.mesh())) << "level " << d.splits_applied();
            ASSERT_TRUE(d.last_split_is_manifold());
            ++checked;
        }
        EXPECT_EQ(checked, pm.splits.size() + 1);
        EXPECT_EQ(d.phase(), Decoder::Phase::done);
        EXPECT_TRUE(same_mesh(d.mesh(), reconstruct(pm)));
    }
}

TEST(Roundtrip, OtherVocabularyAndBins) {
    const ProgressiveMesh pm = encode_generated(gen::icosphere(2), 1024);
    const Vocabulary v = Vocabulary::coordinates_first(1024);
    const std::vector<Token> tokens = serialize(pm, v);
    EXPECT_TRUE(same_mesh(reconstruct(decode(tokens, v)), reconstruct(pm)));
    EXPECT_THROW(serialize(pm, Vocabulary{}), Error);  // bins disagree

    // A coordinate off the grid would become another token's id: refused, not written.
    ProgressiveMesh off = pm;
    off.splits.back().t[1] = 1024;
    pmtok::testing::expect_error([&] { serialize(off, v); }, ErrorKind::invalid_argument,
                                 "coordinate 1024 is outside the grid of 1024 bins");
}

TEST(Roundtrip, VerifyHelperDetectsAMismatch) {
    const Prepared p = prepare(gen::icosphere(1));
    const ProgressiveMesh pm = simplify(p.mesh);
    const std::vector<Token> tokens = serialize(pm, Vocabulary{});
    const VerifyResult ok = verify_roundtrip(tokens, Vocabulary{}, p.mesh);
    EXPECT_TRUE(ok.exact) << ok.problem;
    EXPECT_EQ(ok.levels_checked, pm.splits.size() + 1);
    QuantizedMesh other = p.mesh;
    std::swap(other.faces[0][1], other.faces[0][2]);
    EXPECT_FALSE(verify_roundtrip(tokens, Vocabulary{}, other).exact);
    std::vector<Token> cut(tokens.begin(), tokens.end() - 1);
    EXPECT_FALSE(verify_roundtrip(cut, Vocabulary{}, p.mesh).exact);
}

TEST(Truncation, KeepsBaseAndWholeSplits) {
    const ProgressiveMesh pm = encode_generated(gen::icosphere(2));
    const SequenceStats full = sequence_stats(pm);
    const size_t budget = full.tokens / 2;
    SequenceStats st;
    const std::vector<Token> tokens = serialize(pm, Vocabulary{}, budget, &st);
    EXPECT_LE(tokens.size(), budget);
    EXPECT_GT(tokens.size() + 12, budget);  // the next split would not have fit
    EXPECT_EQ(tokens.back(), eos);
    EXPECT_TRUE(st.truncated());
    EXPECT_EQ(st.vsplits + st.dropped_vsplits, pm.splits.size());
    EXPECT_TRUE(same_mesh(reconstruct(decode(tokens)), reconstruct(pm, st.vsplits)));
    EXPECT_THROW(serialize(pm, Vocabulary{}, 3 + 9 * pm.base.faces.size() - 1), Error);
    EXPECT_EQ(serialize(pm, Vocabulary{}, 3 + 9 * pm.base.faces.size()).size(), 3 + 9 * pm.base.faces.size());
    EXPECT_EQ(serialize(pm, Vocabulary{}, full.tokens), serialize(pm, Vocabulary{}));
}

TEST(Decode, FaceBudget) {
    const ProgressiveMesh pm = encode_generated(gen::icosphere(2));
    const std::vector<Token> tokens = serialize(pm, Vocabulary{});
    EXPECT_EQ(decode_max_faces(tokens, Vocabulary{}, 100).faces.size(), 100u);
    EXPECT_EQ(decode_max_faces(tokens, Vocabulary{}, 1).faces.size(), pm.base.faces.size());
    EXPECT_EQ(decode_max_faces(tokens, Vocabulary{}, 100000).faces.size(), 320u);
    // With border splits (one face each) the budget is met exactly too; the reference steps a cursor.
    const ProgressiveMesh open = encode_generated(gen::combine(gen::grid(5), gen::open_fan(6), {3, 0, 0}));
    const std::vector<Token> open_tokens = serialize(open, Vocabulary{});
    for (size_t budget = open.base.faces.size(); budget <= 60; ++budget) {
        LodCursor cursor(open);
        while (cursor.level() < cursor.levels() &&
               cursor.faces().size() + (open.splits[cursor.level()].is_boundary() ? 1 : 2) <= budget)
            cursor.refine();
        ASSERT_TRUE(same_mesh(decode_max_faces(open_tokens, Vocabulary{}, budget), cursor.mesh())) << budget;
    }
}

TEST(Mask, ExactOnPrefixesOfRealSequences) {
    for (const Mesh& m : {gen::icosphere(1), gen::grid(4), gen::open_fan(5)}) {
        expect_mask_exact_along(serialize(encode_generated(m), Vocabulary{}), Vocabulary{}, 7);
    }
}

TEST(Mask, RandomWalksStayValidAndNeverStall) {
    std::mt19937 rng(12345);
    const std::vector<const char*> names = {"sphere", "grid", "torus"};
    const Mesh meshes[] = {gen::icosphere(1), gen::grid(5), gen::torus(8, 5)};
    for (uint32_t bins : {128u, 8u}) {
        for (const Mesh& m : meshes) {
            const Prepared p = prepare(m, {bins});
            if (!p.accepted()) continue;
            const std::vector<Token> tokens = serialize(simplify(p.mesh), Vocabulary::reference(bins));
            // Start from the real M0, then sample uniformly among the allowed tokens.
            std::vector<Token> prefix(tokens.begin(), std::find(tokens.begin(), tokens.end(), Token(sep)) + 1);
            Decoder d = fed(prefix, Vocabulary::reference(bins));
            for (int step = 0; step < 3000 && d.phase() != Decoder::Phase::done; ++step) {
                const std::vector<uint64_t> mask = d.allowed();
                std::vector<Token> choices;
                for (Token t = 0; t < d.vocabulary().size(); ++t)
                    if (bit(mask, t)) choices.push_back(t);
                ASSERT_FALSE(choices.empty()) << "stalled after " << prefix.size() << " tokens";
                // Prefer to continue rather than stop, so walks get long.
                Token t = choices[rng() % choices.size()];
                if (t == eos && choices.size() > 1 && rng() % 50) continue;
                if (step % 97 == 0) expect_mask_exact(d, prefix, true);
                ASSERT_TRUE(d.feed(t).ok());
                prefix.push_back(t);
                if (d.at_split_boundary()) {
                    ASSERT_TRUE(d.last_split_is_manifold());
                    if (d.splits_applied() % 50 == 0) {
                        ASSERT_EQ(check_oriented_manifold(d.mesh()), Rejection::none);
                    }
                }
            }
            ASSERT_EQ(check_oriented_manifold(d.mesh()), Rejection::none);
            // The walk, completed with <eos>, is a sequence that decodes.
            if (d.at_split_boundary()) {
                prefix.push_back(eos);
                EXPECT_NO_THROW(decode(prefix, Vocabulary::reference(bins)));
            }
        }
    }
}

// Random M0s on tiny grids, where faces collide and the grid fills up: the mask stays exact, and a
// face the mask lets start can always be finished (it never empties mid-face).
TEST(Mask, ExactDuringARandomBaseMeshAndNeverStuckMidFace) {
    for (uint32_t bins : {2u, 3u, 4u}) {
        std::mt19937 rng(7 + bins);
        Decoder d(Vocabulary::reference(bins));
        std::vector<Token> prefix;
        ASSERT_TRUE(d.feed(bos).ok());
        prefix.push_back(bos);
        size_t faces = 0, blocked = 0;
        for (int step = 0; step < 600; ++step) {
            const std::vector<uint64_t> mask = d.allowed();
            std::vector<Token> choices;
            for (Token t = 0; t < d.vocabulary().size(); ++t)
                if (bit(mask, t) && t != sep) choices.push_back(t);
            const bool face_boundary = (prefix.size() - 1) % 9 == 0;
            if (choices.empty()) {
                ASSERT_TRUE(face_boundary) << "stuck mid-face at token " << prefix.size() << ", bins " << bins;
                break;  // the grid has no room for another face
            }
            expect_mask_exact(d, prefix, step % 40 == 0);
            if (bins == 2)  // which refusals the crowded grid produces
                for (uint16_t q = 0; q < bins; ++q) {
                    Decoder probe = fed(prefix, Vocabulary::reference(bins));
                    blocked += probe.feed(Vocabulary::reference(bins).coord(q)).error == DecodeError::base_face_blocked;
                }
            const Token t = choices[rng() % choices.size()];
            ASSERT_TRUE(d.feed(t).ok());
            prefix.push_back(t);
            faces += (prefix.size() - 1) % 9 == 0;
        }
        // Bins 2 fills its grid; 600 steps do not fill bins 3 or 4 (about 210 and 1 260 faces would).
        EXPECT_GE(faces, bins == 2 ? 4u : 20u) << "the walk made too few faces to crowd the grid, bins " << bins;
        if (bins == 2) {
            EXPECT_GT(blocked, 0u) << "the walk never met a face that could not be finished";
        }
    }
}

// The fuzzer's case: a second corner that makes a directed edge used before leaves no third corner,
// so it is refused when it is read, not one coordinate later.
TEST(Mask, ASecondCornerThatReusesADirectedEdgeIsRefused) {
    Decoder d;
    ASSERT_TRUE(d.feed(bos).ok());
    for (uint16_t q : {0, 0, 0, 1, 0, 0, 0, 1, 0}) ASSERT_TRUE(d.feed(c(q)).ok());  // A B C
    for (uint16_t q : {0, 0, 0, 1, 0}) ASSERT_TRUE(d.feed(c(q)).ok());              // A, then B's x y
    EXPECT_EQ(d.feed(c(0)).error, DecodeError::base_edge_conflict);                 // B again: A -> B used
    EXPECT_FALSE(bit(d.allowed(), c(0)));
    EXPECT_TRUE(d.feed(c(1)).ok());  // (1, 0, 1) is new
}

TEST(Malformed, RejectedWithReasonAndPosition) {
    const std::vector<Token> good = serialize(encode_generated(gen::icosphere(1)), Vocabulary{});
    const size_t sep_at = size_t(std::find(good.begin(), good.end(), Token(sep)) - good.begin());
    auto fails_with = [](const std::vector<Token>& tokens, const std::string& reason) {
        pmtok::testing::expect_error([&] { decode(tokens); }, ErrorKind::invalid_sequence, reason);
    };
    fails_with({}, "without <eos>");
    fails_with({c(1)}, "expected_bos");
    fails_with(std::vector<Token>(good.begin(), good.end() - 1), "without <eos>");
    fails_with({bos, c(1), c(2), c(3), c(4), c(5), c(6), c(7), c(8), sep}, "token 9");  // M0 of 8 tokens
    fails_with({bos, c(1), c(2), c(3), c(4), c(5), c(6), c(7), c(8), sep}, "sep_mid_face");
    fails_with({bos, sep}, "empty_base");
    fails_with({bos, eos}, "eos_in_base");
    fails_with({bos, c(1), c(2), c(3), eos}, "eos_in_base");                                      // mid-face
    fails_with({bos, c(0), c(0), c(0), c(1), c(0), c(0), c(0), c(1), c(0), eos}, "eos_in_base");  // after a face
    fails_with({bos, c(1), c(1), c(1), c(1), c(1), c(1)}, "degenerate_face");
    // Two triangles sharing only a vertex: a bow-tie, caught when <sep> closes M0.
    fails_with({bos,  c(0), c(0), c(0), c(1), c(0), c(0), c(0), c(1), c(0),
                c(0), c(0), c(0), c(5), c(5), c(0), c(5), c(6), c(0), sep},
               "invalid_base_mesh");
    // A second face reusing the directed edge of the first is refused at its last coordinate.
    fails_with({bos,  c(0), c(0), c(0), c(1), c(0), c(0), c(0), c(1), c(0),
                c(0), c(0), c(0), c(1), c(0), c(0), c(0), c(0), c(1), sep},
               "base_edge_conflict");
    fails_with({bos, Token(133)}, "out_of_vocabulary");
    fails_with({bos, Token(60000)}, "out_of_vocabulary");
    std::vector<Token> eos_mid(good.begin(), good.begin() + long(sep_at) + 4);
    eos_mid.push_back(eos);
    fails_with(eos_mid, "eos_mid_split");
    std::vector<Token> nil_nil(good.begin(), good.begin() + long(sep_at) + 4);  // s complete
    nil_nil.push_back(nil);  // l = nil, but s of a closed sphere is interior
    fails_with(nil_nil, "l_not_neighbor");
    std::vector<Token> after(good);
    after.push_back(c(0));
    fails_with(after, "after_eos");
    std::vector<Token> pad_mid(good.begin(), good.begin() + 5);
    pad_mid.push_back(0);
    fails_with(pad_mid, "unexpected_token");

    // Two <nil>s on an open mesh.
    const std::vector<Token> open = serialize(encode_generated(gen::grid(3)), Vocabulary{});
    const size_t open_sep = size_t(std::find(open.begin(), open.end(), Token(sep)) - open.begin());
    std::vector<Token> two_nils;
    for (size_t i = 0; i <= open_sep + 3; ++i) two_nils.push_back(open[i]);
    Decoder d = fed(two_nils);
    if (d.accepts(nil)) {  // s is a boundary vertex: one nil is fine, a second is not
        two_nils.push_back(nil);
        two_nils.push_back(nil);
        fails_with(two_nils, "r_not_neighbor");
    }

    // Random garbage never crashes and is rejected.
    std::mt19937 rng(99);
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<Token> junk(1 + rng() % 60);
        for (Token& t : junk) t = Token(rng() % 140);
        if (trial % 2) junk[0] = bos;
        EXPECT_THROW(decode(junk), Error);
    }
    // A rejected token leaves the state unchanged.
    Decoder state = fed(std::vector<Token>(good.begin(), good.begin() + long(sep_at) + 1));
    const size_t before = state.position();
    EXPECT_FALSE(state.feed(Token(nil)).ok());
    EXPECT_EQ(state.position(), before);
    EXPECT_TRUE(state.feed(good[sep_at + 1]).ok());
}

TEST(Decode, WholeSequencePathAcceptsExactlyWhatTheStateMachineAccepts) {
    const std::vector<Token> good =
        serialize(encode_generated(gen::combine(gen::icosphere(1), gen::grid(3), {3, 0, 0})), Vocabulary{});
    const size_t sep_at = size_t(std::find(good.begin(), good.end(), Token(sep)) - good.begin());
    std::mt19937 rng(2024);
    size_t accepted = 0, rejected = 0;
    for (int trial = 0; trial < 600; ++trial) {
        std::vector<Token> seq = good;
        const size_t at = sep_at + 1 + rng() % (seq.size() - sep_at - 1);
        seq[at] = Token(rng() % 136);  // anything, including ids outside the vocabulary
        if (trial % 3 == 0) seq.erase(seq.begin() + long(at));
        Decoder d;
        bool ok = true;
        for (Token t : seq) ok = ok && d.feed(t).ok();
        ok = ok && d.phase() == Decoder::Phase::done;
        try {
            const ProgressiveMesh pm = decode(seq);
            ASSERT_TRUE(ok) << "decode() accepted what the state machine rejects (trial " << trial << ")";
            ASSERT_TRUE(same_mesh(reconstruct(pm), d.mesh()));
            ++accepted;
        } catch (const Error&) {
            ASSERT_FALSE(ok) << "decode() rejected what the state machine accepts (trial " << trial << ")";
            ++rejected;
        }
    }
    EXPECT_GT(accepted, 0u);
    EXPECT_GT(rejected, 0u);
}

TEST(Decode, LargeMeshesAgreeWithTheStateMachineToo) {
    // Over some 16k vertices decode() prefetches splits ahead of applying them.
    const ProgressiveMesh pm = encode_generated(gen::torus(160, 120), 4096);
    const Vocabulary v = Vocabulary::reference(4096);
    const std::vector<Token> good = serialize(pm, v);
    ASSERT_GT(pm.base.positions.size() + pm.splits.size(), 16384u);
    const ProgressiveMesh decoded = decode(good, v);
    EXPECT_TRUE(same_mesh(reconstruct(decoded), reconstruct(pm)));
    ASSERT_EQ(decoded.splits.size(), pm.splits.size());

    // A corrupted token near the end is named exactly as feeding token by token names it.
    std::mt19937 rng(11);
    size_t rejected = 0;
    for (int trial = 0; trial < 6; ++trial) {
        std::vector<Token> seq = good;
        seq[seq.size() - 2 - rng() % 200] = v.coord(uint16_t(rng() % 4096));
        Decoder d(v);
        std::string expected;
        for (size_t i = 0; i < seq.size() && expected.empty(); ++i)
            if (const FeedResult r = d.feed(seq[i]); !r.ok())
                expected = "token " + std::to_string(i) + " (id " + std::to_string(seq[i]) + "): " + to_string(r.error);
        try {
            decode(seq, v);
            EXPECT_TRUE(expected.empty()) << "decode() accepted what the state machine rejects";
        } catch (const Error& e) {
            ASSERT_FALSE(expected.empty()) << e.what();
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what() << " vs " << expected;
            ++rejected;
        }
    }
    EXPECT_GT(rejected, 0u);
}

TEST(Mask, ExactUntilTheGridIsFull) {
    // With 2 bins there are 8 positions: walks fill planes, columns and finally the whole grid.
    const Vocabulary v = Vocabulary::reference(2);
    const QuantizedMesh tetra{
        2, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
    const std::vector<Token> base = serialize(ProgressiveMesh{tetra, {}}, v);
    std::mt19937 rng(5);
    size_t filled = 0;
    for (int walk = 0; walk < 40; ++walk) {
        std::vector<Token> prefix(base.begin(), base.end() - 1);  // without <eos>
        Decoder d = fed(prefix, v);
        while (d.phase() != Decoder::Phase::done) {
            expect_mask_exact(d, prefix, true);
            const std::vector<uint64_t> mask = d.allowed();
            std::vector<Token> choices;
            for (Token t = 0; t < v.size(); ++t)
                if (bit(mask, t) && (t != eos || d.mesh().positions.size() == 8 || rng() % 8 == 0))
                    choices.push_back(t);
            if (choices.empty()) choices.push_back(eos);
            const Token t = choices[rng() % choices.size()];
            ASSERT_TRUE(d.feed(t).ok());
            prefix.push_back(t);
        }
        EXPECT_EQ(check_oriented_manifold(d.mesh()), Rejection::none);
        if (d.mesh().positions.size() == 8) {
            EXPECT_EQ(d.splits_applied(), 4u);
            ++filled;
        }
    }
    EXPECT_GT(filled, 0u);  // some walks reached a full grid, where only <eos> is allowed
}

// Cropping a whole sequence gives what serializing with that budget gives, for every budget.
TEST(Truncate, EqualsSerializingWithTheBudget) {
    for (const Mesh& m : {gen::icosphere(2), gen::grid(6), gen::torus(8, 5)}) {
        const ProgressiveMesh pm = encode_generated(m, 64);
        const Vocabulary vocab = Vocabulary::reference(64);
        const std::vector<Token> whole = serialize(pm, vocab);
        const size_t base = 9 * pm.base.faces.size() + 3;
        EXPECT_EQ(truncate_tokens(whole, vocab, whole.size() + 5), whole);
        for (size_t budget = base; budget <= whole.size(); budget += 7)
            ASSERT_EQ(truncate_tokens(whole, vocab, budget), serialize(pm, vocab, budget)) << budget;
        pmtok::testing::expect_error([&] { truncate_tokens(whole, vocab, base - 1); }, ErrorKind::too_long, "M0 needs");
        std::vector<Token> cut(whole.begin(), whole.end() - 3);
        pmtok::testing::expect_error([&] { truncate_tokens(cut, vocab, whole.size()); }, ErrorKind::invalid_sequence,
                                     "");
    }
}

// Level k's count is the length of the sequence of M0 and the first k splits, in either scheme.
TEST(LevelTokenCounts, EachIsTheLengthOfThatLevelsSequence) {
    for (const Mesh& m : {gen::icosphere(2), gen::grid(6), gen::torus(8, 5)}) {
        const ProgressiveMesh pm = encode_generated(m, 64);
        for (Scheme scheme : {Scheme::vertexregen, Scheme::compact}) {
            SCOPED_TRACE(to_string(scheme));
            const std::vector<size_t> counts = level_token_counts(pm, scheme);
            ASSERT_EQ(counts.size(), pm.splits.size() + 1);
            EXPECT_EQ(counts[0], 3 + 9 * pm.base.faces.size());
            const Vocabulary vocab = Vocabulary::for_scheme(scheme, 64);
            for (size_t k = 0; k <= pm.splits.size(); ++k) {
                const ProgressiveMesh level{pm.base, std::vector<VSplit>(pm.splits.begin(), pm.splits.begin() + long(k))};
                ASSERT_EQ(counts[k], serialize(level, vocab).size()) << k;
            }
        }
    }
}
