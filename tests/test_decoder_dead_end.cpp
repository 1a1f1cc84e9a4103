// The decoder's one dead end (docs/format.md §5), found by fuzz/fuzz_decoder.cpp: without a budget,
// M0 faces that can never become a valid M0 fill a crowded grid until no face fits and <sep> is
// refused, so the mask is empty before <eos>. With a budget it cannot happen.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pmtok/decoder.hpp"
#include "pmtok/prepare.hpp"

using namespace pmtok;

namespace {

constexpr Token bos = 1, sep = 3;

// 16 faces on all 8 positions of a 2-bin grid, 9 coordinates (0 or 1) each: every edge has two
// faces (V - E + F = 8 - 24 + 16 = 0, a torus) but one vertex is pinched between two closed fans.
const char* const kPinchedTorus[] = {
    "110101111", "111001100", "101100001", "010101110", "110111010", "110100011", "011001010", "101001111",
    "101010100", "110011100", "111100010", "110001000", "111011000", "011010001", "101000011", "110000001",
};

std::vector<Token> pinched_torus_tokens() {
    std::vector<Token> tokens{bos};
    for (const char* face : kPinchedTorus)
        for (const char* q = face; *q; ++q) tokens.push_back(Token(5 + (*q - '0')));
    return tokens;
}

bool any_bit(const std::vector<uint64_t>& mask) {
    for (const uint64_t w : mask)
        if (w) return true;
    return false;
}

}  // namespace

TEST(DecoderDeadEnd, WithoutABudgetAPinchedBaseInAFullGridLeavesNoToken) {
    const Vocabulary vocab = Vocabulary::reference(2);
    Decoder d(vocab);
    const std::vector<Token> tokens = pinched_torus_tokens();
    for (size_t i = 0; i < tokens.size(); ++i) {
        ASSERT_TRUE(any_bit(d.allowed())) << "the mask emptied early, at " << i;
        ASSERT_TRUE(d.feed(tokens[i]).ok()) << "token " << i;
    }
    const QuantizedMesh m0 = d.mesh();
    EXPECT_EQ(m0.positions.size(), 8u);
    EXPECT_EQ(m0.faces.size(), 16u);
    EXPECT_EQ(check_oriented_manifold(m0), Rejection::non_manifold_vertex);
    EXPECT_EQ(d.phase(), Decoder::Phase::base);
    EXPECT_FALSE(any_bit(d.allowed()));
    EXPECT_EQ(d.feed(sep).error, DecodeError::invalid_base_mesh);
    for (Token t = 0; t < vocab.size(); ++t) EXPECT_FALSE(d.accepts(t)) << t;
}

TEST(DecoderDeadEnd, WithABudgetTheSameTokensNeverEmptyTheMask) {
    // The budget keeps M0 a manifold face by face: the faces that pinch are refused, and the mask
    // (here with <sep> in it at every face boundary) never empties.
    const Vocabulary vocab = Vocabulary::reference(2);
    DecoderOptions options;
    options.max_tokens = 1000;
    Decoder d(vocab, options);
    size_t refused = 0;
    for (const Token t : pinched_torus_tokens()) {
        const std::vector<uint64_t> mask = d.allowed();
        ASSERT_TRUE(any_bit(mask)) << "at " << d.position();
        if (d.phase() == Decoder::Phase::base && (d.position() - 1) % 9 == 0 && d.position() > 1) {
            EXPECT_TRUE(d.accepts(sep)) << "at " << d.position();
            EXPECT_EQ(check_oriented_manifold(d.mesh()), Rejection::none) << "at " << d.position();
        }
        if (!d.feed(t).ok()) ++refused;
    }
    EXPECT_GT(refused, 0u);
    EXPECT_TRUE(any_bit(d.allowed()));
}
