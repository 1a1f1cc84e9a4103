// The decoder's token budget (DecoderOptions::max_tokens): every walk the mask allows ends with <eos>
// within the budget, M0 stays a manifold after every face, and the mask is still exactly feed().
#include <gtest/gtest.h>

#include <random>

#include "mask_checks.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/prepare.hpp"

using namespace pmtok;
using pmtok::testing::bit;
using pmtok::testing::expect_mask_exact;

namespace {

constexpr Token bos = 1, eos = 2, sep = 3;
constexpr Token c(int q) { return Token(q + 5); }

DecoderOptions budget(size_t n) {
    DecoderOptions o;
    o.max_tokens = n;
    return o;
}

}  // namespace

TEST(Budget, TheSmallestSequenceIsOneFace) {
    const Vocabulary vocab = Vocabulary::reference(8);
    Decoder too_small(vocab, budget(11));
    EXPECT_EQ(too_small.feed(bos).error, DecodeError::over_budget);
    Decoder d(vocab, budget(12));
    ASSERT_TRUE(d.feed(bos).ok());
    for (int q : {0, 0, 0, 1, 0, 0, 0, 1, 0}) ASSERT_TRUE(d.feed(c(q)).ok());
    // No room for another face: only <sep>, then only <eos>.
    EXPECT_EQ(d.feed(c(2)).error, DecodeError::over_budget);
    std::vector<uint64_t> mask = d.allowed();
    for (Token t = 0; t < vocab.size(); ++t) EXPECT_EQ(bit(mask, t), t == sep) << t;
    ASSERT_TRUE(d.feed(sep).ok());
    mask = d.allowed();
    for (Token t = 0; t < vocab.size(); ++t) EXPECT_EQ(bit(mask, t), t == eos) << t;
    EXPECT_EQ(d.feed(c(0)).error, DecodeError::over_budget);
    EXPECT_TRUE(d.feed(eos).ok());
}

TEST(Budget, AFaceTouchingTheBaseAtALoneVertexIsRefused) {
    const Vocabulary vocab = Vocabulary::reference(8);
    Decoder d(vocab, budget(100));
    ASSERT_TRUE(d.feed(bos).ok());
    for (int q : {0, 0, 0, 1, 0, 0, 0, 1, 0}) ASSERT_TRUE(d.feed(c(q)).ok());  // (0,0,0) (1,0,0) (0,1,0)
    // (0,0,0) again, then two fresh corners: the new face would meet M0 at one vertex only.
    // A fresh b is accepted: the face can still end at (1,0,0) and so share the edge (0,0,0)-(1,0,0).
    for (int q : {0, 0, 0, 5, 5, 5}) ASSERT_TRUE(d.feed(c(q)).ok());
    EXPECT_EQ(d.feed(c(6)).error, DecodeError::base_face_blocked);  // a fresh c would not
    const std::vector<uint64_t> mask = d.allowed();
    for (Token t = 0; t < vocab.size(); ++t) EXPECT_EQ(bit(mask, t), t == c(1)) << t;
    for (int q : {1, 0, 0}) ASSERT_TRUE(d.feed(c(q)).ok());
    EXPECT_EQ(check_oriented_manifold(d.mesh()), Rejection::none);
    // Without a budget the same face is accepted (and M0 would be a bow-tie at <sep>).
    Decoder free(vocab);
    for (Token t : std::vector<Token>{bos, c(0), c(0), c(0), c(1), c(0), c(0), c(0), c(1), c(0), c(0), c(0), c(0), c(5),
                                      c(5), c(5), c(6), c(6), c(6)})
        ASSERT_TRUE(free.feed(t).ok());
    EXPECT_EQ(free.feed(sep).error, DecodeError::invalid_base_mesh);
}

// Uniform random walks over the mask from <bos>: they never stall, never pass the budget, and always
// end with <eos>; M0 is a manifold after every face and every walk decodes.
TEST(Budget, RandomWalksAlwaysEndWithinTheBudget) {
    size_t walks = 0, splits = 0;
    for (uint32_t bins : {3u, 4u, 8u, 16u}) {
        const Vocabulary vocab = Vocabulary::reference(bins);
        for (size_t max_tokens : {12u, 23u, 40u, 101u, 300u}) {
            std::mt19937 rng(uint32_t(bins * 1000 + max_tokens));
            for (int walk = 0; walk < 12; ++walk) {
                Decoder d(vocab, budget(max_tokens));
                std::vector<Token> prefix;
                while (d.phase() != Decoder::Phase::done) {
                    const std::vector<uint64_t> mask = d.allowed();
                    std::vector<Token> choices;
                    for (Token t = 0; t < vocab.size(); ++t)
                        if (bit(mask, t)) choices.push_back(t);
                    ASSERT_FALSE(choices.empty())
                        << "stalled after " << prefix.size() << " tokens, bins " << bins << ", budget " << max_tokens;
                    if (prefix.size() % 13 == 0)
                        expect_mask_exact(d, prefix, prefix.size() % 39 == 0, budget(max_tokens));
                    // Rarely choose to stop, so that walks use their budget.
                    Token t = choices[rng() % choices.size()];
                    if ((t == eos || t == sep) && choices.size() > 1 && rng() % 8) continue;
                    ASSERT_TRUE(d.feed(t).ok());
                    prefix.push_back(t);
                    if (d.phase() == Decoder::Phase::base && prefix.size() > 1 && (prefix.size() - 1) % 9 == 0) {
                        ASSERT_EQ(check_oriented_manifold(d.mesh()), Rejection::none) << "M0 after " << prefix.size();
                    }
                }
                ASSERT_LE(prefix.size(), max_tokens);
                const ProgressiveMesh pm = decode(prefix, vocab);  // throws if it does not decode
                splits += pm.splits.size();
                ++walks;
            }
        }
    }
    EXPECT_EQ(walks, 4u * 5u * 12u);
    EXPECT_GT(splits, 100u);  // the walks reached the split phase, not only M0
}
